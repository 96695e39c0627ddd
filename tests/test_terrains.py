"""The terrain benchmark's tasks: layouts, the terrain_ahead observation,
the sparse reward, pits and the metrics (tasks/terrain.py, arenas/)."""

import numpy as np
import pytest

import hier_composer
from hier_composer.tasks.specs.terrain_common import MIN_GEOM_WINDOW
from hier_composer.registry import TERRAIN_TASKS
from hier_composer.tasks import terrain


def _reset(task_name, **settings):
  env = hier_composer.load(task_name, random_state=0, **settings)
  env.reset()
  return env


def _place(env, com_x, lift=0.0):
  """Moves the cheetah so that its torso's center of mass is at com_x."""
  physics = env.physics
  physics.data.qpos[0] += com_x - float(env.task.walker.torso_com(physics)[0])
  physics.data.qpos[1] += lift
  physics.forward()


@pytest.mark.parametrize('task_name', TERRAIN_TASKS)
def test_layouts_are_fixed_shifted_or_random_like_the_block_course(task_name):
  def features(layout, seed):
    env = hier_composer.load(task_name, layout=layout, random_state=seed)
    env.reset()
    f = env.task.arena.features
    return np.stack([f.front, f.length, f.height])
  train = features('train', 1)
  np.testing.assert_array_equal(train, features('train', 2))
  shifted = features('shifted', 1)
  assert not np.array_equal(shifted[0], train[0])
  assert not np.array_equal(features('random', 1), features('random', 2))
  np.testing.assert_array_equal(features('random', 3), features('random', 3))
  # Features are in order, do not overlap, and the course outlasts a fast runner.
  for f in (train, shifted):
    assert np.all(np.diff(f[0]) > 0)
    assert np.all(f[0][1:] >= f[0][:-1] + f[1][:-1] - 1e-9)
  assert train[0][-1] > 300.0


def test_hurdles_and_stairs_geometry():
  hurdles = _reset('hurdles').task.arena.features
  assert np.all(hurdles.length == 0.1)
  assert np.all((hurdles.height >= 0.16) & (hurdles.height <= 0.46))
  gaps = hurdles.front[1:] - hurdles.back[:-1]
  assert gaps.min() >= 3.0 - 1e-9 and gaps.max() <= 6.0 + 1e-9
  steps = _reset('stairs').task.arena.features
  np.testing.assert_allclose(steps.height[:9], 0.2 * np.array([1, 2, 3, 4, 5, 4, 3, 2, 1]))
  np.testing.assert_allclose(steps.front[1:9], steps.back[:8])  # a flight's steps touch
  assert np.all((steps.length >= 0.5) & (steps.length <= 1.0))


def test_gaps_platforms_pits_and_ground_height():
  env = _reset('gaps')
  arena = env.task.arena
  platforms, pits = arena.layout, arena.features
  assert platforms.front[0] < 0 < platforms.back[0]   # the start platform
  np.testing.assert_allclose(pits.front, platforms.back[:-1])
  assert np.all((pits.length >= 0.2 - 1e-9) & (pits.length <= 0.7 + 1e-9))
  assert np.all(pits.height == -0.5)
  middle = pits.front[0] + pits.length[0] / 2
  assert arena.ground_height(middle) == -0.5
  assert arena.ground_height(platforms.front[1] + 0.01) == 0.0


def test_terrain_ahead_describes_the_next_two_features():
  env = _reset('stairs')
  steps = env.task.arena.features
  _place(env, steps.front[0] + 0.05, lift=0.2)   # on the first step
  ahead = env.task.terrain_ahead(env.physics)
  kind = np.eye(4)[terrain.KINDS.index('step')]
  assert ahead[0] == pytest.approx(0.2)           # the ground under the torso
  np.testing.assert_allclose(ahead[1:4], [steps.front[1] - (steps.front[0] + 0.05),
                                          0.2, steps.length[1]])   # one step up
  np.testing.assert_array_equal(ahead[4:8], kind)
  assert ahead[9] == pytest.approx(0.4)           # two steps up
  _place(env, steps.back[-1] + 1.0)               # past the last step
  ahead = env.task.terrain_ahead(env.physics)
  assert ahead[1] == 20.0 and not np.any(ahead[2:8]) and ahead[8] == 20.0


