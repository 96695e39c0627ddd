"""Fine-tuned options at the frozen runs' budget: 20k meta steps (200k env
steps) instead of finetune.py's 10k; otherwise the same sweep."""

from launch.sweeps import finetune


def get_sweep():
  sweep = finetune.get_sweep()
  sweep.overrides.total_steps = 20_000
  return sweep
