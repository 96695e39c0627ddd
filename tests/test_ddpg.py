"""DDPG: learns to run, and each exploration mode behaves as specified."""

import numpy as np
import pytest
import torch

import hier_composer
from hier_composer.agents import compiled_update
from hier_composer.agents import ddpg_config
from hier_composer.agents.ddpg import DDPG
from tests import toy_envs


def _config(**overrides):
  config = ddpg_config.get_config()
  config.update(overrides)
  return config


def _agent(env, **overrides):
  return DDPG(env.observation_spec(), env.action_spec(), _config(**overrides), 0)


class _RandomPolicy:

  def __init__(self, seed):
    self.rng = np.random.RandomState(seed)

  def select_action(self, observation, explore):
    return self.rng.uniform(-1, 1, size=6)


def test_ddpg_learns_to_run_within_a_few_thousand_steps():
  torch.set_num_threads(1)
  env = hier_composer.load('run', random_state=0, time_limit=25.0)  # 500 steps
  # Small networks and batches with a larger step size: the same algorithm,
  # a quarter of the suite time of the default sizes.
  agent = _agent(env, random_steps=1_000, learning_starts=1_000, hidden_sizes=(64, 64),
                 batch_size=64, actor_lr=1e-3, critic_lr=1e-3)
  toy_envs.train(env, agent, 4_000)
  def mean_return(policy):
    eval_env = hier_composer.load('run', random_state=100, time_limit=25.0)
    return np.mean(toy_envs.returns(eval_env, policy, 3))
  random_return, trained = mean_return(_RandomPolicy(0)), mean_return(agent)
  # Random actions score about -150 over 500 steps (control cost, no net
  # progress); +120 over them is 0.25 m/s more forward speed on average.
  assert random_return < -50
  assert trained > random_return + 120, (random_return, trained)


@pytest.mark.parametrize('exploration', ['param', 'gaussian', 'ou'])
def test_exploration_modes_explore_and_evaluation_is_deterministic(exploration):
  env = hier_composer.load('run', random_state=0)
  agent = _agent(env, exploration=exploration, random_steps=0)
  obs = env.reset().observation
  greedy = [agent.select_action(obs, explore=False) for _ in range(3)]
  np.testing.assert_array_equal(greedy[0], greedy[1])
  explored = agent.select_action(obs, explore=True)
  assert not np.allclose(explored, greedy[0])
  assert np.all(np.abs(explored) <= 1.0)


def test_param_noise_adapts_toward_the_target_distance():
  env = hier_composer.load('run', random_state=0)
  agent = _agent(env, param_noise_initial_stddev=1.0, param_noise_target_stddev=0.05)
  obs = torch.randn(256, agent.flatten.size)
  start = agent.param_noise.stddev
  for _ in range(20):
    agent.param_noise.adapt(agent.actor, obs, agent.generator)
  assert agent.param_noise.stddev == pytest.approx(start / 1.01 ** 20)
  agent.param_noise.stddev = 1e-6
  agent.param_noise.adapt(agent.actor, obs, agent.generator)
  assert agent.param_noise.stddev == pytest.approx(1e-6 * 1.01)


def test_param_noise_does_not_perturb_layer_norm_gains():
  env = hier_composer.load('run', random_state=0)
  agent = _agent(env)
  actor, perturbed = agent.actor.state_dict(), agent.param_noise.perturbed_actor.state_dict()
  for name in actor:
    norm_layer = isinstance(dict(agent.actor.named_modules())[name.rsplit('.', 1)[0]],
                            torch.nn.LayerNorm) if '.' in name else False
    if norm_layer or 'action_' in name:
      torch.testing.assert_close(actor[name], perturbed[name])
    else:
      assert not torch.equal(actor[name], perturbed[name]), name


def test_unknown_exploration_is_rejected():
  env = hier_composer.load('run', random_state=0)
  with pytest.raises(ValueError, match="exploration='boltzmann'"):
    _agent(env, exploration='boltzmann')


def test_non_finite_loss_stops_with_a_clear_error():
  env = hier_composer.load('run', random_state=0)
  agent = _agent(env, random_steps=0, learning_starts=0, batch_size=4)
  obs = env.reset().observation
  for _ in range(8):
    agent.replay.add(agent.flatten(obs), np.zeros(6), np.nan, 1.0, agent.flatten(obs))
  agent.steps = 8
  with pytest.raises(FloatingPointError, match='non-finite DDPG loss'):
    agent.update()