def test_sparse_reward_pays_once_per_feature_cleared():
  env = _reset('hurdles', reward='sparse')
  hurdles = env.task.arena.features
  _place(env, hurdles.back[0] + 0.3, lift=0.5)   # just past the first hurdle
  assert env.step(np.zeros(6)).reward == 1.0
  assert env.step(np.zeros(6)).reward == 0.0
  _place(env, hurdles.front[0] - 0.5, lift=0.5)   # back before it, and past it again
  env.step(np.zeros(6))
  _place(env, hurdles.back[0] + 0.3, lift=0.5)
  assert env.step(np.zeros(6)).reward == 0.0
  dense = _reset('hurdles')
  assert dense.step(np.zeros(6)).reward != pytest.approx(0.0)


def test_touching_a_pit_floor_counts_and_ends_the_episode_when_asked():
  for ends in (True, False):
    # Pits wider than the cheetah is long, so that it drops into one.
    env = _reset('gaps', pit_ends_episode=ends, pit_penalty=1.0, gap_width=(1.5, 1.5))
    pits = env.task.arena.features
    _place(env, pits.front[0] + pits.length[0] / 2)
    last = None
    for _ in range(20):
      timestep = env.step(np.zeros(6))
      if timestep.last():
        last = timestep
        break
    if ends:
      assert last is not None and last.reward == -1.0 and last.discount == 0.0
      assert env.episode_metrics()['fell_in_gap']
    else:  # counted, not ended
      assert last is None and env.episode_metrics()['fell_in_gap']


def test_metrics_use_the_terrain_names():
  env = _reset('hurdles')
  hurdles = env.task.arena.features
  _place(env, hurdles.back[2] + 0.5, lift=0.3)
  env.step(np.zeros(6))
  metrics = env.episode_metrics()
  assert metrics['features_cleared'] == 3
  for key in ('stuck', 'flips_near_feature', 'near_feature_fraction', 'time_before_feature',
              'time_on_feature', 'fell_in_gap'):
    assert key in metrics
  assert not any('block' in key for key in metrics), sorted(metrics)


@pytest.mark.parametrize('task_name', TERRAIN_TASKS)
def test_the_geom_window_holds_every_feature_near_the_cheetah(task_name):
  # The smallest window allowed, on the densest features each terrain allows.
  dense = {'hurdles': dict(spacing=(0.5, 0.5)), 'gaps': dict(platform_length=(0.5, 0.5)),
           'stairs': dict(tread=(0.5, 0.5)),
           'mixed': dict(spacing=(0.5, 0.5), tread=(0.5, 0.5))}[task_name]
  env = _reset(task_name, geom_window=MIN_GEOM_WINDOW, **dense)
  arena, physics = env.task.arena, env.physics
  layout = arena.layout
  assert len(arena.block_geoms) == MIN_GEOM_WINDOW < layout.num_blocks
  for x in list(np.linspace(0.0, layout.back[-1] + 5, 60)) + [30.0, 2.0]:  # ahead, then back
    _place(env, x, lift=1.0)
    env.step(np.zeros(6))
    x = env.task.torso_com_x(physics)
    geoms = physics.bind(arena.block_geoms)
    placed = {round(float(p), 6) for p, on in zip(geoms.xpos[:, 0], geoms.contype) if on}
    centres = layout.front + layout.length / 2
    near = (layout.back >= x - 1.5) & (layout.front <= x + 3.0)
    for centre in centres[near]:
      assert round(float(centre), 6) in placed, (task_name, x, centre)


def test_the_mixed_course_mixes_blocks_hurdles_flights_and_pits_and_observes_each_kind():
  env = _reset('mixed')
  arena = env.task.arena
  f = arena.features
  kinds = [arena.feature_kind(i) for i in range(f.num_blocks)]
  assert set(kinds) == {'block', 'hurdle', 'step', 'gap'}
  for i, kind in enumerate(kinds):
    if kind == 'hurdle':
      assert f.length[i] == pytest.approx(0.1) and 0.16 <= f.height[i] <= 0.46
    elif kind == 'block':
      assert 0.5 <= f.length[i] <= 1.5 and 0.2 <= f.height[i] <= 0.3
    elif kind == 'gap':
      assert 0.2 <= f.length[i] <= 0.7 and f.height[i] == -0.5
  # A flight: 3 steps up, 2 down, touching, 0.2 m apart in height.
  first_step = kinds.index('step')
  np.testing.assert_allclose(f.height[first_step:first_step + 5], [0.2, 0.4, 0.6, 0.4, 0.2])
  np.testing.assert_allclose(f.front[first_step + 1:first_step + 5],
                             f.back[first_step:first_step + 4])
  # terrain_ahead names each feature's own kind.
  per = 3 + len(terrain.KINDS)
  for i in (kinds.index('block'), kinds.index('hurdle'), first_step, kinds.index('gap')):
    _place(env, float(f.front[i]) - 0.5)
    ahead = env.task.terrain_ahead(env.physics)
    assert terrain.KINDS[int(np.argmax(ahead[4:1 + per]))] == kinds[i]
  only_hurdles = _reset('mixed', segment_kinds=('hurdle',)).task.arena
  assert {only_hurdles.feature_kind(i) for i in range(only_hurdles.features.num_blocks)} == {
      'hurdle'}
  with pytest.raises(ValueError, match=r"mixed.segment_kinds=\('pit',\): expected a non-empty"):
    hier_composer.load('mixed', segment_kinds=('pit',))


