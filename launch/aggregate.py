r"""Collects a sweep's evaluations into tables and learning curves.

    python launch/aggregate.py --dir=runs/table1 --out=docs/table1
    python launch/aggregate.py --dir=runs/table1 --dir=runs/finetune --out=docs/all

Writes <out>.md (with --summary_baseline, first one row per method against
the baseline trained on its own layout; then per method and evaluation
layout: episode mean and std as in the report, the interquartile mean of
the runs' mean returns with a 95% stratified-bootstrap confidence interval,
the task's metrics, and the probability of improvement between methods; then per method the env steps
its runs took to reach each of --thresholds, with the options' pre-training
steps beside them; with --adaptation, the terrain benchmark's table (return
at --at_steps, env steps to --fractions_of_best of the best method's final
return) and, with --speedup_at=N, the env steps each method took to reach
the return every other method had at N; with --ablation_reference, the
ablation table; then, for evaluations that counted them, where the flips
happen: near a block (or a terrain's feature), at a switch of option,
with the base rates and the options' usage, and the seconds spent before
and on blocks) and <out>_curves.png (evaluation return vs env steps,
mean over seeds with a 95% bootstrap band).
With --targets=METHOD it writes only the adaptation benchmark's targets
instead, one row per terrain (each --dir one terrain's sweep) and
meta-controller method, against METHOD learning from scratch.

A method is an agent, its variant (fine-tuned or interruptible options,
see method_name) and the layout it was trained on; the evaluation layouts are the run's
eval_<layout>.json files. Several --dir flags pool their runs into one table.
"""

import argparse
import collections
import glob
import json
import os
import shutil
import sys

import numpy as np

from hier_composer import paths
from hier_composer.agents.meta_config import REPORT_LIBRARY
from hier_composer.agents.meta_config import ROUGH_600K_LIBRARY
from hier_composer.agents.meta_config import ROUGH_LIBRARY
from hier_composer.launch import run_folder
from hier_composer.launch import stats
from hier_composer.launch.configs import experiment as experiment_config

SMALL_FILES = ('run.json', 'config.json', 'command.txt', 'result.json', 'eval.csv',
               'episodes.csv')
# '': named by the agent alone.
LIBRARIES = {'': REPORT_LIBRARY, 'rough': ROUGH_LIBRARY, 'rough_600k': ROUGH_600K_LIBRARY}
METRICS = ('distance_mean', 'blocks_cleared_mean', 'stuck_on_block_mean',
           'upside_down_mean', 'fell_in_gap_mean')
# The terrains' names of the block course's metrics (a block is one kind of
# feature): their evaluations are read under the course's names, so one set
# of tables serves both.
TERRAIN_METRICS = {'features_cleared_mean': 'blocks_cleared_mean',
                   'stuck_mean': 'stuck_on_block_mean',
                   'flips_near_feature_mean': 'flips_near_block_mean',
                   'near_feature_fraction_mean': 'near_block_fraction_mean',
                   'time_before_feature_mean': 'time_before_block_mean',
                   'time_on_feature_mean': 'time_on_block_mean'}


def _evaluation(path):
  """An eval_<layout>.json, the terrains' metric names read as the course's."""
  with open(path) as f:
    summary = json.load(f)
  return {TERRAIN_METRICS.get(k, k): v for k, v in summary.items()}


def _run_config(run_dir):
  path = os.path.join(run_dir, 'config.json')
  if not os.path.exists(path):
    return {'agent': {}, 'task': {}}
  with open(path) as f:
    return json.load(f)


def _library_name(option_paths):
  """'' for the report's library (in checkpoints/report/, or checkpoints/
  before it moved there); a library's name for the whole of another named
  library ('rough'); else the options' file names
  ('run_rough_ss,jump_far_rough,run_td3'), so that an ablation which drops,
  swaps or reorders options gets a row of its own."""
  if not option_paths:
    return ''
  normalised = [paths.MOVED_CHECKPOINTS.get(os.path.normpath(p), os.path.normpath(p))
                for p in option_paths]
  for name, library in LIBRARIES.items():
    if normalised == [os.path.normpath(p) for p in library]:
      return name
  return ','.join(os.path.splitext(os.path.basename(p))[0] for p in option_paths)


