"""The meta-controller over the rough-ground library (checkpoints/rough/):
primitives pre-trained on the generic `rough` task (TD3 switches, observing
the next feature ahead), frozen, 5 seeds on the fixed training course and on
random courses, 200k env steps each; evaluated with 100 episodes on `train`,
`shifted` and the fixed layouts of two other layout seeds. fp32 matmuls, as
the Table 1 runs it is compared with."""

from hier_composer.agents.meta_config import ROUGH_LIBRARY as LIBRARY
from hier_composer.launch.sweeps import meta_variant

EVALUATE_ON = ('train', 'shifted', 'train@1', 'train@2')


def get_sweep():
  return meta_variant(200_000, {'option_paths': LIBRARY}, eval_every=20_000,
                      layouts=('train', 'random'), evaluate_on=EVALUATE_ON)
