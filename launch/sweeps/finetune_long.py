"""Fine-tuned options at the frozen runs' budget: 200k env steps (20k meta
steps) instead of finetune.py's 100k; otherwise the same sweep."""

from hier_composer.launch.sweeps import finetune


def get_sweep():
  sweep = finetune.get_sweep()
  sweep.overrides.total_steps = 200_000
  return sweep