def method_name(run_dir, spec):
  """E.g. 'dqn_meta+finetune (trained on train)': the agent, the options'
  library when it is not the report's ('dqn_meta[rough]'), then each switch
  that makes a variant: fine-tuned options (with their settings that are not
  the defaults, '+finetune(lr=0.0003)'), a residual learner over frozen
  options (likewise, '+residual(scale=0.25)'), interruptible options, TD3's switches
  on DDPG, a warm start from another run's networks (transfer), a fall ending the training episode, a cost per flip, harvested start states."""
  config = _run_config(run_dir)
  agent, task = config['agent'], config.get('task', {})
  name = spec['agent']
  library = _library_name(agent.get('option_paths'))
  if library:
    name += f'[{library}]'
  if agent.get('finetune', {}).get('enabled'):
    name += '+finetune' + _variant_settings(agent, 'finetune')
  if agent.get('residual', {}).get('enabled'):
    name += '+residual' + _variant_settings(agent, 'residual')
  if agent.get('interrupt_every'):
    name += f"+interrupt{agent['interrupt_every']}"
  if agent.get('twin_critics'):
    name += '+td3'
  if agent.get('warm_start'):
    name += '+transfer'
  if task.get('fall_ends_episode'):
    name += '+fall_ends'
  if task.get('flip_penalty'):
    name += f"+flip_cost({task['flip_penalty']:g})"
  if task.get('start_state_probability'):
    name += '+start_states'
  return f"{name} (trained on {spec['layout']})" if spec['layout'] else name


def _differing(saved, defaults, prefix=''):
  """{dotted key: saved value} where a saved setting differs from its
  default (a setting saved before it existed has its default)."""
  differ = {}
  for key in sorted(defaults):
    if key == 'enabled' or key not in saved:
      continue
    default, value = defaults[key], saved[key]
    if hasattr(default, 'keys'):
      differ.update(_differing(value, default, f'{prefix}{key}.'))
    elif (list(value) if isinstance(value, (list, tuple)) else value) != (
        list(default) if isinstance(default, (list, tuple)) else default):
      differ[prefix + key] = value
  return differ


def _variant_settings(agent, section):
  """The settings of the agent config's `section` (a meta-controller's
  'finetune' or 'residual') that differ from the defaults, e.g.
  '(lr=0.0003)', '(updates_per_step=2)' or '(learner.actor_lr=0.0003)'; ''
  for the defaults."""
  from hier_composer.agents import meta_config as dqn_meta  # pylint: disable=g-import-not-at-top
  differ = {k: v for k, v in _differing(agent[section], dqn_meta.get_config()[section]).items()
            if k.split('.')[-1] not in experiment_config.SPEED_SETTINGS}
  if 'actor_lr' in differ and differ.get('critic_lr') == differ['actor_lr']:
    differ = dict(lr=differ.pop('actor_lr'), **{k: v for k, v in differ.items()
                                                 if k != 'critic_lr'})
  return '(' + ','.join(f'{k}={v:g}' if isinstance(v, float) else f'{k}={v}'
                        for k, v in differ.items()) + ')' if differ else ''


def unfinished(run_dir, spec, require_result=False):
  """What a sweep run still lacks: its result.json and the final evaluations
  its sweep asked for (run.json's `evaluate_on`). A run whose run.json
  predates that list lacks nothing, or only its result.json with
  `require_result` (folders of evaluations made by hand have none)."""
  if 'evaluate_on' in spec:
    return run_folder.missing_results(run_dir, spec['evaluate_on'])
  return run_folder.missing_results(run_dir, ()) if require_result else []


def _finished_runs(sweep_dir, require_result=False, what='left out of the tables'):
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


def collect(sweep_dirs):
  """{(method, eval layout): [run summaries]} from the finished runs of
  sweep folders."""
  if isinstance(sweep_dirs, (str, os.PathLike)):
    sweep_dirs = [sweep_dirs]
  groups = collections.defaultdict(list)
  runs = sorted((run for d in sweep_dirs for run in _finished_runs(d)), key=lambda r: r[0])
  for run_dir, spec in runs:
    method = method_name(run_dir, spec)
    for path in sorted(glob.glob(os.path.join(run_dir, 'eval_*.json'))):
      layout = os.path.basename(path)[len('eval_'):-len('.json')]
      groups[(method, layout)].append(dict(_evaluation(path), run=run_dir))
  if not groups:
    raise ValueError(f'{", ".join(map(os.fspath, sweep_dirs))}: no finished runs with eval_<layout>.json files')
  return groups


def summarize_group(runs):
  returns = np.concatenate([r['returns'] for r in runs])
  per_run = np.array([np.mean(r['returns']) for r in runs])
  row = {'runs': len(runs), 'episodes': int(returns.size),
         'return_mean': float(returns.mean()), 'return_std': float(returns.std()),
         'iqm': stats.iqm(per_run), 'iqm_ci': stats.stratified_bootstrap_ci(per_run),
         'per_run': per_run.tolist()}
  for key in METRICS:
    if key in runs[0]:
      row[key] = float(np.mean([r[key] for r in runs]))
  return row


