"""The block course: layouts, and a geom pool that moves without recompiling."""

from dm_control.composer.variation import distributions
import numpy as np
import pytest

import hier_composer
from hier_composer.arenas.blocks import BlockCourse
from hier_composer.arenas.blocks import Layout


def _layout(env):
  env.reset()
  layout = env.task.arena.layout
  return np.stack([layout.front, layout.length, layout.height])


def test_train_layout_is_identical_across_seeds_and_episodes():
  a = hier_composer.load('obstacles', layout='train', random_state=1)
  b = hier_composer.load('obstacles', layout='train', random_state=2)
  first = _layout(a)
  np.testing.assert_array_equal(first, _layout(b))
  np.testing.assert_array_equal(first, _layout(a))
  assert first.shape == (3, hier_composer.TASK_DEFAULTS['obstacles']['num_blocks'])


def test_shifted_moves_the_same_blocks():
  train = _layout(hier_composer.load('obstacles', layout='train', random_state=0))
  env = hier_composer.load('obstacles', layout='shifted', random_state=0)
  shifted = _layout(env)
  np.testing.assert_array_equal(shifted[1:], train[1:])  # same sizes, same order
  moved = np.abs(shifted[0] - train[0])
  assert moved.max() > 0.5
  assert np.all(moved <= hier_composer.TASK_DEFAULTS['obstacles']['shift'] + 2.0 + 1e-9)
  assert not np.array_equal(_layout(env)[0], shifted[0])  # a new shift per episode


def test_random_layout_differs_per_episode_and_is_seeded():
  env = hier_composer.load('obstacles', layout='random', random_state=3)
  first, second = _layout(env), _layout(env)
  assert not np.array_equal(first, second)
  again = hier_composer.load('obstacles', layout='random', random_state=3)
  np.testing.assert_array_equal(_layout(again), first)


@pytest.mark.parametrize('layout', hier_composer.LAYOUTS)
def test_blocks_never_overlap_and_leave_room_at_the_start(layout):
  env = hier_composer.load('obstacles', layout=layout, random_state=0)
  for _ in range(5):
    env.reset()
    lay = env.task.arena.layout
    assert lay.front[0] >= 2.0
    assert np.all(lay.front[1:] - lay.back[:-1] >= 2.0 - 1e-9)


def test_course_is_longer_than_a_fast_runner_covers():
  env = hier_composer.load('obstacles', random_state=0)
  env.reset()
  # 12 m/s (well above the report's best runner) for one 50 s episode.
  assert env.task.arena.layout.back[-1] > 12.0 * 50.0 * 0.95


def _settled_torso_height(env, layout):
  """Drops the cheetah from 0.4 m above its start pose and lets it rest."""
  env.reset()
  env.task.arena.set_layout(env.physics, layout)
  env.physics.bind(env.task.walker.root_joints[1]).qpos = 0.4
  env.physics.forward()
  for _ in range(60):
    env.step(np.zeros(6))
  return float(env.task.walker.torso_height(env.physics))


def test_moved_and_resized_blocks_collide_at_their_new_size():
  env = hier_composer.load('obstacles', num_blocks=3, random_state=0,
                           reset_noise_scale=0.0)
  on_ground = _settled_torso_height(
      env, Layout(np.array([20., 30., 40.]), np.ones(3), np.full(3, 0.2)))
  on_block = _settled_torso_height(
      env, Layout(np.array([-2., 30., 40.]), np.array([4., 1., 1.]),
                  np.array([0.3, 0.2, 0.2])))
  assert on_block - on_ground == pytest.approx(0.3, abs=0.05)


def test_unused_pool_blocks_are_parked_without_collision():
  env = hier_composer.load('obstacles', num_blocks=4, random_state=0)
  env.reset()
  arena = env.task.arena
  arena.set_layout(env.physics, Layout(np.array([5.0]), np.ones(1), np.ones(1) * 0.2))
  geoms = env.physics.bind(arena.block_geoms)
  np.testing.assert_array_equal(geoms.contype, [1, 0, 0, 0])
  assert np.all(env.physics.bind(arena._block_bodies).pos[1:, 0] < -100)


def test_reset_does_not_recompile():
  env = hier_composer.load('obstacles', random_state=0)
  env.reset()
  model_ptr = env.physics.model.ptr
  layout = env.task.arena.layout
  env.reset()
  assert env.physics.model.ptr is model_ptr
  assert env.task.arena.layout is not layout


def test_layout_bigger_than_the_pool_is_rejected():
  env = hier_composer.load('obstacles', num_blocks=2, random_state=0)
  env.reset()
  with pytest.raises(ValueError, match='at most 2'):
    env.task.arena.set_layout(env.physics, Layout(np.arange(3.0) * 5, np.ones(3), np.ones(3) * 0.2))


def test_block_taller_than_the_pool_is_rejected():
  # By the task's settings, before anything is built ...
  with pytest.raises(hier_composer.ConfigError, match=r'block_height=\(0.5, 1.5\)'):
    hier_composer.load('obstacles', block_height=(0.5, 1.5), random_state=0)
  # ... and by the arena itself, for a course built without them.
  arena = BlockCourse(num_blocks=3, height=distributions.Uniform(0.5, 1.5), max_height=1.0)
  with pytest.raises(ValueError, match='block height'):
    arena.draw_layout(np.random.RandomState(0))


def test_rough_ground_has_steps_and_bumps_and_a_new_ground_each_episode():
  env = hier_composer.load('rough', random_state=0)
  env.reset()
  first = env.task.arena.layout
  env.reset()
  second = env.task.arena.layout
  assert not np.allclose(first.front, second.front)
  for layout in (first, second):
    gaps = layout.front[1:] - layout.back[:-1]
    assert np.all(gaps >= -1e-9)                 # never overlapping
    assert gaps.min() < 0.5 and gaps.max() > 8   # steps, and long flat stretches
    assert 0.05 <= layout.height.min() and layout.height.max() <= 0.3
    # Longer than 12 m/s covers in an episode, so no run reaches its end.
    assert layout.back[-1] > 600.0
  # Not the block course: denser, lower on average, some features short.
  course = hier_composer.load('obstacles', random_state=0)
  course.reset()
  blocks = course.task.arena.layout
  assert layout.num_blocks / layout.back[-1] > blocks.num_blocks / blocks.back[-1]
  assert layout.height.mean() < blocks.height.mean()
