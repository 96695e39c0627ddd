r"""A side picture of a task's start (its first features ahead), headless.

    python launch/picture.py --task=hurdles --out=docs/figures/hurdles.png
    python launch/picture.py --task=obstacles --out=docs/figures/course.png

The picture is the first frame of an episode of the task's `train` layout
(seed 0), seen from the side as in the GIFs (`render.course_frame`), wide
enough to show the first few features.
"""

import os
import sys

from absl import app
from absl import flags

import hier_composer
from hier_composer import render
from hier_composer.launch import cli

flags.DEFINE_string('task', 'obstacles', 'Task to picture.')
flags.DEFINE_string('out', None, 'Write the picture here (.png).', required=True)
flags.DEFINE_float('distance', 9.0, 'Camera distance (m).')
flags.DEFINE_float('lookahead', 5.0, 'How far ahead of the torso the camera looks (m).')


def main(argv):
  del argv
  f = flags.FLAGS
  with cli.one_line_errors():
    cli.check_writable('--out', f.out)
    course = 'layout' in hier_composer.TASK_DEFAULTS.get(f.task, {})
    env = hier_composer.load(f.task, random_state=0, **({'layout': 'train'} if course else {}))
    env.reset()
    frame = render.course_frame(env, height=240, width=640, distance=f.distance,
                                lookahead=f.lookahead)
  render.save_frame(frame, f.out)
  print(f'wrote {f.out}')


def run():
  """The console command's entry point."""
  app.run(main)


if __name__ == '__main__':
  run()