def table(groups):
  rows = {key: summarize_group(runs) for key, runs in groups.items()}
  # Episodes that ended in a pit: a column only where some did (`gaps`).
  pits = any(r.get('fell_in_gap_mean') for r in rows.values())
  lines = ['| method | eval layout | runs | episodes | return mean +- std (episodes) | '
           'IQM of run means [95% CI] | distance | cleared (blocks or features) | stuck | '
           'upside down |' + (' fell in a pit |' if pits else ''),
           '|---|---|---|---|---|---|---|---|---|---|' + ('---|' if pits else '')]
  for (method, layout), r in sorted(rows.items()):
    lines.append(
        f"| {method} | {layout} | {r['runs']} | {r['episodes']} | "
        f"{r['return_mean']:.1f} +- {r['return_std']:.1f} | "
        f"{r['iqm']:.1f} [{r['iqm_ci'][0]:.1f}, {r['iqm_ci'][1]:.1f}] | "
        f"{r.get('distance_mean', float('nan')):.1f} | "
        f"{r.get('blocks_cleared_mean', float('nan')):.1f} | "
        f"{r.get('stuck_on_block_mean', float('nan')):.2f} | "
        f"{r.get('upside_down_mean', float('nan')):.2f} |"
        + (f" {r.get('fell_in_gap_mean', float('nan')):.2f} |" if pits else ''))
  lines += ['', '| eval layout | P(A > B) | A | B | 95% CI |', '|---|---|---|---|---|']
  layouts = sorted({layout for _, layout in rows})
  for layout in layouts:
    methods = sorted(m for m, l in rows if l == layout)
    for a in methods:
      for b in methods:
        if a < b:
          x, y = rows[(a, layout)]['per_run'], rows[(b, layout)]['per_run']
          low, high = stats.probability_of_improvement_ci(x, y)
          lines.append(f'| {layout} | {stats.probability_of_improvement(x, y):.2f} | '
                       f'{a} | {b} | [{low:.2f}, {high:.2f}] |')
  return '\n'.join(lines) + '\n', rows


def _mean(runs, key):
  return float(np.mean([r[key] for r in runs]))


def block_time_table(groups):
  """Where episodes spend their time, per method and evaluation layout, for
  groups whose evaluations timed it (older ones did not): seconds within
  the near distance before a block or feature and on top of one, and both
  per one cleared. The ground those zones cover is fixed by the layout, so
  more seconds there is hesitation."""
  lines = ['| method | eval layout | runs | seconds before a block or feature | seconds on one | '
           'cleared | seconds before and on, per one cleared |',
           '|---|---|---|---|---|---|---|']
  for (method, layout), runs in sorted(groups.items()):
    if not all('time_before_block_mean' in r for r in runs):
      continue
    before, on = _mean(runs, 'time_before_block_mean'), _mean(runs, 'time_on_block_mean')
    cleared = _mean(runs, 'blocks_cleared_mean')
    per_one = f'{(before + on) / cleared:.2f}' if cleared else '-'
    lines.append(f'| {method} | {layout} | {len(runs)} | {before:.1f} | {on:.1f} | '
                 f'{cleared:.1f} | {per_one} |')
  return '\n'.join(lines) + '\n' if len(lines) > 2 else ''


def _per_run_flips(runs):
  """Each run's flips per episode, or None where a run did not count them."""
  if not all('flips_mean' in run for run in runs):
    return None
  return [run['flips_mean'] for run in runs]


def flips_table(groups):
  """Where episodes turn upside down, per method and evaluation layout, for
  groups whose evaluations counted flips (older ones did not). A share of
  flips above its base rate (the share of steps near a block, of meta steps
  that switched option) points at that cause."""
  lines = ['| method | eval layout | flips per episode | flips near a block or feature '
           '[steps near one] | flips at an option switch [meta steps that switched] | '
           'option usage (share of env steps) |',
           '|---|---|---|---|---|---|']
  for (method, layout), runs in sorted(groups.items()):
    per_run = _per_run_flips(runs)
    if per_run is None:
      continue
    flips = float(np.mean(per_run))

    def share(key, base):
      flips_there = f'{_mean(runs, key) / flips:.2f}' if flips else '-'
      return f'{flips_there} [{_mean(runs, base):.2f}]'

    near = share('flips_near_block_mean', 'near_block_fraction_mean')
    switch, usage = '-', '-'
    if all('switch_fraction_mean' in r for r in runs):
      switch = share('flips_at_switch_mean', 'switch_fraction_mean')
      names = [k[len('usage/'):-len('_mean')] for k in runs[0]
               if k.startswith('usage/') and k.endswith('_mean')]
      usage = ', '.join(f"{n} {_mean(runs, f'usage/{n}_mean'):.2f}" for n in names)
    lines.append(f'| {method} | {layout} | {flips:.2f} | {near} | {switch} | {usage} |')
  return '\n'.join(lines) + '\n' if len(lines) > 2 else ''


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
  agent = _run_config(run_dir)['agent']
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


