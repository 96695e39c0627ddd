"""Headless evaluation of checkpoints, and the export of shippable ones."""

import json
import re
import os
import subprocess
import sys
import time

import pytest
from PIL import Image

from hier_composer.agents import checkpoint
from hier_composer.launch import rollouts
from hier_composer.launch import loop
from hier_composer.launch import cli
from hier_composer.launch import export
from hier_composer.launch.configs.experiment import ConfigError
from tests.conftest import tiny_config

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_evaluate_cli_writes_json_and_gif_on_another_task(tiny_ddpg_run, tmp_path):
  out, gif = tmp_path / 'eval.json', tmp_path / 'roll.gif'
  result = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'launch', 'evaluate.py'),
       f'--checkpoint={tiny_ddpg_run / "checkpoint.pt"}', '--episodes=2',
       '--task=obstacles', '--layout=shifted', '--config.task.time_limit=10.0',
       f'--json={out}', f'--gif={gif}', '--gif_every=10'],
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
  a = rollouts.evaluate_checkpoint(path, 2, seed=5)
  b = rollouts.evaluate_checkpoint(path, 2, seed=5)
  assert a['returns'] == b['returns']


def test_bad_task_override_is_one_clear_line(tiny_ddpg_run):
  result = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'launch', 'evaluate.py'),
       f'--checkpoint={tiny_ddpg_run / "checkpoint.pt"}', '--layout=train'],
      capture_output=True, text=True, timeout=120)
  assert result.returncode != 0
  assert result.stderr.strip().splitlines()[-1].startswith(
      "error: config.task.layout: task 'run' has no such setting")


def _evaluate_cli(*args, timeout=120):
  return subprocess.run([sys.executable, os.path.join(ROOT, 'launch', 'evaluate.py'), *args],
                        capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize('episodes,json_path,gif,message', [
    (0, None, None, '--episodes=0: expected >= 1'),
    (5, None, '{tmp}/file.txt/roll.gif', 'cannot write into'),
    (5, None, '{tmp}/roll.png', 'expected a .gif file name'),
    (5, '{tmp}', None, 'is a folder'),
    (5, None, '/proc/nodir/x.gif', '--gif=/proc/nodir/x.gif: cannot write into /proc'),
    (5, '/proc/nodir/x.json', None, '--json=/proc/nodir/x.json: cannot write into /proc'),
])
def test_evaluate_checks_its_outputs(tmp_path, episodes, json_path, gif, message):
  (tmp_path / 'file.txt').write_text('not a folder')
  fill = lambda p: p and p.format(tmp=tmp_path)
  with pytest.raises(ConfigError, match=re.escape(message)):
    cli.check_evaluation_outputs(episodes, fill(json_path), fill(gif), 2)


def test_evaluate_cli_fails_before_the_first_episode(tiny_ddpg_run, tmp_path):
  (tmp_path / 'file.txt').write_text('not a folder')
  started = time.time()
  result = _evaluate_cli(f'--checkpoint={tiny_ddpg_run / "checkpoint.pt"}', '--episodes=50',
                         f'--gif={tmp_path}/file.txt/roll.gif')
  assert result.returncode != 0
  lines = result.stderr.strip().splitlines()
  assert lines[-1].startswith('error: --gif=') and 'Traceback' not in result.stderr
  assert time.time() - started < 60   # not after 50 episodes
  assert os.listdir(tmp_path) == ['file.txt']


def test_evaluate_takes_any_task_setting(tiny_ddpg_run, tmp_path):
  out = tmp_path / 'eval.json'
  result = _evaluate_cli(f'--checkpoint={tiny_ddpg_run / "checkpoint.pt"}', '--episodes=1',
                         '--task=obstacles', '--config.task.block_height=(0.6, 0.7)',
                         '--config.task.first_block=(1.0, 1.0)', '--config.task.time_limit=2.0',
                         f'--json={out}')
  assert result.returncode == 0, result.stderr
  summary = json.loads(out.read_text())
  assert summary['task'] == 'obstacles' and summary['returns']
  with pytest.raises(ConfigError, match=r'config.task.spacing=\(-1.0, 2.0\): expected'):
    rollouts.load_config(tiny_ddpg_run / 'checkpoint.pt', 'obstacles', {'spacing': (-1.0, 2.0)})


def test_an_exported_hierarchy_card_counts_its_options_pretraining(tmp_path):
  run = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data', 'run_folders',
                     'dqn_meta_obstacles')
  card = export.export(run, str(tmp_path / 'meta.pt'), episodes=1, seed=0)
  # The default library's cards: run_rough_600k 600k, jump_far_rough 300k, run_td3 260k.
  assert card['pretraining_env_steps'] == 1_160_000
  assert card['env_steps'] == checkpoint.load(str(tmp_path / 'meta.pt'))['progress']['step']


