"""The option layer: trained low-level policies as discrete meta actions.

An `Option` is a policy loaded from a DDPG checkpoint of this project, with
the observation mapping it was trained on (its checkpoint names the
observation keys and shapes; the environment it now runs in may offer more,
e.g. the obstacle distance, which the option never sees). It acts with its
checkpoint's actor, or, once it `follow`s a learner (the meta-controller's
fine-tuning, agents/meta.py), with that learner's actor as it trains; once
`corrected_by` a residual learner (agents/residual.py), its action is that
learner's correction of its own.

`OptionEnvironment` wraps a `dm_env` and a list of options into a `dm_env`
with a `DiscreteArray(len(options))` action spec: one meta step runs the
chosen option for `steps_per_option` low-level steps (N=10 in the report),
sums the rewards (discounted by `option_discount` within the option, 1.0 by
default) and stops early when the episode ends. Its observation is the
wrapped environment's full observation: the meta-controller's. It only
simulates: nothing learns inside `step`. What happened is reported:
`last_transitions` holds the low-level transitions of the last meta step
(which option ran each), for a learner to use and for counting env steps.

With `interrupt_every=k` (0 < k < steps_per_option), the meta-controller is
asked every k low-level steps instead: choosing the running option lets it
continue (up to steps_per_option steps in all), choosing another interrupts
it. The observation then also carries `option/active` (one-hot of the
running option) and `option/elapsed` (the fraction of steps_per_option it
has run), so the meta-controller can tell continuing from starting.

`episode_metrics()` gives the wrapped environment's metrics and how the
episode used the options: the fraction of low-level steps each ran
(`usage/<name>`), the fraction of meta steps that switched to another
option, and how many of the task's flips began in a meta step that
switched: a primitive started in another's gait is off its training
distribution.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import os

import dm_env
from dm_env import specs
import ml_collections
import numpy as np
import torch

from hier_composer.agents import checkpoint
from hier_composer.agents.core import Transition
from hier_composer.agents.networks import Actor
from hier_composer.agents.observations import ObservationFlattener

OPTION_AGENTS = ('ddpg',)
# The entries the option layer adds to the observation when options are
# interruptible (the wrapped environment's observations do not have them).
OPTION_LAYER_KEYS = ('option/active', 'option/elapsed')


def _ddpg_actor(payload):
  config = ml_collections.ConfigDict(checkpoint.saved_config(payload)).agent
  description = payload['env']
  obs_size = sum(int(np.prod(s)) for s in description['observation']['shapes'].values())
  action = description['action']
  actor = Actor(obs_size, len(action['minimum']), tuple(config.hidden_sizes),
                config.layer_norm, action['minimum'], action['maximum'])
  actor.load_state_dict(payload['state']['actor'])
  return actor.eval().requires_grad_(False)


class Option:
  """A low-level policy from a DDPG checkpoint and the observation entries
  it reads."""

  def __init__(self, name: str, path: str | os.PathLike,
               observation_spec: Mapping[str, specs.Array],
               action_spec: specs.BoundedArray) -> None:
    payload = checkpoint.load(path)
    if payload['agent'] not in OPTION_AGENTS:
      raise checkpoint.CheckpointError(
          f"option {name!r}: checkpoint {path} holds a {payload['agent']!r} agent; "
          f'options need one of {list(OPTION_AGENTS)}')
    saved = payload['env']
    for key, shape in saved['observation']['shapes'].items():
      if key not in observation_spec or list(observation_spec[key].shape) != shape:
        offered = (list(observation_spec[key].shape) if key in observation_spec
                   else 'nothing')
        raise checkpoint.CheckpointError(
            f'option {name!r}: checkpoint {path} reads observation {key!r} of shape '
            f'{shape}; the environment offers {offered}')
    if saved['action']['shape'] != list(action_spec.shape):
      raise checkpoint.CheckpointError(
          f"option {name!r}: checkpoint {path} acts with shape {saved['action']['shape']}; "
          f'the environment expects {list(action_spec.shape)}')
    self.name = name
    self.path = str(path)
    self.checkpoint = payload     # what a learner is warm-started from
    self.observation_keys = list(saved['observation']['keys'])
    self.flatten = ObservationFlattener(observation_spec, self.observation_keys)
    self.actor = _ddpg_actor(payload)
    self._explore = None          # the learner's exploring action, once following one
    self._residual = None         # (residual learner, this option's meta action, explore)

  def follow(self, learner, explore=True):
    """Acts with `learner`'s actor from now on (its weights as they train)
    and, if `explore`, explores as it does; the learner is trained
    elsewhere."""
    self.actor = learner.actor
    self._explore = learner.select_action if explore else None

  def corrected_by(self, residual, index, explore=True):
    """Adds `residual`'s correction (it reads that this is meta action
    `index`) to every action from now on; `explore`: with its exploration
    noise where the environment explores."""
    self._residual = (residual, index, explore)

  @torch.inference_mode()
  def base_action(self, observation):
    """The option's own deterministic action, before any correction."""
    return self.actor(torch.from_numpy(self.flatten(observation))).numpy()

  def act(self, observation: Mapping[str, np.ndarray], explore: bool = False) -> np.ndarray:
    """The option's action; `explore` only matters once it follows a
    learner or is corrected by one."""
    if explore and self._explore is not None:
      action = self._explore(observation, explore=True)
    else:
      action = self.base_action(observation)
    if self._residual is not None:
      residual, index, residual_explores = self._residual
      action = residual.act(observation, index, action, explore and residual_explores)
    return action


