"""Ablation of start-state diversity: as rough_library.py (frozen options,
5 seeds, 200k env steps each), with `run_rough` swapped for `run_rough_ss`,
the same recipe trained with half its episodes starting from harvested
states (checkpoints/rough/run_rough_ss.json). On the training course only:
the ablation table compares it with the rough library's row there."""

from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON
from hier_composer.launch.sweeps.rough_library import LIBRARY

START_STATE_LIBRARY = tuple(p.replace('run_rough.pt', 'run_rough_ss.pt') for p in LIBRARY)


def get_sweep():
  return meta_variant(200_000, {'option_paths': START_STATE_LIBRARY}, eval_every=20_000,
                      layouts=('train',), evaluate_on=EVALUATE_ON)
