"""The training loop: outputs, resume after a kill, refusal to overwrite."""

import csv
import json
import os
import signal
import subprocess
import sys
import time

import pytest
import torch

from agents import checkpoint
from launch import experiment
from launch.configs import experiment as experiment_config

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# A DDPG run small enough for CI: 100-step episodes, tiny networks.
SMALL = ['--task=run', '--agent=ddpg', '--seed=3',
         '--config.task.time_limit=5.0', '--config.total_steps=1500',
         '--config.checkpoint_every=300', '--config.eval_every=500',
         '--config.eval_episodes=1', '--config.log_every=100',
         '--config.agent.hidden_sizes=(32, 32)', '--config.agent.batch_size=32',
         '--config.agent.random_steps=200', '--config.agent.learning_starts=200']


def _train(workdir, *extra):
  return subprocess.Popen([sys.executable, os.path.join(ROOT, 'launch', 'train.py'),
                           *SMALL, f'--workdir={workdir}', *extra],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _state(workdir):
  return checkpoint.load(os.path.join(workdir, experiment.CHECKPOINT))['state']


@pytest.mark.parametrize('sig', [signal.SIGKILL, signal.SIGTERM])
def test_resume_after_a_kill_matches_the_uninterrupted_run(tmp_path, sig):
  reference, killed = tmp_path / 'reference', tmp_path / 'killed'
  assert _train(reference).wait(timeout=300) == 0
  process = _train(killed)
  checkpoint_file = killed / experiment.CHECKPOINT
  deadline = time.time() + 300
  while not checkpoint_file.exists() and time.time() < deadline:
    time.sleep(0.02)
  process.send_signal(sig)
  process.wait(timeout=60)
  assert not (killed / experiment.RESULT).exists(), 'the run finished before the kill'
  killed_at = checkpoint.load(checkpoint_file)['progress']['step']
  assert killed_at < 1500

  assert _train(killed, '--resume').wait(timeout=300) == 0
  for name, tensor in _state(reference)['actor'].items():
    torch.testing.assert_close(_state(killed)['actor'][name], tensor, rtol=0, atol=0)
  ref_result = json.loads((reference / experiment.RESULT).read_text())
  res_result = json.loads((killed / experiment.RESULT).read_text())
  assert res_result['returns'] == ref_result['returns']
  with open(reference / experiment.EPISODES_CSV) as a, open(killed / experiment.EPISODES_CSV) as b:
    ref_rows = [r[:4] for r in csv.reader(a)]
    res_rows = [r[:4] for r in csv.reader(b)]
  assert res_rows == ref_rows  # no duplicated or missing episodes


def test_outputs_and_refusal_to_overwrite(tmp_path):
  workdir = tmp_path / 'run'
  process = _train(workdir, '--config.total_steps=300')
  _, err = process.communicate(timeout=300)
  assert process.returncode == 0, err
  assert sorted(os.listdir(workdir)) == ['checkpoint.pt', 'command.txt', 'config.json', 'episodes.csv',
                                         'eval.csv', 'result.json']
  with open(workdir / 'episodes.csv') as f:
    rows = list(csv.DictReader(f))
  assert [int(r['step']) for r in rows] == [100, 200, 300]
  payload = torch.load(workdir / 'checkpoint.pt', weights_only=True)
  assert payload['agent'] == 'ddpg' and payload['progress']['step'] == 300
  assert payload['env']['observation']['keys'][0] == 'walker/joints_pos'
  again = _train(workdir, '--config.total_steps=300')
  _, err = again.communicate(timeout=300)
  assert again.returncode != 0 and 'pass --resume' in err


def test_resuming_with_another_observation_size_fails_clearly(tmp_path):
  workdir = tmp_path / 'run'
  assert _train(workdir, '--config.total_steps=300').wait(timeout=300) == 0
  os.remove(workdir / experiment.RESULT)
  process = _train(workdir, '--resume', '--config.agent.observation_keys=("walker/joints_pos",)')
  _, err = process.communicate(timeout=300)
  assert process.returncode != 0
  assert 'observation spec differs: saved 17 numbers' in err.strip().splitlines()[-1]


@pytest.mark.parametrize('override,message', [
    ('--config.agent.actor_lrr=1', 'unknown config key --config.agent.actor_lrr'),
    ('--config.total_steps=abc', 'config.total_steps'),
    ('--config.agent.tau=2.0', 'config.agent.tau=2.0: expected in [0, 1]'),
    ('--config.task.layout=train', 'unknown config key --config.task.layout'),
    ('--config.agent.exploration=boltzmann', "exploration='boltzmann'"),
])
def test_bad_overrides_exit_with_one_line_and_write_nothing(tmp_path, override, message):
  workdir = tmp_path / 'never'
  process = _train(workdir, override)
  _, err = process.communicate(timeout=120)
  assert process.returncode != 0
  lines = [l for l in err.strip().splitlines() if 'Deprecat' not in l and l.strip()]
  assert message in lines[0] or message in lines[-1], err
  assert not workdir.exists()


def test_config_validation_names_the_key():
  config = experiment_config.get_config('run', 'ddpg')
  config.eval_every = 0
  with pytest.raises(ValueError, match='config.eval_every=0'):
    experiment.validate(config)