def test_with_pits_the_mixed_course_stands_on_ground_boxes_above_the_pit_floor():
  env = _reset('mixed')
  arena = env.task.arena
  f, boxes = arena.features, arena.layout
  kinds = [arena.feature_kind(i) for i in range(f.num_blocks)]
  # The boxes cover the course from behind the start to past the last
  # feature, touching, except over the pits; each feature's box reaches
  # down to the floor, 0.5 m below the ground.
  assert boxes.front[0] < 0 and boxes.covering(0.0) and boxes.back[-1] > f.back[-1]
  joins = boxes.back[:-1]
  apart = boxes.front[1:] - joins > 1e-9
  pits = np.array([kind == 'gap' for kind in kinds])
  np.testing.assert_allclose(joins[apart], f.front[pits])
  np.testing.assert_allclose(boxes.front[1:][apart], f.back[pits])
  assert np.all(boxes.length <= 4.0 + 1e-9)
  first_block = kinds.index('block')
  box = boxes.starting_at_or_before(f.front[first_block]) - 1
  assert boxes.height[box] == pytest.approx(f.height[first_block] + 0.5)
  over_block = f.front[first_block] + f.length[first_block] / 2
  assert arena.ground_height(over_block) == pytest.approx(f.height[first_block])
  over_pit = f.front[kinds.index('gap')] + f.length[kinds.index('gap')] / 2
  assert arena.ground_height(over_pit) == -0.5
  assert arena.ground_height(f.front[0] - 1.0) == 0.0
  # A cheetah dropped over a wide pit touches its floor: counted, and the
  # episode ends (the default, as on `gaps`).
  env = _reset('mixed', gap_width=(1.5, 1.5))
  f = env.task.arena.features
  i = [env.task.arena.feature_kind(i) for i in range(f.num_blocks)].index('gap')
  _place(env, f.front[i] + f.length[i] / 2)
  for _ in range(20):
    timestep = env.step(np.zeros(6))
    if timestep.last():
      break
  assert timestep.last() and timestep.discount == 0.0
  assert env.episode_metrics()['fell_in_gap']
  # A course drawn and placed by hand keeps its features; with no segments
  # the start still stands on ground.
  env = _reset('mixed', layout='random')
  arena, before = env.task.arena, env.task.arena.features
  boxes = arena.draw_layout(np.random.RandomState(7))
  arena.set_layout(env.physics, boxes)
  f = arena.features
  assert f is not before and f.num_blocks < boxes.num_blocks
  assert 'gap' in [arena.feature_kind(i) for i in range(f.num_blocks)]
  _place(env, float(f.front[-2]) - 0.5)
  assert env.task.terrain_ahead(env.physics)[1] == pytest.approx(0.5)
  empty = _reset('mixed', num_segments=0)
  assert empty.task.arena.features.num_blocks == 0
  assert empty.task.arena.ground_height(0.0) == 0.0
  assert not any(empty.step(np.zeros(6)).last() for _ in range(20))
  assert not empty.episode_metrics()['fell_in_gap']
  with pytest.raises(ValueError, match=r"mixed.steps_per_flight=6: expected a flight's top"):
    hier_composer.load('mixed', steps_per_flight=6)
  # Without pits, the floor plane is the ground: no ground boxes.
  no_pits = _reset('mixed', segment_kinds=('block', 'hurdle', 'stairs')).task.arena
  assert no_pits.layout is no_pits.features
  assert no_pits.ground_height(no_pits.features.front[0] - 1.0) == 0.0
