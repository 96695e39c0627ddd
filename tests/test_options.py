"""The option layer: checkpoints as discrete meta actions."""

import functools
import json
import os
import re
import tempfile
import unittest

from dm_env import specs
from dm_env import test_utils
import numpy as np
import pytest

import hier_composer
from hier_composer.agents import checkpoint
from hier_composer.agents import ddpg_config
from hier_composer.agents import dqn_config
from hier_composer.agents.ddpg import DDPG
from hier_composer.agents.dqn import DQN
from hier_composer.agents.observations import describe_environment
from hier_composer.agents.options import Option
from hier_composer.agents.options import OptionEnvironment
from tests import toy_envs
from tests.toy_envs import Chain


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _ddpg_checkpoint(folder, task='run', steps=100):
  """A small DDPG agent trained `steps` env steps on `task`, saved as a
  run's checkpoint: the agents and the checkpoint module only."""
  env = hier_composer.load(task, random_state=0, time_limit=5.0)
  config = ddpg_config.get_config()
  config.update(hidden_sizes=(32, 32), batch_size=32, random_steps=50, learning_starts=50)
  agent = DDPG(env.observation_spec(), env.action_spec(), config, seed=0)
  toy_envs.train(env, agent, steps)
  path = os.path.join(folder, 'checkpoint.pt')
  checkpoint.save(path, checkpoint.run_payload(
      'ddpg', json.dumps({'agent': config.to_dict(), 'task': {'name': task}}),
      describe_environment(env), agent.state_dict(include_replay=False), {'step': steps}))
  return path


@pytest.fixture(scope='module')
def tiny_ddpg_run(tmp_path_factory):
  """A folder holding a small DDPG agent's checkpoint.pt (on `run`)."""
  folder = tmp_path_factory.mktemp('option_policy')
  _ddpg_checkpoint(folder)
  return folder


def _options(run_dir, env, count=2):
  path = run_dir / 'checkpoint.pt'
  return [Option(f'o{i}', path, env.observation_spec(), env.action_spec())
          for i in range(count)]


def test_meta_step_runs_the_option_for_n_steps_and_sums_rewards(tiny_ddpg_run):
  env = hier_composer.load('obstacles', random_state=0, time_limit=2.0)  # 40 steps
  twin = hier_composer.load('obstacles', random_state=0, time_limit=2.0)
  options = _options(tiny_ddpg_run, env)
  meta = OptionEnvironment(env, options, steps_per_option=10)
  assert meta.action_spec() == specs.DiscreteArray(2, name='option')
  assert 'obstacle_distance' in meta.observation_spec()
  ts = meta.reset()
  twin_ts = twin.reset()
  for _ in range(4):
    ts = meta.step(1)
    expected = 0.0
    for _ in range(10):
      twin_ts = twin.step(options[1].act(twin_ts.observation))
      expected += twin_ts.reward
    assert ts.reward == pytest.approx(expected, rel=1e-12)
    np.testing.assert_array_equal(ts.observation['walker/joints_pos'],
                                  twin_ts.observation['walker/joints_pos'])
  assert ts.last() and meta.low_level_steps == 40


@pytest.mark.parametrize('action', [3, 99, -1, 1.5, 1.0, True, '1', np.array([1])])
def test_an_option_index_outside_the_spec_is_refused(tiny_ddpg_run, action):
  env = hier_composer.load('run', random_state=0, time_limit=1.0)
  meta = OptionEnvironment(env, _options(tiny_ddpg_run, env, count=3), steps_per_option=5)
  meta.reset()
  with pytest.raises(ValueError, match=re.escape(f'option {action!r}: expected an integer '
                                                 'in [0, 3), one of the 3 options')):
    meta.step(action)
  assert meta.low_level_steps == 0
  for good in (0, np.int64(2), np.array(1, dtype=np.int32)):
    meta.step(good)
  assert meta.low_level_steps == 15


