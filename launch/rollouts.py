"""Deterministic-policy rollouts and their episode metrics, and loading a
checkpoint with its environment: shared by training (launch/loop.py),
launch/evaluate.py, the export of primitives, the sweeps and the harvest of
start states (launch/harvest_states.py)."""

from __future__ import annotations

import collections
from collections.abc import Callable, Mapping
import os
from typing import Any

import dm_env
import ml_collections
import numpy as np

from hier_composer.agents import checkpoint
from hier_composer.agents.core import Agent
from hier_composer.agents.observations import describe_environment
from hier_composer.agents.options import OptionEnvironment
import hier_composer
from hier_composer import render
from hier_composer import start_states
from hier_composer.environment import Environment
from hier_composer.launch import factory
from hier_composer.launch.configs import experiment as experiment_config
from hier_composer.launch.configs import tasks


def episode_metrics(env: dm_env.Environment) -> dict[str, float]:
  """The episode's metrics: the task's (and the option layer's usage
  figures under it) for this project's environments, none for others."""
  if isinstance(env, (Environment, OptionEnvironment)):
    return env.episode_metrics()
  return {}


def evaluation_seed(seed: int, step: int) -> int:
  """The seed of the evaluation at env step `step` of a run whose
  evaluation environment has seed `seed`: where a run was stopped and
  resumed does not change what its evaluations draw."""
  return int(np.random.SeedSequence([int(seed), int(step)]).generate_state(1)[0])


def evaluate(env: dm_env.Environment, agent: Agent, episodes: int,
             on_step: Callable[[dm_env.Environment, int, int], None] | None = None,
             seed: int | None = None) -> dict[str, list]:
  """Runs `episodes` episodes with explore=False; returns per-episode data.

  `seed`, if given, reseeds the environment's random state (layouts, start
  jitter) and the agent's evaluation draws (`seed_evaluation`, for agents
  whose evaluation policy draws) first. `on_step(env, episode, t)`, if
  given, runs after the reset (t=0) and after every step (rendering uses it).
  """
  if episodes < 1:
    raise ValueError(f'episodes={episodes}: expected >= 1')
  if seed is not None:
    env.random_state.seed(seed)
    if hasattr(agent, 'seed_evaluation'):
      agent.seed_evaluation(seed)
  returns, lengths, metrics = [], [], []
  for episode in range(episodes):
    timestep = env.reset()
    total, length = 0.0, 0
    if on_step:
      on_step(env, episode, 0)
    while not timestep.last():
      timestep = env.step(agent.select_action(timestep.observation, explore=False))
      total += timestep.reward
      length += 1
      if on_step:
        on_step(env, episode, length)
    returns.append(total)
    lengths.append(length)
    metrics.append(episode_metrics(env))
  return {'returns': returns, 'lengths': lengths, 'metrics': metrics}


def summarize(result: Mapping[str, Any]) -> dict[str, float]:
  """Mean/std of the return and mean of each numeric metric."""
  returns = np.asarray(result['returns'], dtype=float)
  summary = {'episodes': len(returns), 'return_mean': float(returns.mean()),
             'return_std': float(returns.std())}
  for key in result['metrics'][0]:
    values = np.asarray([m[key] for m in result['metrics']], dtype=float)
    summary[f'{key}_mean'] = float(values.mean())
    summary[f'{key}_std'] = float(values.std())
  return summary


def load_config(path: str | os.PathLike, task_name: str | None = None,
                task_overrides: Mapping[str, Any] | None = None
                ) -> tuple[dict[str, Any], ml_collections.ConfigDict]:
  """The config saved in checkpoint `path`, on `task_name` (default: its
  own) with `task_overrides` applied and checked: (payload, config)."""
  payload = checkpoint.load(path)
  config = experiment_config.from_saved(checkpoint.saved_config(payload))
  if task_name and task_name != config.task.name:
    config.task = tasks.get_config(task_name)
  task_overrides = dict(task_overrides or {})
  for key, value in task_overrides.items():
    if key not in config.task or key == 'name':
      raise experiment_config.ConfigError(
          f'config.task.{key}: task {config.task.name!r} has no such setting: expected '
          f'some of {sorted(k for k in config.task if k != "name")}')
    config.task[key] = value
  # The agent reads the observation entries it was trained on, whatever else
  # the (possibly other) task offers: a flat-ground policy runs the course.
  config.agent.observation_keys = tuple(payload['env']['observation']['keys'])
  experiment_config.validate(config)
  return payload, config


