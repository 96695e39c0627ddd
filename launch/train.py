r"""Trains an agent on a task: flags -> config -> `run_experiment`.

    python launch/train.py --task=run --agent=ddpg --workdir=runs/run_ddpg
    python launch/train.py --task=obstacles --agent=dqn_meta
    python launch/train.py --task=run --agent=ddpg --config.agent.actor_lr=1e-4 \
        --config.total_steps=50000 --seed=3 --workdir=runs/x --resume

Any config field can be overridden with --config.<path>=<value>. A bad
override (unknown key, wrong type, invalid value) exits non-zero with one
line naming it, before anything is written.
"""

import os
import shlex
import sys

# Runnable as a script from a checkout: the repository root on the path.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# pylint: disable=wrong-import-position
from absl import app
from absl import flags
from absl import logging
from ml_collections import config_flags

import hier_composer
from launch import experiment
from launch.configs import experiment as experiment_config


def _peek(name, default):
  """--task / --agent are needed to build the config the overrides apply to."""
  for i, arg in enumerate(sys.argv):
    if arg.startswith(f'--{name}='):
      return arg.split('=', 1)[1]
    if arg == f'--{name}' and i + 1 < len(sys.argv):
      return sys.argv[i + 1]
  return default


def _check_override_keys(config):
  """config_flags raises a traceback on an unknown key; say it in one line."""
  for arg in sys.argv[1:]:
    if not arg.startswith('--config.'):
      continue
    path = arg[len('--config.'):].split('=', 1)[0].split('.')
    node = config
    for depth, key in enumerate(path):
      if not hasattr(node, 'keys') or key not in node:
        where = '.'.join(['config'] + path[:depth])
        choices = sorted(node.keys()) if hasattr(node, 'keys') else []
        sys.exit(f"error: unknown config key --config.{'.'.join(path)}: {where} "
                 f'has {choices}')
      node = node[key]


def _initial_config():
  task, agent = _peek('task', 'run'), _peek('agent', 'ddpg')
  try:
    config = experiment_config.get_config(task, agent)
  except ValueError as e:
    sys.exit(f'error: {e}')
  _check_override_keys(config)
  return config


flags.DEFINE_enum('task', 'run', list(hier_composer.ALL_TASKS), 'Task to train on.')
flags.DEFINE_enum('agent', 'ddpg', list(experiment_config.AGENT_CONFIGS), 'Agent.')
flags.DEFINE_integer('seed', None, 'Seed (overrides config.seed).')
flags.DEFINE_string('workdir', None, 'Run folder (default runs/<task>_<agent>_s<seed>).')
flags.DEFINE_bool('resume', False, 'Continue the run in --workdir from its checkpoint.')
_CONFIG = config_flags.DEFINE_config_dict('config', _initial_config())


def main(argv):
  del argv
  config = _CONFIG.value
  if flags.FLAGS.seed is not None:
    config.seed = flags.FLAGS.seed
  workdir = flags.FLAGS.workdir or os.path.join(
      'runs', f'{config.task.name}_{config.agent.name}_s{config.seed}')
  try:
    command = ' '.join(['python', 'launch/train.py'] + [shlex.quote(a) for a in sys.argv[1:]])
    summary = experiment.run_experiment(config, workdir, resume=flags.FLAGS.resume,
                                        command=command)
  except (ValueError, FloatingPointError) as e:
    sys.exit(f'error: {e}')
  logging.info('done: %s', {k: v for k, v in summary.items() if k != 'returns'})
  print(f"{workdir}: return {summary['return_mean']:.1f} +- {summary['return_std']:.1f} "
        f"over {summary['episodes']} episodes after {summary['steps']} steps")


if __name__ == '__main__':
  app.run(main)
