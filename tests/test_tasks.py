"""The tasks: dm_env conformance, timing, rewards, observations, metrics."""

import re
import unittest

from dm_env import test_utils
import numpy as np
import pytest

import hier_composer
from hier_composer.arenas.blocks import Layout
from hier_composer.registry import TERRAIN_TASKS

PROPRIO = {'walker/joints_pos': (6,), 'walker/joints_vel': (6,),
           'walker/torso_height': (1,), 'walker/torso_pitch': (1,),
           'walker/torso_velocity': (3,)}


def _conformance_case(task_name):
  class Case(test_utils.EnvironmentTestMixin, unittest.TestCase):

    def make_object_under_test(self):
      return hier_composer.load(task_name, time_limit=1.0, random_state=0)

  Case.__name__ = Case.__qualname__ = f'Test{task_name.title()}Conformance'
  return Case


TestRunConformance = _conformance_case('run')
TestJumpHighConformance = _conformance_case('jump_high')
TestJumpFarConformance = _conformance_case('jump_far')
TestObstaclesConformance = _conformance_case('obstacles')
TestRoughConformance = _conformance_case('rough')
TestHurdlesConformance = _conformance_case('hurdles')
TestGapsConformance = _conformance_case('gaps')
TestStairsConformance = _conformance_case('stairs')
TestMixedConformance = _conformance_case('mixed')


@pytest.mark.parametrize('task_name', hier_composer.ALL_TASKS)
def test_specs(task_name):
  env = hier_composer.load(task_name, random_state=0)
  expected = dict(PROPRIO)
  if task_name in ('obstacles', 'rough') + TERRAIN_TASKS:
    expected.update(obstacle_distance=(1,), obstacle_height=(1,))
  if task_name in TERRAIN_TASKS:
    expected.update(terrain_ahead=(15,))  # ground, then 2 x (3 numbers + 4 kinds)
  spec = env.observation_spec()
  assert {k: v.shape for k, v in spec.items()} == expected
  obs = env.reset().observation
  assert {k: v.shape for k, v in obs.items()} == expected
  action = env.action_spec()
  assert action.shape == (6,)
  np.testing.assert_array_equal(action.minimum, -1)
  np.testing.assert_array_equal(action.maximum, 1)


@pytest.mark.parametrize('control_timestep,time_limit', [(0.05, 50.0), (0.01, 10.0)])
def test_episode_has_1000_control_steps(control_timestep, time_limit):
  env = hier_composer.load('run', control_timestep=control_timestep,
                           time_limit=time_limit, random_state=0)
  assert env.control_timestep() == pytest.approx(control_timestep)
  env.reset()
  steps = 0
  while not env.step(np.zeros(6)).last():
    steps += 1
  assert steps + 1 == 1000


@pytest.mark.parametrize('task_name', hier_composer.ALL_TASKS)
def test_same_seed_same_actions_same_episode(task_name):
  rng = np.random.RandomState(0)
  actions = rng.uniform(-1, 1, size=(30, 6))
  runs = []
  for _ in range(2):
    env = hier_composer.load(task_name, random_state=7)
    trace = [env.reset().observation]
    for a in actions:
      ts = env.step(a)
      trace.append((ts.reward, ts.observation))
    runs.append(trace)
  for a, b in zip(*runs):
    np.testing.assert_equal(a, b)
  other = hier_composer.load(task_name, random_state=8).reset().observation
  assert not np.array_equal(other['walker/joints_pos'], runs[0][0]['walker/joints_pos'])


@pytest.mark.parametrize('task_name,weights', [
    ('run', {}), ('jump_high', {}), ('jump_far', {}),
    ('run', {'upright': 2.0, 'vertical_velocity': -0.5})])  # a get-up weighting