def test_meta_episode_stops_early_at_the_time_limit(tiny_ddpg_run):
  env = hier_composer.load('run', random_state=0, time_limit=1.25)  # 25 steps
  meta = OptionEnvironment(env, _options(tiny_ddpg_run, env), steps_per_option=10)
  meta.reset()
  steps = [meta.step(0) for _ in range(3)]
  assert [s.last() for s in steps] == [False, False, True]
  assert meta.low_level_steps == 25 and steps[-1].discount == 1.0


def test_option_discount_weights_later_rewards(tiny_ddpg_run):
  rewards = []
  for discount in (1.0, 0.5):
    env = hier_composer.load('run', random_state=0)
    meta = OptionEnvironment(env, _options(tiny_ddpg_run, env, 1), 2, discount)
    meta.reset()
    rewards.append(meta.step(0).reward)
  env = hier_composer.load('run', random_state=0)
  option = _options(tiny_ddpg_run, env, 1)[0]
  ts = env.reset()
  r = []
  for _ in range(2):
    ts = env.step(option.act(ts.observation))
    r.append(ts.reward)
  assert rewards == pytest.approx([r[0] + r[1], r[0] + 0.5 * r[1]])


def test_incompatible_and_missing_checkpoints_fail_at_construction(tmp_path, tiny_ddpg_run):
  course = _ddpg_checkpoint(tmp_path, task='obstacles', steps=60)
  flat = hier_composer.load('run', random_state=0)
  with pytest.raises(checkpoint.CheckpointError,
                     match="reads observation 'obstacle_distance' of shape \\[1\\]; the "
                           'environment offers nothing'):
    Option('course', course, flat.observation_spec(), flat.action_spec())
  with pytest.raises(checkpoint.CheckpointError, match='missing.pt: no such file'):
    Option('x', tmp_path / 'missing.pt', flat.observation_spec(), flat.action_spec())
  dqn_run = tmp_path / 'dqn'
  chain = Chain()
  agent = DQN(chain.observation_spec(), chain.action_spec(), dqn_config.get_config(), 0)
  checkpoint.save(dqn_run / 'c.pt', {'agent': 'dqn', 'config': '{}', 'env': {},
                                     'state': agent.state_dict(include_replay=False),
                                     'progress': {}})
  with pytest.raises(checkpoint.CheckpointError, match="holds a 'dqn' agent"):
    Option('q', dqn_run / 'c.pt', flat.observation_spec(), flat.action_spec())


def test_option_inference_does_not_track_gradients(tiny_ddpg_run):
  env = hier_composer.load('run', random_state=0)
  option = _options(tiny_ddpg_run, env, 1)[0]
  action = option.act(env.reset().observation)
  assert action.shape == (6,) and action.dtype == np.float32
  assert not any(p.requires_grad for p in option.actor.parameters())


@functools.lru_cache(maxsize=None)
def _tiny_policy_dir():
  """pytest fixtures do not reach unittest classes: one tiny run, made once."""
  workdir = tempfile.mkdtemp(prefix='hier_composer_option_')
  _ddpg_checkpoint(workdir)
  return workdir


class OptionEnvironmentConformance(test_utils.EnvironmentTestMixin, unittest.TestCase):

  def make_object_under_test(self):
    workdir = _tiny_policy_dir()
    env = hier_composer.load('obstacles', random_state=0, time_limit=1.0)
    option = Option('o', f'{workdir}/checkpoint.pt', env.observation_spec(), env.action_spec())
    return OptionEnvironment(env, [option, option], steps_per_option=5)


