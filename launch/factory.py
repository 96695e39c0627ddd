"""Builds environments and agents from a config: the registry of agents."""

import hier_composer

from agents.a2c import A2C
from agents.ddpg import DDPG
from agents.dqn import DQN
from launch.configs import tasks

AGENTS = {'ddpg': DDPG, 'dqn': DQN, 'a2c': A2C}


def _agent_class(name):
  if name not in AGENTS:
    raise ValueError(f'config.agent.name={name!r}: expected one of {sorted(AGENTS)}')
  return AGENTS[name]


def validate_agent_config(agent_config):
  _agent_class(agent_config.name)
  for key, value in agent_config.items():
    if key.endswith(('_lr', 'batch_size', 'replay_capacity')) and not value > 0:
      raise ValueError(f'config.agent.{key}={value!r}: expected a positive number')
  for key in ('gamma', 'tau'):
    if key in agent_config and not 0 <= agent_config[key] <= 1:
      raise ValueError(f'config.agent.{key}={agent_config[key]!r}: expected in [0, 1]')


def observation_keys(config):
  keys = config.agent.get('observation_keys')
  return None if keys is None else list(keys)


def make_environment(config, seed):
  return hier_composer.load(config.task.name, random_state=seed,
                            **tasks.load_kwargs(config.task))


def make_agent(config, env, seed):
  return _agent_class(config.agent.name)(
      env.observation_spec(), env.action_spec(), config.agent, seed,
      observation_keys=observation_keys(config))
