"""Ablation of a recovery skill: as rough_library.py (frozen options, 5
seeds, 200k env steps each), with a fourth option, `get_up`, trained on
`rough` from states where the cheetah lies on its back
(checkpoints/rough/get_up.json: the run reward plus the torso's
uprightness). On the training course only: the ablation table compares it
with the rough library's row there."""

from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON
from hier_composer.launch.sweeps.rough_library import LIBRARY

GET_UP = 'checkpoints/rough/get_up.pt'


def get_sweep():
  return meta_variant(200_000, {'option_paths': LIBRARY + (GET_UP,)}, eval_every=20_000,
                      layouts=('train',), evaluate_on=EVALUATE_ON)
