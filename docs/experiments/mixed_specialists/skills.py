r"""The terrain specialists against the runner they started from: each on its
own terrain's fixed `train` layout (the sweep's final evaluation, seed
12345) and on `mixed`'s `train` layout (the card's, seed 54321), 100
episodes each, beside `run_rough_600k` evaluated the same way
(runner_reference.sh).

Reads docs/runs/terrain_specialists/seed=0-task=<terrain>/eval_train.json,
checkpoints/terrains/<terrain>_td3.json and
docs/runs/specialists_reference/run_rough_600k_on_<task>.json.

    python docs/experiments/mixed_specialists/skills.py > docs/experiments/mixed_specialists/skills.md
"""

import json
import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
TERRAINS = ('hurdles', 'gaps', 'stairs')
RUNNER = 'run_rough_600k'


def _read(*parts):
  path = os.path.join(ROOT, *parts)
  if not os.path.exists(path):
    return None
  with open(path) as f:
    return json.load(f)


def cell(summary):
  """'mean +- std (features cleared, share of episodes in a pit, upside down)'."""
  if summary is None:
    return '-'
  returns = summary.get('returns')
  mean, std = ((np.mean(returns), np.std(returns)) if returns is not None else
               (summary['return_mean'], summary['return_std']))
  return (f'{mean:.1f} +- {std:.1f} ({summary["features_cleared_mean"]:.1f} cleared, '
          f'{summary["fell_in_gap_mean"]:.0%} pit, {summary["upside_down_mean"]:.0%} '
          'upside down)')


def main():
  print('Return mean +- std over 100 episodes (features cleared per episode, share of '
        'episodes ending in a pit, share ending upside down):\n')
  print(f'| skill | own env steps | on its terrain (`train`, seed 12345) | {RUNNER} there | '
        f'on `mixed` (`train`, seed 54321) | {RUNNER} on `mixed` |')
  print('|---|---|---|---|---|---|')
  runner_mixed = _read('docs', 'runs', 'specialists_reference', f'{RUNNER}_on_mixed.json')
  for terrain in TERRAINS:
    own = _read('docs', 'runs', 'terrain_specialists', f'seed=0-task={terrain}',
                'eval_train.json')
    card = _read('checkpoints', 'terrains', f'{terrain}_td3.json')
    runner = _read('docs', 'runs', 'specialists_reference', f'{RUNNER}_on_{terrain}.json')
    steps = (f'{card["env_steps"]:,} (+{card["pretraining_env_steps"]:,} of {RUNNER})'
             if card else 'not trained yet')
    mixed = card['also_evaluated_on'].get('mixed') if card else None
    print(f'| {terrain}_td3 | {steps} | {cell(own)} | {cell(runner)} | {cell(mixed)} | '
          f'{cell(runner_mixed)} |')


if __name__ == '__main__':
  main()
