"""Ablation of robust pre-training: as rough_library.py (frozen options, 5
seeds, 200k env steps each), with `run_rough` swapped for
`run_rough_robust`, the same recipe trained with random pushes (on 20% of
the control steps, up to 300 N on the torso) and 5 random-action steps
after each reset, as Lee et al. 2019 made their primitives robust
(checkpoints/rough/run_rough_robust.json). On the training course only:
the ablation table compares it with the rough library's row there."""

from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON
from hier_composer.launch.sweeps.rough_library import LIBRARY

ROBUST_LIBRARY = tuple(p.replace('run_rough.pt', 'run_rough_robust.pt') for p in LIBRARY)


def get_sweep():
  return meta_variant(200_000, {'option_paths': ROBUST_LIBRARY}, eval_every=20_000,
                      layouts=('train',), evaluate_on=EVALUATE_ON)
