r"""Headless evaluation of a checkpoint: deterministic policy, N episodes.

    python launch/evaluate.py --checkpoint=runs/obstacles_ddpg_s0/checkpoint.pt \
        --episodes=100 --layout=shifted --json=results/eval.json --gif=roll.gif

Prints mean/std return and the episode metrics (distance, blocks cleared,
stuck, upside down, flips and where they began; option usage under the
option layer). The task is the checkpoint's own unless
--task or --layout say otherwise. Frames are rendered offscreen (EGL or
OSMesa); no viewer, no display.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# pylint: disable=wrong-import-position
from absl import app
from absl import flags

from agents import checkpoint
from launch import evaluation

flags.DEFINE_string('checkpoint', None, 'Checkpoint file to evaluate.', required=True)
flags.DEFINE_integer('episodes', 100, 'Episodes to run.')
flags.DEFINE_integer('seed', 12345, 'Seed of the evaluation environment.')
flags.DEFINE_string('task', None, 'Task (default: the checkpoint\'s).')
flags.DEFINE_string('layout', None, 'Obstacle layout: train, shifted or random.')
flags.DEFINE_string('json', None, 'Write the results here as JSON.')
flags.DEFINE_string('gif', None, 'Write a GIF of the first episode here.')
flags.DEFINE_integer('gif_every', 2, 'Render every n-th control step into the GIF.')
flags.DEFINE_float('gif_seconds', None, 'Only the first this many seconds of the episode '
                   'go into the GIF (default: all of it).')


def main(argv):
  del argv
  f = flags.FLAGS
  overrides = {'layout': f.layout} if f.layout else {}
  try:
    summary = evaluation.evaluate_checkpoint(f.checkpoint, f.episodes, f.seed, f.task, overrides,
                                  gif=f.gif, gif_every=f.gif_every,
                                  gif_seconds=f.gif_seconds)
  except ValueError as e:
    sys.exit(f'error: {e}')
  for key, value in summary.items():
    if key != 'returns':
      print(f'{key:>22s}: {value}')
  if f.json:
    checkpoint.save_json(f.json, summary)


if __name__ == '__main__':
  app.run(main)
