"""The Gymnasium ids (hier_composer/gymnasium_envs.py): Gymnasium's checker
on every id, seeding, settings, and a stable-baselines3 agent on one."""

import numpy as np
import pytest

gymnasium = pytest.importorskip('gymnasium')
pytest.importorskip('shimmy')

from gymnasium.utils import env_checker
import hier_composer
from hier_composer import gymnasium_envs


@pytest.mark.parametrize('env_id', gymnasium_envs.ENV_IDS)
def test_every_id_passes_gymnasium_checks_and_renders(env_id):
  env = gymnasium.make(env_id, render_mode='rgb_array', time_limit=1.0)
  env_checker.check_env(env.unwrapped)   # every advertised render mode included
  assert env.spec.max_episode_steps == 20
  observation, _ = env.reset(seed=0)
  assert isinstance(env.observation_space, gymnasium.spaces.Box)
  assert observation.shape == env.observation_space.shape
  assert env.action_space.shape == (6,)
  frame = env.render()
  assert frame.shape == (240, 320, 3) and frame.std() > 0
  env.close()


def test_episodes_truncate_where_the_spec_says():
  env = gymnasium.make('hier_composer/Run-v0')
  assert env.spec.max_episode_steps == 1000
  env = gymnasium.make('hier_composer/Run-v0', time_limit=2.0)
  assert env.spec.max_episode_steps == 40
  env.reset(seed=0)
  for step in range(1, 41):
    _, _, terminated, truncated, _ = env.step(env.action_space.sample())
    assert not terminated and truncated == (step == 40), step


def test_multi_camera_tiles_every_camera_and_human_is_not_offered():
  env = gymnasium.make('hier_composer/Run-v0', render_mode='multi_camera', time_limit=1.0)
  env.reset(seed=0)
  cameras = env.unwrapped._env.physics.model.ncam
  columns = int(np.ceil(np.sqrt(cameras)))
  rows = int(np.ceil(cameras / columns))
  assert env.render().shape == (rows * 240, columns * 320, 3)
  assert 'human' not in env.metadata['render_modes']
  with pytest.raises(ValueError, match="render_mode='human': expected None or one of"):
    gymnasium.make('hier_composer/Run-v0', render_mode='human')


def test_non_finite_actions_are_refused_and_huge_ones_clipped():
  env = gymnasium.make('hier_composer/Run-v0', time_limit=1.0)
  env.reset(seed=0)
  action = np.zeros(6, np.float32)
  action[[1, 4]] = np.nan, np.inf
  with pytest.raises(ValueError, match=r'action entries \{1: nan, 4: inf\} are not finite'):
    env.unwrapped.step(action)
  _, reward, _, _, _ = env.unwrapped.step(np.full(6, 1e9, np.float32))
  assert np.isfinite(reward)


def test_ids_are_named_after_the_tasks():
  assert gymnasium_envs.env_id('jump_high') == 'hier_composer/JumpHigh-v0'
  assert set(gymnasium_envs.ENV_IDS) <= set(gymnasium.registry)
  assert len(gymnasium_envs.ENV_IDS) == len(hier_composer.ALL_TASKS)


def test_reset_seed_fixes_the_episode_and_settings_pass_through():
  def rollout(seed):
    env = gymnasium.make('hier_composer/Hurdles-v0', layout='random', reward='sparse')
    observations = [env.reset(seed=seed)[0]]
    for action in np.random.RandomState(0).uniform(-1, 1, size=(5, 6)):
      observations.append(env.step(action)[0])
    return np.array(observations)
  np.testing.assert_array_equal(rollout(3), rollout(3))
  assert not np.array_equal(rollout(3), rollout(4))
  with pytest.raises(hier_composer.ConfigError, match="reward='shaped'"):
    gymnasium.make('hier_composer/Hurdles-v0', reward='shaped')


def test_an_episode_ends_in_a_truncation_at_the_time_limit():
  env = gymnasium.make('hier_composer/Run-v0', time_limit=0.5)   # 10 control steps
  env.reset(seed=0)
  ends = [env.step(np.zeros(6))[2:4] for _ in range(10)]
  assert ends[-1] == (False, True) and all(e == (False, False) for e in ends[:-1])


def test_a_stable_baselines3_agent_trains_and_its_returns_match_the_dm_env_task():
  sb3 = pytest.importorskip('stable_baselines3')
  env = gymnasium.make('hier_composer/Obstacles-v0', time_limit=2.0)   # 40 steps
  model = sb3.PPO('MlpPolicy', env, n_steps=64, batch_size=32, n_epochs=1, seed=0,
                  device='cpu')
  model.learn(total_timesteps=128)
  assert model.num_timesteps == 128
  # The same actions through Gymnasium and through the dm_env task give the
  # same rewards: the adapter adds nothing and drops nothing.
  observation, _ = env.reset(seed=5)
  dm_env = hier_composer.load('obstacles', time_limit=2.0, random_state=5)
  dm_env.reset()
  gym_rewards, dm_rewards, done = [], [], False
  while not done:
    action, _ = model.predict(observation, deterministic=True)
    observation, reward, terminated, truncated, _ = env.step(action)
    gym_rewards.append(reward)
    dm_rewards.append(dm_env.step(action).reward)
    done = terminated or truncated
  assert len(gym_rewards) == 40
  np.testing.assert_allclose(gym_rewards, dm_rewards)
