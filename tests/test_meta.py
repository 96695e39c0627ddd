"""The meta-controller on the shipped primitives: out of the box, and learning."""

import csv
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import torch

import hier_composer
from hier_composer.agents import checkpoint
from hier_composer.agents import meta_config as dqn_meta
from hier_composer.agents import options
from hier_composer.agents.core import Transition
from hier_composer.agents.dqn import DQN
from hier_composer.agents.options import Option
from hier_composer.agents.options import OptionEnvironment
from hier_composer.launch import factory
from hier_composer.launch import loop
from hier_composer.launch import rollouts
from hier_composer.launch import run_folder
from hier_composer.launch.configs import experiment as experiment_config
from tests.conftest import tiny_config
from tests import toy_envs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHIPPED = [os.path.join(ROOT, p) for p in dqn_meta.get_config().option_paths]
# The report's flat-ground primitives: the tests below that run on flat
# ground or name options use them.
REPORT = [os.path.join(ROOT, p) for p in dqn_meta.REPORT_LIBRARY]


class _Always:

  def __init__(self, action):
    self.action = action

  def select_action(self, observation, explore):
    return self.action


def test_the_default_config_lists_the_shipped_primitives():
  assert SHIPPED[0].endswith(os.path.join('checkpoints', 'rough', 'run_rough_600k.pt'))
  for path in SHIPPED + REPORT:
    assert os.path.exists(path), f'{path} is not shipped'
    assert os.path.exists(os.path.splitext(path)[0] + '.json'), 'its card is missing'


@pytest.mark.parametrize('extra', [[], ['--config.agent.interrupt_every=5']])
def test_train_dqn_meta_works_with_no_flags_but_size(tmp_path, extra):
  workdir = tmp_path / 'meta'
  result = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'launch', 'train.py'), '--task=obstacles',
       '--agent=dqn_meta', f'--workdir={workdir}', '--config.total_steps=1200',
       '--config.eval_every=1200', '--config.eval_episodes=1',
       '--config.task.time_limit=10.0', '--config.agent.learning_starts=50', *extra],
      capture_output=True, text=True, timeout=300, cwd=tmp_path)  # not the repo root
  assert result.returncode == 0, result.stderr
  assert (workdir / 'result.json').exists() and (workdir / 'checkpoint.pt').exists()


def test_dqn_learns_to_pick_the_running_option_on_flat_ground():
  def meta_env(seed):
    env = hier_composer.load('run', random_state=seed, time_limit=10.0)  # 20 meta steps
    library = [Option(os.path.basename(p), p, env.observation_spec(), env.action_spec())
               for p in REPORT[:2]]                                       # run, jump_high
    return OptionEnvironment(env, library, steps_per_option=10)

  config = experiment_config.get_config('run', 'dqn_meta').agent
  config.update(hidden_sizes=(64, 64), learning_starts=200, epsilon_decay_steps=800,
                target_update_every=100, batch_size=64)
  env = meta_env(0)
  agent = DQN(env.observation_spec(), env.action_spec(), config, seed=0)
  toy_envs.train(env, agent, 1_500)
  learned = np.mean(rollouts.evaluate(meta_env(1), agent, 3)['returns'])
  always_run = np.mean(rollouts.evaluate(meta_env(1), _Always(0), 3)['returns'])
  always_jump = np.mean(rollouts.evaluate(meta_env(1), _Always(1), 3)['returns'])
  assert always_run > always_jump + 100
  assert learned >= 0.9 * always_run, (learned, always_run, always_jump)


def _finetune_config(steps):
  config = experiment_config.get_config('obstacles', 'dqn_meta')
  config.task.time_limit = 5.0                     # 100 env steps: 10 meta steps
  config.update(total_steps=steps, eval_every=steps, checkpoint_every=300,
                eval_episodes=1, log_every=steps)
  config.agent.update(learning_starts=20, batch_size=16, hidden_sizes=(32, 32),
                      option_paths=dqn_meta.REPORT_LIBRARY)
  config.agent.finetune.update(enabled=True, learning_starts=64, batch_size=32,
                               critic_warmup=40, replay_capacity=2_000)
  return config


