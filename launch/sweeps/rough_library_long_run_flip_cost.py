"""Flip-aware meta training by cost instead of termination (the flips
target): rough_library_long_run.py's fine-tuned arm, with each flip costing
100 reward on the step it happens (`flip_penalty`; the fall cost of
rough_library_long_run_flip_aware.py) and the episode going on, so the
options, fine-tuned on the course, still see the states after a flip and
can learn to get back up, which a termination hides from them. 5 seeds on
the training course; the final evaluations run the report's task, without
the cost, so their returns compare with every other row; the evaluations
during training (eval.csv) keep it."""

from hier_composer.launch.sweeps import rough_library_long_run

FLIP_COST_TRAINING = {'flip_penalty': 100.0}
REPORT_TASK_EVALUATION = {'flip_penalty': 0.0}


def get_sweep():
  sweep = rough_library_long_run.get_sweep()
  sweep.grid['arm'] = ['finetune']
  sweep.overrides.task.update(FLIP_COST_TRAINING)
  sweep.evaluate_overrides = dict(REPORT_TASK_EVALUATION)
  return sweep
