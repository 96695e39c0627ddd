"""Builds environments and agents from a config: the registry of agents."""

import os

import hier_composer

from agents.a2c import A2C
from agents.ddpg import DDPG
from agents.dqn import DQN
from agents.meta import MetaController
from agents.options import Option
from agents.options import OptionEnvironment
from launch.configs import tasks

AGENTS = {'ddpg': DDPG, 'dqn': DQN, 'a2c': A2C, 'dqn_meta': MetaController}
REPOSITORY_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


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


def resolve_path(path):
  """As given if it exists, else relative to the repository root."""
  if os.path.isabs(path) or os.path.exists(path):
    return path
  return os.path.join(REPOSITORY_ROOT, path)


def make_options(agent_config, env, seed):
  """The meta-controller's options, in `option_paths` order; each with a
  learner of its own seed when `finetune.enabled`."""
  if not agent_config.option_paths:
    raise ValueError('config.agent.option_paths is empty: expected checkpoint paths')
  finetune = agent_config.finetune if agent_config.finetune.enabled else None
  return [Option(os.path.splitext(os.path.basename(path))[0], resolve_path(path),
                 env.observation_spec(), env.action_spec(), finetune, seed + i)
          for i, path in enumerate(agent_config.option_paths)]


def make_environment(config, seed, options=None, training=False):
  """The task's environment; for the meta-controller wrapped in the option
  layer, over `options` if given (the training environment's, shared so
  that evaluation sees the fine-tuned weights), else over new ones.
  `training`: fine-tuned options explore and learn in it."""
  env = hier_composer.load(config.task.name, random_state=seed,
                           **tasks.load_kwargs(config.task))
  if config.agent.name == 'dqn_meta':
    if options is None:
      options = make_options(config.agent, env, seed)
    env = OptionEnvironment(env, options, config.agent.steps_per_option,
                            config.agent.option_discount, config.agent.interrupt_every,
                            learn=training)
  return env


def make_agent(config, env, seed):
  extra = {'options': env.options} if config.agent.name == 'dqn_meta' else {}
  return _agent_class(config.agent.name)(
      env.observation_spec(), env.action_spec(), config.agent, seed,
      observation_keys=observation_keys(config), **extra)
