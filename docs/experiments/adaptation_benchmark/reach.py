r"""Adaptation speed over the whole learning curve, from the archived runs.

The benchmark's target reads one point of the curves: the hierarchy's mean
return at 50k env steps, and the env steps the from-scratch learner (DDPG
with TD3's switches, arm `td3`) first reaches it in. That ratio moves with
the cut. This script gives it at other cuts, and the ratio over the whole
curve instead: for returns X at 25%, 50% and 75% of the terrain's best
final return (the aggregate's: the highest mean over an arm's runs of their
last evaluation) and, where another arm has that best, at 25%, 50% and 75%
of TD3's own final return, the env steps each arm's runs take to first reach X (the
first 5-episode evaluation at or above it; the median over the runs, a run
that never does counted as beyond its last evaluation, so the median can be
a bound; where it is the runs' first evaluation, 10k env steps, the arm
may have needed fewer, and the ratio is a lower bound), and TD3's median
over the arm's.

    python docs/experiments/adaptation_benchmark/reach.py \
        > docs/experiments/adaptation_benchmark/reach.md       # every terrain
    python docs/experiments/adaptation_benchmark/reach.py --terrain=hurdles

Reads only docs/runs/adapt_<terrain>/arm=<arm>-seed=<n>/eval.csv (and, for
the hurdles check at the end, the 100-episode evaluations beside them and
docs/runs/primitives_on_hurdles/).
"""

import argparse
import csv
import glob
import json
import os
import re

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
TERRAINS = ('hurdles', 'stairs', 'rough', 'gaps')
HIERARCHY = {'meta_rough': 'default library, frozen',
             'meta_rough_finetune': 'default library, fine-tuned'}
SCRATCH = 'td3'
FRACTIONS = (0.25, 0.5, 0.75)
CUTS = (30_000, 50_000, 70_000)


def curves(terrain):
  """{arm: [(steps, returns) per run]} of one terrain's sweep."""
  by_arm = {}
  for run in sorted(glob.glob(os.path.join(ROOT, 'docs', 'runs', f'adapt_{terrain}', 'arm=*'))):
    arm = re.match(r'arm=(.+)-seed=\d+$', os.path.basename(run)).group(1)
    with open(os.path.join(run, 'eval.csv')) as f:
      rows = list(csv.DictReader(f))
    steps = np.array([float(r['step']) for r in rows])
    returns = np.array([float(r['return_mean']) for r in rows])
    by_arm.setdefault(arm, []).append((steps, returns))
  return by_arm


def first_reach(curve, x):
  steps, returns = curve
  hit = np.flatnonzero(returns >= x)
  return float(steps[hit[0]]) if hit.size else None


def median_bounds(runs, x):
  """(low, high, reached, at_first): bounds on the median env steps to first
  reach x, how many runs reach it, and whether the median is the runs'
  first evaluation (then the true env steps may be fewer)."""
  reached = [first_reach(c, x) for c in runs]
  low = np.median([s if s is not None else c[0][-1] for s, c in zip(reached, runs)])
  high = np.median([s if s is not None else np.inf for s in reached])
  first = max(c[0][0] for c in runs)
  return float(low), float(high), sum(s is not None for s in reached), high <= first


def steps_text(low, high, at_first=False):
  if low == high:
    return (f'<= {low:,.0f} (first evaluation)' if at_first else f'{low:,.0f}')
  return f'beyond {low:,.0f}' if high == np.inf else f'{low:,.0f}-{high:,.0f}'


def ratio_text(scratch, arm, at_first=False):
  """TD3's median over the arm's, as bounds: (s_low, s_high) / (a_low, a_high);
  at least that where the arm's median is its first evaluation."""
  (s_low, s_high), (a_low, a_high) = scratch, arm
  if a_high == np.inf:
    return 'arm never reaches it'
  low, high = s_low / a_high, s_high / a_low
  if low == high:
    return f'>= {low:.1f}x' if at_first else f'{low:.1f}x'
  return f'> {low:.1f}x' if high == np.inf else f'{low:.1f}-{high:.1f}x'


