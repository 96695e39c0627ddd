"""As rough_library.py, with the options fine-tuned on the course while the
meta-controller learns (`finetune.enabled`): 5 seeds per training layout,
200k env steps each."""

from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON
from hier_composer.launch.sweeps.rough_library import LIBRARY


def get_sweep():
  return meta_variant(200_000, {'option_paths': LIBRARY, 'finetune': {'enabled': True}},
                      eval_every=20_000, layouts=('train', 'random'), evaluate_on=EVALUATE_ON)
