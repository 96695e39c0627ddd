r"""The course ablation's verdict, by its pre-registered rule.

Composition is credited only if `hierarchy_finetune` (A) beats each of
`runner_only_finetune`, `runner_copies_finetune`, `runner_warm_td3` and
`random_choice_finetune` with P(A > X) >= 0.75 and the 95% bootstrap
interval of P(A > X) above 0.5, on `train` (each run's mean return over its
100 final evaluation episodes; `shifted` beside it). P(A > X) is also given
against the TD3 baseline, and, where the library-seed runs exist, the
spread of A across pre-training seeds of the library beside the spread
across meta-controller seeds of one library.

Run folders: docs/runs/course_ablation/arm=<arm>-seed=<n> (the new arms),
docs/runs/course_ablation_libraries/arm=hierarchy_library<k>-seed=<n> (the
library seeds), docs/runs/rough_library_long_run/arm=finetune-seed=<n>
(A on the shipped library), docs/runs/baseline_td3/seed=<n>-layout=train.

    python docs/experiments/course_ablation/verdict.py > docs/experiments/course_ablation/verdict.md
"""

import glob
import json
import os

import numpy as np

from hier_composer.launch import stats

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
RUNS = os.path.join(ROOT, 'docs', 'runs')
ARMS = {
    'hierarchy_finetune': 'rough_library_long_run/arm=finetune-seed=*',
    'runner_only_finetune': 'course_ablation/arm=runner_only_finetune-seed=*',
    'runner_copies_finetune': 'course_ablation/arm=runner_copies_finetune-seed=*',
    'runner_warm_td3': 'course_ablation/arm=runner_warm_td3-seed=*',
    'random_choice_finetune': 'course_ablation/arm=random_choice_finetune-seed=*',
    'TD3 baseline': 'baseline_td3/seed=*-layout=train',
}
# The rule's arms (the baseline is reported, not part of the rule).
RULE = ('runner_only_finetune', 'runner_copies_finetune', 'runner_warm_td3',
        'random_choice_finetune')
# Seeds each arm is to have (the ablation's plan).
PLANNED = {'hierarchy_finetune': 5, 'runner_only_finetune': 5, 'runner_copies_finetune': 3,
           'runner_warm_td3': 5, 'random_choice_finetune': 5, 'TD3 baseline': 5}
LIBRARY_SEEDS = {  # the library pre-trained again with another seed
    'library seed 1': 'course_ablation_libraries/arm=hierarchy_library1-seed=*',
    'library seed 2': 'course_ablation_libraries/arm=hierarchy_library2-seed=*',
}
THRESHOLD = 0.75


def run_means(pattern, layout):
  """{run folder name: mean return over its final evaluation on `layout`}
  for the finished runs matching `pattern`."""
  means = {}
  for run in sorted(glob.glob(os.path.join(RUNS, pattern))):
    path = os.path.join(run, f'eval_{layout}.json')
    if os.path.exists(path):
      with open(path) as f:
        means[os.path.basename(run)] = float(np.mean(json.load(f)['returns']))
  return means


def best_case(a, x, missing):
  """P(A > X) at its highest over X's `missing` runs to come: each below
  every run of A. Under THRESHOLD, the rule fails whatever they return."""
  return stats.probability_of_improvement(a, np.concatenate([x, np.full(missing, -np.inf)]))


def runs_so_far(train):
  """One line: each arm's mean of run means on `train`, its runs of those
  planned and its range (the line the README quotes)."""
  parts = []
  for arm in ARMS:
    values = list(train[arm].values())
    if not values:
      parts.append(f'{arm} no runs yet (0 of {PLANNED[arm]})')
    elif len(values) == 1:
      parts.append(f'{arm} {values[0]:.1f} (1 of {PLANNED[arm]})')
    else:
      parts.append(f'{arm} {np.mean(values):.1f} ({len(values)} of {PLANNED[arm]} runs, '
                   f'{min(values):.1f} to {max(values):.1f})')
  return 'Runs so far, mean return on train: ' + '; '.join(parts) + '.'


