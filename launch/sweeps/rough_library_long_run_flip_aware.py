"""Flip-aware meta training over the default library (the flips
target): rough_library_long_run.py's fine-tuned arm, with a fall (lying on
the back) ending the training episode at a cost of 100, as
rough_library_flip_aware.py did for the library before it. 5 seeds on the
training course; the final evaluations run the report's task, without the
termination, so their returns compare with every other row."""

from hier_composer.launch.sweeps import rough_library_flip_aware
from hier_composer.launch.sweeps import rough_library_long_run


def get_sweep():
  sweep = rough_library_long_run.get_sweep()
  sweep.grid['arm'] = ['finetune']
  sweep.overrides.task.update(rough_library_flip_aware.FALL_ENDS_TRAINING)
  sweep.evaluate_overrides = dict(rough_library_flip_aware.REPORT_TASK_EVALUATION)
  return sweep
