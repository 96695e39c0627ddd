"""Start-state diversity: the file, the task setting and the harvester."""

import numpy as np
import pytest

import hier_composer
from hier_composer import start_states
from hier_composer.launch import rollouts

_NUM_JOINTS = 9


def _write(path, qpos, qvel=None, sources=None):
  qpos = np.asarray(qpos, dtype=float)
  qvel = np.zeros_like(qpos) if qvel is None else np.asarray(qvel, dtype=float)
  sources = np.array(['test'] * len(qpos)) if sources is None else sources
  path.write_bytes(start_states.StartStates(qpos, qvel, sources).to_bytes())
  return str(path)


def _upside_down_state(z=0.3):
  qpos = np.zeros(_NUM_JOINTS)
  qpos[1:3] = z, np.pi  # root z, pitch: on its back
  return qpos


def test_episodes_start_from_the_file_with_the_given_probability(tmp_path):
  path = _write(tmp_path / 'states.npz', [_upside_down_state()])
  env = hier_composer.load('rough', random_state=0, start_states=path,
                           start_state_probability=0.5, reset_noise_scale=0.0)
  flipped = []
  for _ in range(40):
    env.reset()
    flipped.append(bool(env.task.walker.is_upside_down(env.physics)))
    if flipped[-1]:
      np.testing.assert_allclose(env.task.walker.root_qpos(env.physics), [0, 0.3, np.pi])
  assert 10 <= sum(flipped) <= 30, sum(flipped)


def test_off_by_default_and_probability_zero_leave_the_episode_unchanged(tmp_path):
  path = _write(tmp_path / 'states.npz', [_upside_down_state()])
  def first_observations(**settings):
    env = hier_composer.load('run', random_state=4, **settings)
    return [env.reset().observation['walker/joints_pos'] for _ in range(3)]
  np.testing.assert_array_equal(
      first_observations(), first_observations(start_states=path, start_state_probability=0.0))


def test_penetration_measures_how_deep_a_state_sits_in_the_ground():
  env = hier_composer.load('run', random_state=0)
  env.reset()
  walker, physics = env.task.walker, env.physics
  standing = np.zeros(_NUM_JOINTS)
  assert start_states.penetration(walker, physics, standing) < 0.01
  sunk = standing.copy()
  sunk[1] = -0.5  # the torso 0.5 m lower: the legs deep in the floor
  assert start_states.penetration(walker, physics, sunk) > 0.1


def test_a_state_keeps_its_height_above_the_ground_it_was_captured_on():
  env = hier_composer.load('obstacles', random_state=0, num_blocks=1, first_block=(1.0, 1.0),
                           block_height=(0.3, 0.3), block_length=(4.0, 4.0))
  env.reset()
  physics, walker = env.physics, env.task.walker
  physics.data.qpos[0] += 3.0 - float(walker.torso_com(physics)[0])
  physics.data.qpos[1] += 0.3  # standing on the block
  physics.forward()
  qpos, _ = start_states.capture(walker, physics, env.task.ground_height(physics))
  assert qpos[0] == 0.0
  assert qpos[1] == pytest.approx(physics.data.qpos[1] - 0.3)


@pytest.mark.parametrize('settings, message', [
    (dict(start_state_probability=0.5), 'expected 0 without a start_states file'),
    (dict(start_states='/no/such.npz', start_state_probability=0.5), 'no such file'),
    (dict(start_state_probability=1.5, start_states='x.npz'), 'a number in [0, 1]'),
])
def test_bad_settings_name_the_setting(settings, message):
  with pytest.raises(hier_composer.ConfigError, match='start_state') as error:
    hier_composer.load('run', **settings)
  assert message in str(error.value)