def _runs_by_method(groups):
  by_method = collections.defaultdict(set)
  for (method, _), runs in groups.items():
    by_method[method].update(r['run'] for r in runs)
  return {method: sorted(run_dirs) for method, run_dirs in by_method.items()}


def steps_table(groups, thresholds, count_pretraining=False):
  """Sample cost: per method and return threshold, the median env steps its
  runs took to first reach it (with `count_pretraining`, their
  pre-training's too; bounded where runs that never do decide it:
  median_bounds), and how many reach it."""
  header = ' | '.join(f'return >= {t:g}' for t in thresholds)
  lines = [f'| method | runs | pre-training env steps | {header} |',
           '|---|---|---|' + '---|' * len(thresholds)]
  for method, run_dirs in sorted(_runs_by_method(groups).items()):
    curves = read_curves(run_dirs, count_pretraining)
    cells = [_steps_to_return(curves, t)[0] for t in thresholds]
    lines.append(f'| {method} | {len(run_dirs)} | {_pretraining_cell(run_dirs)} | '
                 f'{" | ".join(cells)} |')
  return '\n'.join(lines) + '\n'


def _pretraining_cell(run_dirs):
  """The runs' options' pre-training env steps ('unknown' if a card is
  missing or the runs differ)."""
  pretraining = {pretraining_env_steps(d) for d in run_dirs}
  return (f'{pretraining.pop():,}' if len(pretraining) == 1 and None not in pretraining
          else 'unknown')


def return_at(curve, step):
  """A curve's evaluation return at `step` env steps (linearly
  interpolated); None outside its evaluations (before the first, after the
  last)."""
  steps, returns = curve
  if not steps.size or not steps[0] <= step <= steps[-1]:
    return None
  return float(np.interp(step, steps, returns))


def _no_return_at(curves, step):
  """Why no run of a method has a return at `step` env steps."""
  firsts = [steps[0] for steps, _ in curves.values() if steps.size]
  if firsts and step < min(firsts):
    return f'first evaluation at {min(firsts):,.0f}'
  return 'not trained that long'


def adaptation_table(groups, at_steps, fractions, count_pretraining=False):
  """Adaptation speed, the terrain benchmark's table: per method, the mean
  evaluation return at each of `at_steps` env steps, and the env steps its
  runs took to reach each of `fractions` of the best method's final return
  (the best mean over runs of the last evaluation), with the options'
  pre-training beside them (`count_pretraining`: counted in the env steps
  too)."""
  by_method = _runs_by_method(groups)
  curves = {m: require_evaluations(read_curves(dirs, count_pretraining))
            for m, dirs in by_method.items()}
  finals = {m: np.mean([returns[-1] for _, returns in cs.values()])
            for m, cs in curves.items()}
  best_method = max(finals, key=finals.get)
  best = finals[best_method]
  # A fraction of a best that is not positive is no target (a terrain where
  # every method so far loses reward, e.g. standing still at a pit).
  positive = best > 0
  at_header = ' | '.join(f'return at {s:,}' for s in at_steps)
  reach_header = ' | '.join(f'{f:.0%} of best ({f * best:.0f})' if positive
                            else f'{f:.0%} of best (none: best <= 0)' for f in fractions)
  lines = [f'Best final return: {best:.1f} ({best_method}).', '',
           f'| method | runs | pre-training env steps | {at_header} | {reach_header} |',
           '|---|---|---|' + '---|' * (len(at_steps) + len(fractions))]
  for method, run_dirs in sorted(by_method.items()):
    cells = []
    for step in at_steps:
      values = [v for v in (return_at(c, step) for c in curves[method].values())
                if v is not None]
      cells.append(f'{np.mean(values):.1f} ({len(values)}/{len(run_dirs)})' if values
                   else _no_return_at(curves[method], step))
    cells += [_steps_to_return(curves[method], f * best)[0] if positive else '-'
              for f in fractions]
    lines.append(f'| {method} | {len(run_dirs)} | {_pretraining_cell(run_dirs)} | '
                 f'{" | ".join(cells)} |')
  return '\n'.join(lines) + '\n'


def speedup_table(groups, at_step, count_pretraining=False):
  """The adaptation benchmark's target, per pair of methods: method A's mean
  evaluation return at `at_step` env steps, the env steps method B's runs
  took to first reach it (their median, bounded where runs that never do
  decide it: median_bounds), and that as a multiple of `at_step`
  (`count_pretraining`: env steps with pre-training)."""
  curves = {m: read_curves(dirs, count_pretraining)
            for m, dirs in _runs_by_method(groups).items()}
  lines = [f'| method A | its return at {at_step:,} (its runs there) | method B | B\'s env '
           f'steps to that return | x {at_step:,} |', '|---|---|---|---|---|']
  for a in sorted(curves):
    values = [v for v in (return_at(c, at_step) for c in curves[a].values()) if v is not None]
    if not values:
      continue
    target = float(np.mean(values))
    for b in sorted(curves):
      if b == a:
        continue
      cell, low, high = _steps_to_return(curves[b], target)
      lines.append(f'| {a} | {target:.1f} ({len(values)}/{len(curves[a])}) | {b} | {cell} | '
                   f'{_ratio_cell(low, high, at_step)} |')
  return '\n'.join(lines) + '\n' if len(lines) > 2 else ''