def test_finetuning_trains_the_options_and_the_checkpoint_carries_them(tmp_path):
  config = _finetune_config(600)
  loop.run_experiment(config, tmp_path / 'a')
  path = tmp_path / 'a' / 'checkpoint.pt'
  saved = checkpoint.load(path)['state']['options']
  assert sorted(saved) == ['jump_far', 'jump_high', 'run']
  # Every low-level step of training went to the option that ran it.
  assert sum(s['steps'] for s in saved.values()) == 600
  agent, env, _ = rollouts.load_agent(path)
  trained = 0
  for option in env.options:
    learner = agent.learners[option.name]
    assert option.actor is learner.actor      # acts with the learner's weights
    shipped = checkpoint.load(option.path)['state']
    state = saved[option.name]
    for key, value in state['actor'].items():
      assert torch.equal(option.actor.state_dict()[key], value)
    if state['updates'] > config.agent.finetune.critic_warmup:
      trained += 1
      assert any(not torch.equal(shipped['actor'][k], v) for k, v in state['actor'].items())
      assert any(not torch.equal(shipped['critic'][k], v) for k, v in state['critic'].items())
  assert trained >= 1


def test_finetuning_updates_per_step_multiplies_each_learners_updates(tmp_path):
  config = _finetune_config(300)
  config.agent.finetune.updates_per_step = 2
  loop.run_experiment(config, tmp_path / 'a')
  saved = checkpoint.load(tmp_path / 'a' / 'checkpoint.pt')['state']['options']
  # A learner updates after each of its env steps from its learning_starts-th on.
  first = config.agent.finetune.learning_starts
  assert any(state['steps'] >= first for state in saved.values())
  for name, state in saved.items():
    assert state['updates'] == 2 * max(0, state['steps'] - first + 1), name


