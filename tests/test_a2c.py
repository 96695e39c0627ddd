"""A2C with a Gaussian head improves on a small continuous task."""

import numpy as np

from hier_composer.agents import a2c_config
from hier_composer.agents.a2c import A2C
from tests import toy_envs
from tests.toy_envs import PointTarget


def test_a2c_learns_to_reach_the_target():
  config = a2c_config.get_config()
  config.update(lr=3e-3, n_steps=10, ent_coef=0.0)
  env = PointTarget(seed=0)
  agent = A2C(env.observation_spec(), env.action_spec(), config, 0)
  before = np.mean(toy_envs.returns(PointTarget(seed=1), agent, 20))
  toy_envs.train(env, agent, 30_000)
  after = np.mean(toy_envs.returns(PointTarget(seed=1), agent, 20))
  # Untrained: ~-17 (standing still) or worse; moving to the goal: ~-3.
  assert after > -6.0 and after > before + 6.0, (before, after)


def test_explore_samples_and_test_time_uses_the_mean():
  config = a2c_config.get_config()
  env = PointTarget()
  agent = A2C(env.observation_spec(), env.action_spec(), config, 0)
  obs = env.reset().observation
  greedy = {float(agent.select_action(obs, explore=False)[0]) for _ in range(5)}
  sampled = {float(agent.select_action(obs, explore=True)[0]) for _ in range(5)}
  assert len(greedy) == 1 and len(sampled) == 5