def test_reward_matches_hand_computed_formula(task_name, weights):
  env = hier_composer.load(task_name, random_state=0, reward_weights=weights)
  w = dict(hier_composer.TASK_DEFAULTS[task_name]['reward_weights'], **weights)
  env.reset()
  physics = env.physics  # the first reset compiles the model anew
  rng = np.random.RandomState(1)
  for _ in range(20):
    x_before = float(physics.data.qpos[0])
    action = rng.uniform(-1.5, 1.5, size=6)  # out of range: clipped
    ts = env.step(action)
    u = np.clip(action, -1, 1)
    z = float(physics.named.data.xpos['walker/torso', 'z'])
    expected = (w['forward_velocity'] * (physics.data.qpos[0] - x_before) / 0.05
                + w['height_squared'] * z ** 2
                + w['vertical_velocity'] * physics.data.qvel[1]
                - w['abs_pitch'] * abs(physics.data.qpos[2])
                - w['control'] * np.sum(u ** 2)
                + w['upright'] * physics.named.data.xmat['walker/torso', 'zz'])
    assert ts.reward == pytest.approx(expected, rel=1e-9, abs=1e-9)


def test_jump_weightings_differ():
  weights = [hier_composer.TASK_DEFAULTS[t]['reward_weights'] for t in ('jump_high', 'jump_far')]
  assert weights[0] != weights[1]
  assert all(w['height_squared'] > 0 and w['abs_pitch'] > 0 for w in weights)


def test_reward_weights_are_overridable():
  env = hier_composer.load('run', reward_weights={'control': 0.0}, random_state=0)
  env.reset()
  x = float(env.physics.data.qpos[0])
  ts = env.step(np.ones(6))
  assert ts.reward == pytest.approx((env.physics.data.qpos[0] - x) / 0.05)


def test_observations_read_the_physics_state():
  env = hier_composer.load('run', random_state=0)
  obs = env.reset().observation
  physics = env.physics
  np.testing.assert_array_equal(obs['walker/joints_pos'], physics.data.qpos[3:])
  np.testing.assert_array_equal(obs['walker/joints_vel'], physics.data.qvel[3:])
  np.testing.assert_array_equal(obs['walker/torso_velocity'], physics.data.qvel[:3])
  np.testing.assert_array_equal(obs['walker/torso_pitch'], physics.data.qpos[2:3])
  assert obs['walker/torso_height'][0] == pytest.approx(0.7 + physics.data.qpos[1])


ONE_BLOCK = Layout(np.array([3.0]), np.array([1.0]), np.array([0.25]))


def _place(env, com_x):
  """Moves the cheetah so that its torso's center of mass is at com_x."""
  physics = env.physics
  offset = com_x - env.task.walker.torso_com(physics)[0]
  physics.data.qpos[0] += offset
  physics.forward()


@pytest.mark.parametrize('com_x,distance,height', [
    (1.0, 2.0, 0.25),     # before the block: distance to its front face
    (3.4, 0.0, 0.25),     # above it
    (4.5, 20.0, 0.0),     # past the last block: max distance, no height
])
def test_obstacle_distance_before_above_and_past_a_block(com_x, distance, height):
  env = hier_composer.load('obstacles', num_blocks=1, random_state=0)
  env.reset()
  env.task.arena.set_layout(env.physics, ONE_BLOCK)
  _place(env, com_x)
  np.testing.assert_allclose(env.task.nearest_obstacle(env.physics), [distance, height],
                             atol=1e-9)


def test_obstacle_observation_tracks_the_torso_during_an_episode():
  env = hier_composer.load('obstacles', random_state=0)
  ts = env.reset()
  layout = env.task.arena.layout
  for _ in range(10):
    com_x = env.task.walker.torso_com(env.physics)[0]
    assert ts.observation['obstacle_distance'][0] == pytest.approx(layout.front[0] - com_x)
    assert ts.observation['obstacle_height'][0] == layout.height[0]
    ts = env.step(np.zeros(6))


def test_episode_metrics_blocks_cleared_and_stuck_on_block():
  env = hier_composer.load('obstacles', num_blocks=2, random_state=0,
                           reset_noise_scale=0.0)
  env.reset()
  env.task.arena.set_layout(
      env.physics, Layout(np.array([-1.5, 8.0]), np.array([3.0, 1.0]), np.array([0.3, 0.3])))
  for _ in range(60):   # 3 s motionless on top of block 0
    env.step(np.zeros(6))
  metrics = env.task.episode_metrics(env.physics)
  assert metrics['stuck_on_block'] and metrics['blocks_cleared'] == 0
  assert not metrics['upside_down']
  _place(env, 9.5)
  env.step(np.zeros(6))
  metrics = env.task.episode_metrics(env.physics)
  assert metrics['blocks_cleared'] == 2 and not metrics['stuck_on_block']


