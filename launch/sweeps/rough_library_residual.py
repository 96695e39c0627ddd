"""The residual ingredient: the frozen rough-ground library with
one residual learner correcting every option's action
(`residual.enabled`, agents/residual.py), on the training course, against
the frozen and the fine-tuned hierarchies of rough_library.py and
rough_library_finetune.py. Fine-tuning splits the course's 200k
transitions between the options' learners; the residual learner learns
from all of them (one update per env step, as fine-tuning), with a fresh
critic and a correction of at most a quarter of the action range
(`residual.scale=0.5` half ranges)."""

from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON
from hier_composer.launch.sweeps.rough_library import LIBRARY


def get_sweep():
  return meta_variant(200_000, {'option_paths': LIBRARY, 'residual': {'enabled': True}},
                      eval_every=20_000, evaluate_on=EVALUATE_ON)
