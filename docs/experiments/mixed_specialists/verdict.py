r"""The mixed-course experiment's pre-registered targets, each met, missed
or not yet known, with its figure.

Each run's score is its mean over its 100 final evaluation episodes
(evaluation seed 12345); an arm's score is the mean of its run means, with
a 95% bootstrap interval over its runs. A ratio's interval resamples the
runs of both arms. A target whose arms lack planned runs is given "so far".

Run folders: docs/runs/mixed/arm=<arm>-seed=<n> (dense reward) and
docs/runs/mixed_sparse/arm=<arm>-seed=<n> (sparse: the return is the
features cleared).

    python docs/experiments/mixed_specialists/verdict.py > docs/experiments/mixed_specialists/verdict.md
"""

import glob
import json
import os

import numpy as np

from hier_composer.launch import stats
from hier_composer.launch.results import tables

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
RUNS = os.path.join(ROOT, 'docs', 'runs')
# Seeds each arm is to have (the experiment's plan).
PLANNED = {'specialists_finetune': 5, 'specialists_frozen': 3, 'default_library_finetune': 3,
           'random_choice_specialists': 3, 'runner_warm_td3': 5, 'td3_transfer': 3,
           'td3_scratch': 5, 'generalist_equal_steps': 3}
PLANNED_SPARSE = {'specialists_finetune': 3, 'runner_warm_td3': 3, 'td3_scratch': 3}
A = 'specialists_finetune'
HELD_OUT = ('shifted', 'train@1', 'train@2', 'wide_spacing', 'tight_spacing', 'no_pits',
            'hurdles_and_pits')
# Each specialist's own kind of feature on `mixed` (hier_composer.tasks.terrain.KINDS).
SPECIALIST_KIND = {'hurdles_td3': 'hurdle', 'gaps_td3': 'gap', 'stairs_td3': 'step'}
THRESHOLD = 0.75
REPS = 2000


def evaluations(sweep, arm, layout):
  """[evaluation summary] of the arm's finished runs on `layout`."""
  found = []
  for run in sorted(glob.glob(os.path.join(RUNS, sweep, f'arm={arm}-seed=*'))):
    path = os.path.join(run, f'eval_{layout}.json')
    if os.path.exists(path):
      with open(path) as f:
        found.append(json.load(f))
  return found


def run_means(sweep, arm, layout, key=None):
  """The arm's run means on `layout`: of the episodes' returns, or of the
  summary's `key` (e.g. 'features_cleared_mean')."""
  return np.array([e[key] if key else np.mean(e['returns'])
                   for e in evaluations(sweep, arm, layout)])


NO_INTERVAL = '(no interval: one run of an arm)'


def interval(bounds, digits, *arms):
  """'[low, high]' of `bounds()`, or NO_INTERVAL where an arm has one run
  (a bootstrap over one run is no interval)."""
  if min(arm.size for arm in arms) < 2:
    return NO_INTERVAL
  low, high = bounds()
  return f'[{low:.{digits}f}, {high:.{digits}f}]'


def mean_ci(values):
  ci = interval(lambda: stats.stratified_bootstrap_ci(values, statistic=np.mean), 1, values)
  return f'{np.mean(values):.1f} {ci}'


def ratio_ci(a, x, seed=0):
  """mean(a) / mean(x) and its 95% bootstrap interval (runs resampled
  within each arm)."""
  rng = np.random.RandomState(seed)
  samples = [np.mean(rng.choice(a, a.size)) / np.mean(rng.choice(x, x.size))
             for _ in range(REPS)]
  return float(np.mean(a) / np.mean(x)), tuple(np.quantile(samples, [0.025, 0.975]))


def completeness(runs, planned):
  """'' when every planned run is in, else ' so far (n of m runs)'."""
  missing = [f'{arm} {n} of {planned[arm]}' for arm, n in runs.items() if n < planned[arm]]
  return f' so far ({"; ".join(missing)} runs)' if missing else ''


def unknown(arms, *values):
  """The verdict cell of a target whose arms have no runs yet."""
  lacking = [arm for arm, v in zip(arms, values) if not v.size]
  return f'not yet known (no runs of {" or ".join(lacking)} yet)'


def ratio_target(name, a, x, needed, arms, planned, strictly=False):
  """A table row: target `name`, ratio mean(a)/mean(x) at least `needed`
  (`strictly`: above it)."""
  if not a.size or not x.size:
    return f'| {name} | - | {unknown(arms, a, x)} |'
  ratio, bounds = ratio_ci(a, x)
  met = 'met' if ratio > needed or (ratio == needed and not strictly) else 'missed'
  return (f'| {name} | {ratio:.2f}x {interval(lambda: bounds, 2, a, x)} | {met}'
          f'{completeness(dict(zip(arms, (a.size, x.size))), planned)} |')


def improvement_target(name, a, x, arms, planned):
  if not a.size or not x.size:
    return f'| {name} | - | {unknown(arms, a, x)} |'
  p = stats.probability_of_improvement(a, x)
  ci = interval(lambda: stats.probability_of_improvement_ci(a, x), 2, a, x)
  met = 'met' if p >= THRESHOLD else 'missed'
  return (f'| {name} | P = {p:.2f} {ci} | {met}'
          f'{completeness(dict(zip(arms, (a.size, x.size))), planned)} |')


