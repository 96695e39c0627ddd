"""The experiment config: task x agent, plus the loop's own settings."""

import importlib

import ml_collections

from launch.configs import tasks

AGENT_CONFIGS = ('ddpg', 'dqn', 'a2c', 'dqn_meta')


def get_config(task_name='run', agent_name='ddpg'):
  if agent_name not in AGENT_CONFIGS:
    raise ValueError(f'unknown agent {agent_name!r}: expected one of {list(AGENT_CONFIGS)}')
  agent_module = importlib.import_module(f'launch.configs.{agent_name}')
  config = ml_collections.ConfigDict(dict(
      task=tasks.get_config(task_name),
      agent=agent_module.get_config(),
      seed=0,
      total_steps=100_000,
      eval_every=10_000,
      eval_episodes=5,
      checkpoint_every=10_000,
      log_every=5_000,
      torch_threads=1,
      # float32 matmuls: 'highest' (true fp32), 'high' or 'medium' (bf16 inputs,
      # fp32 accumulate, where the CPU has bf16 matrix units, else fp32); see
      # torch's set_float32_matmul_precision. 'medium' trains DDPG 10-15%
      # faster here and learned as well (docs/precision.md).
      matmul_precision='medium',
  ))
  config.update(agent_module.experiment_overrides())
  return config


def from_saved(saved):
  """A run's saved config (a dict) laid over today's defaults for its task
  and agent: a run saved before a setting existed gets that setting's
  default, which is the behaviour it was trained with."""
  config = get_config(saved['task']['name'], saved['agent']['name'])
  config.update(saved)
  return config