def main():
  print('Per-run mean return over 100 final evaluation episodes (seed 12345); '
        'runs finished of those planned:\n')
  print('| arm | runs | train: mean of run means | per run (train) | shifted: mean of run means |')
  print('|---|---|---|---|---|')
  train = {arm: run_means(p, 'train') for arm, p in ARMS.items()}
  shifted = {arm: run_means(p, 'shifted') for arm, p in ARMS.items()}
  for arm in ARMS:
    values = list(train[arm].values())
    if not values:
      print(f'| {arm} | 0 of {PLANNED[arm]} | - | - | - |')
      continue
    shift = list(shifted[arm].values())
    shift_cell = f'{np.mean(shift):.1f}' if shift else '-'
    print(f'| {arm} | {len(values)} of {PLANNED[arm]} | {np.mean(values):.1f} | '
          f'{", ".join(f"{v:.1f}" for v in values)} | {shift_cell} |')
  print('\nP(hierarchy_finetune > X) over run means, with its 95% bootstrap interval:\n')
  print('| X | layout | runs of X | P(A > X) | 95% CI | rule met (>= 0.75, CI above 0.5) |')
  print('|---|---|---|---|---|---|')
  met, figures, failing = {}, {}, []
  layouts = (('train', train), ('shifted', shifted))
  hierarchy = {layout: np.array(list(means['hierarchy_finetune'].values()))
               for layout, means in layouts}
  for arm in list(RULE) + ['TD3 baseline']:
    for layout, means in layouts:
      x, a = np.array(list(means[arm].values())), hierarchy[layout]
      if not x.size:
        print(f'| {arm} | {layout} | 0 | - | - | not yet known |')
        continue
      p = stats.probability_of_improvement(a, x)
      low, high = stats.probability_of_improvement_ci(a, x)
      verdict = 'yes' if p >= THRESHOLD and low > 0.5 else 'no'
      missing = PLANNED[arm] - x.size
      best = best_case(a, x, missing) if missing > 0 else None
      if best is None:
        status, fails = verdict, verdict == 'no'
      elif best < THRESHOLD:
        status, fails = (f'no, decided (at best {best:.2f}, if the {missing} missing run'
                         f'{"s" if missing > 1 else ""} fell below every A run)'), True
      else:
        status, fails = f'{verdict} so far', False
      if arm in RULE and layout == 'train':
        met[arm] = status
        if fails:
          failing.append(arm)
        figures[arm] = (f'{p:.2f} [{low:.2f}, {high:.2f}] over {x.size} of {PLANNED[arm]} runs' +
                        (f', at most {best:.2f} whatever the rest return'
                         if best is not None else ''))
      print(f'| {arm} | {layout} | {x.size} of {PLANNED[arm]} | {p:.2f} | '
            f'[{low:.2f}, {high:.2f}] | {status} |')
  print()
  print(runs_so_far(train))
  print()
  if all(met.get(arm) == 'yes' for arm in RULE):
    print('Verdict: composition credited (the rule holds against every arm).')
  elif failing:
    print('Verdict: composition not credited on the block course: hierarchy_finetune '
          'does not beat ' + '; nor '.join(
              f'{arm} (P(A > X) {figures[arm]})' for arm in failing) + '.')
  else:
    print('Verdict: not yet known: ' + ', '.join(
        f'{arm} {met.get(arm, "no runs")}' for arm in RULE) + '.')
  libraries = {name: run_means(p, 'train') for name, p in LIBRARY_SEEDS.items()}
  if any(libraries.values()):
    print('\nSpread of hierarchy_finetune across pre-training seeds of the library '
          '(train, run means):\n')
    print('| library | meta seeds | run means | mean | std over meta seeds |')
    print('|---|---|---|---|---|')
    per_library = {'library seed 0 (shipped)': train['hierarchy_finetune'], **libraries}
    for name, means in per_library.items():
      values = list(means.values())
      if values:
        print(f'| {name} | {len(values)} | {", ".join(f"{v:.1f}" for v in values)} | '
              f'{np.mean(values):.1f} | {np.std(values):.1f} |')
    centres = [np.mean(list(m.values())) for m in per_library.values() if m]
    print(f'\nStd of the library means: {np.std(centres):.1f} over {len(centres)} libraries.')


if __name__ == '__main__':
  main()
