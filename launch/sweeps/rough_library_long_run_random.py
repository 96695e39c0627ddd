"""rough_library_long_run.py's arms (the library with `run_rough_600k`,
options frozen and fine-tuned) trained on random courses, a new layout each
episode: 5 seeds each, 200k env steps of the meta-controller's own,
evaluated like the training-course runs; against rough_library.py's and
rough_library_finetune.py's random-layout rows."""

from hier_composer.launch.sweeps import rough_library_long_run


def get_sweep():
  sweep = rough_library_long_run.get_sweep()
  sweep.overrides.task.layout = 'random'
  return sweep