# How the tables' env steps to a return are read (_steps_to_return).
MEDIAN_OVER_RUNS = ('the median over all the runs, how many reach it in brackets: a run '
                    'that never does took more than its last evaluation\'s env steps, so '
                    'where such runs decide the median it reads `beyond N` or a range `N-M`')


def median_bounds(reached, last_steps):
  """Bounds on the median env steps to a return over runs where some never
  reached it: `reached` holds each run's env steps, or None for a run that
  did not within its evaluations, which ended at its `last_steps`. Such a
  run took more than its last step, maybe much more: the low bound puts
  it there, the high bound at infinity. Equal bounds are the median."""
  low = np.median([s if s is not None else last for s, last in zip(reached, last_steps)])
  high = np.median([s if s is not None else np.inf for s in reached])
  return float(low), float(high)


def _steps_to_return(curves, target):
  """The cell for the env steps `curves`' runs took to first reach
  `target`: the median (or its bounds, `beyond N` or `N-M`, where runs
  that never reach it decide it) with how many runs reach it; and the
  bounds."""
  steps = [env_steps_to_reach(c, target) for c in curves.values()]
  last_steps = [c[0][-1] if c[0].size else 0 for c in curves.values()]
  low, high = median_bounds(steps, last_steps)
  reached = f'({sum(s is not None for s in steps)}/{len(steps)})'
  text = _bounds_text(low, high, lambda s: f'{s:,.0f}', 'beyond ')
  return f'{text} {reached}', low, high


def _ratio_cell(low, high, at_step):
  """Median bounds from _steps_to_return as multiples of `at_step`."""
  return _bounds_text(low / at_step, high / at_step, lambda r: f'{r:.1f}', '> ') + 'x'


def _bounds_text(low, high, number, beyond):
  """Bounds on a median as text: the value where they agree, `beyond`
  the low bound where the high one is infinite, else the range."""
  if low == high:
    return number(low)
  if high == np.inf:
    return beyond + number(low)
  return f'{number(low)}-{number(high)}'


TARGET_LAYOUTS = ('shifted', 'train@1', 'train@2')


def targets_table(sweep_dirs, scratch, at_step, speedup=3.0, retention=0.9):
  """The adaptation benchmark's two targets, one row per meta-controller
  method and terrain (each of `sweep_dirs` one terrain's sweep): its mean
  evaluation return at `at_step` env steps of its own, the env steps the
  `scratch` method's runs took to first reach it (their median, bounded
  where some runs never do: median_bounds; unreached runs are not
  dropped), that as a multiple of `at_step` against `speedup`, and its
  100-episode return on each of TARGET_LAYOUTS as a share of its return on
  `train` against `retention`."""
  lines = [f'| terrain | method | runs | return at {at_step:,} | {scratch}: env steps to '
           f'it (runs reaching it) | x {at_step:,} | >= {speedup:g}x | return on train | '
           + ' | '.join(f'{layout} (share of train)' for layout in TARGET_LAYOUTS)
           + f' | >= {retention:.0%} on all |', '|---' * (9 + len(TARGET_LAYOUTS)) + '|']
  for sweep_dir in sweep_dirs:
    groups = collect(sweep_dir)
    by_method = _runs_by_method(groups)
    if scratch not in by_method:
      raise ValueError(f'{sweep_dir}: no finished runs of {scratch!r}; methods: '
                       f'{sorted(by_method)}')
    with open(os.path.join(by_method[scratch][0], 'run.json')) as f:
      terrain = json.load(f).get('task') or os.path.basename(os.path.normpath(sweep_dir))
    scratch_curves = require_evaluations(read_curves(by_method[scratch]))
    rows = {key: summarize_group(runs) for key, runs in groups.items()}
    for method in sorted(m for m in by_method if m.startswith('dqn_meta')):
      curves = read_curves(by_method[method])
      values = [v for v in (return_at(c, at_step) for c in curves.values()) if v is not None]
      if (method, 'train') not in rows or not values:
        print(f'{sweep_dir}: {method} left out of the targets (no evaluation on train, or '
              f'none during training at {at_step:,} env steps)', file=sys.stderr)
        continue
      target = float(np.mean(values))
      steps_cell, low, high = _steps_to_return(scratch_curves, target)
      on_train = rows[(method, 'train')]['return_mean']
      cells = [steps_cell, _ratio_cell(low, high, at_step),
               'yes' if low / at_step >= speedup else
               'no' if high / at_step < speedup else 'not yet known',
               f'{on_train:.1f}']
      shares = []
      for layout in TARGET_LAYOUTS:
        other = rows.get((method, layout))
        share = other['return_mean'] / on_train if other and on_train > 0 else None
        shares.append(share)
        cells.append(f"{other['return_mean']:.1f} ({share:.0%})" if share is not None else '-')
      cells.append('-' if None in shares else
                   'yes' if min(shares) >= retention else 'no')
      lines.append(f'| {terrain} | {method} | {len(by_method[method])} | '
                   f'{target:.1f} ({len(values)}/{len(curves)}) | ' + ' | '.join(cells) + ' |')
  return '\n'.join(lines) + '\n'


