r"""How the last 5-episode evaluation during training compares with the
100-episode final evaluation of the same policy on `train`, over every
archived run that has both (docs/runs/<sweep>/<run>/eval.csv, its last row,
and eval_train.json), to read the learning curves' swings as noise or not.

    python docs/experiments/adaptation_benchmark/noise.py > docs/experiments/adaptation_benchmark/noise.md
"""

import csv
import glob
import json
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))


def main():
  above = below = equal = 0
  for run in sorted(glob.glob(os.path.join(ROOT, 'docs', 'runs', '*', '*'))):
    curve, final = os.path.join(run, 'eval.csv'), os.path.join(run, 'eval_train.json')
    if not (os.path.isfile(curve) and os.path.isfile(final)):
      continue
    with open(curve) as f:
      rows = list(csv.DictReader(f))
    with open(final) as f:
      evaluation = json.load(f)
    if not rows or evaluation.get('episodes', 0) < 100:
      continue
    last, hundred = float(rows[-1]['return_mean']), evaluation['return_mean']
    above += last > hundred
    below += last < hundred
    equal += last == hundred
  print(f'Runs with both: {above + below + equal}; the last 5-episode evaluation lies above the '
        f'100-episode one on train in {above}, below it in {below}, equal in {equal}.')


if __name__ == '__main__':
  main()
