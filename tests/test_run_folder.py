"""The run folder: lock, files of a killed run, resume only with the same
config, leftover temporary files, the record of commands."""

import csv
import json
import os
import time

import pytest
import torch

from hier_composer.agents import checkpoint
from hier_composer.launch import loop
from hier_composer.launch import run_folder
from hier_composer.launch.configs.experiment import ConfigError
from hier_composer.launch.run_folder import RunFolderError
from tests.conftest import tiny_config
from tests.conftest import train_process


def _config(total_steps):
  """tiny_config with evaluations, checkpoints and logs every 100 steps and
  a run length of its own."""
  config = tiny_config(steps=100)
  config.total_steps = total_steps
  return config


def _steps(path):
  with open(path) as f:
    return [int(r['step']) for r in csv.DictReader(f)]


def test_a_second_run_on_a_held_workdir_exits_at_once_naming_the_holder(tmp_path):
  workdir = tmp_path / 'run'
  first = train_process(workdir, '--config.total_steps=100000')
  deadline = time.time() + 120
  lock = workdir / run_folder.LOCK
  while not (lock.exists() and lock.read_text().strip()) and time.time() < deadline:
    time.sleep(0.05)
  try:
    second = train_process(workdir, '--resume', '--config.total_steps=100000')
    _, err = second.communicate(timeout=120)
    assert second.returncode != 0
    assert f'is in use by process {first.pid}' in err.strip().splitlines()[-1], err
  finally:
    first.kill()
    first.wait()


def test_files_of_a_run_killed_before_its_first_checkpoint_are_not_appended_to(tmp_path):
  workdir = tmp_path / 'run'
  workdir.mkdir()
  # What a run killed after two episodes, before any checkpoint, leaves.
  (workdir / run_folder.EPISODES_CSV).write_text(
      'step,episode,return,length,steps_per_second,wall_time\r\n100,1,1.0,100,1,1\r\n'
      '200,2,1.0,100,1,2\r\n')
  with pytest.raises(RunFolderError, match=r'already holds a run \(episodes.csv\)'):
    loop.run_experiment(tiny_config(), workdir)
  loop.run_experiment(tiny_config(), workdir, resume=True)   # starts afresh
  assert _steps(workdir / run_folder.EPISODES_CSV) == [100, 200, 300]


def test_resume_cuts_the_csvs_back_to_the_checkpoint(tmp_path):
  workdir = tmp_path / 'run'
  config = tiny_config(steps=300)
  config.checkpoint_every = 100
  loop.run_experiment(config, workdir)
  # As if killed after step 300's rows were written, before its checkpoint:
  # the checkpoint is step 200's.
  payload = checkpoint.load(workdir / run_folder.CHECKPOINT)
  os.remove(workdir / run_folder.RESULT)
  payload['progress']['step'] = 200
  checkpoint.save(workdir / run_folder.CHECKPOINT, payload)
  run_folder.truncate_csv(workdir / run_folder.EPISODES_CSV, 10**9)
  loop.run_experiment(config, workdir, resume=True)
  assert _steps(workdir / run_folder.EPISODES_CSV) == [100, 200, 300]


@pytest.mark.parametrize('change,named', [
    (dict(agent=dict(actor_lr=1e-4)), 'config.agent.actor_lr (saved 0.0003, now 0.0001)'),
    (dict(task=dict(reward_weights=dict(height_squared=8.0))),
     'config.task.reward_weights.height_squared'),
    (dict(seed=4), 'config.seed'),
])
def test_resume_refuses_another_config_and_names_the_keys(tmp_path, change, named):
  workdir = tmp_path / 'run'
  loop.run_experiment(tiny_config(steps=100), workdir)
  before = {n: (workdir / n).read_bytes() for n in os.listdir(workdir)}
  config = _config(200)
  for key, value in change.items():
    if isinstance(value, dict):
      for k, v in value.items():
        if isinstance(v, dict):
          config[key][k].update(v)
        else:
          config[key][k] = v
    else:
      config[key] = value
  with pytest.raises(ConfigError, match='differs from the saved one') as raised:
    loop.run_experiment(config, workdir, resume=True)
  assert named in str(raised.value) and 'total_steps' not in str(raised.value).split(';')[0]
  assert {n: (workdir / n).read_bytes() for n in os.listdir(workdir)} == before