def test_upside_down_metric():
  env = hier_composer.load('run', random_state=0)
  env.reset()
  env.physics.data.qpos[2] = np.pi
  env.physics.forward()
  assert env.task.episode_metrics(env.physics)['upside_down']


def test_distance_metric_is_progress_since_reset():
  env = hier_composer.load('run', random_state=0)
  env.reset()
  start = float(env.physics.data.qpos[0])
  for _ in range(20):
    env.step(np.ones(6) * 0.3)
  assert env.task.episode_metrics(env.physics)['distance'] == pytest.approx(
      env.physics.data.qpos[0] - start)


def test_gait_metrics():
  env = hier_composer.load('run', random_state=0, reset_noise_scale=0.0)
  env.reset()
  env.physics.bind(env.task.walker.root_joints[1]).qpos = 1.0  # dropped from 1.7 m
  env.physics.forward()
  for _ in range(20):
    env.step(np.zeros(6))
  metrics = env.task.episode_metrics(env.physics)
  assert 0.1 < metrics['airborne_fraction'] < 1.0   # fell, then landed
  assert metrics["peak_height"] > 1.6
  assert metrics['upright_fraction'] == 1.0
  assert metrics["mean_speed"] == pytest.approx(metrics["distance"] / 1.0)


def _set_pitch(env, pitch, height=1.0):
  """Puts the torso in the air at `pitch` (pi: upside down)."""
  env.physics.data.qpos[1:3] = height, pitch
  env.physics.forward()


def test_flips_count_each_turn_from_upright_to_upside_down():
  env = hier_composer.load('run', random_state=0, reset_noise_scale=0.0)
  env.reset()
  for pitch in (np.pi, np.pi, 0.0, np.pi):   # flip, stay, recover, flip again
    _set_pitch(env, pitch)
    env.step(np.zeros(6))
  assert env.task.flips == 2
  assert env.task.episode_metrics(env.physics)['flips'] == 2
  env.reset()
  assert env.task.flips == 0


def _one_block_course():
  """The course with one block, 10-11 m, and 2 m as 'near' it."""
  env = hier_composer.load('obstacles', num_blocks=1, random_state=0,
                           reset_noise_scale=0.0, near_block_distance=2.0)
  env.reset()
  env.task.arena.set_layout(
      env.physics, Layout(np.array([10.0]), np.array([1.0]), np.array([0.3])))
  return env


def test_flips_near_block_counts_only_flips_close_to_a_block():
  env = _one_block_course()
  for com_x, near in ((2.0, False), (8.5, True), (10.5, True), (12.5, True), (20.0, False)):
    _set_pitch(env, 0.0)
    env.step(np.zeros(6))
    _set_pitch(env, np.pi)
    _place(env, com_x)
    flips_near = env.task.episode_metrics(env.physics)['flips_near_block']
    env.step(np.zeros(6))
    metrics = env.task.episode_metrics(env.physics)
    assert metrics['flips_near_block'] == flips_near + near, com_x
  assert metrics['flips'] == 5 and metrics['flips_near_block'] == 3
  # 10 steps: each flip and the upright step after it at the same place.
  assert metrics['near_block_fraction'] == pytest.approx(6 / 10)


def test_time_before_and_on_blocks_counts_the_steps_in_each_zone():
  env = _one_block_course()
  # Far before, within 2 m before, on top, just past (no block ahead), far past.
  for com_x in (2.0, 8.5, 10.5, 12.5, 20.0):
    _set_pitch(env, 0.0)
    _place(env, com_x)
    env.step(np.zeros(6))
  metrics = env.task.episode_metrics(env.physics)
  step = env.control_timestep()
  assert metrics['time_before_block'] == pytest.approx(step)
  assert metrics['time_on_block'] == pytest.approx(step)