def test_a_malformed_file_is_refused_in_one_line(tmp_path):
  wrong_width = _write(tmp_path / 'wide.npz', np.zeros((3, 5)))
  not_npz = tmp_path / 'text.npz'
  not_npz.write_text('hello')
  with_nan = _write(tmp_path / 'nan.npz', np.full((2, _NUM_JOINTS), np.nan))
  for path, message in ((wrong_width, 'expected (n, 9)'), (not_npz, 'not a start-state file'),
                        (with_nan, 'NaN')):
    with pytest.raises(hier_composer.ConfigError, match='start_states=') as error:
      hier_composer.load('run', start_states=str(path), start_state_probability=1.0)
    assert message in str(error.value) and '\n' not in str(error.value)


def test_harvested_states_restart_the_cheetah_where_the_policy_was(tmp_path):
  qpos, qvel, upside_down = rollouts.harvest_states(
      'checkpoints/report/run.pt', 'obstacles', {'layout': 'random', 'time_limit': 5.0},
      episodes=2, every=10, keep='all', seed=0)
  # Steps 0, 10, ..., 100 of two episodes, less those that would start
  # inside flat ground.
  assert 15 <= len(qpos) == len(qvel) == len(upside_down) <= 2 * 11
  flat = hier_composer.load('run', random_state=0)
  flat.reset()
  assert all(start_states.penetration(flat.task.walker, flat.physics, q)
             <= rollouts.MAX_PENETRATION for q in qpos)
  qpos, qvel = np.array(qpos), np.array(qvel)
  assert np.all(qpos[:, 0] == 0.0)
  assert qvel[:, 0].max() > 2.0  # captured at speed, not only standing
  path = _write(tmp_path / 'states.npz', qpos, qvel)
  env = hier_composer.load('run', random_state=0, start_states=path,
                           start_state_probability=1.0, reset_noise_scale=0.0)
  env.reset()
  joints = env.physics.bind(env.task.walker.all_joints)
  matches = [i for i in range(len(qpos)) if np.allclose(joints.qpos, qpos[i])
             and np.allclose(joints.qvel, qvel[i])]
  assert matches


def test_only_the_training_environment_starts_from_the_states(tmp_path):
  from hier_composer.launch import factory  # pylint: disable=g-import-not-at-top
  from hier_composer.launch.configs import experiment as experiment_config  # pylint: disable=g-import-not-at-top
  config = experiment_config.get_config('rough', 'ddpg')
  config.task.start_states = _write(tmp_path / 'states.npz', [_upside_down_state()])
  config.task.start_state_probability = 1.0
  for explore, from_start_states, flipped in ((True, False, True), (False, False, False),
                                              (False, True, True)):
    env = factory.make_environment(config, 0, explore=explore,
                                   from_start_states=from_start_states)
    env.reset()
    assert bool(env.task.walker.is_upside_down(env.physics)) == flipped


def test_an_evaluation_can_start_from_the_states(tiny_ddpg_run, tmp_path):
  """How a get-up skill is evaluated: every episode begins on its back."""
  path = _write(tmp_path / 'states.npz', [_upside_down_state()])
  overrides = {'start_states': path, 'start_state_probability': 1.0, 'time_limit': 0.5}
  standing = rollouts.evaluate_checkpoint(tiny_ddpg_run / 'checkpoint.pt', 2, 0, 'rough',
                                          overrides)
  on_its_back = rollouts.evaluate_checkpoint(tiny_ddpg_run / 'checkpoint.pt', 2, 0, 'rough',
                                             overrides, from_start_states=True)
  assert standing['upright_fraction_mean'] == 1.0 and 'start_states' not in standing
  assert on_its_back['upright_fraction_mean'] < 0.5
  assert on_its_back['start_states'] == path


def test_an_evaluation_from_start_states_needs_them(tiny_ddpg_run):
  from hier_composer.launch.configs import experiment as experiment_config  # pylint: disable=g-import-not-at-top
  with pytest.raises(experiment_config.ConfigError,
                     match="from_start_states: task 'rough' has start_states='', "
                     "start_state_probability=0.0: expected"):
    rollouts.evaluate_checkpoint(tiny_ddpg_run / 'checkpoint.pt', 1, 0, 'rough',
                                 from_start_states=True)
