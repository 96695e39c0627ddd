"""The residual learner over the options: it starts as the options, learns a
correction, and the meta-controller trains, checkpoints and restores it."""

import numpy as np
import pytest
import torch

from agents import checkpoint
from agents.core import Transition
from agents.observations import ObservationFlattener
from agents.residual import Residual
from launch import export
from launch import factory
from launch import loop
from launch import rollouts
from launch.configs import dqn_meta
from launch.configs import experiment as experiment_config
from hier_composer import validation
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
  observation = env.reset().observation
  # Before learning, the hierarchy acts exactly as its option, exploring or not.
  assert residual.act(observation, 0, option.action, explore=False) == pytest.approx(0.5)
  before = _corrected_return(toy_envs.PointTarget(seed=1), residual, option)
  learner = residual.learner
  timestep = env.reset()
  for _ in range(2_500):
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


def test_the_transition_holds_the_correction_as_applied():
  env = toy_envs.PointTarget(seed=0)
  option = _Constant([0.8])
  residual = _residual(env, option)
  observation = env.reset().observation
  # 0.8 + 0.5 was clipped to the bound 1.0: the correction applied was 0.2.
  low_level = Transition(observation, np.array([1.0], np.float32), -1.0, 1.0, observation, False)
  transition = residual.transition(0, low_level)
  assert transition.action == pytest.approx([0.2])
  assert transition.observation['residual/input'][-1] == pytest.approx(0.8)
  assert transition.observation['residual/input'][-2] == 1.0        # option 0 of 1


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


def test_the_residual_reads_low_level_observations_under_interruptible_options(tmp_path):
  config = _residual_config(200)
  config.agent.interrupt_every = 5
  loop.run_experiment(config, tmp_path / 'a')
  assert checkpoint.load(tmp_path / 'a' / 'checkpoint.pt')['state']['residual']['steps'] == 200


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
