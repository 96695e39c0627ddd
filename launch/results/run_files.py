"""Reading a sweep's run folders: which runs are finished, their final
evaluations, their learning curves, their options' pre-training, and
archiving their small files."""

import glob
import json
import os
import shutil
import sys

import numpy as np

from hier_composer import paths
from hier_composer.launch import run_folder

SMALL_FILES = ('run.json', 'config.json', 'command.txt', 'result.json', 'eval.csv',
               'episodes.csv')


# The terrains' names of the block course's metrics (a block is one kind of
# feature): their evaluations are read under the course's names, so one set
# of tables serves both.
TERRAIN_METRICS = {'features_cleared_mean': 'blocks_cleared_mean',
                   'stuck_mean': 'stuck_on_block_mean',
                   'flips_near_feature_mean': 'flips_near_block_mean',
                   'near_feature_fraction_mean': 'near_block_fraction_mean',
                   'time_before_feature_mean': 'time_before_block_mean',
                   'time_on_feature_mean': 'time_on_block_mean'}


def evaluation(path):
  """An eval_<layout>.json, the terrains' metric names read as the course's."""
  with open(path) as f:
    summary = json.load(f)
  return {TERRAIN_METRICS.get(k, k): v for k, v in summary.items()}


def run_config(run_dir):
  path = os.path.join(run_dir, 'config.json')
  if not os.path.exists(path):
    return {'agent': {}, 'task': {}}
  with open(path) as f:
    return json.load(f)


def unfinished(run_dir, spec, require_result=False):
  """What a sweep run still lacks: its result.json and the final evaluations
  its sweep asked for (run.json's `evaluate_on`). A run whose run.json
  predates that list lacks nothing, or only its result.json with
  `require_result` (folders of evaluations made by hand have none)."""
  if 'evaluate_on' in spec:
    return run_folder.missing_results(run_dir, spec['evaluate_on'])
  return run_folder.missing_results(run_dir, ()) if require_result else []


def finished_runs(sweep_dir, require_result=False, what='left out of the tables'):
  """(run folder, run.json) of each finished run of a sweep folder; the
  others are named on stderr, so a table never mixes a run's finished and
  missing evaluations."""
  found = []
  for spec_path in sorted(glob.glob(os.path.join(sweep_dir, '*', 'run.json'))):
    run_dir = os.path.dirname(spec_path)
    with open(spec_path) as f:
      spec = json.load(f)
    missing = unfinished(run_dir, spec, require_result)
    if missing:
      print(f'{run_dir}: {what}, unfinished (no {", ".join(missing)})', file=sys.stderr)
    else:
      found.append((run_dir, spec))
  return found


def read_curves(run_dirs, count_pretraining=False):
  """Each run's (steps, returns) of its evaluations during training
  (eval.csv), read once per table; empty arrays for a run without any.
  `count_pretraining`: each run's steps start after its options' (or warm
  start's) pre-training env steps, so runs compare at equal total env
  steps."""
  from hier_composer.launch import plot  # pylint: disable=g-import-not-at-top
  empty = (np.zeros(0), np.zeros(0))
  curves = {d: plot.read_curve(d) if os.path.exists(os.path.join(d, 'eval.csv')) else empty
            for d in run_dirs}
  if not count_pretraining:
    return curves
  shifted = {}
  for run_dir, (steps, returns) in curves.items():
    pretraining = pretraining_env_steps(run_dir)
    if pretraining is None:
      raise ValueError(f'{run_dir}: its pre-training env steps are unknown (a card '
                       '<checkpoint>.json of its options or warm start is missing); '
                       'counting pre-training needs them')
    shifted[run_dir] = (steps + pretraining, returns)
  return shifted


def require_evaluations(curves):
  """`curves` (read_curves'), checked to have an evaluation each: the
  tables and plots that read returns at given steps need one."""
  for run_dir, (steps, _) in curves.items():
    if not steps.size:
      raise ValueError(f'{run_dir}: no evaluation during training yet (eval.csv missing '
                       'or empty)')
  return curves


def env_steps_to_reach(curve, threshold):
  """Env steps at a curve's first evaluation with a mean return of at least
  `threshold`; None if none has."""
  steps, returns = curve
  reached = np.flatnonzero(returns >= threshold)
  if not reached.size:
    return None
  return int(steps[reached[0]])


def pretraining_env_steps(run_dir):
  """Env steps that trained the run's options or the checkpoint it was
  warm-started from: from their cards (<checkpoint>.json, found as the
  checkpoints are), a warm start from a run's checkpoint from its own
  count; 0 without either, None when an option's card is missing."""
  from hier_composer.launch import factory  # pylint: disable=g-import-not-at-top
  agent = run_config(run_dir)['agent']
  total = 0
  for path in agent.get('option_paths') or ():
    steps = _card_env_steps(path)
    if steps is None:
      return None
    total += steps
  if agent.get('warm_start'):
    steps = _card_env_steps(agent['warm_start'])
    if steps is None:  # a run's checkpoint: its own count
      from hier_composer.agents import checkpoint  # pylint: disable=g-import-not-at-top
      try:
        steps = checkpoint.load(paths.resolve_path(agent['warm_start']))['progress']['step']
      except checkpoint.CheckpointError:
        return None
    total += steps
  return total


def _card_env_steps(path):
  """The env steps on checkpoint `path`'s card (<checkpoint>.json), found as
  the checkpoint is; None without a card."""
  from hier_composer.launch import factory  # pylint: disable=g-import-not-at-top
  card = paths.resolve_path(os.path.splitext(path)[0] + '.json')
  if not os.path.exists(card):
    return None
  with open(card) as f:
    return json.load(f)['env_steps']


def return_at(curve, step):
  """A curve's evaluation return at `step` env steps (linearly
  interpolated); None outside its evaluations (before the first, after the
  last)."""
  steps, returns = curve
  if not steps.size or not steps[0] <= step <= steps[-1]:
    return None
  return float(np.interp(step, steps, returns))


def archive(sweep_dir, out_dir):
  """Copies each finished run's small result files (no checkpoints) for
  committing, to <out_dir>/<sweep folder name>/<run>; runs still training
  or evaluating are left for a later call."""
  sweep_name = os.path.basename(os.path.normpath(sweep_dir))
  for run_dir, _ in finished_runs(sweep_dir, require_result=True, what='not archived'):
    target = os.path.join(out_dir, sweep_name, os.path.basename(run_dir))
    os.makedirs(target, exist_ok=True)
    names = list(SMALL_FILES) + [os.path.basename(p) for p in
                                 glob.glob(os.path.join(run_dir, 'eval_*.json'))]
    for name in names:
      if os.path.exists(os.path.join(run_dir, name)):
        shutil.copy2(os.path.join(run_dir, name), target)
