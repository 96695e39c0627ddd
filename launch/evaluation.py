"""Deterministic-policy evaluation, shared by training, launch/evaluate.py,
the export of primitives and the sweeps."""

import json
import os

import numpy as np
import torch

from agents import checkpoint
from agents.options import OptionEnvironment
from agents.specs import describe_environment
from hier_composer import render
from launch import factory
from launch.configs import experiment as experiment_config
from launch.configs import tasks


def episode_metrics(env):
  """The task's per-episode metrics, reached through any wrapper, and the
  option layer's usage figures where there is one."""
  task = getattr(env, 'task', None)
  metrics = {}
  if task is not None and hasattr(task, 'episode_metrics'):
    metrics.update(task.episode_metrics(env.physics))
  if hasattr(env, 'option_metrics'):
    metrics.update(env.option_metrics())
  return metrics


def evaluate(env, agent, episodes, on_step=None):
  """Runs `episodes` episodes with explore=False; returns per-episode data.

  `on_step(env, episode, t)`, if given, runs after the reset (t=0) and after
  every step (rendering uses it).
  """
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


def summarize(result):
  """Mean/std of the return and mean of each numeric metric."""
  returns = np.asarray(result['returns'], dtype=float)
  summary = {'episodes': len(returns),
             'return_mean': float(returns.mean()) if len(returns) else float('nan'),
             'return_std': float(returns.std()) if len(returns) else float('nan')}
  for key in (result['metrics'][0] if result['metrics'] else {}):
    values = np.asarray([m[key] for m in result['metrics']], dtype=float)
    summary[f'{key}_mean'] = float(values.mean())
    summary[f'{key}_std'] = float(values.std())
  return summary


def load_agent(path, task_name=None, task_overrides=None, seed=0):
  """Rebuilds the agent saved at `path` and its (possibly changed) environment."""
  payload = checkpoint.load(path)
  config = experiment_config.from_saved(json.loads(payload['config']))
  if task_name and task_name != config.task.name:
    config.task = tasks.get_config(task_name)
  for key, value in (task_overrides or {}).items():
    if key not in config.task:
      raise ValueError(f'task {config.task.name!r} has no setting {key!r}')
    config.task[key] = value
  # The agent reads the observation entries it was trained on, whatever else
  # the (possibly other) task offers: a flat-ground policy runs the course.
  config.agent.observation_keys = tuple(payload['env']['observation']['keys'])
  env = factory.make_environment(config, seed)
  checkpoint.check_env(path, payload['env'],
                       describe_environment(env, factory.observation_keys(config)))
  agent = factory.make_agent(config, env, seed)
  agent.load_state_dict(payload['state'])
  return agent, env, config


def evaluate_checkpoint(path, episodes, seed, task_name=None, task_overrides=None,
                        gif=None, gif_every=2, gif_seconds=None):
  torch.set_num_threads(1)
  agent, env, config = load_agent(path, task_name, task_overrides, seed)
  # The GIF shows the first episode (its first `gif_seconds`, if given) at
  # every `gif_every`-th env step, also under the option layer (whose own
  # steps are N env steps long).
  frames, recording = [], {'on': False, 'step': 0}
  low_level = env.environment if isinstance(env, OptionEnvironment) else env
  last_step = (float('inf') if gif_seconds is None
               else gif_seconds / low_level.control_timestep())

  def frame(env_now):
    if (recording['on'] and recording['step'] % gif_every == 0
        and recording['step'] <= last_step):
      frames.append(render.course_frame(env_now))
    recording['step'] += 1

  def on_step(env_now, episode, t):
    recording['on'] = episode == 0
    if env_now is low_level or t == 0:
      frame(env_now)

  if gif and low_level is not env:
    env.on_low_level_step = frame
  result = evaluate(env, agent, episodes, on_step=on_step if gif else None)
  if gif:
    render.save_animation(frames, gif, fps=max(
        1, int(round(1 / (low_level.control_timestep() * gif_every)))))
  summary = dict(summarize(result), checkpoint=os.fspath(path),
                 task=config.task.name, layout=config.task.get('layout'),
                 seed=seed, returns=result['returns'])
  return summary
