r"""Trains an agent on a task: flags -> config -> `run_experiment`.

    python launch/train.py --task=run --agent=ddpg --workdir=runs/run_ddpg
    python launch/train.py --task=obstacles --agent=dqn_meta
    python launch/train.py --task=run --agent=ddpg --config.agent.actor_lr=1e-4 \
        --config.total_steps=50000 --seed=3 --workdir=runs/x --resume

Any config field can be overridden with --config.<path>=<value>. A bad
override (unknown key, wrong type, invalid value) exits non-zero with one
line naming it, before anything is written. `--resume` continues the run in
--workdir with the same config (only --config.total_steps may grow, and the
speed settings compile_update and torch_threads may change).
Ctrl-C or SIGTERM finishes the episode in progress, writes a checkpoint and
exits.
"""

import os
import shlex
import sys

from absl import app
from absl import flags
from ml_collections import config_flags

import hier_composer
from hier_composer.launch import cli
from hier_composer.launch import loop
from hier_composer.launch.configs import experiment as experiment_config


def _initial_config():
  task, agent = cli.peek('task', 'run'), cli.peek('agent', 'ddpg')
  with cli.one_line_errors():
    config = experiment_config.get_config(task, agent)
  cli.check_override_keys(config)
  return config


flags.DEFINE_enum('task', 'run', list(hier_composer.ALL_TASKS), 'Task to train on.')
flags.DEFINE_enum('agent', 'ddpg', list(experiment_config.agent_names()), 'Agent.')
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
  command = ' '.join(['python', 'launch/train.py'] + [shlex.quote(a) for a in sys.argv[1:]])
  with cli.one_line_errors():
    try:
      summary = loop.run_experiment(config, workdir, resume=flags.FLAGS.resume,
                                    command=command)
    except loop.RunInterrupted as e:
      print(e, file=sys.stderr)
      sys.exit(128 + e.signum)
  if summary['already_finished']:
    print(f"{workdir}: already finished at env step {summary['steps']} (return "
          f"{summary['return_mean']:.1f} +- {summary['return_std']:.1f}); pass a larger "
          '--config.total_steps to train on')
    return
  print('\n'.join(done_lines(summary, workdir)))


# The figures of the closing summary, where the run has them (the whole
# summary is in result.json).
SUMMARY = (('distance', 'distance (m)'), ('blocks_cleared', 'blocks cleared'),
           ('upside_down', 'ended upside down'), ('fell', 'fell'), ('flips', 'flips'))


def done_lines(summary, workdir):
  """A short aligned summary of a finished run."""
  rows = [('return', f"{summary['return_mean']:.1f} +- {summary['return_std']:.1f} over "
                     f"{summary['episodes']} episodes")]
  rows += [(label, f"{summary[f'{key}_mean']:.2f}") for key, label in SUMMARY
           if f'{key}_mean' in summary]
  usage = {k[len('usage/'):-len('_mean')]: v for k, v in summary.items()
           if k.startswith('usage/') and k.endswith('_mean')}
  if usage:
    rows.append(('option usage', ', '.join(f'{name} {share:.0%}' for name, share in usage.items())))
  steps = f"{summary['steps']} env steps"
  if 'meta_steps' in summary:
    steps += f" ({summary['meta_steps']} meta steps)"
  minutes = summary['wall_time'] / 60
  rows += [('trained', f"{steps}, {summary['train_episodes']} episodes, {minutes:.1f} min"),
           ('run folder', f'{workdir} (everything in result.json)')]
  width = max(len(label) for label, _ in rows)
  return ['done:'] + [f'  {label:<{width}}  {value}' for label, value in rows]


def run():
  """The console command's entry point."""
  cli.print_help_if_asked(__doc__, _CONFIG.default, ('task', 'agent', 'seed', 'workdir', 'resume'))
  app.run(main)


if __name__ == '__main__':
  run()