def specialisation(summaries):
  """(peak_line, peaks, lead_line, leads): each specialist's share of the
  env steps at each kind of segment (tables.usage_by_kind: the option layer's
  `steps_at/<kind>/<option>_mean`, means over the runs). The target reads
  two ways, both reported: `peaks`, each specialist's share is highest at
  its own kind; `leads`, at its own kind each specialist is the option used
  most. None where no usage is recorded."""
  per_kind = ({kind: shares for kind, (_, shares) in tables.usage_by_kind(summaries).items()}
              if summaries else {})
  if not per_kind:
    return ('no option usage by kind recorded', None) * 2
  peak_parts, lead_parts, peaks, leads = [], [], True, True
  for option, own in SPECIALIST_KIND.items():
    by_kind = {kind: s.get(option, 0.0) for kind, s in per_kind.items()}
    top = max(by_kind, key=by_kind.get)
    there = per_kind.get(own, {})
    leader = max(there, key=there.get) if there else '-'
    peaks &= top == own
    leads &= leader == option
    peak_parts.append(f'{option} {by_kind.get(own, 0.0):.2f} at {own}, its most at {top} '
                      f'{by_kind[top]:.2f}')
    lead_parts.append(f'at {own} {leader} {there.get(leader, 0.0):.3f}'
                      + ('' if leader == option else f' ({option} {there.get(option, 0.0):.3f})'))
  return '; '.join(peak_parts), peaks, '; '.join(lead_parts), leads


def outcome(rows):
  """One line counting the target rows met, missed and not yet known."""
  counts = {'met': 0, 'missed': 0, 'not yet known': 0}
  for row in rows:
    verdict = row.rstrip(' |').rsplit(' | ', 1)[1]
    counts[next(v for v in counts if verdict.startswith(v))] += 1
  return ('Targets so far: ' + ', '.join(f'{n} {v}' for v, n in counts.items())
          + f' (of {len(rows)}; "so far" where an arm lacks planned runs).')


def main():
  print('Per-run mean return over 100 final evaluation episodes (seed 12345) on '
        '`train`, dense reward; mean of run means with a 95% bootstrap interval:\n')
  print('| arm | runs | mean [95% CI] | per run |')
  print('|---|---|---|---|')
  train = {arm: run_means('mixed', arm, 'train') for arm in PLANNED}
  for arm, values in train.items():
    if not values.size:
      print(f'| {arm} | 0 of {PLANNED[arm]} | - | - |')
    else:
      print(f'| {arm} | {values.size} of {PLANNED[arm]} | {mean_ci(values)} | '
            f'{", ".join(f"{v:.1f}" for v in values)} |')
  a = train[A]
  rows = [ratio_target(f'{A} >= 1.5x td3_scratch', a, train['td3_scratch'], 1.5,
                       (A, 'td3_scratch'), PLANNED)]
  flat = ('runner_warm_td3', 'td3_transfer')
  warm = [arm for arm in flat if train[arm].size]
  better = max(warm, key=lambda arm: np.mean(train[arm])) if warm else 'runner_warm_td3'
  # Which arm is the better one is itself "so far" until both have their runs.
  so_far = 'so far ' if completeness({arm: train[arm].size for arm in flat}, PLANNED) else ''
  rows.append(ratio_target(f'{A} >= 1.2x the better of runner_warm_td3 / td3_transfer '
                           f'({so_far}{better})', a, train[better], 1.2, (A, better),
                           PLANNED))
  rows.append(ratio_target(f'{A} >= 1.0x generalist_equal_steps', a,
                           train['generalist_equal_steps'], 1.0,
                           (A, 'generalist_equal_steps'), PLANNED))
  for arm in ('random_choice_specialists', 'specialists_frozen'):
    rows.append(improvement_target(f'{A} beats {arm} with P(A > X) >= 0.75', a,
                                   train[arm], (A, arm), PLANNED))
  for layout in HELD_OUT:
    held = run_means('mixed', A, layout)
    if not held.size:
      rows.append(f'| {A} on {layout} >= 90% of train | - | not yet known |')
      continue
    share = np.mean(held) / np.mean(a)
    rows.append(f'| {A} on {layout} >= 90% of train | {share:.0%} ({np.mean(held):.1f} of '
                f'{np.mean(a):.1f}) | {"met" if share >= 0.9 else "missed"}'
                f'{completeness({A: held.size}, PLANNED)} |')
  sparse = {arm: run_means('mixed_sparse', arm, 'train', 'features_cleared_mean')
            for arm in PLANNED_SPARSE}
  rows.append(ratio_target(f'sparse: {A} >= 3x td3_scratch (features cleared)', sparse[A],
                           sparse['td3_scratch'], 3.0, (A, 'td3_scratch'), PLANNED_SPARSE))
  rows.append(ratio_target(f'sparse: {A} above runner_warm_td3 (features cleared)',
                           sparse[A], sparse['runner_warm_td3'], 1.0,
                           (A, 'runner_warm_td3'), PLANNED_SPARSE, strictly=True))
  peak_line, peaks, lead_line, leads = specialisation(evaluations('mixed', A, 'train'))
  done = completeness({A: a.size}, PLANNED) if peaks is not None else ''
  for target, line, met in (
      ('each specialist used most at its own kind of segment (its share highest there)',
       peak_line, peaks),
      ('each specialist the option used most at its own kind of segment', lead_line, leads)):
    verdict = 'not yet known' if met is None else ('met' if met else 'missed')
    rows.append(f'| {target} | {line} | {verdict}{done} |')

  print('\nTargets (pre-registered):\n')
  print('| target | figure | verdict |')
  print('|---|---|---|')
  print('\n'.join(rows))
  print(f'\n{outcome(rows)}')


if __name__ == '__main__':
  main()
