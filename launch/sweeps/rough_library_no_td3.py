"""Ablation of the flat runner: as rough_library.py (frozen options, 5
seeds, 200k env steps each, on the training course), with `run_td3` left
out, so the meta-controller picks between the two rough-ground primitives
only. The frozen hierarchy runs `run_td3` (flat ground only; alone it stops
at the first blocks) in about 45% of its env steps and flips near blocks
more often than elsewhere: this row says what the flat runner buys and
what it costs."""

from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON
from hier_composer.launch.sweeps.rough_library import LIBRARY

WITHOUT_TD3 = tuple(p for p in LIBRARY if not p.endswith('run_td3.pt'))


def get_sweep():
  return meta_variant(200_000, {'option_paths': WITHOUT_TD3}, eval_every=20_000,
                      layouts=('train',), evaluate_on=EVALUATE_ON)
