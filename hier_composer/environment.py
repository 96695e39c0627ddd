"""A `composer.Environment` with a lighter observation path.

Composer's observation `Updater` schedules buffered, delayed and aggregated
observations; with plain observables (update every physics step, a buffer
of one, no delay, corruptor or aggregator) all that bookkeeping yields just
the latest value, yet it took over half of a control step here (reported
upstream: github.com/google-deepmind/dm_control/issues/98). For such observables this environment reads each one once, after
the control step. Any other observable configuration falls back to
Composer's own `Updater`, so behaviour never changes, only cost.
"""

import collections

from dm_control import composer
from dm_env import specs
import numpy as np


def _is_plain(obs):
  return (obs.update_interval == 1 and obs.buffer_size in (None, 1)
          and obs.delay in (None, 0) and obs.aggregator is None
          and obs.corruptor is None)


class LatestValueUpdater:
  """The `observation.Updater` interface, for plain observables only."""

  def __init__(self, observables):
    self._observables = observables
    self._callables = None
    self._specs = None

  def reset(self, physics, random_state):
    enabled = [(name, obs) for name, obs in self._observables.items()
               if obs.enabled]
    self._callables = [(name, obs.observation_callable(physics, random_state))
                       for name, obs in enabled]
    first = self.get_observation()
    self._specs = collections.OrderedDict()
    for name, obs in enabled:
      spec = obs.array_spec
      self._specs[name] = (
          spec.replace(name=name, shape=first[name].shape) if spec is not None
          else specs.Array(first[name].shape, first[name].dtype, name=name))

  def prepare_for_next_control_step(self):
    pass

  def update(self):
    pass

  def get_observation(self):
    return collections.OrderedDict(
        (name, np.array(fn())) for name, fn in self._callables)

  def observation_spec(self):
    return self._specs


class Environment(composer.Environment):
  """`composer.Environment`, reading plain observables directly, with the
  task's episode metrics (`tasks.Locomotion` and its subclasses)."""

  def episode_metrics(self):
    """The episode's figures beside the return (distance, flips, ...);
    read at its end."""
    return self.task.episode_metrics(self.physics)

  @property
  def flips(self):
    """The task's flips so far this episode, read live (the option layer
    counts those that begin at a switch of option)."""
    return self.task.flips

  def _make_observation_updater(self):
    observables = self._task.observables
    if (self._strip_singleton_obs_buffer_dim
        and isinstance(observables, dict)
        and all(_is_plain(obs) for obs in observables.values()
                if obs.enabled)):
      return LatestValueUpdater(observables)
    return super()._make_observation_updater()