def test_interruptible_options_continue_or_switch_every_k_steps(tiny_ddpg_run):
  env = hier_composer.load('run', random_state=0, time_limit=5.0)
  meta = OptionEnvironment(env, _options(tiny_ddpg_run, env), steps_per_option=10,
                           interrupt_every=4)
  assert meta.observation_spec()['option/active'].shape == (2,)
  ts = meta.reset()
  np.testing.assert_array_equal(ts.observation['option/active'], [0, 0])
  elapsed = []
  for action in (0, 0, 0, 0, 1, 1):
    ts = meta.step(action)
    elapsed.append(float(ts.observation['option/elapsed'][0]))
  # 4 + 4 + 2 steps (option 0 completes its 10), a fresh start of 0 (4),
  # then an interruption by option 1 (4 + 4).
  assert elapsed == pytest.approx([0.4, 0.8, 1.0, 0.4, 0.4, 0.8])
  np.testing.assert_array_equal(ts.observation['option/active'], [0, 1])
  assert meta.low_level_steps == 4 + 4 + 2 + 4 + 4 + 4
  with pytest.raises(ValueError, match='interrupt_every=10'):
    OptionEnvironment(env, _options(tiny_ddpg_run, env), 10, interrupt_every=10)


def test_episode_metrics_report_option_usage_switches_and_flips_at_switches(tiny_ddpg_run):
  env = hier_composer.load('obstacles', random_state=0, reset_noise_scale=0.0)
  meta = OptionEnvironment(env, _options(tiny_ddpg_run, env), steps_per_option=10)
  flip_at = {23, 45}   # low-level steps: in meta step 3 (a switch), in 5 (none)

  def turn_over(low_level):
    if meta.low_level_steps in flip_at:
      low_level.physics.data.qpos[1:3] = 1.0, np.pi
    elif meta.low_level_steps in {s + 3 for s in flip_at}:
      low_level.physics.data.qpos[1:3] = 1.0, 0.0   # upright again
    low_level.physics.forward()

  meta.add_step_observer(turn_over)
  meta.reset()
  for action in (0, 0, 1, 1, 1):
    meta.step(action)
  metrics = meta.episode_metrics()
  assert metrics['usage/o0'] == pytest.approx(0.4)
  assert metrics['usage/o1'] == pytest.approx(0.6)
  assert metrics['switch_fraction'] == pytest.approx(1 / 5)
  assert metrics['flips'] == 2 and metrics['flips_at_switch'] == 1
  assert 'blocks_cleared' in metrics   # the task's own metrics come along
  meta.reset()
  assert meta.episode_metrics()['switch_fraction'] == 0.0


def _runners(env):
  # Shipped skills that move along the course (a tiny run's policy would not).
  return [Option(f'o{i}', os.path.join(ROOT, 'checkpoints', 'rough', f'{name}.pt'),
                 env.observation_spec(), env.action_spec())
          for i, name in enumerate(('run_rough_600k', 'jump_far_rough'))]


def test_on_a_terrain_course_each_options_steps_are_counted_by_feature_kind():
  env = hier_composer.load('mixed', random_state=0, time_limit=10.0)   # 200 env steps
  meta = OptionEnvironment(env, _runners(env), steps_per_option=10)
  twin = hier_composer.load('mixed', random_state=0, time_limit=10.0)
  twin_options = _runners(twin)
  meta.reset()
  timestep = twin.reset()
  expected = {}
  for meta_step in range(20):
    option = meta_step % 2
    meta.step(option)
    for _ in range(10):   # the same steps by hand: the kind before each step
      kind = twin.task.feature_kind_at(twin.physics)
      expected[(kind, option)] = expected.get((kind, option), 0) + 1
      timestep = twin.step(twin_options[option].act(timestep.observation))
  metrics = meta.episode_metrics()
  counted = {k: v for k, v in metrics.items() if k.startswith('steps_at/')}
  assert len(counted) == len(env.task.SEGMENT_KINDS) * 2
  for (kind, option), steps in expected.items():
    assert counted[f'steps_at/{kind}/o{option}'] == steps, (kind, option)
  assert sum(counted.values()) == meta.low_level_steps == 200
  assert len({kind for kind, _ in expected}) >= 2   # the course changes under it


def test_off_terrain_courses_there_is_no_count_by_feature_kind(tiny_ddpg_run):
  env = hier_composer.load('obstacles', random_state=0, time_limit=1.0)
  meta = OptionEnvironment(env, _options(tiny_ddpg_run, env), steps_per_option=10)
  meta.reset()
  meta.step(0)
  assert not [k for k in meta.episode_metrics() if k.startswith('steps_at/')]