def _trained_on(method):
  suffix = method.rfind(' (trained on ')
  return method[suffix:] if suffix >= 0 else ''


def ablation_table(groups, reference, baseline=None):
  """Each method trained on the reference's layout against the `reference`
  method: its return on `train` and `shifted` (and, with `baseline`, as a
  multiple of that method's), flips per episode, episodes ending upside
  down, blocks cleared, and the change in return against the reference
  with the probability of improvement over it (95% CI), on `train`."""
  rows = {key: summarize_group(runs) for key, runs in groups.items()}
  if (reference, 'train') not in rows:
    raise ValueError(f'ablation reference {reference!r}: no such method evaluated on train; '
                     f"methods: {sorted({m for m, _ in rows})}")
  if baseline is not None and (baseline, 'train') not in rows:
    raise ValueError(f'baseline {baseline!r}: no such method evaluated on train')
  trained_on = _trained_on(reference)  # '': every method
  ref = rows[(reference, 'train')]
  lines = ['| method | runs | train | x baseline | shifted | flips per episode | upside down | '
           'cleared (blocks or features) | change in train return | '
           'P(> reference), train [95% CI] |',
           '|---|---|---|---|---|---|---|---|---|---|']
  for method in sorted({m for m, l in rows if l == 'train' and m.endswith(trained_on)}):
    r = rows[(method, 'train')]
    shifted = rows.get((method, 'shifted'))
    times = (f"{r['return_mean'] / rows[(baseline, 'train')]['return_mean']:.2f}x"
             if baseline else '')
    flips = _per_run_flips(groups[(method, 'train')])
    flips = float(np.mean(flips)) if flips is not None else float('nan')
    if method == reference:
      change, improvement = 'reference', ''
    else:
      low, high = stats.probability_of_improvement_ci(r['per_run'], ref['per_run'])
      change = f"{r['return_mean'] - ref['return_mean']:+.1f}"
      improvement = (f"{stats.probability_of_improvement(r['per_run'], ref['per_run']):.2f} "
                     f'[{low:.2f}, {high:.2f}]')
    lines.append(
        f"| {method} | {r['runs']} | {r['return_mean']:.1f} +- {r['return_std']:.1f} | "
        f"{times} | "
        + (f"{shifted['return_mean']:.1f} +- {shifted['return_std']:.1f}" if shifted else '-')
        + f" | {flips:.2f} | {r.get('upside_down_mean', float('nan')):.2f} | "
        f"{r.get('blocks_cleared_mean', float('nan')):.1f} | {change} | {improvement} |")
  return '\n'.join(lines) + '\n'


SUMMARY_LAYOUTS = ('train', 'shifted', 'train@1', 'train@2')