@pytest.mark.parametrize('learner', ['finetune', 'residual'])
def test_a_run_that_learns_low_level_resumed_after_a_kill_matches_the_uninterrupted_run(
    tmp_path, learner):
  """Fine-tuned options, or the residual learner: every learner's state
  survives a kill."""
  prefix = '--config.agent.' + ('finetune.' if learner == 'finetune' else 'residual.learner.')
  flags = ['--task=obstacles', '--agent=dqn_meta', '--config.task.time_limit=5.0',
           '--config.total_steps=400', '--config.checkpoint_every=200',
           '--config.eval_every=400', '--config.eval_episodes=1',
           '--config.agent.learning_starts=20', '--config.agent.batch_size=16',
           '--config.agent.hidden_sizes=(32, 32)', f'--config.agent.{learner}.enabled=True',
           f'{prefix}learning_starts=64', f'{prefix}batch_size=32',
           f'--config.agent.{learner}.critic_warmup=40', f'{prefix}replay_capacity=2000']
  if learner == 'residual':
    flags.append(f'{prefix}hidden_sizes=(32, 32)')

  def train(workdir, *extra):
    return subprocess.Popen([sys.executable, os.path.join(ROOT, 'launch', 'train.py'),
                             *flags, f'--workdir={workdir}', *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

  reference, killed = tmp_path / 'reference', tmp_path / 'killed'
  assert train(reference).wait(timeout=300) == 0
  process = train(killed)
  deadline = time.time() + 300
  while not (killed / run_folder.CHECKPOINT).exists() and time.time() < deadline:
    time.sleep(0.02)
  process.send_signal(signal.SIGKILL)
  process.wait(timeout=60)
  assert not (killed / run_folder.RESULT).exists(), 'the run finished before the kill'
  assert train(killed, '--resume').wait(timeout=300) == 0
  whole = checkpoint.load(reference / run_folder.CHECKPOINT)['state']
  split = checkpoint.load(killed / run_folder.CHECKPOINT)['state']
  for key, value in whole['q'].items():
    assert torch.equal(split['q'][key], value), key
  learners = (whole['options'].items() if learner == 'finetune'
              else [('residual', whole['residual'])])
  for name, state in learners:
    resumed = split['options'][name] if learner == 'finetune' else split['residual']
    assert state['steps'] == resumed['steps'] and state['updates'] == resumed['updates']
    for part in ('actor', 'critic') + (('critic2',) if 'critic2' in state else ()):
      for key, value in state[part].items():
        assert torch.equal(resumed[part][key], value), (name, part, key)


def test_the_option_layer_only_simulates_and_the_agent_learns():
  config = _finetune_config(100)
  env = factory.make_environment(config, 0, explore=True)
  eval_env = factory.make_environment(config, 1)
  agent = factory.make_agent(config, env, 0, also_acting_in=(eval_env,))
  # Built on its own, the evaluation environment acts with the same weights.
  assert all(a is not b for a, b in zip(eval_env.options, env.options))
  for option in eval_env.options:
    assert option.actor is agent.learners[option.name].actor
  eval_env.reset()
  first = [eval_env.step(0).reward for _ in range(3)]
  twin = factory.make_environment(config, 1)
  agent.attach(twin.options)
  twin.reset()
  assert [twin.step(0).reward for _ in range(3)] == first     # deterministic
  timestep = env.reset()
  next_timestep = env.step(0)
  # A meta step ran 10 env steps and trained nothing ...
  assert len(env.last_transitions) == 10
  assert all(index == 0 for index, _ in env.last_transitions)
  assert all(learner.steps == 0 for learner in agent.learners.values())
  # ... until the agent observes them and updates.
  agent.observe(Transition(timestep.observation, 0, next_timestep.reward,
                           next_timestep.discount, next_timestep.observation, False,
                           env.last_transitions))
  agent.update()
  assert agent.learners['run'].steps == 10
  assert agent.learners['jump_high'].steps == 0


def test_a_finetuned_checkpoint_does_not_load_into_frozen_options(tmp_path):
  loop.run_experiment(_finetune_config(300), tmp_path / 'a')
  config = _finetune_config(300)
  config.agent.finetune.enabled = False
  env = factory.make_environment(config, 0)
  agent = factory.make_agent(config, env, 0)
  state = checkpoint.load(tmp_path / 'a' / 'checkpoint.pt')['state']
  with pytest.raises(ValueError, match='fine-tuned options'):
    agent.load_state_dict(state)


def test_steps_are_env_steps_when_k_does_not_divide_n(tmp_path):
  config = tiny_config('obstacles', 'dqn_meta', steps=200)
  config.agent.update(learning_starts=10, batch_size=8, hidden_sizes=(16, 16),
                      interrupt_every=3)
  summary = loop.run_experiment(config, tmp_path / 'k3')
  with open(tmp_path / 'k3' / run_folder.EPISODES_CSV) as f:
    rows = list(csv.DictReader(f))
  # Two episodes of 100 env steps (5 s at 0.05 s), whatever the meta steps.
  assert [int(r['step']) for r in rows] == [100, 200]
  assert [int(r['length']) for r in rows] == [100, 100]
  meta_steps = [int(r['meta_steps']) for r in rows]
  assert all(34 <= m <= 100 for m in meta_steps)    # 3, 3, 3, 1 ... env steps each
  assert summary['steps'] == 200 and summary['meta_steps'] == sum(meta_steps)
  with open(tmp_path / 'k3' / run_folder.EVAL_CSV) as f:
    assert [int(r['step']) for r in csv.DictReader(f)] == [200]


def test_the_uniform_meta_policy_draws_every_option_and_never_moves_the_dqn(tmp_path):
  config = _finetune_config(600)
  config.agent.meta_policy = 'uniform'
  config.agent.option_paths = dqn_meta.ROUGH_600K_LIBRARY
  env = factory.make_environment(config, seed=0, explore=True)
  agent = factory.make_agent(config, env, seed=0)
  before = {k: v.clone() for k, v in agent.q.state_dict().items()}
  counts = np.zeros(3, dtype=int)
  timestep = env.reset()
  for _ in range(300):
    action = agent.select_action(timestep.observation, explore=True)
    counts[action] += 1
    next_timestep = env.step(action)
    agent.observe(options.transition(env, timestep, action, next_timestep)[0])
    agent.update()
    timestep = env.reset() if next_timestep.last() else next_timestep
  # Uniform over 3 options: each drawn about 100 times of 300 (binomial sd ~8).
  assert counts.min() >= 70 and counts.max() <= 130, counts
  for key, value in agent.q.state_dict().items():
    torch.testing.assert_close(value, before[key])            # the DQN never learned
  assert sum(learner.updates for learner in agent.learners.values()) > 0   # the options did
  # Evaluation draws come from their own stream, seeded per evaluation.
  draws = lambda: [int(agent.select_action(timestep.observation, explore=False))
                   for _ in range(20)]
  agent.seed_evaluation(7)
  first = draws()
  agent.seed_evaluation(7)
  assert draws() == first and len(set(first)) == 3


@pytest.mark.parametrize('library', [(dqn_meta.ROUGH_600K_LIBRARY[0],),
                                     (dqn_meta.ROUGH_600K_LIBRARY[0],) * 3])
def test_a_one_option_library_and_repeated_copies_train(tmp_path, library):
  config = _finetune_config(300)
  config.agent.option_paths = library
  summary = loop.run_experiment(config, tmp_path / 'run')
  names = ['run_rough_600k', 'run_rough_600k_2', 'run_rough_600k_3'][:len(library)]
  assert sorted(k[len('usage/'):-len('_mean')] for k in summary
                if k.startswith('usage/') and k.endswith('_mean')) == sorted(names)
  saved = checkpoint.load(tmp_path / 'run' / 'checkpoint.pt')['state']['options']
  assert sorted(saved) == sorted(names)
  assert sum(s['steps'] for s in saved.values()) == 300   # every env step to its copy
