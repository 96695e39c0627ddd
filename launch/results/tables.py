"""The tables of a sweep's results: per method and evaluation layout, env
steps to returns, the adaptation benchmark's, ablations, the summary, where
episodes flip and spend their time. Each takes the groups of
`methods.collect` and returns Markdown."""

import json
import os
import sys

import numpy as np

from hier_composer.launch import stats
from hier_composer.launch.results import methods
from hier_composer.launch.results.methods import collect
from hier_composer.launch.results.methods import runs_by_method
from hier_composer.launch.results.run_files import env_steps_to_reach
from hier_composer.launch.results.run_files import pretraining_env_steps
from hier_composer.launch.results.run_files import read_curves
from hier_composer.launch.results.run_files import require_evaluations
from hier_composer.launch.results.run_files import return_at

METRICS = ('distance_mean', 'blocks_cleared_mean', 'stuck_on_block_mean',
           'upside_down_mean', 'fell_in_gap_mean')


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


def usage_by_kind(runs):
  """{kind: (env steps per episode at it, {option: share of those steps})},
  means over `runs` (evaluation summaries of one method and layout) of the
  option layer's `steps_at/<kind>/<option>_mean`; {} where the evaluations
  did not count them (off terrain courses, flat agents)."""
  keys = [k for k in runs[0] if k.startswith('steps_at/') and k.endswith('_mean')]
  if not keys or not all(all(k in r for k in keys) for r in runs):
    return {}
  steps = {}
  for key in keys:
    kind, option = key[len('steps_at/'):-len('_mean')].split('/', 1)
    steps.setdefault(kind, {})[option] = float(np.mean([r[key] for r in runs]))
  found = {}
  for kind, by_option in steps.items():
    total = sum(by_option.values())
    if total > 0:
      found[kind] = (total, {o: v / total for o, v in by_option.items()})
  return found


def kind_usage_table(groups):
  """Which option runs at which kind of feature, per method and evaluation
  layout whose evaluations counted it: the env steps per episode over or
  just before each kind, and each option's share of them."""
  lines = ['| method | eval layout | feature kind | env steps per episode there | '
           'option shares there |', '|---|---|---|---|---|']
  for (method, layout), runs in sorted(groups.items()):
    for kind, (steps, shares) in usage_by_kind(runs).items():
      cells = ', '.join(f'{o} {share:.2f}' for o, share in shares.items())
      lines.append(f'| {method} | {layout} | {kind} | {steps:.1f} | {cells} |')
  return '\n'.join(lines) + '\n' if len(lines) > 2 else ''


def steps_table(groups, thresholds, count_pretraining=False):
  """Sample cost: per method and return threshold, the median env steps its
  runs took to first reach it (with `count_pretraining`, their
  pre-training's too; bounded where runs that never do decide it:
  median_bounds), and how many reach it."""
  header = ' | '.join(f'return >= {t:g}' for t in thresholds)
  lines = [f'| method | runs | pre-training env steps | {header} |',
           '|---|---|---|' + '---|' * len(thresholds)]
  for method, run_dirs in sorted(runs_by_method(groups).items()):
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
  by_method = runs_by_method(groups)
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
            for m, dirs in runs_by_method(groups).items()}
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
    by_method = runs_by_method(groups)
    if scratch not in by_method:
      raise ValueError(f'{sweep_dir}: no finished runs of {scratch!r}; methods: '
                       f'{sorted(by_method)}')
    with open(os.path.join(by_method[scratch][0], 'run.json')) as f:
      terrain = json.load(f).get('task') or os.path.basename(os.path.normpath(sweep_dir))
    scratch_curves = require_evaluations(read_curves(by_method[scratch]))
    rows = {key: summarize_group(runs) for key, runs in groups.items()}
    for method in sorted(m for m in by_method if m.agent == 'dqn_meta'):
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


def ablation_table(groups, reference, baseline=None):
  """Each method trained on the reference's layout against the `reference`
  method: its return on `train` and `shifted` (and, with `baseline`, as a
  multiple of that method's), flips per episode, episodes ending upside
  down, blocks cleared, and the change in return against the reference
  with the probability of improvement over it (95% CI), on `train`."""
  rows = {key: summarize_group(runs) for key, runs in groups.items()}
  on_train = [m for m, layout in rows if layout == 'train']
  reference = methods.find(on_train, reference, 'ablation reference')
  if baseline is not None:
    baseline = methods.find(on_train, baseline, 'baseline')
  ref = rows[(reference, 'train')]
  lines = ['| method | runs | train | x baseline | shifted | flips per episode | upside down | '
           'cleared (blocks or features) | change in train return | '
           'P(> reference), train [95% CI] |',
           '|---|---|---|---|---|---|---|---|---|---|']
  # Every method trained on the reference's layout (on any, for a sweep without layouts).
  for method in sorted({m for m in on_train if m.layout == reference.layout
                        or not reference.layout}):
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
  on_train = [m for m, layout in rows if layout == 'train']
  for name in baselines:
    baseline = methods.find(on_train, name, 'summary baseline')
    by_layout[baseline.layout] = baseline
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
    baseline = by_layout.get(method.layout)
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
