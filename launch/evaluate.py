r"""Headless evaluation of a checkpoint: deterministic policy, N episodes.

    python launch/evaluate.py --checkpoint=runs/obstacles_ddpg_s0/checkpoint.pt \
        --episodes=100 --layout=shifted --json=results/eval.json --gif=roll.gif
    python launch/evaluate.py --checkpoint=checkpoints/report/run.pt --task=obstacles \
        --config.task.spacing='(5.0, 8.0)' --config.task.block_height='(0.3, 0.4)'
    python launch/evaluate.py --checkpoint=checkpoints/rough/run_rough.pt --from_start_states \
        --config.task.start_states=checkpoints/rough/upside_down_states.npz \
        --config.task.start_state_probability=1.0      # from the back

Prints mean/std return and the episode metrics (distance, blocks cleared,
stuck, upside down, flips and where they began; option usage under the
option layer). The task is the checkpoint's own unless --task says
otherwise; any of its settings can be overridden with --config.task.<key>
(--layout is short for --config.task.layout). The outputs are checked
before the first episode. Frames are rendered offscreen (EGL or OSMesa); no
viewer, no display.
"""

import os
import sys

from absl import app
from absl import flags
import ml_collections
from ml_collections import config_flags
import torch

from hier_composer.agents import checkpoint
from hier_composer.launch import cli
from hier_composer.launch import rollouts
from hier_composer.launch import run_folder
from hier_composer.launch.configs import experiment as experiment_config
from hier_composer.launch.configs import tasks


def _initial_config():
  """The task config the --config.task.* overrides apply to: --task's, else
  the checkpoint's (empty when the checkpoint cannot be read; main then
  reports why)."""
  task, path = cli.peek('task', None), cli.peek('checkpoint', None)
  try:
    if task is None and path is not None:
      task_config = rollouts.load_config(path)[1].task
    else:
      task_config = tasks.get_config(task or 'run')
  except (checkpoint.CheckpointError, experiment_config.ConfigError):
    task_config = ml_collections.ConfigDict()
  config = ml_collections.ConfigDict({'task': task_config})
  cli.check_override_keys(config)
  return config


flags.DEFINE_string('checkpoint', None, 'Checkpoint file to evaluate.', required=True)
flags.DEFINE_integer('episodes', 100, 'Episodes to run (>= 1).')
flags.DEFINE_integer('seed', experiment_config.EVALUATION_SEED,
                     'Seed of the evaluation environment.')
flags.DEFINE_string('task', None, 'Task (default: the checkpoint\'s).')
flags.DEFINE_string('layout', None, 'Obstacle layout: train, shifted or random '
                    '(short for --config.task.layout).')
flags.DEFINE_string('json', None, 'Write the results here as JSON.')
flags.DEFINE_string('gif', None, 'Write a GIF of the first episode here (.gif).')
flags.DEFINE_bool('from_start_states', False, 'Begin the episodes as the task\'s '
                  'start-state settings say (--config.task.start_states, '
                  '--config.task.start_state_probability), not standing: the '
                  'evaluation of a skill meant to start elsewhere, e.g. getting up.')
flags.DEFINE_integer('gif_every', rollouts.GIF_EVERY,
                     'Render every n-th control step into the GIF.')
flags.DEFINE_integer('gif_width', rollouts.GIF_WIDTH, 'Width of the GIF in pixels '
                     '(its height is 3/8 of it).')
flags.DEFINE_float('gif_seconds', None, 'Only the first this many seconds of the episode '
                   'go into the GIF (default: all of it).')
_CONFIG = config_flags.DEFINE_config_dict('config', _initial_config())


def main(argv):
  del argv
  f = flags.FLAGS
  torch.set_num_threads(1)
  overrides = {k: v for k, v in _CONFIG.value.task.items() if k != 'name'}
  if f.layout:
    overrides['layout'] = f.layout
  with cli.one_line_errors():
    cli.check_evaluation_outputs(f.episodes, f.json, f.gif, f.gif_every, f.gif_width)
    summary = rollouts.evaluate_checkpoint(f.checkpoint, f.episodes, f.seed, f.task,
                                           overrides, gif=f.gif, gif_every=f.gif_every,
                                           gif_seconds=f.gif_seconds, gif_width=f.gif_width,
                                           from_start_states=f.from_start_states)
  for key, value in summary.items():
    if key != 'returns':
      print(f'{key:>22s}: {value}')
  if f.json:
    run_folder.write_json(f.json, summary)
    print(f'{"json":>22s}: wrote {os.path.abspath(f.json)}')
  if f.gif:
    size = os.path.getsize(f.gif) / 2**20
    print(f'{"gif":>22s}: wrote {os.path.abspath(f.gif)} ({size:.1f} MB)')


def run():
  """The console command's entry point."""
  cli.print_help_if_asked(__doc__, _CONFIG.default, (
      'checkpoint', 'episodes', 'seed', 'task', 'layout', 'json', 'gif', 'gif_every',
      'gif_width', 'gif_seconds', 'from_start_states'))
  app.run(main)


if __name__ == '__main__':
  run()