def transition(env: OptionEnvironment, timestep: dm_env.TimeStep, action: int,
               next_timestep: dm_env.TimeStep) -> tuple[Transition, int]:
  """What one meta step hands the learner (`core.transition`'s form): the
  meta transition with the option's low-level transitions, and the env
  steps it ran."""
  low_level = env.last_transitions
  return Transition(timestep.observation, action, next_timestep.reward, next_timestep.discount,
                    next_timestep.observation, next_timestep.last(), low_level), len(low_level)


class OptionEnvironment(dm_env.Environment):
  """Runs one option per meta step; see the module docstring."""

  def __init__(self, environment: dm_env.Environment, options: Sequence[Option],
               steps_per_option: int = 10, option_discount: float = 1.0,
               interrupt_every: int = 0, explore: bool = False) -> None:
    """`environment`: a `hier_composer` environment (its task counts flips
    and gives episode metrics). `explore`: options that follow a learner
    explore as it does, and a residual learner's correction explores (the
    training environment); otherwise every option acts deterministically."""
    if not options:
      raise ValueError('OptionEnvironment needs at least one option')
    if steps_per_option < 1:
      raise ValueError(f'steps_per_option={steps_per_option}: expected >= 1')
    if not 0 <= interrupt_every < steps_per_option:
      raise ValueError(f'interrupt_every={interrupt_every}: expected 0 (off) or '
                       f'1..{steps_per_option - 1} (below steps_per_option)')
    self._env = environment
    self._options = list(options)
    self._steps_per_option = int(steps_per_option)
    self._option_discount = float(option_discount)
    self._interrupt_every = int(interrupt_every)
    self._explore = bool(explore)
    self._step_observers: list[Callable[[dm_env.Environment], None]] = []
    self._timestep = None
    self._active = None     # index of the running option (interruptible mode)
    self._elapsed = 0       # its low-level steps so far
    self.last_transitions = ()
    self.low_level_steps = 0
    self._usage = np.zeros(len(self._options), dtype=np.int64)
    self._previous: int | None = None
    # Where options run, on a terrain course (its task's feature_kind_at).
    task = getattr(environment, 'task', None)
    self._kind_at = getattr(task, 'feature_kind_at', None)
    self._segment_kinds: tuple[str, ...] = getattr(task, 'SEGMENT_KINDS', ()) if self._kind_at else ()
    self._usage_at = np.zeros((len(self._segment_kinds), len(self._options)), dtype=np.int64)
    self._meta_steps = self._switches = self._flips_at_switch = 0

  @property
  def options(self):
    return tuple(self._options)

  @property
  def environment(self):
    """The wrapped (low-level) environment."""
    return self._env

  @property
  def current_option(self):
    """Index of the option chosen at the latest meta step (None before the
    episode's first): the one running during that meta step's env steps."""
    return self._previous

  @property
  def physics(self):
    return self._env.physics

  @property
  def random_state(self):
    return self._env.random_state

  def add_step_observer(self, observer):
    """`observer(environment)` runs after every low-level step (e.g. to
    render each env step of a meta step)."""
    self._step_observers.append(observer)

  def control_timestep(self):
    return self._env.control_timestep() * (
        self._interrupt_every or self._steps_per_option)

  def _observation(self):
    observation = self._timestep.observation
    if not self._interrupt_every:
      return observation
    active = np.zeros(len(self._options), np.float32)
    if self._active is not None:
      active[self._active] = 1.0
    elapsed = np.array([self._elapsed / self._steps_per_option], np.float32)
    return dict(observation, **dict(zip(OPTION_LAYER_KEYS, (active, elapsed))))

  def reset(self) -> dm_env.TimeStep:
    self._timestep = self._env.reset()
    self._active, self._elapsed = None, 0
    self.last_transitions = ()
    self._usage = np.zeros(len(self._options), dtype=np.int64)
    self._usage_at = np.zeros((len(self._segment_kinds), len(self._options)), dtype=np.int64)
    self._previous = None
    self._meta_steps = self._switches = self._flips_at_switch = 0
    return dm_env.restart(self._observation())

  def episode_metrics(self) -> dict[str, float]:
    """The wrapped task's episode metrics, and this episode's option usage,
    switches and flips at switches."""
    metrics = self._env.episode_metrics()
    total = max(int(self._usage.sum()), 1)
    for option, steps in zip(self._options, self._usage):
      metrics[f'usage/{option.name}'] = steps / total
    metrics['switch_fraction'] = self._switches / max(self._meta_steps, 1)
    metrics['flips_at_switch'] = self._flips_at_switch
    # On a terrain course: each option's env steps at each kind of feature
    # (`steps_at/<kind>/<option>`; every pair, 0 where it never ran there).
    for kind, counts in zip(self._segment_kinds, self._usage_at):
      for option, steps in zip(self._options, counts):
        metrics[f'steps_at/{kind}/{option.name}'] = int(steps)
    return metrics

  def step(self, action: int | np.integer) -> dm_env.TimeStep:
    if self._timestep is None or self._timestep.last():
      return self.reset()
    action = self._option_index(action)
    steps = self._steps_per_option
    if self._interrupt_every:
      if action != self._active or self._elapsed >= self._steps_per_option:
        self._active, self._elapsed = action, 0   # start (or interrupt for) it
      steps = min(self._interrupt_every, self._steps_per_option - self._elapsed)
      self._elapsed += steps
    option = self._options[action]
    switched = self._previous is not None and action != self._previous
    self._previous = action
    self._meta_steps += 1
    self._switches += switched
    flips_before = self._env.flips
    transitions = []
    total, scale, discount = 0.0, 1.0, 1.0
    for _ in range(steps):
      if self._kind_at is not None:
        kind = self._segment_kinds.index(self._kind_at(self._env.physics))
        self._usage_at[kind, action] += 1
      previous = self._timestep
      low_level_action = option.act(previous.observation, explore=self._explore)
      self._timestep = self._env.step(low_level_action)
      self.low_level_steps += 1
      for observer in self._step_observers:
        observer(self._env)
      transitions.append((action, Transition(
          previous.observation, low_level_action, self._timestep.reward,
          self._timestep.discount, self._timestep.observation, self._timestep.last())))
      self._usage[action] += 1
      total += scale * self._timestep.reward
      discount *= self._timestep.discount
      scale *= self._option_discount * self._timestep.discount
      if self._timestep.last():
        break
    self.last_transitions = tuple(transitions)
    if switched:
      self._flips_at_switch += self._env.flips - flips_before
    step_type = dm_env.StepType.LAST if self._timestep.last() else dm_env.StepType.MID
    return dm_env.TimeStep(step_type, total, discount, self._observation())

  def _option_index(self, action: object) -> int:
    """`action` as an option index, checked against the DiscreteArray spec."""
    count = len(self._options)
    value = np.asarray(action)
    if (value.shape == () and np.issubdtype(value.dtype, np.integer)
        and 0 <= int(value) < count):
      return int(value)
    raise ValueError(f'option {action!r}: expected an integer in [0, {count}), '
                     f'one of the {count} options')

  def observation_spec(self) -> dict[str, specs.Array]:
    spec = dict(self._env.observation_spec())
    if self._interrupt_every:
      active, elapsed = OPTION_LAYER_KEYS
      spec[active] = specs.Array((len(self._options),), np.float32, active)
      spec[elapsed] = specs.Array((1,), np.float32, elapsed)
    return spec

  def action_spec(self) -> specs.DiscreteArray:
    return specs.DiscreteArray(len(self._options), name='option')

  def reward_spec(self):
    return self._env.reward_spec()

  def discount_spec(self):
    return self._env.discount_spec()
