r"""Harvests start states from rollouts of trained policies, for
start-state diversity (hier_composer/start_states.py).

    python launch/harvest_states.py --checkpoint=checkpoints/report/run.pt \
        --checkpoint=checkpoints/report/jump_far.pt --task=obstacles --layout=random \
        --episodes=10 --every=20 --out=checkpoints/rough/start_states.npz

Each checkpoint (a flat policy or a meta-controller, as launch/evaluate.py
takes) runs `--episodes` deterministic episodes on `--task`; every
`--every`-th env step the cheetah's state is kept (all of them, or with
--keep=upside_down only those lying on the back, for a get-up skill).
A task then starts episodes from them with
`--config.task.start_states=<out> --config.task.start_state_probability=p`.
"""

import os
import sys

from absl import app
from absl import flags
import numpy as np
import torch

from hier_composer.agents import checkpoint
from hier_composer import start_states
from hier_composer.launch import cli
from hier_composer.launch import rollouts
from hier_composer.launch.configs import experiment as experiment_config
from hier_composer.launch.configs import tasks

flags.DEFINE_multi_string('checkpoint', None, 'Policy checkpoint(s) to roll out.',
                          required=True)
flags.DEFINE_string('task', 'obstacles', 'Task the policies run on.')
flags.DEFINE_string('layout', 'random', 'Layout of a course task.')
flags.DEFINE_integer('episodes', 10, 'Episodes per checkpoint (>= 1).')
flags.DEFINE_integer('every', 20, 'Keep every n-th env step (>= 1).')
flags.DEFINE_enum('keep', 'all', rollouts.KEEP, 'Which states to keep.')
flags.DEFINE_integer('seed', experiment_config.EVALUATION_SEED + 1,
                     'Seed of the rollouts\' environments.')
flags.DEFINE_string('out', None, 'Write the states here (.npz).', required=True)


def main(argv):
  del argv
  f = flags.FLAGS
  torch.set_num_threads(1)
  with cli.one_line_errors():
    for name, value in (('episodes', f.episodes), ('every', f.every)):
      if value < 1:
        raise experiment_config.ConfigError(f'--{name}={value}: expected >= 1')
    if not f.out.endswith('.npz'):
      raise experiment_config.ConfigError(f'--out={f.out!r}: expected a .npz path')
    cli.check_writable('--out', f.out)
    overrides = {'layout': f.layout} if 'layout' in tasks.get_config(f.task) else {}
    qpos, qvel, flips, sources = [], [], [], []
    for path in f.checkpoint:
      q, v, u = rollouts.harvest_states(path, f.task, overrides, f.episodes, f.every,
                                        f.keep, f.seed)
      print(f'{path}: {len(q)} states, {np.mean(u) if u else 0:.0%} upside down')
      qpos += q
      qvel += v
      flips += u
      sources += [f'{path}@{f.task}'] * len(q)
    if not qpos:
      raise experiment_config.ConfigError(
          f'--keep={f.keep}: no state of {len(f.checkpoint)} checkpoint(s) qualified')
    states = start_states.StartStates(np.array(qpos), np.array(qvel), np.array(sources))
    checkpoint.write_atomically(f.out, states.to_bytes())
  print(f'wrote {len(states)} states ({np.mean(flips):.0%} upside down) to {f.out}')


def run():
  """The console command's entry point."""
  app.run(main)


if __name__ == '__main__':
  run()
