"""Deterministic-policy evaluation, shared by training and launch/evaluate.py."""

import numpy as np


def episode_metrics(env):
  """The task's per-episode metrics, reached through any wrapper."""
  task = getattr(env, 'task', None)
  if task is None or not hasattr(task, 'episode_metrics'):
    return {}
  return task.episode_metrics(env.physics)


def evaluate(env, agent, episodes, on_step=None):
  """Runs `episodes` episodes with explore=False; returns per-episode data."""
  returns, lengths, metrics = [], [], []
  for _ in range(episodes):
    timestep = env.reset()
    total, length = 0.0, 0
    if on_step:
      on_step(env)
    while not timestep.last():
      timestep = env.step(agent.select_action(timestep.observation, explore=False))
      total += timestep.reward
      length += 1
      if on_step:
        on_step(env)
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