def test_a_fall_ends_the_episode_only_when_asked():
  for ends in (False, True):
    env = hier_composer.load('run', random_state=0, fall_ends_episode=ends, fall_penalty=5.0)
    env.reset()
    env.physics.data.qpos[1:3] = 0.5, np.pi     # on its back
    env.physics.forward()
    timestep = env.step(np.zeros(6))
    assert timestep.last() == ends
    if ends:
      assert timestep.discount == 0.0 and timestep.reward == -5.0
      assert env.episode_metrics()['fell']
    else:
      assert timestep.discount == 1.0 and not env.episode_metrics()['fell']


def test_a_flip_costs_reward_only_when_asked_and_the_episode_goes_on():
  rewards = {}
  for penalty in (0.0, 7.0):
    env = hier_composer.load('run', random_state=0, flip_penalty=penalty)
    env.reset()
    upright = env.step(np.zeros(6))
    env.physics.data.qpos[1:3] = 0.5, np.pi     # turned onto its back
    env.physics.forward()
    flipped = env.step(np.zeros(6))
    still_down = env.step(np.zeros(6))           # no new flip: no new cost
    assert env.episode_metrics()['flips'] == 1
    assert not flipped.last() and flipped.discount == 1.0
    rewards[penalty] = [t.reward for t in (upright, flipped, still_down)]
  assert rewards[7.0][0] == rewards[0.0][0] and rewards[7.0][2] == rewards[0.0][2]
  assert rewards[7.0][1] == pytest.approx(rewards[0.0][1] - 7.0)


@pytest.mark.parametrize('task, settings, reward_without_the_cost', [
    ('run', dict(fall_ends_episode=True, fall_penalty=5.0), -5.0),  # the flip is a fall
    ('hurdles', dict(reward='sparse'), 0.0),                         # nothing cleared
])
def test_a_flip_costs_on_top_of_what_the_step_pays_otherwise(task, settings,
                                                             reward_without_the_cost):
  env = hier_composer.load(task, random_state=0, flip_penalty=7.0, **settings)
  env.reset()
  env.physics.data.qpos[1:3] = 0.5, np.pi
  env.physics.forward()
  assert env.step(np.zeros(6)).reward == pytest.approx(reward_without_the_cost - 7.0)


def test_pushes_are_seeded_and_change_the_motion():
  def torso_path(**settings):
    env = hier_composer.load('run', random_state=3, **settings)
    env.reset()
    return np.array([env.step(np.zeros(6)).observation['walker/torso_velocity']
                     for _ in range(20)])
  calm = torso_path()
  pushed = torso_path(push_probability=1.0, push_force=200.0)
  np.testing.assert_array_equal(pushed, torso_path(push_probability=1.0, push_force=200.0))
  assert np.abs(pushed - calm).max() > 0.1


def test_the_height_term_counts_from_the_ground_under_the_torso():
  env = hier_composer.load('obstacles', random_state=0, num_blocks=1, first_block=(1.0, 1.0),
                           block_height=(0.3, 0.3), block_length=(4.0, 4.0))
  env.reset()
  task, physics = env.task, env.physics
  assert task.ground_height(physics) == 0.0
  physics.data.qpos[0] = 3.0 - float(task.walker.torso_com(physics)[0]) + physics.data.qpos[0]
  physics.forward()
  assert task.ground_height(physics) == pytest.approx(0.3)
  env.step(np.zeros(6))
  z = float(task.walker.torso_height(physics))
  assert task.reward_terms(physics)['height_squared'] == pytest.approx((z - 0.3) ** 2)


@pytest.mark.parametrize('task_name', hier_composer.ALL_TASKS)
def test_non_finite_actions_are_refused_and_huge_ones_clipped(task_name):
  env = hier_composer.load(task_name, time_limit=1.0, random_state=0)
  env.reset()
  for bad, named in (([np.nan, 0, 0, 0, 0, 0], '{0: nan}'),
                     ([0, 0, -np.inf, 0, 0, np.inf], '{2: -inf, 5: inf}')):
    with pytest.raises(ValueError, match=re.escape(f'action entries {named} are not finite')):
      env.step(np.array(bad))
  before = env.physics.data.qpos.copy()
  timestep = env.step(np.full(6, 1e12))
  assert np.isfinite(timestep.reward) and not np.array_equal(before, env.physics.data.qpos)
  np.testing.assert_array_equal(env.physics.data.ctrl, env.physics.model.actuator_ctrlrange[:, 1])
