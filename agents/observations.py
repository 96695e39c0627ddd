"""Observation flattening and spec descriptions: one place for both.

A flattener is built from an observation spec and an explicit key order, so
a policy trained on some keys can be fed from an environment that offers
more (the option layer relies on this). Its description goes into every
checkpoint and is compared on load.
"""

import dm_env
from dm_env import specs
import numpy as np


class ObservationKeyError(ValueError):
  """Observation keys (e.g. config.agent.observation_keys) that the
  environment does not offer: bad input, reported in one line."""


class ObservationFlattener:
  """Concatenates the chosen observation entries into one float32 vector."""

  def __init__(self, observation_spec, keys=None):
    keys = list(observation_spec) if keys is None else list(keys)
    missing = [k for k in keys if k not in observation_spec]
    if missing:
      raise ObservationKeyError(f'observation keys {missing} not offered: the environment '
                       f'has {sorted(observation_spec)}')
    self.keys = keys
    self.shapes = {k: tuple(observation_spec[k].shape) for k in keys}
    self.size = int(sum(np.prod(s, dtype=int) for s in self.shapes.values()))

  def __call__(self, observation):
    return np.concatenate(
        [np.asarray(observation[k], dtype=np.float32).ravel() for k in self.keys])

  def columns(self, keys):
    """The indices in the flat vector of entries `keys`, in that order."""
    starts = np.cumsum([0] + [int(np.prod(self.shapes[k], dtype=int)) for k in self.keys])
    where = {k: range(starts[i], starts[i + 1]) for i, k in enumerate(self.keys)}
    return [i for k in keys for i in where[k]]

  def describe(self):
    return {'keys': list(self.keys),
            'shapes': {k: list(s) for k, s in self.shapes.items()}}


def describe_action_spec(spec):
  if isinstance(spec, specs.DiscreteArray):
    return {'kind': 'discrete', 'num_values': int(spec.num_values)}
  return {'kind': 'continuous', 'shape': list(spec.shape),
          'minimum': np.broadcast_to(spec.minimum, spec.shape).tolist(),
          'maximum': np.broadcast_to(spec.maximum, spec.shape).tolist()}


def describe_environment(env: dm_env.Environment, observation_keys=None):
  """What a checkpoint records about the environment its agent was built for."""
  return {'observation': ObservationFlattener(env.observation_spec(),
                                              observation_keys).describe(),
          'action': describe_action_spec(env.action_spec())}