def test_random_steps_after_reset_begin_every_training_episode():
  from hier_composer.agents.core import Transition  # pylint: disable=g-import-not-at-top
  from tests.toy_envs import PointTarget  # pylint: disable=g-import-not-at-top
  env = PointTarget(seed=0, episode_length=5)
  # No other exploration: the policy's own actions are its greedy ones.
  settings = dict(random_steps=0, random_steps_after_reset=3, exploration='gaussian',
                  action_noise_stddev=0.0)
  agent = _agent(env, **settings)
  random_at = []
  for _ in range(2):
    timestep = env.reset()
    while not timestep.last():
      action = agent.select_action(timestep.observation, explore=True)
      random_at.append(not np.array_equal(
          action, agent.select_action(timestep.observation, explore=False)))
      next_timestep = env.step(action)
      agent.observe(Transition(timestep.observation, action, next_timestep.reward,
                               next_timestep.discount, next_timestep.observation,
                               next_timestep.last()))
      timestep = next_timestep
    assert agent.episode_steps == 0
  assert random_at == [True, True, True, False, False] * 2
  # The count is part of the agent's state, so a resumed run goes on alike.
  agent.episode_steps = 2
  fresh = _agent(env, **settings)
  fresh.load_state_dict(agent.state_dict())
  assert fresh.episode_steps == 2


def test_compiled_update_matches_the_eager_one(monkeypatch):
  """The update compiled into one graph (`compile_update`) takes the same
  step as the eager one: critic-only (TD3's delay), critic + actor, and a
  critic-only step that still moves the targets (`train_actor=False`); for
  a second agent too, which reuses the first one's graphs (a meta-controller
  fine-tunes several). Traced without inductor's code generation (a minute
  of C++ compilation on CI); `benchmarks/train_speed.py --variants
  medium+compiled` runs inductor's."""
  monkeypatch.setattr(compiled_update, 'BACKEND', 'aot_eager')
  torch.set_num_threads(1)
  env = hier_composer.load('run', random_state=0)
  settings = dict(hidden_sizes=(16, 16), batch_size=32, random_steps=0, learning_starts=0,
                  twin_critics=True, target_noise=0.2, policy_delay=2)
  for seed in (0, 1):
    eager = DDPG(env.observation_spec(), env.action_spec(),
                 _config(**settings), seed)
    compiled = DDPG(env.observation_spec(), env.action_spec(),
                    _config(compile_update=True, **settings), seed)
    rng = np.random.RandomState(seed)
    size = eager.flatten.size
    for _ in range(64):
      transition = (rng.randn(size), rng.uniform(-1, 1, 6), rng.randn(), 1.0, rng.randn(size))
      eager.replay.add(*transition)
      compiled.replay.add(*transition)
    eager.steps = compiled.steps = 64
    initial_actor = eager.actor.state_dict()['net.0.weight'].clone()
    for train_actor in (True, True, True, True, False, False):
      losses = eager._update_once(train_actor), compiled._update_once(train_actor)
      assert losses[0].keys() == losses[1].keys()
      for name in losses[0]:
        assert losses[1][name] == pytest.approx(losses[0][name], rel=1e-4, abs=1e-6), name
    states = eager.state_dict(include_replay=False), compiled.state_dict(include_replay=False)
    for name in ('actor', 'critic', 'critic2', 'actor_target', 'critic_target', 'critic2_target'):
      for key, value in states[0][name].items():
        torch.testing.assert_close(states[1][name][key], value, rtol=1e-4, atol=1e-6)
    for opt in ('actor_opt', 'critic_opt'):
      for index, state in states[0][opt]['state'].items():
        for key, value in state.items():
          torch.testing.assert_close(states[1][opt]['state'][index][key], value,
                                     rtol=1e-4, atol=1e-7)
    # The weights moved: the two agents did not match by staying where they began.
    assert not torch.equal(states[1]['actor']['net.0.weight'], initial_actor)


def test_compile_update_without_a_compiler_is_refused_before_the_run(monkeypatch):
  from hier_composer import validation  # pylint: disable=g-import-not-at-top
  monkeypatch.setattr(compiled_update, 'compiler_available', lambda: False)
  with pytest.raises(validation.ConfigError,
                     match=r'config.agent.compile_update=True: no C\+\+ compiler'):
    ddpg_config.check(_config(compile_update=True))
  ddpg_config.check(_config())  # the eager update needs none