def test_speed_settings_may_change_on_resume(tmp_path):
  """compile_update and torch_threads change how fast a run trains, not what
  it learns: a run may go on with them changed, and its config says so."""
  workdir = tmp_path / 'run'
  loop.run_experiment(_config(100), workdir)
  config = _config(200)
  config.torch_threads = 2
  threads = torch.get_num_threads()
  try:
    loop.run_experiment(config, workdir, resume=True)
  finally:
    torch.set_num_threads(threads)  # the process's, for the tests after this one
  saved = json.loads((workdir / run_folder.CONFIG).read_text())
  assert saved['torch_threads'] == 2 and saved['total_steps'] == 200
  config.agent.compile_update = True
  loop.check_resume_config(saved, config)
  config.agent.actor_lr = 1e-4
  with pytest.raises(ConfigError, match=r'config.agent.actor_lr .*; only total_steps '
                     r"\(growing\) and the speed settings \['compile_update', 'torch_threads'\]"):
    loop.check_resume_config(saved, config)


def test_resume_on_another_task_is_refused(tmp_path):
  workdir = tmp_path / 'run'
  loop.run_experiment(_config(100), workdir)
  other = tiny_config('jump_high', steps=100)
  with pytest.raises(ConfigError, match='--resume with a config that differs') as raised:
    loop.run_experiment(other, workdir, resume=True)
  assert 'config.task.reward_weights.height_squared' in str(raised.value)


def test_a_finished_run_says_so_or_trains_on_with_a_larger_total(tmp_path):
  workdir = tmp_path / 'run'
  loop.run_experiment(_config(200), workdir)
  again = loop.run_experiment(_config(200), workdir, resume=True)
  assert again['already_finished'] and again['steps'] == 200
  longer = loop.run_experiment(_config(400), workdir, resume=True)
  assert not longer['already_finished'] and longer['steps'] == 400
  assert _steps(workdir / run_folder.EPISODES_CSV) == [100, 200, 300, 400]
  assert json.loads((workdir / run_folder.RESULT).read_text())['steps'] == 400
  assert json.loads((workdir / run_folder.CONFIG).read_text())['total_steps'] == 400
  with pytest.raises(ConfigError, match='total_steps=300: expected >= the saved 400'):
    loop.run_experiment(_config(300), workdir, resume=True)


def test_a_run_trained_on_evaluates_at_the_uninterrupted_runs_steps(tmp_path):
  def config(total_steps):
    c = _config(total_steps)
    c.eval_every = 200  # two 100-step episodes
    return c
  loop.run_experiment(config(200), tmp_path / 'on')
  loop.run_experiment(config(400), tmp_path / 'on', resume=True)
  # As a 400-step run evaluates: every 200 env steps, the last at its end.
  assert _steps(tmp_path / 'on' / run_folder.EVAL_CSV) == [200, 400]


def test_leftover_temporary_files_are_removed_and_commands_recorded(tmp_path):
  workdir = tmp_path / 'run'
  loop.run_experiment(tiny_config(steps=100), workdir, command='python launch/train.py a')
  os.remove(workdir / run_folder.RESULT)
  leftover = workdir / f'{run_folder.CHECKPOINT}.tmp.12345'
  leftover.write_bytes(b'half a checkpoint')
  loop.run_experiment(_config(200), workdir, resume=True,
                      command='python launch/train.py a --resume')
  assert not leftover.exists()
  assert (workdir / run_folder.COMMAND).read_text().splitlines() == [
      'python launch/train.py a', 'python launch/train.py a --resume']
  assert not [n for n in os.listdir(workdir) if '.tmp' in n]


def test_evaluations_do_not_depend_on_where_a_run_was_stopped(tmp_path):
  def config(total_steps):
    c = _config(total_steps)
    c.eval_every, c.checkpoint_every = 200, 100
    return c

  def rows(workdir, name):
    with open(workdir / name) as f:
      return {int(r['step']): {k: v for k, v in r.items()
                               if k not in ('episode_steps_per_second', 'wall_time')}
              for r in csv.DictReader(f)}

  loop.run_experiment(config(600), tmp_path / 'whole')
  loop.run_experiment(config(300), tmp_path / 'parts')   # its last evaluation is at 300
  loop.run_experiment(config(600), tmp_path / 'parts', resume=True)
  whole, parts = rows(tmp_path / 'whole', run_folder.EVAL_CSV), rows(tmp_path / 'parts',
                                                                      run_folder.EVAL_CSV)
  assert sorted(whole) == [200, 400, 600] and sorted(parts) == [200, 300, 400, 600]
  for step in whole:
    assert parts[step] == whole[step], step
  assert rows(tmp_path / 'parts', run_folder.EPISODES_CSV) == rows(tmp_path / 'whole',
                                                                    run_folder.EPISODES_CSV)