def summary_table(groups, baselines):
  """One row per method: its return on each of SUMMARY_LAYOUTS, the IQM on
  `train` with its 95% CI, multiples of the baseline trained on the same
  layout (one of `baselines`: a method trained on random compares with the
  baseline trained on random) on `train` and `shifted` with the probability
  of beating it on `train`, flips per episode on `train` (the mean over
  runs with its 95% bootstrap CI, and the probability that a run flips less
  often than one of the baseline's: the flips target is a comparison of
  few-seed means) and episodes ending upside down on `train`."""
  rows = {key: summarize_group(runs) for key, runs in groups.items()}
  by_layout = {}
  for baseline in baselines:
    if (baseline, 'train') not in rows:
      raise ValueError(f'summary baseline {baseline!r}: no such method evaluated on train; '
                       f"methods: {sorted({m for m, _ in rows})}")
    by_layout[_trained_on(baseline)] = baseline
  lines = ['| method | runs | ' + ' | '.join(SUMMARY_LAYOUTS) + ' | IQM [95% CI], train | '
           'baseline (trained on the same layout) | x baseline, train | x baseline, shifted | '
           'P(> baseline), train [95% CI] | flips per episode (train) [95% CI] | '
           'P(fewer flips than baseline) [95% CI] | upside down (train) |',
           '|---' * (len(SUMMARY_LAYOUTS) + 10) + '|']
  for method in sorted({m for m, l in rows if l == 'train'}):
    r = rows[(method, 'train')]
    cells = [method, str(r['runs'])]
    for layout in SUMMARY_LAYOUTS:
      other = rows.get((method, layout))
      cells.append(f"{other['return_mean']:.1f} +- {other['return_std']:.1f}" if other else '')
    cells.append(f"{r['iqm']:.1f} [{r['iqm_ci'][0]:.1f}, {r['iqm_ci'][1]:.1f}]")
    baseline = by_layout.get(_trained_on(method))
    flips = _per_run_flips(groups[(method, 'train')])
    if baseline is None:
      cells += ['none', '', '', '']
    else:
      cells.append(baseline)
      for layout in ('train', 'shifted'):
        mine, theirs = rows.get((method, layout)), rows.get((baseline, layout))
        cells.append(f"{mine['return_mean'] / theirs['return_mean']:.2f}x"
                     if mine and theirs else '')
      if method == baseline:
        cells.append('')
      else:
        x, y = r['per_run'], rows[(baseline, 'train')]['per_run']
        low, high = stats.probability_of_improvement_ci(x, y)
        cells.append(f'{stats.probability_of_improvement(x, y):.2f} [{low:.2f}, {high:.2f}]')
    if flips is None:
      cells.append('')
    else:
      low, high = stats.stratified_bootstrap_ci(flips, np.mean)
      cells.append(f'{np.mean(flips):.2f} [{low:.2f}, {high:.2f}]')
    baseline_flips = (_per_run_flips(groups[(baseline, 'train')])
                      if baseline is not None and baseline != method else None)
    if flips is None or baseline_flips is None:
      cells.append('')
    else:
      low, high = stats.probability_of_improvement_ci(baseline_flips, flips)
      cells.append(f'{stats.probability_of_improvement(baseline_flips, flips):.2f} '
                   f'[{low:.2f}, {high:.2f}]')
    cells.append(f"{r.get('upside_down_mean', float('nan')):.2f}")
    lines.append('| ' + ' | '.join(cells) + ' |')
  return '\n'.join(lines) + '\n'


def curves(groups, out, count_pretraining=False):
  import matplotlib  # pylint: disable=g-import-not-at-top
  matplotlib.use('Agg')
  import matplotlib.pyplot as plt  # pylint: disable=g-import-not-at-top
  from hier_composer.launch import plot  # pylint: disable=g-import-not-at-top
  fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
  methods = _runs_by_method(groups)
  for index, (method, run_dirs) in enumerate(sorted(methods.items())):
    runs = require_evaluations(read_curves(run_dirs, count_pretraining))
    grid, values = plot.interpolate_seeds(list(runs.values()))
    band = np.array([stats.stratified_bootstrap_ci(values[:, i], np.mean, reps=500)
                     for i in range(values.shape[1])])
    plot.add_curve(ax, index, grid, values.mean(0), band.T, f'{method} ({len(run_dirs)} seeds)')
  ax.set_xlabel('environment steps, pre-training included' if count_pretraining else
                'environment steps (the meta-controller\'s low-level steps; '
                'primitives\' pre-training not included)', fontsize=7)
  ax.set_ylabel('evaluation return')
  ax.grid(alpha=0.3)
  plot.finish(fig, ax, len(methods), out, fontsize=7)


