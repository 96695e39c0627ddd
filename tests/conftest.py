"""Shared fixtures: one torch thread, and small trained runs made once."""

import os
import subprocess
import sys

os.environ.setdefault('OMP_NUM_THREADS', '1')

import pytest

from hier_composer.launch import loop
from hier_composer.launch.configs import experiment as experiment_config


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# A DDPG run small enough for CI: 100-step episodes, tiny networks.
SMALL = ['--task=run', '--agent=ddpg', '--seed=3',
         '--config.task.time_limit=5.0', '--config.total_steps=700',
         '--config.checkpoint_every=300', '--config.eval_every=500',
         '--config.eval_episodes=1', '--config.log_every=100',
         '--config.agent.hidden_sizes=(32, 32)', '--config.agent.batch_size=32',
         '--config.agent.random_steps=200', '--config.agent.learning_starts=200']


def train_process(workdir, *extra):
  """launch/train.py on the SMALL run in `workdir`, as a child process."""
  return subprocess.Popen([sys.executable, os.path.join(ROOT, 'launch', 'train.py'),
                           *SMALL, f'--workdir={workdir}', *extra],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def tiny_config(task='run', agent='ddpg', steps=300, **task_overrides):
  config = experiment_config.get_config(task, agent)
  config.task.time_limit = 5.0          # 100-step episodes
  config.task.update(task_overrides)
  config.update(total_steps=steps, eval_every=steps, checkpoint_every=steps,
                eval_episodes=1, log_every=steps)
  if agent == 'ddpg':
    config.agent.update(hidden_sizes=(32, 32), batch_size=32, random_steps=100,
                        learning_starts=100)
  return config


@pytest.fixture(scope='session')
def tiny_ddpg_run(tmp_path_factory):
  """A finished 300-step DDPG run on `run`: its workdir."""
  workdir = tmp_path_factory.mktemp('tiny_ddpg')
  loop.run_experiment(tiny_config(), workdir, command='python launch/train.py (tiny)')
  return workdir
