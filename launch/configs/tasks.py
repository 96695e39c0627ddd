"""Task configs, built from `hier_composer.TASK_DEFAULTS` (the one home of
every task setting, including the jump reward weights)."""

import ml_collections

import hier_composer
from hier_composer.validation import ConfigError


def get_config(task_name):
  if task_name not in hier_composer.TASK_DEFAULTS:
    raise ConfigError(f'unknown task {task_name!r}: expected one of '
                      f'{list(hier_composer.ALL_TASKS)}')
  return ml_collections.ConfigDict(
      dict(name=task_name, **hier_composer.TASK_DEFAULTS[task_name]))


def load_kwargs(task_config):
  """The keyword arguments of `hier_composer.load` for this task config."""
  kwargs = task_config.to_dict()
  kwargs.pop('name')
  return kwargs