def load_agent(path: str | os.PathLike, task_name: str | None = None,
               task_overrides: Mapping[str, Any] | None = None, seed: int = 0,
               from_start_states: bool = False
               ) -> tuple[Agent, dm_env.Environment, ml_collections.ConfigDict]:
  """Rebuilds the agent saved at `path` and its (possibly changed)
  environment; `from_start_states`: its episodes begin as the task's
  start-state settings say, not standing (factory.make_environment)."""
  payload, config = load_config(path, task_name, task_overrides)
  if from_start_states and not (config.task.get('start_states')
                                and config.task.get('start_state_probability')):
    raise experiment_config.ConfigError(
        f'from_start_states: task {config.task.name!r} has start_states='
        f'{config.task.get("start_states")!r}, start_state_probability='
        f'{config.task.get("start_state_probability")!r}: expected a file of start '
        'states and a probability > 0 (--config.task.start_states, '
        '--config.task.start_state_probability)')
  env = factory.make_environment(config, seed, from_start_states=from_start_states)
  checkpoint.check_env(path, payload['env'],
                       describe_environment(env, factory.observation_keys(config)))
  agent = factory.make_agent(config, env, seed)
  agent.load_state_dict(payload['state'])
  return agent, env, config


class StepRecorder:
  """Calls `record(low_level_env, episode)` at every `every`-th env step of
  an episode (its reset included), also under the option layer, whose own
  steps are many env steps long; passed to `evaluate` as `on_step`.

  Args:
    env: the environment `evaluate` runs (plain or `OptionEnvironment`).
    record: what to do with the low-level environment at a recorded step.
    every: record every n-th env step.
    seconds: only the first this many seconds of each episode.
    episodes: record only these episode indices (default: all).
  """

  def __init__(self, env, record, every=1, seconds=None, episodes=None):
    self.low_level = env.environment if isinstance(env, OptionEnvironment) else env
    self._record_fn = record
    self._every = every
    self._last_step = (float('inf') if seconds is None
                       else seconds / self.low_level.control_timestep())
    self._episodes = None if episodes is None else frozenset(episodes)
    self._episode = 0
    self._env_step = 0
    if self.low_level is not env:
      env.add_step_observer(self._record)

  def _record(self, low_level_env):
    if ((self._episodes is None or self._episode in self._episodes)
        and self._env_step % self._every == 0 and self._env_step <= self._last_step):
      self._record_fn(low_level_env, self._episode)
    self._env_step += 1

  def on_step(self, env, episode, t):
    """`evaluate`'s hook: the reset's step, and each step of a plain env."""
    if t == 0:
      self._episode, self._env_step = episode, 0
    if env is self.low_level or t == 0:
      self._record(self.low_level)


# The GIF of an evaluation: every GIF_EVERY-th control step, GIF_WIDTH
# pixels wide (the course frame's 8:3), a file of a few MB for a whole
# 1000-step episode.
GIF_EVERY = 4
GIF_WIDTH = 480


class FrameRecorder(StepRecorder):
  """Frames (`width` pixels wide, 8:3) of the first episode at every
  `every`-th env step, up to `seconds` of it."""

  def __init__(self, env, every=GIF_EVERY, seconds=None, width=GIF_WIDTH):
    self.frames = []
    height = max(2, int(round(width * 3 / 8)))
    super().__init__(env, lambda low_level, _: self.frames.append(
        render.course_frame(low_level, height=height, width=width)), every, seconds,
                     episodes=(0,))

  def fps(self):
    return max(1, int(round(1 / (self.low_level.control_timestep() * self._every))))


def evaluate_checkpoint(path: str | os.PathLike, episodes: int, seed: int,
                        task_name: str | None = None,
                        task_overrides: Mapping[str, Any] | None = None,
                        gif: str | None = None, gif_every: int = GIF_EVERY,
                        gif_seconds: float | None = None, gif_width: int = GIF_WIDTH,
                        from_start_states: bool = False) -> dict[str, Any]:
  """Evaluates checkpoint `path` for `episodes` episodes; with `gif`, writes
  the first episode as an animation. Returns the summary with the returns."""
  agent, env, config = load_agent(path, task_name, task_overrides, seed, from_start_states)
  recorder = FrameRecorder(env, gif_every, gif_seconds, gif_width) if gif else None
  result = evaluate(env, agent, episodes, on_step=recorder.on_step if recorder else None)
  if recorder is not None:
    render.save_animation(recorder.frames, gif, fps=recorder.fps())
  summary = dict(summarize(result), checkpoint=os.fspath(path),
                 task=config.task.name, layout=config.task.get('layout'), seed=seed)
  if from_start_states:
    summary.update(start_states=config.task.start_states,
                   start_state_probability=config.task.start_state_probability)
  return dict(summary, returns=result['returns'])


