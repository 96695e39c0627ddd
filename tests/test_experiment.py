"""The training loop: outputs, resume after a kill, refusal to overwrite."""

import csv
import json
import os
import signal
import subprocess
import sys
import time
import types

import pytest
import torch

from hier_composer.agents import checkpoint
from hier_composer.agents import networks
from hier_composer.agents.registry import AGENTS
from hier_composer.launch import cli
from hier_composer.launch import factory
from hier_composer.launch import loop
from hier_composer.launch import observers
from hier_composer.launch import run_folder
from hier_composer.launch.configs import experiment as experiment_config
from hier_composer.launch.configs.experiment import ConfigError
from tests.conftest import SMALL
from tests.conftest import tiny_config
from tests.conftest import train_process

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

def _state(workdir):
  return checkpoint.load(os.path.join(workdir, run_folder.CHECKPOINT))['state']


@pytest.fixture(scope='module')
def reference(tmp_path_factory):
  """The uninterrupted run the interrupted ones are compared with."""
  workdir = tmp_path_factory.mktemp('reference') / 'run'
  assert train_process(workdir).wait(timeout=300) == 0
  return workdir


@pytest.mark.parametrize('sig', [signal.SIGKILL, signal.SIGINT])
def test_resume_after_a_kill_matches_the_uninterrupted_run(tmp_path, reference, sig):
  killed = tmp_path / 'killed'
  process = train_process(killed)
  checkpoint_file = killed / run_folder.CHECKPOINT
  deadline = time.time() + 300
  while not checkpoint_file.exists() and time.time() < deadline:
    time.sleep(0.02)
  first_checkpoint = checkpoint.load(checkpoint_file)['progress']['step']
  process.send_signal(sig)
  _, err = process.communicate(timeout=60)
  assert not (killed / run_folder.RESULT).exists(), 'the run finished before the kill'
  killed_at = checkpoint.load(checkpoint_file)['progress']['step']
  assert killed_at < 700
  if sig != signal.SIGKILL:
    # The episode in progress finishes, then a checkpoint: nothing is lost.
    assert process.returncode == 128 + sig
    lines = err.strip().splitlines()
    assert f'stopped by {signal.Signals(sig).name} at env step {killed_at}' in lines[-1]
    assert 'Traceback' not in err
    with open(killed / run_folder.EPISODES_CSV) as f:
      assert int(list(csv.DictReader(f))[-1]['step']) == killed_at
    assert killed_at >= first_checkpoint

  assert train_process(killed, '--resume').wait(timeout=300) == 0
  for name, tensor in _state(reference)['actor'].items():
    torch.testing.assert_close(_state(killed)['actor'][name], tensor, rtol=0, atol=0)
  ref_result = json.loads((reference / run_folder.RESULT).read_text())
  res_result = json.loads((killed / run_folder.RESULT).read_text())
  assert res_result['returns'] == ref_result['returns']
  with open(reference / run_folder.EPISODES_CSV) as a, open(killed / run_folder.EPISODES_CSV) as b:
    ref_rows = [r[:4] for r in csv.reader(a)]
    res_rows = [r[:4] for r in csv.reader(b)]
  assert res_rows == ref_rows  # no duplicated or missing episodes


def test_outputs_and_refusal_to_overwrite(tmp_path):
  workdir = tmp_path / 'run'
  process = train_process(workdir, '--config.total_steps=300')
  out, err = process.communicate(timeout=300)
  assert process.returncode == 0, err
  done = out[out.index('done:'):].splitlines()
  assert len(done) <= 10 and max(len(line) for line in done[:-1]) < 100, out
  assert done[1].split()[:2] == ['return', json.loads((workdir / 'result.json').read_text())[
      'return_mean'].__format__('.1f')], done
  assert done[-1].split()[:3] == ['run', 'folder', str(workdir)], done
  assert sorted(os.listdir(workdir)) == ['checkpoint.pt', 'command.txt', 'config.json', 'episodes.csv',
                                         'eval.csv', 'result.json']
  with open(workdir / 'episodes.csv') as f:
    rows = list(csv.DictReader(f))
  assert [int(r['step']) for r in rows] == [100, 200, 300]
  payload = torch.load(workdir / 'checkpoint.pt', weights_only=True)
  assert payload['agent'] == 'ddpg' and payload['progress']['step'] == 300
  assert payload['env']['observation']['keys'][0] == 'walker/joints_pos'
  again = train_process(workdir, '--config.total_steps=300')
  _, err = again.communicate(timeout=300)
  assert again.returncode != 0 and 'pass --resume' in err
  assert 'Traceback' not in err


