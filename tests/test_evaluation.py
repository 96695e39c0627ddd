"""Headless evaluation of checkpoints, and the export of shippable ones."""

import json
import os
import subprocess
import sys

import pytest
from PIL import Image

from agents import checkpoint
from launch import evaluation
from launch import experiment
from launch import export
from tests.conftest import tiny_config

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_evaluate_cli_writes_json_and_gif_on_another_task(tiny_ddpg_run, tmp_path):
  out, gif = tmp_path / 'eval.json', tmp_path / 'roll.gif'
  result = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'launch', 'evaluate.py'),
       f'--checkpoint={tiny_ddpg_run / "checkpoint.pt"}', '--episodes=2',
       '--task=obstacles', '--layout=shifted', f'--json={out}', f'--gif={gif}',
       '--gif_every=10'],
      capture_output=True, text=True, timeout=300)
  # A flat-ground policy on the course: it reads only the 17 numbers it was
  # trained on, not the obstacle entries the course adds.
  assert result.returncode == 0, result.stderr
  summary = json.loads(out.read_text())
  assert summary['episodes'] == 2 and len(summary['returns']) == 2
  assert summary['layout'] == 'shifted' and 'blocks_cleared_mean' in summary
  assert Image.open(gif).n_frames >= 10
  assert 'return_mean' in result.stdout


def test_evaluation_is_deterministic(tiny_ddpg_run):
  path = tiny_ddpg_run / 'checkpoint.pt'
  a = evaluation.evaluate_checkpoint(path, 2, seed=5)
  b = evaluation.evaluate_checkpoint(path, 2, seed=5)
  assert a['returns'] == b['returns']


def test_bad_task_override_is_one_clear_line(tiny_ddpg_run):
  result = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'launch', 'evaluate.py'),
       f'--checkpoint={tiny_ddpg_run / "checkpoint.pt"}', '--layout=train'],
      capture_output=True, text=True, timeout=120)
  assert result.returncode != 0
  assert "task 'run' has no setting 'layout'" in result.stderr.strip().splitlines()[-1]


def test_export_drops_the_replay_and_writes_a_card(tiny_ddpg_run, tmp_path):
  out = tmp_path / 'primitive.pt'
  card = export.export(str(tiny_ddpg_run), str(out), episodes=1, seed=0)
  payload = checkpoint.load(out, agent='ddpg')
  assert 'replay' not in payload['state'] and 'actor' in payload['state']
  assert os.path.getsize(out) < os.path.getsize(tiny_ddpg_run / 'checkpoint.pt')
  saved = json.loads((tmp_path / 'primitive.json').read_text())
  assert saved == card
  assert card['env_steps'] == 300 and card['command'].startswith('python launch/train.py')
  for key in ('return_mean', 'mean_speed_mean', 'upright_fraction_mean',
              'airborne_fraction_mean', 'peak_height_mean'):
    assert key in card['evaluation']


def test_missing_checkpoint_is_named(tmp_path):
  with pytest.raises(checkpoint.CheckpointError, match='nope.pt: no such file'):
    evaluation.evaluate_checkpoint(tmp_path / 'nope.pt', 1, seed=0)


def test_meta_gif_shows_every_env_step_of_the_first_seconds(tmp_path):
  config = tiny_config('obstacles', 'dqn_meta', steps=20)
  config.agent.update(learning_starts=10, batch_size=8, hidden_sizes=(16, 16))
  experiment.run_experiment(config, tmp_path / 'meta')
  gif = tmp_path / 'meta.gif'
  evaluation.evaluate_checkpoint(tmp_path / 'meta' / 'checkpoint.pt', 2, seed=0, gif=gif,
                                 gif_every=5, gif_seconds=2.0)
  # 2 s of 0.05 s env steps, every 5th one, plus the reset: 9 frames, though
  # a meta step lasts 10 env steps.
  assert Image.open(gif).n_frames == 9
