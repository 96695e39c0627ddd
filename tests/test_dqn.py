"""DQN learns the optimal policy of a small discrete environment."""

import numpy as np
import pytest

from hier_composer.agents import dqn_config
from hier_composer.agents.dqn import DQN
from tests import toy_envs
from tests.toy_envs import Chain, PointTarget


def _config():
  config = dqn_config.get_config()
  config.update(hidden_sizes=(64,), learning_starts=200, batch_size=64,
                epsilon_decay_steps=2_000, target_update_every=100, lr=1e-3,
                replay_capacity=10_000)
  return config


@pytest.mark.parametrize('seed', [0, 1])
def test_dqn_solves_the_chain(seed):
  env = Chain()
  agent = DQN(env.observation_spec(), env.action_spec(), _config(), seed)
  before = toy_envs.returns(env, agent, 1)[0]
  toy_envs.train(env, agent, 4_000)
  after = toy_envs.returns(env, agent, 1)[0]
  assert after == pytest.approx(env.optimal_return)
  assert before < env.optimal_return - 0.5


def test_epsilon_decays_linearly():
  env = Chain()
  agent = DQN(env.observation_spec(), env.action_spec(), _config(), 0)
  assert agent.epsilon() == 1.0
  agent.steps = 1_000
  assert agent.epsilon() == pytest.approx(1.0 + 0.5 * (0.05 - 1.0))
  agent.steps = 10**6
  assert agent.epsilon() == pytest.approx(0.05)


def test_dqn_rejects_continuous_actions():
  env = PointTarget()
  with pytest.raises(ValueError, match='DiscreteArray'):
    DQN(env.observation_spec(), env.action_spec(), _config(), 0)


def test_state_dict_round_trip_gives_the_same_greedy_actions():
  env = Chain()
  agent = DQN(env.observation_spec(), env.action_spec(), _config(), 0)
  toy_envs.train(env, agent, 500)
  clone = DQN(env.observation_spec(), env.action_spec(), _config(), 1)
  clone.load_state_dict(agent.state_dict())
  obs = env.reset().observation
  np.testing.assert_array_equal(agent.q_values(obs), clone.q_values(obs))
  assert clone.replay.size == agent.replay.size and clone.steps == agent.steps