def test_export_drops_the_replay_and_writes_a_card(tiny_ddpg_run, tmp_path):
  out = tmp_path / 'primitive.pt'
  with pytest.raises(ConfigError, match='no_such_setting'):
    export.export(str(tiny_ddpg_run), str(out), episodes=1, seed=0,
                  also_on=('obstacles:no_such_setting=1',))
  assert not os.listdir(tmp_path)  # nothing written when an evaluation fails
  card = export.export(str(tiny_ddpg_run), str(out), episodes=1, seed=0,
                       also_on=('obstacles:shifted', 'obstacles:num_blocks=0'))
  on_course = card['also_evaluated_on']['obstacles:shifted']
  assert (on_course['task'], on_course['layout']) == ('obstacles', 'shifted')
  assert 'blocks_cleared_mean' in on_course and len(on_course['returns']) == 1
  assert card['also_evaluated_on']['obstacles:num_blocks=0']['blocks_cleared_mean'] == 0
  payload = checkpoint.load(out, agent='ddpg')
  assert 'replay' not in payload['state'] and 'actor' in payload['state']
  assert os.path.getsize(out) < os.path.getsize(tiny_ddpg_run / 'checkpoint.pt')
  saved = json.loads((tmp_path / 'primitive.json').read_text())
  assert saved == card
  assert card['env_steps'] == 300 and card['command'].startswith('python launch/train.py')
  assert card['pretraining_env_steps'] == 0  # trained from scratch
  for key in ('return_mean', 'mean_speed_mean', 'upright_fraction_mean',
              'airborne_fraction_mean', 'peak_height_mean'):
    assert key in card['evaluation']


def test_missing_checkpoint_is_named(tmp_path):
  with pytest.raises(checkpoint.CheckpointError, match='nope.pt: no such file'):
    rollouts.evaluate_checkpoint(tmp_path / 'nope.pt', 1, seed=0)


def test_meta_gif_shows_every_env_step_of_the_first_seconds(tmp_path):
  config = tiny_config('obstacles', 'dqn_meta', steps=20)
  config.agent.update(learning_starts=10, batch_size=8, hidden_sizes=(16, 16))
  loop.run_experiment(config, tmp_path / 'meta')
  gif = tmp_path / 'meta.gif'
  rollouts.evaluate_checkpoint(tmp_path / 'meta' / 'checkpoint.pt', 2, seed=0, gif=gif,
                                 gif_every=5, gif_seconds=2.0)
  # 2 s of 0.05 s env steps, every 5th one, plus the reset: 9 frames, though
  # a meta step lasts 10 env steps.
  assert Image.open(gif).n_frames == 9


def _check_profile(summary):
  zones = summary['zones']
  assert list(zones) == list(rollouts.ZONES)
  assert sum(z['share'] for z in zones.values()) == pytest.approx(1.0)
  # The zones' speeds, weighted by their shares, make the overall speed.
  assert sum(z['share'] * z['speed'] for z in zones.values() if z['share']) == pytest.approx(
      summary['speed'])


def test_speed_profile_splits_the_steps_by_zone_and_option():
  path = os.path.join(ROOT, 'checkpoints', 'hierarchy', 'meta_rough_finetune.pt')
  summary = rollouts.speed_profile(path, None, 'train', 1, 0)
  _check_profile(summary)
  # The same episode evaluated: its metrics count the same steps.
  agent, env, _ = rollouts.load_agent(path, None, {'layout': 'train'}, 0)
  metrics = rollouts.evaluate(env, agent, 1)['metrics'][0]
  steps, dt = summary['env_steps'], env.environment.control_timestep()
  zones = summary['zones']
  assert zones['on a feature']['share'] * steps * dt == pytest.approx(metrics['time_on_block'])
  assert zones['within 1 m before']['share'] * steps * dt == pytest.approx(
      metrics['time_before_block'])
  for option in env.options:
    runs = sum(z['share'] * z['options'].get(option.name, {'share': 0})['share']
               for z in zones.values())
    assert runs == pytest.approx(metrics[f'usage/{option.name}']), option.name
  for entry in zones.values():
    assert sum(o['share'] for o in entry['options'].values()) == pytest.approx(1.0)
  # The policy runs forward, so it passes blocks: every zone has steps.
  assert all(entry['share'] > 0 for entry in zones.values())


def test_speed_profile_of_a_flat_policy_and_a_task_without_features(tiny_ddpg_run):
  summary = rollouts.speed_profile(tiny_ddpg_run / 'checkpoint.pt', 'obstacles', 'train', 1, 0)
  _check_profile(summary)
  assert all('options' not in entry for entry in summary['zones'].values())
  with pytest.raises(ConfigError, match="task 'run' has no features ahead"):
    rollouts.speed_profile(tiny_ddpg_run / 'checkpoint.pt', None, 'train', 1, 0)
