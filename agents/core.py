"""The interface every agent implements, and the transition it learns from.

    action = agent.select_action(observation, explore=True)
    agent.observe(Transition(observation, action, reward, discount,
                             next_observation, last))
    metrics = agent.update()       # {} until there is enough data
    agent.state_dict() / agent.load_state_dict(state)

Observations are `dm_env` observation dicts; each agent flattens them with
its `specs.ObservationFlattener`, the one flattening path of the project.
`discount` is the environment's: 0 on a true termination, 1 at a time limit
(so the learner still bootstraps there); `last` marks the episode's end.
`low_level`: under the option layer, the meta step's low-level transitions
as (option index, Transition) pairs (`OptionEnvironment.last_transitions`),
for agents that also train the options; empty otherwise.
"""

from __future__ import annotations

from collections.abc import Mapping
import typing
from typing import Any

import dm_env
import numpy as np


class Transition(typing.NamedTuple):
  observation: dict
  action: np.ndarray
  reward: float
  discount: float
  next_observation: dict
  last: bool
  low_level: tuple = ()


class Agent(typing.Protocol):
  """What the training loop, the evaluation and the checkpoints call."""

  def select_action(self, observation: Mapping[str, np.ndarray], explore: bool) -> Any: ...

  def observe(self, transition: Transition) -> None: ...

  def update(self) -> dict[str, float]: ...

  def state_dict(self, include_replay: bool = True) -> dict[str, Any]: ...

  def load_state_dict(self, state: Mapping[str, Any]) -> None: ...


def transition(env: dm_env.Environment, timestep: dm_env.TimeStep, action: np.ndarray,
               next_timestep: dm_env.TimeStep) -> tuple[Transition, int]:
  """What one agent step hands the learner, and the env steps it took: a
  plain environment's step is one env step."""
  del env
  return Transition(timestep.observation, action, next_timestep.reward, next_timestep.discount,
                    next_timestep.observation, next_timestep.last()), 1


def action_bounds(action_spec):
  """(low, high) float32 arrays of the action's shape: a spec may give its
  bounds as scalars."""
  return tuple(np.broadcast_to(np.asarray(bound, np.float32), action_spec.shape).copy()
               for bound in (action_spec.minimum, action_spec.maximum))