def archive(sweep_dir, out_dir):
  """Copies each finished run's small result files (no checkpoints) for
  committing, to <out_dir>/<sweep folder name>/<run>; runs still training
  or evaluating are left for a later call."""
  sweep_name = os.path.basename(os.path.normpath(sweep_dir))
  for run_dir, _ in _finished_runs(sweep_dir, require_result=True, what='not archived'):
    target = os.path.join(out_dir, sweep_name, os.path.basename(run_dir))
    os.makedirs(target, exist_ok=True)
    names = list(SMALL_FILES) + [os.path.basename(p) for p in
                                 glob.glob(os.path.join(run_dir, 'eval_*.json'))]
    for name in names:
      if os.path.exists(os.path.join(run_dir, name)):
        shutil.copy2(os.path.join(run_dir, name), target)


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--dir', required=True, action='append',
                      help='a sweep folder; repeat to pool several')
  parser.add_argument('--out', required=True, help='output path without extension')
  parser.add_argument('--thresholds', default='500,1000,2000,3000',
                      help='comma-separated returns for the env-steps-to-reach table')
  parser.add_argument('--adaptation', action='store_true',
                      help='add the adaptation table (the terrain benchmark\'s)')
  parser.add_argument('--at_steps', default='50000,200000',
                      help='comma-separated env steps for the adaptation table\'s returns')
  parser.add_argument('--speedup_at', type=int,
                      help='with --adaptation: the table of env steps each method took to '
                      'reach the return every other method had at this many env steps')
  parser.add_argument('--fractions_of_best', default='0.5,0.9',
                      help='comma-separated fractions of the best final return for the '
                      'adaptation table')
  parser.add_argument('--ablation_reference',
                      help='add the ablation table: every method trained on the same '
                      'layout against this one, e.g. "dqn_meta[rough] (trained on train)"')
  parser.add_argument('--baseline', help='with --ablation_reference: the method whose '
                      'train return the table gives multiples of')
  parser.add_argument('--summary_baseline', action='append',
                      help='put the summary table first (one row per method, each against '
                      'the baseline trained on its own layout); repeat for each training '
                      'layout, e.g. "ddpg+td3 (trained on train)"')
  parser.add_argument('--count_pretraining', action='store_true',
                      help='count each run\'s options\' (or warm start\'s) pre-training in '
                      'its env steps, in the env-step tables and the curves (equal total '
                      'env steps)')
  parser.add_argument('--archive', help='also copy the runs\' small files to '
                      '<archive>/<sweep folder name>/')
  parser.add_argument('--targets', metavar='METHOD',
                      help='write only the adaptation targets\' table instead: each --dir '
                      'is one terrain\'s sweep, every meta-controller method there against '
                      'this from-scratch method, e.g. "ddpg+td3 (trained on train)"; '
                      '--speedup_at gives the env steps (default 50000)')
  args = parser.parse_args()
  if args.targets:
    try:
      targets = targets_table(args.dir, args.targets, args.speedup_at or 50_000)
    except ValueError as e:
      parser.exit(2, f'error: {e}\n')
    run_folder.write_text(f'{args.out}.md', targets)
    print(targets)
    return
  if args.speedup_at and not args.adaptation:
    parser.error('--speedup_at: expected with --adaptation')
  numbers = {}
  for flag in ('thresholds', 'at_steps', 'fractions_of_best'):
    text = getattr(args, flag)
    try:
      numbers[flag] = [float(t) for t in text.split(',')]
    except ValueError:
      parser.exit(2, f'error: --{flag}={text!r}: expected comma-separated numbers\n')
  count = args.count_pretraining
  try:
    groups = collect(args.dir)
    steps = steps_table(groups, numbers['thresholds'], count)
  except ValueError as e:
    parser.exit(2, f'error: {e}\n')
  markdown, _ = table(groups)
  if args.summary_baseline:
    try:
      summary = summary_table(groups, args.summary_baseline)
    except ValueError as e:
      parser.exit(2, f'error: {e}\n')
    markdown = ('Summary (100 evaluation episodes per run and layout; return mean +- std '
                'over all the runs\' episodes):\n\n' + summary + '\n' + markdown)
  markdown += ('\nEnv steps to the first evaluation during training at or '
               f'above each return: {MEDIAN_OVER_RUNS}; '
               + ('the options\' pre-training counted in them.\n\n' if count else
                  'the pre-training steps of the options come on top.\n\n')
               + steps)
  if args.adaptation:
    try:
      adaptation = adaptation_table(groups, [int(s) for s in numbers['at_steps']],
                                    numbers['fractions_of_best'], count)
    except ValueError as e:
      parser.exit(2, f'error: {e}\n')
    markdown += ('\nAdaptation speed (mean evaluation return during training at given '
                 'env steps; env steps to fractions of the best method\'s final return, '
                 f'{MEDIAN_OVER_RUNS}):\n\n' + adaptation)
    speedup = speedup_table(groups, args.speedup_at, count) if args.speedup_at else ''
    if speedup:
      markdown += (f'\nSpeed-up: the env steps each method B took to reach the return '
                   f'method A had at {args.speedup_at:,} (first evaluation at or above '
                   f'it; {MEDIAN_OVER_RUNS}):\n\n' + speedup)
  if args.ablation_reference:
    try:
      ablation = ablation_table(groups, args.ablation_reference, args.baseline)
    except ValueError as e:
      parser.exit(2, f'error: {e}\n')
    markdown += ('\nAblation (the evaluation episodes of each run pooled; the change and '
                 'the probability of improvement are against the reference row):\n\n'
                 + ablation)
  flips = flips_table(groups)
  if flips:
    markdown += ('\nWhere the evaluation episodes flip (shares of all flips; '
                 'the base rates in brackets):\n\n' + flips)
  block_time = block_time_table(groups)
  if block_time:
    markdown += ('\nWhere the evaluation episodes spend their time (means over the '
                 'runs):\n\n' + block_time)
  if args.archive:  # only once every table could be made
    for sweep_dir in args.dir:
      archive(sweep_dir, args.archive)
  run_folder.write_text(f'{args.out}.md', markdown)
  curves(groups, f'{args.out}_curves.png', count)
  print(markdown)


def run():
  """The console command's entry point."""
  main()


if __name__ == '__main__':
  run()
