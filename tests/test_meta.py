"""The meta-controller on the shipped primitives: out of the box, and learning."""

import os
import subprocess
import sys

import numpy as np
import pytest

import hier_composer
from agents.dqn import DQN
from agents.options import Option
from agents.options import OptionEnvironment
from launch import evaluation
from launch.configs import dqn_meta
from launch.configs import experiment as experiment_config
from tests.test_dqn import _train

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHIPPED = [os.path.join(ROOT, p) for p in dqn_meta.get_config().option_paths]


class _Always:

  def __init__(self, action):
    self.action = action

  def select_action(self, observation, explore):
    return self.action


def test_the_default_config_lists_the_shipped_primitives():
  for path in SHIPPED:
    assert os.path.exists(path), f'{path} is not shipped'
    assert os.path.exists(os.path.splitext(path)[0] + '.json'), 'its card is missing'


@pytest.mark.parametrize('extra', [[], ['--config.agent.interrupt_every=5']])
def test_train_dqn_meta_works_with_no_flags_but_size(tmp_path, extra):
  workdir = tmp_path / 'meta'
  result = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'launch', 'train.py'), '--task=obstacles',
       '--agent=dqn_meta', f'--workdir={workdir}', '--config.total_steps=120',
       '--config.eval_every=120', '--config.eval_episodes=1',
       '--config.task.time_limit=10.0', '--config.agent.learning_starts=50', *extra],
      capture_output=True, text=True, timeout=300, cwd=tmp_path)  # not the repo root
  assert result.returncode == 0, result.stderr
  assert (workdir / 'result.json').exists() and (workdir / 'checkpoint.pt').exists()


def test_dqn_learns_to_pick_the_running_option_on_flat_ground():
  def meta_env(seed):
    env = hier_composer.load('run', random_state=seed, time_limit=10.0)  # 20 meta steps
    options = [Option(os.path.basename(p), p, env.observation_spec(), env.action_spec())
               for p in SHIPPED[:2]]                                      # run, jump_high
    return OptionEnvironment(env, options, steps_per_option=10)

  config = experiment_config.get_config('run', 'dqn_meta').agent
  config.update(hidden_sizes=(64, 64), learning_starts=200, epsilon_decay_steps=800,
                target_update_every=100, batch_size=64)
  env = meta_env(0)
  agent = DQN(env.observation_spec(), env.action_spec(), config, seed=0)
  _train(env, agent, 1_500)
  learned = np.mean(evaluation.evaluate(meta_env(1), agent, 3)['returns'])
  always_run = np.mean(evaluation.evaluate(meta_env(1), _Always(0), 3)['returns'])
  always_jump = np.mean(evaluation.evaluate(meta_env(1), _Always(1), 3)['returns'])
  assert always_run > always_jump + 100
  assert learned >= 0.9 * always_run, (learned, always_run, always_jump)