def return_at(curve, step):
  steps, returns = curve
  return float(np.interp(step, steps, returns)) if steps[0] <= step <= steps[-1] else None


def report(terrain):
  by_arm = curves(terrain)
  finals = {arm: np.mean([r[-1] for _, r in runs]) for arm, runs in by_arm.items()}
  best_arm = max(finals, key=finals.get)
  best = finals[best_arm]
  print(f'## {terrain}\n')
  print(f'Best final return: {best:.1f} (arm {best_arm}); TD3 from scratch ends at '
        f'{finals[SCRATCH]:.1f} (mean of its {len(by_arm[SCRATCH])} runs\' last evaluations).\n')
  print('| arm | X | runs reaching X (arm / TD3) | arm: env steps to X | TD3: env steps to X '
        '| TD3 / arm |')
  print('|---|---|---|---|---|---|')
  levels = [(f'{f:.0%} of best ({f * best:.0f})', f * best) for f in FRACTIONS]
  if best_arm != SCRATCH:
    levels += [(f'{f:.0%} of TD3\'s final ({f * finals[SCRATCH]:.0f})', f * finals[SCRATCH])
               for f in FRACTIONS]
  for arm, name in HIERARCHY.items():
    for label, x in levels:
      a_low, a_high, a_n, a_first = median_bounds(by_arm[arm], x)
      s_low, s_high, s_n, _ = median_bounds(by_arm[SCRATCH], x)
      print(f'| {name} | {label} | {a_n}/{len(by_arm[arm])} / '
            f'{s_n}/{len(by_arm[SCRATCH])} | {steps_text(a_low, a_high, a_first)} | '
            f'{steps_text(s_low, s_high)} | '
            f'{ratio_text((s_low, s_high), (a_low, a_high), a_first)} |')
  print()
  print('The one-point ratio at other cuts (the arm\'s mean return at the cut; TD3\'s median '
        'env steps to first reach it, over the cut):\n')
  print('| arm | cut | arm\'s return there | TD3: env steps to it | x cut |')
  print('|---|---|---|---|---|')
  for arm, name in HIERARCHY.items():
    for cut in CUTS:
      target = float(np.mean([return_at(c, cut) for c in by_arm[arm]]))
      low, high, _, _ = median_bounds(by_arm[SCRATCH], target)
      ratio = (f'{low / cut:.1f}x' if low == high else
               f'> {low / cut:.1f}x' if high == np.inf else f'{low / cut:.1f}-{high / cut:.1f}x')
      print(f'| {name} | {cut:,} | {target:.1f} | {steps_text(low, high)} | {ratio} |')
  print()


def hurdles_check():
  """run_rough_600k alone against the frozen hierarchy on hurdles' training layout."""
  with open(os.path.join(ROOT, 'docs', 'runs', 'primitives_on_hurdles',
                         'run_rough_600k_train.json')) as f:
    alone = json.load(f)
  frozen = []
  for run in sorted(glob.glob(os.path.join(ROOT, 'docs', 'runs', 'adapt_hurdles',
                                           'arm=meta_rough-seed=*'))):
    with open(os.path.join(run, 'eval_train.json')) as f:
      frozen.append(json.load(f))
  pooled = np.mean([r for e in frozen for r in e['returns']])
  print(f'run_rough_600k alone on hurdles (train, {alone["episodes"]} episodes): '
        f'{alone["return_mean"]:.1f} +- {alone["return_std"]:.1f}; the frozen hierarchy over '
        f'the default library ({len(frozen)} runs x {frozen[0]["episodes"]} episodes, train): '
        f'{pooled:.1f}.')


def main():
  parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
  parser.add_argument('--terrain', choices=TERRAINS, action='append')
  args = parser.parse_args()
  for terrain in args.terrain or TERRAINS:
    report(terrain)
  if not args.terrain or 'hurdles' in args.terrain:
    hurdles_check()


if __name__ == '__main__':
  main()
