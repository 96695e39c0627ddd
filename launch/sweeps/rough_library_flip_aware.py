"""Flip-aware meta training: as rough_library.py (frozen options), with a
fall (lying on the back) ending the training episode at a cost of 100
(`fall_ends_episode`, `fall_penalty`; bisk ends its episodes so). The final
evaluations run the report's task, without the termination, so their returns
compare with every other row; the evaluations during training (eval.csv)
keep it."""

from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON
from hier_composer.launch.sweeps.rough_library import LIBRARY


# Training: a fall ends the episode at this cost; evaluation: the report's task.
FALL_ENDS_TRAINING = {'fall_ends_episode': True, 'fall_penalty': 100.0}
REPORT_TASK_EVALUATION = {'fall_ends_episode': False, 'fall_penalty': 0.0}


def get_sweep():
  sweep = meta_variant(200_000, {'option_paths': LIBRARY}, eval_every=20_000,
                       layouts=('train', 'random'), evaluate_on=EVALUATE_ON)
  sweep.overrides.task = dict(FALL_ENDS_TRAINING)
  sweep.evaluate_overrides = dict(REPORT_TASK_EVALUATION)
  return sweep
