"""Interruptible options trained on random layouts: interrupt.py's sweep
with a new course every episode, as Table 1's random-layout runs."""

from hier_composer.launch.sweeps import interrupt


def get_sweep():
  sweep = interrupt.get_sweep()
  sweep.overrides.task.layout = 'random'
  return sweep