def test_resuming_with_another_observation_size_fails_clearly(tmp_path):
  workdir = tmp_path / 'run'
  loop.run_experiment(tiny_config(steps=100), workdir)
  os.remove(workdir / run_folder.RESULT)
  config = tiny_config(steps=100)
  config.agent.observation_keys = ('walker/joints_pos',)
  with pytest.raises(ConfigError, match=r'config.agent.observation_keys \(saved None'):
    loop.run_experiment(config, workdir, resume=True)
  # Without the saved config, the checkpoint's own description still says it.
  os.remove(workdir / run_folder.CONFIG)
  with pytest.raises(checkpoint.CheckpointError, match='observation spec differs: saved 17 numbers'):
    loop.run_experiment(config, workdir, resume=True)


# Through the command line: config_flags' parsing and our one-line errors.
BAD_OVERRIDES = [
    ('--config.agent.actor_lrr=1', 'unknown config key --config.agent.actor_lrr'),
    ('--config.total_steps=abc', 'config.total_steps'),
    ('--config.task.layout=train', 'unknown config key --config.task.layout'),
    ('--config.agent.hidden_sizes=(64,abc)', 'config.agent.hidden_sizes='),
]


@pytest.mark.parametrize('override,message', BAD_OVERRIDES)
def test_bad_overrides_exit_with_one_line_and_write_nothing(tmp_path, override, message):
  workdir = tmp_path / 'never'
  # Only the bad override: config_flags concatenates a tuple given twice.
  process = subprocess.Popen([sys.executable, os.path.join(ROOT, 'launch', 'train.py'),
                              '--task=run', '--agent=ddpg', f'--workdir={workdir}', override],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
  _, err = process.communicate(timeout=120)
  assert process.returncode != 0
  lines = [l for l in err.strip().splitlines() if 'Deprecat' not in l and l.strip()]
  assert message in lines[0] and 'Traceback' not in err, err
  if 'abc' not in override or 'hidden_sizes' in override:  # absl's own parse errors add a hint line
    assert len(lines) == 1 and lines[0].startswith('error: '), err
  assert not workdir.exists()


@pytest.mark.parametrize('agent,key,value,message', [
    ('ddpg', 'agent.tau', 2.0, 'config.agent.tau=2.0: expected a number in [0, 1]'),
    ('ddpg', 'agent.exploration', 'boltzmann',
     "config.agent.exploration='boltzmann': expected one of ['param', 'gaussian', 'ou']"),
    ('ddpg', 'agent.hidden_sizes', (0,), 'config.agent.hidden_sizes=(0,): expected'),
    ('ddpg', 'agent.hidden_sizes', (64, -3), 'config.agent.hidden_sizes=(64, -3): expected a '
     'non-empty tuple of integers >= 1'),
    ('ddpg', 'agent.critic_lr', float('inf'), 'config.agent.critic_lr=inf: expected a finite'),
    ('ddpg', 'agent.hidden_sizes', (), 'config.agent.hidden_sizes=(): expected'),
    ('ddpg', 'agent.updates_per_step', 0, 'config.agent.updates_per_step=0: expected an integer >= 1'),
    ('ddpg', 'eval_episodes', 0, 'config.eval_episodes=0: expected an integer >= 1'),
    ('ddpg', 'torch_threads', 0, 'config.torch_threads=0: expected an integer >= 1'),
    ('ddpg', 'agent.critic_lr', float('nan'), 'config.agent.critic_lr=nan: expected a finite'),
    ('ddpg', 'agent.replay_capacity', 16,
     'config.agent.replay_capacity=16: expected >= config.agent.batch_size (256)'),
    ('ddpg', 'task.reward_weights.control', float('nan'), 'config.task.reward_weights.control=nan'),
    ('ddpg', 'task.reset_noise_scale', -1.0, 'config.task.reset_noise_scale=-1.0'),
    ('dqn_meta', 'agent.finetune.batch_size', 0, 'config.agent.finetune.batch_size=0'),
    ('dqn_meta', 'agent.steps_per_option', 0, 'config.agent.steps_per_option=0'),
    ('dqn_meta', 'agent.residual.scale', 0.0,
     'config.agent.residual.scale=0.0: expected a number in (0, 1]'),
    ('dqn_meta', 'agent.residual.critic_warmup', -1,
     'config.agent.residual.critic_warmup=-1: expected an integer >= 0'),
    ('dqn_meta', 'agent.residual.learner.replay_capacity', 16,
     'config.agent.residual.learner.replay_capacity=16: expected >= '
     'config.agent.residual.learner.batch_size (256)'),
    ('dqn_meta', 'agent.interrupt_every', 10,
     'config.agent.interrupt_every=10: expected 0 (off) or 1..9'),
    ('a2c', 'agent.log_std_bounds', (1.0, -5.0), 'config.agent.log_std_bounds=(1.0, -5.0)'),
])
def test_validation_names_every_bad_value(tmp_path, agent, key, value, message):
  config = experiment_config.get_config('obstacles', agent)
  *parents, leaf = key.split('.')
  node = config
  for parent in parents:
    node = node[parent]
  node[leaf] = value
  with pytest.raises(ConfigError) as raised:
    loop.run_experiment(config, tmp_path / 'never')
  assert message in str(raised.value) and '\n' not in str(raised.value)
  assert not (tmp_path / 'never').exists()


@pytest.mark.parametrize('override,message', [
    ('--config.agent.finetune.actor_lr=-1', 'config.agent.finetune.actor_lr=-1'),
    ('--config.agent.residual.learner.random_steps=100',
     'unknown config key --config.agent.residual.learner.random_steps'),
])
def test_bad_nested_meta_overrides_exit_with_one_line(tmp_path, override, message):
  workdir = tmp_path / 'never'
  result = subprocess.run([sys.executable, os.path.join(ROOT, 'launch', 'train.py'),
                           '--task=obstacles', '--agent=dqn_meta', f'--workdir={workdir}',
                           override], capture_output=True, text=True, timeout=120)
  assert result.returncode != 0
  lines = [l for l in result.stderr.strip().splitlines() if l.strip()]
  assert len(lines) == 1 and message in lines[0], result.stderr
  assert not workdir.exists()


def test_every_config_key_has_a_rule_and_the_defaults_pass():
  for agent in experiment_config.agent_names():
    config = experiment_config.get_config('obstacles', agent)
    experiment_config.validate(config)
    rules = AGENTS[agent].config.RULES

    def walk(node, rule, where):
      assert set(node) == set(rule), (where, sorted(set(node) ^ set(rule)))
      for key, value in node.items():
        if hasattr(value, 'keys'):
          walk(value, rule[key], f'{where}.{key}')
    walk(config.agent, rules, agent)
    assert set(config) == set(experiment_config.RULES) | {'task', 'agent'}


def test_sigterm_and_sigint_both_ask_the_loop_to_stop():
  # The kill test above sends SIGINT through a real run; SIGTERM takes the
  # same handler.
  for sig in (signal.SIGTERM, signal.SIGINT):
    run = types.SimpleNamespace(stop_signal=None)
    observer = observers.StopOnSignals()
    observer.on_start(run)
    try:
      os.kill(os.getpid(), sig)
      time.sleep(0.01)
    finally:
      observer.close()
    assert run.stop_signal == sig
    assert signal.getsignal(sig) is not observer   # the previous handler is back


def test_only_bad_input_is_one_line_other_errors_keep_their_traceback():
  with pytest.raises(SystemExit, match='error: config.x=1: expected'):
    with cli.one_line_errors():
      raise ConfigError('config.x=1: expected something')
  with pytest.raises(ValueError, match='a bug'):   # not turned into one line
    with cli.one_line_errors():
      raise ValueError('a bug deep in training')


def test_config_validation_names_the_key():
  config = experiment_config.get_config('run', 'ddpg')
  config.eval_every = 0
  with pytest.raises(ConfigError, match='config.eval_every=0'):
    experiment_config.validate(config)


def test_warm_start_begins_from_the_checkpoints_networks_on_another_task(tmp_path, tiny_ddpg_run):
  source = checkpoint.load(os.path.join(tiny_ddpg_run, run_folder.CHECKPOINT))
  config = tiny_config(task='obstacles', steps=100)
  config.agent.update(warm_start=os.fspath(tiny_ddpg_run / run_folder.CHECKPOINT),
                      random_steps=100, learning_starts=1000)  # no update in this run
  with pytest.raises(checkpoint.CheckpointError, match='set config.agent.observation_keys'):
    loop.run_experiment(config, tmp_path / 'all_keys')
  config.agent.observation_keys = tuple(source['env']['observation']['keys'])
  loop.run_experiment(config, tmp_path / 'transfer')
  state = _state(tmp_path / 'transfer')
  for name in ('actor', 'critic', 'actor_target', 'critic_target'):
    for key, tensor in source['state'][name].items():
      assert torch.equal(state[name][key], tensor), (name, key)
  assert state['updates'] == 0 and state['steps'] == 100
  # A resume continues from the run's own checkpoint, not from the warm start.
  payload = checkpoint.load(tmp_path / 'transfer' / run_folder.CHECKPOINT)
  payload['state']['actor']['net.0.bias'] += 1.0
  checkpoint.save(tmp_path / 'transfer' / run_folder.CHECKPOINT, payload)
  config.total_steps = 200
  loop.run_experiment(config, tmp_path / 'transfer', resume=True)
  assert torch.equal(_state(tmp_path / 'transfer')['actor']['net.0.bias'],
                     source['state']['actor']['net.0.bias'] + 1.0)
  config.agent.hidden_sizes = (16, 16)
  with pytest.raises(checkpoint.CheckpointError, match='its actor does not fit this agent'):
    loop.run_experiment(config, tmp_path / 'other_sizes')
  config.agent.warm_start = 'runs/nowhere.pt'
  with pytest.raises(ConfigError, match='config.agent.warm_start=runs/nowhere.pt: no such'):
    loop.run_experiment(config, tmp_path / 'missing')
  assert not (tmp_path / 'missing').exists()


def test_warm_start_with_new_entries_starts_from_the_checkpoints_functions(tmp_path,
                                                                          tiny_ddpg_run):
  """The agent reads every entry of `obstacles`, the checkpoint only `run`'s:
  the new entries' first-layer weights start at zero, so actor and critics
  compute exactly the checkpoint's functions of the entries it read."""
  source = checkpoint.load(os.path.join(tiny_ddpg_run, run_folder.CHECKPOINT))
  config = tiny_config(task='obstacles', steps=100)
  config.agent.update(warm_start=os.fspath(tiny_ddpg_run / run_folder.CHECKPOINT),
                      warm_start_new_entries=True, random_steps=100, learning_starts=1000)
  loop.run_experiment(config, tmp_path / 'widened')
  saved = checkpoint.load(tmp_path / 'widened' / run_folder.CHECKPOINT)
  keys = saved['env']['observation']['keys']
  old_keys = source['env']['observation']['keys']
  assert set(old_keys) < set(keys)
  sizes = {k: int(torch.tensor(s).prod()) for k, s in saved['env']['observation']['shapes'].items()}
  generator = torch.Generator().manual_seed(0)
  observation = {k: torch.randn(8, sizes[k], generator=generator) for k in keys}
  new_obs = torch.cat([observation[k] for k in keys], dim=1)
  old_obs = torch.cat([observation[k] for k in old_keys], dim=1)
  action = torch.rand(8, 6, generator=generator) * 2 - 1
  hidden, norm = tuple(config.agent.hidden_sizes), config.agent.layer_norm
  def network(name, weights, obs_size):
    if 'critic' in name:
      module = networks.Critic(obs_size, 6, hidden, norm)
    else:
      module = networks.Actor(obs_size, 6, hidden, norm, -torch.ones(6), torch.ones(6))
    module.load_state_dict(weights)
    return module
  for name in ('actor', 'actor_target', 'critic', 'critic_target'):
    new = network(name, saved['state'][name], new_obs.shape[1])
    old = network(name, source['state'][name], old_obs.shape[1])
    inputs = ((new_obs, action), (old_obs, action)) if 'critic' in name else ((new_obs,), (old_obs,))
    with torch.no_grad():
      assert torch.allclose(new(*inputs[0]), old(*inputs[1]), atol=1e-6), name
    columns = [i for i, k in enumerate(k for k in keys for _ in range(sizes[k]))
               if k not in old_keys]
    assert columns and not saved['state'][name]['net.0.weight'][:, columns].any(), name
  # Without the switch the same config is refused, naming both ways out.
  config.agent.warm_start_new_entries = False
  with pytest.raises(checkpoint.CheckpointError, match='warm_start_new_entries=True'):
    loop.run_experiment(config, tmp_path / 'refused')
  assert not (tmp_path / 'refused').exists()  # refused: no empty run folder left
  (tmp_path / 'given').mkdir()
  with pytest.raises(checkpoint.CheckpointError):
    loop.run_experiment(config, tmp_path / 'given')
  assert (tmp_path / 'given').is_dir()  # a folder the user made stays
  # A checkpoint entry the agent does not read is refused, in one line.
  config.agent.update(warm_start_new_entries=True, observation_keys=('obstacle_distance',))
  with pytest.raises(checkpoint.CheckpointError, match="reads observation entry '"):
    loop.run_experiment(config, tmp_path / 'missing_entry')


@pytest.mark.parametrize('script,args,expected', [
    ('train.py', ['--task=obstacles', '--agent=dqn_meta'],
     ['  [config.agent.finetune]', '    --config.agent.finetune.enabled=False',
      '    --config.task.layout=train', '    --config.total_steps=200000']),
    ('evaluate.py', ['--task=gaps'], ['  [config.task]', '    --config.task.reward=dense']),
])
def test_help_lists_every_config_key_flat_by_section(script, args, expected):
  done = subprocess.run([sys.executable, os.path.join(ROOT, 'launch', script), *args, '--help'],
                        capture_output=True, text=True, timeout=120)
  assert done.returncode == 0, done.stderr[-1000:]
  lines = done.stdout.splitlines()
  for line in expected:
    assert line in lines, line
  assert 'ConfigDict instance' not in done.stdout and '!!python' not in done.stdout
