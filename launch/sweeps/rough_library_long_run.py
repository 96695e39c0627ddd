"""Longer pre-training where it pays: the rough library with
`run_rough` trained on to 600k env steps (checkpoints/rough/run_rough_600k.pt:
the same run continued from its 300k checkpoint, its card has the commands),
the options frozen and fine-tuned, 5 seeds each on the training course,
200k env steps of the meta-controller's own; against rough_library.py's and
rough_library_finetune.py's rows (options' pre-training: 1.16M env steps
here, 860k there)."""

from hier_composer.agents.meta_config import ROUGH_600K_LIBRARY
from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON


def get_sweep():
  sweep = meta_variant(200_000, {'option_paths': ROUGH_600K_LIBRARY}, eval_every=20_000,
                       layouts=('train',), evaluate_on=EVALUATE_ON)
  sweep.grid['arm'] = ['frozen', 'finetune']
  sweep.arms = {name: {'agent': 'dqn_meta', 'overrides': {'agent': {'finetune': {
      'enabled': name == 'finetune'}}}} for name in ('frozen', 'finetune')}
  return sweep
