"""The training loop's observers (launch/observers.py): the progress line,
the TensorBoard notice, the run folder a finished run leaves."""

import importlib.util
import logging
import os
import types

from hier_composer.launch import loop
from hier_composer.launch import observers
from hier_composer.launch import run_folder
from tests.conftest import tiny_config


def _run(step, last_eval=None, warmup=0):
  return types.SimpleNamespace(
      progress={'step': step, 'last_eval': {} if last_eval is None else
                {'return_mean': last_eval}},
      agent=types.SimpleNamespace(warmup_env_steps=warmup))


def _lines(caplog):
  return [r.getMessage() for r in caplog.records if r.getMessage().startswith('step ')]


def test_the_progress_line_before_the_first_evaluation_and_during_the_warm_up(caplog):
  caplog.set_level(logging.INFO)
  log = observers.ProgressLog(log_every=100, total_steps=1000)
  run = _run(0, warmup=150)
  log.on_start(run)
  for step, last_eval in ((100, None), (200, None), (300, 12.34)):
    run.progress.update(step=step, last_eval={} if last_eval is None else
                        {'return_mean': last_eval})
    log.on_step(run)
  first, second, third = _lines(caplog)
  assert first.startswith('step 100/1000 | ') and 'last eval none yet' in first
  assert first.endswith('ETA after the warm-up (150 env steps)')
  assert second.endswith('ETA after the warm-up (150 env steps)')   # its window began at 100
  assert 'last eval 12.3 | ETA ' in third and 'warm-up' not in third
  assert 'nan' not in ' '.join((first, second, third))


def test_the_progress_line_comes_once_per_log_every_env_steps(caplog):
  caplog.set_level(logging.INFO)
  log = observers.ProgressLog(log_every=100, total_steps=1000)
  run = _run(250)   # resumed
  log.on_start(run)
  for step in (260, 290, 310, 350, 420):   # meta steps jump several env steps
    run.progress['step'] = step
    log.on_step(run)
  assert [line.split()[1] for line in _lines(caplog)] == ['310/1000', '420/1000']


def test_a_finished_run_leaves_its_files_says_whether_tensorboard_writes(tmp_path, caplog):
  caplog.set_level(logging.INFO)
  loop.run_experiment(tiny_config(steps=200), tmp_path / 'run')
  notices = [r.getMessage() for r in caplog.records if r.getMessage().startswith('TensorBoard:')]
  assert len(notices) == 1
  files = set(os.listdir(tmp_path / 'run'))
  assert run_folder.LOCK not in files
  installed = importlib.util.find_spec('tensorboard') is not None
  if installed:
    assert notices[0].startswith('TensorBoard: writing events to ')
    assert os.listdir(tmp_path / 'run' / run_folder.TENSORBOARD)
  else:
    assert "pip install 'hier-composer[tensorboard]'" in notices[0]
    assert run_folder.TENSORBOARD not in files
  with open(tmp_path / 'run' / run_folder.EPISODES_CSV) as f:
    header = f.readline().strip().split(',')
  assert header == ['step', 'episode', 'return', 'length', 'episode_steps_per_second',
                    'wall_time']
