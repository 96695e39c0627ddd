r"""What the archived fine-tuned runs already say about the course ablation's
question, before its new arms finish.

The ablation's hierarchy_finetune arm reuses
docs/runs/rough_library_long_run/arm=finetune-seed=*. For each of those 5
runs: its return over the 100 final evaluation episodes on `train`, the
share of those episodes' env steps spent in run_rough_600k (the option
usage `usage/run_rough_600k_mean` of eval_train.json), their mean, and the
Pearson correlation of share with return over the 5 runs; and the same
from result.json (the last 5-episode evaluation during training), whose
share paired with the 100-episode return gives another r. Beside them, the
frozen runs' share (arm=frozen) and run_rough_600k's return alone on the
course (docs/runs/primitives_on_course/run_rough_600k_train.json).

    python docs/experiments/course_ablation/known.py > docs/experiments/course_ablation/known.md
"""

import glob
import json
import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
RUNS = os.path.join(ROOT, 'docs', 'runs', 'rough_library_long_run', 'arm=finetune-seed=*')
FROZEN = os.path.join(ROOT, 'docs', 'runs', 'rough_library_long_run', 'arm=frozen-seed=*')
ALONE = os.path.join(ROOT, 'docs', 'runs', 'primitives_on_course', 'run_rough_600k_train.json')
SHARE = 'usage/run_rough_600k_mean'


def main():
  rows = []
  for run in sorted(glob.glob(RUNS)):
    with open(os.path.join(run, 'eval_train.json')) as f:
      evaluation = json.load(f)
    with open(os.path.join(run, 'result.json')) as f:
      last = json.load(f)
    rows.append((os.path.basename(run), evaluation['episodes'], evaluation['return_mean'],
                 evaluation[SHARE], last['episodes'], last['return_mean'], last[SHARE]))
  print('| run | episodes | return on train | share of env steps in run_rough_600k | '
        'last evaluation during training: episodes, return, share |')
  print('|---|---|---|---|---|')
  for name, episodes, ret, share, last_episodes, last_ret, last_share in rows:
    print(f'| {name} | {episodes} | {ret:.1f} | {share:.1%} | {last_episodes}, {last_ret:.1f}, '
          f'{last_share:.1%} |')
  returns = np.array([r[2] for r in rows])
  shares = np.array([r[3] for r in rows])
  r = np.corrcoef(shares, returns)[0, 1]
  print()
  print(f'Share in run_rough_600k: {shares.min():.1%} to {shares.max():.1%}, mean '
        f'{shares.mean():.1%} over the {len(rows)} runs; Pearson r of share with return: '
        f'{r:.2f}.')
  last_returns = np.array([r[5] for r in rows])
  last_shares = np.array([r[6] for r in rows])
  print()
  print(f'From result.json (the last 5-episode evaluation): share {last_shares.min():.1%} to '
        f'{last_shares.max():.1%}, mean {last_shares.mean():.1%}; r with its own return '
        f'{np.corrcoef(last_shares, last_returns)[0, 1]:.2f}, with the 100-episode return on '
        f'train {np.corrcoef(last_shares, returns)[0, 1]:.2f}.')
  frozen = []
  for run in sorted(glob.glob(FROZEN)):
    with open(os.path.join(run, 'eval_train.json')) as f:
      frozen.append(json.load(f)[SHARE])
  with open(ALONE) as f:
    alone = json.load(f)
  print()
  print(f'Frozen (arm=frozen, {len(frozen)} runs): share {min(frozen):.1%} to {max(frozen):.1%}, '
        f'mean {np.mean(frozen):.1%}. run_rough_600k alone on train: {alone["return_mean"]:.1f} '
        f'over {alone["episodes"]} episodes; the fine-tuned runs: {returns.mean():.1f}.')


if __name__ == '__main__':
  main()
