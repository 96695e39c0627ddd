"""Shared fixtures: one torch thread, and small trained runs made once."""

import os

os.environ.setdefault('OMP_NUM_THREADS', '1')

import pytest

from hier_composer.launch import loop
from hier_composer.launch.configs import experiment as experiment_config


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
