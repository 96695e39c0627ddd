"""The experiment config: task x agent, plus the loop's own settings.

`validate(config)` checks the whole config, nested keys included, against
the rules declared beside each default (agents/<agent>_config.py,
`hier_composer.TASK_RULES`, `RULES` below) and raises a one-line
`ConfigError` naming the first bad key. Step counts are env steps for
every agent.
"""

import ml_collections

import hier_composer
from hier_composer import validation as v
from hier_composer.agents.registry import AGENTS
from hier_composer.launch.configs import tasks
from hier_composer.validation import ConfigError

MATMUL_PRECISIONS = ('highest', 'high', 'medium')
# The seeds of evaluations outside training, named once: launch/evaluate.py
# and the sweeps' evaluations on other layouts, and the export's card.
EVALUATION_SEED = 12345
CARD_EVALUATION_SEED = 54321

# Settings that change how fast a run trains, not what it learns (the
# compiled update is the eager one to float rounding): they may change on
# --resume, and method names in tables leave them out.
SPEED_SETTINGS = ('compile_update', 'torch_threads')

RULES = dict(
    seed=v.NONNEGATIVE_INT,
    total_steps=v.POSITIVE_INT,
    eval_every=v.POSITIVE_INT,
    eval_episodes=v.POSITIVE_INT,
    eval_seed_offset=v.POSITIVE_INT,
    checkpoint_every=v.POSITIVE_INT,
    log_every=v.POSITIVE_INT,
    torch_threads=v.POSITIVE_INT,
    matmul_precision=v.one_of(*MATMUL_PRECISIONS),
)


# Each agent's experiment: its run length and schedules (env steps).
AGENT_EXPERIMENTS = {
    'ddpg': dict(total_steps=300_000, eval_every=10_000, checkpoint_every=10_000),
    'dqn': dict(total_steps=100_000, eval_every=10_000, checkpoint_every=10_000),
    'a2c': dict(total_steps=1_000_000, eval_every=20_000, checkpoint_every=20_000),
    # 200k env steps: 20k meta steps of 10 env steps.
    'dqn_meta': dict(total_steps=200_000, eval_every=20_000, eval_episodes=5,
                     checkpoint_every=20_000, log_every=10_000),
}


def agent_names():
  return tuple(AGENTS)


def _agent_module(agent_name):
  if agent_name not in AGENTS:
    raise ConfigError(f'unknown agent {agent_name!r}: expected one of {list(AGENTS)}')
  return AGENTS[agent_name].config


def get_config(task_name='run', agent_name='ddpg'):
  agent_module = _agent_module(agent_name)
  config = ml_collections.ConfigDict(dict(
      task=tasks.get_config(task_name),
      agent=agent_module.get_config(),
      seed=0,
      # Env steps, for every agent (a meta step of the option layer counts
      # the env steps it ran).
      total_steps=100_000,
      eval_every=10_000,
      eval_episodes=5,
      # The evaluation environment's seed is the run's seed plus this.
      eval_seed_offset=1_000_003,
      checkpoint_every=10_000,
      log_every=5_000,
      torch_threads=1,
      # float32 matmuls: 'highest' (true fp32), 'high' or 'medium' (bf16 inputs,
      # fp32 accumulate, where the CPU has bf16 matrix units, else fp32); see
      # torch's set_float32_matmul_precision. 'medium' trains DDPG 10-15%
      # faster here and learned as well (docs/experiments/baselines/, "Precision").
      matmul_precision='medium',
  ))
  config.update(AGENT_EXPERIMENTS.get(agent_name, {}))
  return config


def validate(config):
  """Raises `ConfigError` naming the first bad setting; returns nothing."""
  for part in ('task', 'agent'):
    if part not in config or 'name' not in config[part]:
      raise ConfigError(f'config.{part}.name: missing')
  agent_module = _agent_module(config.agent.name)
  # The task's settings by the task's own check (its rules and the rules
  # between them); everything else by the rules declared here and the agent's.
  hier_composer.check_settings(config.task.name, tasks.load_kwargs(config.task),
                               prefix='config.task')
  v.check({k: config[k] for k in config if k != 'task'},
          dict(RULES, agent=agent_module.RULES), 'config')
  for key in RULES:
    if key not in config:
      raise ConfigError(f'config.{key}: missing')
  agent_module.check(config.agent)


def from_saved(saved):
  """A run's saved config (a dict) laid over today's defaults for its task
  and agent: a run saved before a setting existed gets that setting's
  default, which is the behaviour it was trained with."""
  config = get_config(saved['task']['name'], saved['agent']['name'])
  config.update(saved)
  return config
