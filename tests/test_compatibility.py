"""Run folders and checkpoints written before the loop's observers and the
checkpoint module's run helpers still load, evaluate to the same returns,
and resume (fixtures in tests/data/run_folders/, written by that code)."""

import csv
import json
import os
import shutil

import pytest
import torch

from hier_composer.agents import checkpoint
from hier_composer.launch import loop
from hier_composer.launch import rollouts
from hier_composer.launch import run_folder
from hier_composer.launch.configs import experiment as experiment_config

FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data', 'run_folders')
with open(os.path.join(FIXTURES, 'expected_returns.json')) as f:
  EXPECTED = json.load(f)


@pytest.mark.parametrize('name', sorted(EXPECTED['returns']))
def test_an_old_checkpoint_evaluates_to_the_same_returns(name):
  # As launch/evaluate.py evaluates, in a fresh process (torch's default
  # precision; a test run before may have set another).
  torch.set_float32_matmul_precision('highest')
  summary = rollouts.evaluate_checkpoint(os.path.join(FIXTURES, name, run_folder.CHECKPOINT),
                                         EXPECTED['episodes'], EXPECTED['seed'])
  assert summary['returns'] == pytest.approx(EXPECTED['returns'][name], abs=1e-9)


@pytest.mark.parametrize('name', sorted(EXPECTED['returns']))
def test_an_old_run_folder_resumes(tmp_path, name):
  workdir = tmp_path / name
  shutil.copytree(os.path.join(FIXTURES, name), workdir)
  with open(workdir / run_folder.CONFIG) as f:
    config = experiment_config.from_saved(json.load(f))
  before = checkpoint.load(workdir / run_folder.CHECKPOINT)['progress']['step']
  with open(workdir / run_folder.EPISODES_CSV) as f:
    old_rows = list(csv.reader(f))
  config.total_steps = 2 * before
  summary = loop.run_experiment(config, workdir, resume=True)
  assert summary['steps'] == 2 * before and not summary['already_finished']
  with open(workdir / run_folder.EPISODES_CSV) as f:
    rows = list(csv.reader(f))
  assert rows[:len(old_rows)] == old_rows       # kept, its columns too
  assert int(rows[-1][0]) == 2 * before
  assert checkpoint.load(workdir / run_folder.CHECKPOINT)['progress']['step'] == 2 * before
