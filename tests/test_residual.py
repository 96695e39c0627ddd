"""The residual learner over the options: it starts as the options, learns a
correction, and the meta-controller trains, checkpoints and restores it."""

import numpy as np
import pytest
import torch

from hier_composer import validation
from hier_composer.agents import checkpoint
from hier_composer.agents import meta_config as dqn_meta
from hier_composer.agents.core import Transition
from hier_composer.agents.observations import ObservationFlattener
from hier_composer.agents.residual import Residual
from hier_composer.launch import export
from hier_composer.launch import factory
from hier_composer.launch import loop
from hier_composer.launch import rollouts
from hier_composer.launch.configs import experiment as experiment_config
from tests import toy_envs


class _Constant:
  """An 'option' that always does the same thing."""

  def __init__(self, action):
    self.action = np.asarray(action, np.float32)

  def base_action(self, observation):
    return self.action.copy()


def _residual(env, option, **learner):
  config = dqn_meta.get_config().residual
  config.update(scale=1.0, critic_warmup=500)
  config.learner.update(hidden_sizes=(64, 64), batch_size=64, learning_starts=500,
                        actor_lr=1e-3, critic_lr=1e-3, **learner)
  return Residual([option], ObservationFlattener(env.observation_spec()), env.action_spec(),
                  config, seed=0)


def _corrected_return(env, residual, option, episodes=10):
  total = 0.0
  for _ in range(episodes):
    timestep = env.reset()
    while not timestep.last():
      observation = timestep.observation
      timestep = env.step(residual.act(observation, 0, option.base_action(observation), False))
      total += timestep.reward
  return total / episodes


def test_the_residual_starts_at_zero_and_learns_a_correction():
  torch.set_num_threads(1)
  option = _Constant([0.5])   # always right: overshoots every goal left of 0.5
  env = toy_envs.PointTarget(seed=0)
  residual = _residual(env, option)
  before = _corrected_return(toy_envs.PointTarget(seed=1), residual, option)
  learner = residual.learner
  timestep = env.reset()
  for _ in range(1_500):
    observation = timestep.observation
    action = residual.act(observation, 0, option.base_action(observation), explore=True)
    timestep = env.step(action)
    learner.observe(residual.transition(0, Transition(
        observation, action, timestep.reward, timestep.discount, timestep.observation,
        timestep.last())))
    learner.update(train_actor=learner.updates >= residual.critic_warmup)
    if timestep.last():
      timestep = env.reset()
  after = _corrected_return(toy_envs.PointTarget(seed=1), residual, option)
  # Going right at 0.05 per step for 50 steps costs about -170 per episode;
  # moving to the goal and staying there costs a few units.
  assert before < -100, before
  assert after > -20, (before, after)


def _residual_config(steps):
  config = experiment_config.get_config('obstacles', 'dqn_meta')
  config.task.time_limit = 5.0                     # 100 env steps: 10 meta steps
  config.update(total_steps=steps, eval_every=steps, checkpoint_every=300,
                eval_episodes=1, log_every=steps)
  config.agent.update(learning_starts=20, batch_size=16, hidden_sizes=(32, 32))
  config.agent.residual.update(enabled=True, critic_warmup=40)
  config.agent.residual.learner.update(learning_starts=64, batch_size=32,
                                       replay_capacity=2_000, hidden_sizes=(32, 32))
  return config


@pytest.fixture(scope='module')
def residual_run(tmp_path_factory):
  """A finished 600-step meta-controller run with a residual learner: its workdir."""
  workdir = tmp_path_factory.mktemp('residual') / 'a'
  loop.run_experiment(_residual_config(600), workdir)
  return workdir


def test_the_meta_controller_trains_the_residual_on_every_env_step(residual_run, tmp_path):
  config = _residual_config(600)
  state = checkpoint.load(residual_run / 'checkpoint.pt')['state']
  assert 'options' not in state                    # the options stay frozen
  assert state['residual']['steps'] == 600
  assert state['residual']['updates'] == 600 - 64 + 1
  agent, env, _ = rollouts.load_agent(residual_run / 'checkpoint.pt')
  for key, value in state['residual']['actor'].items():
    assert torch.equal(agent.residual.learner.actor.state_dict()[key], value)
  # The evaluation environment's options act with the trained correction:
  # the same episode as a twin environment's, and not the frozen options'.
  returns = []
  for attach in (True, True, False):
    eval_env = factory.make_environment(config, 1)
    if attach:
      agent.attach(eval_env.options)
    returns.append(rollouts.evaluate(eval_env, agent, 1)['returns'][0])
  assert returns[0] == returns[1]
  assert returns[0] != returns[2]
  # Policy-only, it evaluates as the run's checkpoint does.
  out = tmp_path / 'hierarchy.pt'
  card = export.export(str(residual_run), str(out), episodes=1, seed=3)
  assert 'replay' not in checkpoint.load(out)['state']['residual']
  assert card['evaluation_returns'] == rollouts.evaluate_checkpoint(
      residual_run / 'checkpoint.pt', 1, seed=3)['returns']