KEEP = ('all', 'upside_down')  # which harvested states to keep
MAX_PENETRATION = 0.01  # m: a harvested state deeper in flat ground is left out


def harvest_states(path, task_name, task_overrides, episodes, every, keep, seed):
  """Start states (hier_composer/start_states.py) from `episodes` rollouts
  of checkpoint `path` on `task_name` (with `task_overrides`): every
  `every`-th env step's state, all of them or (`keep='upside_down'`) those
  lying on the back. States over a pit, and states that would start inside
  flat ground (a torso over a block, feet on the floor), are left out.
  Returns (qpos list, qvel list, upside-down flags)."""
  if keep not in KEEP:
    raise ValueError(f'keep={keep!r}: expected one of {KEEP}')
  agent, env, _ = load_agent(path, task_name, task_overrides, seed)
  flat = hier_composer.load('run', random_state=0)  # where the states will start
  flat.reset()
  qpos, qvel, upside_down = [], [], []

  def record(low_level, _):
    physics, task = low_level.physics, low_level.task
    flipped = bool(task.walker.is_upside_down(physics))
    ground = task.ground_height(physics)
    if (keep == 'upside_down' and not flipped) or ground < 0:
      return
    q, v = start_states.capture(task.walker, physics, ground)
    if start_states.penetration(flat.task.walker, flat.physics, q) > MAX_PENETRATION:
      return
    qpos.append(q)
    qvel.append(v)
    upside_down.append(flipped)

  recorder = StepRecorder(env, record, every=every)
  evaluate(env, agent, episodes, on_step=recorder.on_step)
  return qpos, qvel, upside_down


# Zones of a course by the distance to the next feature ahead (speed_profile):
# on one, then up to each of ZONE_EDGES (m) before one (the first is the
# course's default near_block_distance), then farther.
ZONES = ('on a feature', 'within 1 m before', '1-4 m before', 'farther')
ZONE_EDGES = (1.0, 4.0)


def course_zone(task, physics):
  """The zone of ZONES the torso is in."""
  if task.is_over_block(physics):
    return ZONES[0]
  ahead = task.nearest_obstacle(physics)[0]
  for name, edge in zip(ZONES[1:], ZONE_EDGES):
    if ahead <= edge:
      return name
  return ZONES[-1]


def speed_profile(path, task_name, layout, episodes, seed):
  """Where on a course the policy at `path` is slow (launch/speed_profile.py),
  over `episodes` deterministic episodes on `layout`. Each env step counts
  in the zone of ZONES where it ended (as the course's `time_before_block`
  and `time_on_block` count it) and for the option that ran it. Per zone:
  the share of env steps and the mean forward speed (m/s) and, under the
  option layer, each option's share of the zone's steps and its speed
  there. Also the episodes' mean return and the env steps counted."""
  config = load_config(path, task_name)[1]
  if 'layout' not in config.task:
    raise experiment_config.ConfigError(
        f'task {config.task.name!r} has no features ahead: expected a course task '
        '(pass --task=obstacles or a terrain)')
  agent, env, config = load_agent(path, task_name, {'layout': layout}, seed)
  low_level = env.environment if isinstance(env, OptionEnvironment) else env
  dt = low_level.control_timestep()
  steps = collections.Counter()      # (zone, option) -> env steps
  distance = collections.Counter()   # (zone, option) -> m covered
  last = {}                          # the previous record's episode and torso x

  def record(environment, episode):
    task, physics = environment.task, environment.physics
    x = task.torso_com_x(physics)
    if last.get('episode') == episode:  # not the reset's record: an env step ended here
      key = (course_zone(task, physics),
             env.options[env.current_option].name if low_level is not env else None)
      steps[key] += 1
      distance[key] += x - last['x']
    last.update(episode=episode, x=x)

  recorder = StepRecorder(env, record)
  result = evaluate(env, agent, episodes, on_step=recorder.on_step)
  total = sum(steps.values())
  zones = {}
  for name in ZONES:
    keys = sorted(k for k in steps if k[0] == name)
    zone_steps = sum(steps[k] for k in keys)
    entry = {'share': zone_steps / total,
             'speed': sum(distance[k] for k in keys) / (zone_steps * dt) if zone_steps else None}
    if low_level is not env:
      entry['options'] = {option: {'share': steps[k] / zone_steps,
                                   'speed': distance[k] / (steps[k] * dt)}
                          for k in keys for option in (k[1],)}
    zones[name] = entry
  return {'checkpoint': os.fspath(path), 'task': config.task.name, 'layout': layout,
          'episodes': episodes, 'seed': seed, 'env_steps': total,
          'return_mean': float(np.mean(result['returns'])),
          'speed': sum(distance.values()) / (total * dt), 'zones': zones}