@pytest.mark.parametrize('exploration', ['gaussian', 'param'])
def test_before_learning_the_hierarchy_acts_as_its_frozen_options(exploration):
  config = _residual_config(100)
  config.agent.residual.learner.exploration = exploration
  frozen = _residual_config(100)
  frozen.agent.residual.enabled = False
  agent = factory.make_agent(config, factory.make_environment(config, 0, explore=True), 0)
  rewards = []
  for setting, explore in ((config, False), (frozen, False)):
    env = factory.make_environment(setting, 1, explore=explore)
    if setting is config:
      agent.attach(env.options)
    env.reset()
    rewards.append([env.step(step % 3).reward for step in range(6)])
  assert rewards[0] == rewards[1]
  # Exploring, the training environment's corrections are not zero.
  env = factory.make_environment(config, 1, explore=True)
  agent.attach(env.options, explore=True)
  timestep = env.reset()
  option = env.options[0]
  assert not np.array_equal(option.act(timestep.observation, explore=True),
                            option.base_action(timestep.observation))


def test_the_option_layer_records_the_clipped_action_and_the_residual_its_correction():
  config = _residual_config(100)
  env = factory.make_environment(config, 0, explore=True)
  agent = factory.make_agent(config, env, 0)
  agent.residual.learner.action_noise.stddev = 0.0   # no exploration noise: exact values
  with torch.no_grad():                              # a correction of +scale everywhere
    agent.residual.learner.actor.net[-2].bias.fill_(100.0)
  env.reset()
  env.step(0)
  clipped = 0
  for index, low_level in env.last_transitions:
    base = env.options[index].base_action(low_level.observation)
    assert np.array_equal(low_level.action, np.clip(base + 0.5, -1.0, 1.0).astype(np.float32))
    transition = agent.residual.transition(index, low_level)
    np.testing.assert_allclose(transition.action, low_level.action - base, atol=1e-6)
    assert np.all(transition.action <= 0.5 + 1e-6)
    clipped += int(np.sum(base > 0.5))
    inputs = transition.observation['residual/input']
    assert inputs[-6 - len(env.options) + index] == 1.0   # which option ran
    np.testing.assert_array_equal(inputs[-6:], base)      # and its action
  assert clipped > 0, 'no action reached the bound: the clipping was not exercised'


def test_the_critic_trains_alone_during_warmup_under_interruptible_options(tmp_path):
  config = _residual_config(200)
  config.agent.interrupt_every = 5        # the residual reads the low-level entries only
  config.agent.residual.critic_warmup = 10_000
  loop.run_experiment(config, tmp_path / 'a')
  state = checkpoint.load(tmp_path / 'a' / 'checkpoint.pt')['state']['residual']
  assert state['steps'] == 200 and state['updates'] > 0
  fresh = factory.make_agent(config, factory.make_environment(config, 0), 0).residual.learner
  head = f'net.{len(fresh.actor.net) - 2}.'
  heads = [v for k, v in state['actor'].items() if k.startswith(head)]
  assert len(heads) == 2 and not any(v.any() for v in heads)      # weight and bias
  assert any(not torch.equal(fresh.critic.state_dict()[k], v) for k, v in state['critic'].items())


def test_a_residual_checkpoint_and_a_frozen_one_do_not_mix(residual_run):
  state = checkpoint.load(residual_run / 'checkpoint.pt')['state']
  config = _residual_config(300)
  config.agent.residual.enabled = False
  frozen = factory.make_agent(config, factory.make_environment(config, 0), 0)
  with pytest.raises(ValueError, match='holds a residual learner'):
    frozen.load_state_dict(state)
  del state['residual']
  config.agent.residual.enabled = True
  residual = factory.make_agent(config, factory.make_environment(config, 0), 0)
  with pytest.raises(ValueError, match='has no residual learner'):
    residual.load_state_dict(state)


def test_residual_and_finetuning_together_are_rejected():
  config = _residual_config(300)
  config.agent.finetune.enabled = True
  with pytest.raises(validation.ConfigError, match='expected at most one'):
    experiment_config.validate(config)
