r"""How many final evaluation episodes of each fine-tuned run end upside down.

For every archived run with fine-tuned options over the rough-ground
libraries (the sweeps below), each of its 100-episode evaluations
(eval_<layout>.json): upside_down_mean x episodes, the number of episodes
whose last state is upside down (upside_down is 0 or 1 per episode, so the
product is a whole number).

    python docs/experiments/composable_library/upside_down.py \
        > docs/experiments/composable_library/upside_down.md
"""

import glob
import json
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
SWEEPS = ('rough_library_long_run', 'rough_library_long_run_random',
          'rough_library_long_run_flip_aware', 'rough_library_long_run_flip_cost',
          'rough_library_finetune')
LAYOUTS = ('train', 'shifted', 'train@1', 'train@2')


def finetuned(run):
  with open(os.path.join(run, 'config.json')) as f:
    return json.load(f)['agent'].get('finetune', {}).get('enabled', False)


def main():
  print('| sweep | run | ' + ' | '.join(LAYOUTS) + ' | all layouts |')
  print('|---|---|' + '---|' * (len(LAYOUTS) + 1))
  totals = {}
  for sweep in SWEEPS:
    for run in sorted(glob.glob(os.path.join(ROOT, 'docs', 'runs', sweep, '*'))):
      if not os.path.isdir(run) or not finetuned(run):
        continue
      cells, upside, episodes = [], 0, 0
      for layout in LAYOUTS:
        path = os.path.join(run, f'eval_{layout}.json')
        if not os.path.exists(path):
          cells.append('-')
          continue
        with open(path) as f:
          evaluation = json.load(f)
        product = evaluation['upside_down_mean'] * evaluation['episodes']
        count = round(product)
        assert abs(product - count) < 1e-6, (path, product)
        cells.append(f'{count} of {evaluation["episodes"]}')
        upside += count
        episodes += evaluation['episodes']
      total = totals.setdefault(sweep, [0, 0, {}])
      total[0] += upside
      total[1] += episodes
      for layout, cell in zip(LAYOUTS, cells):
        if cell != '-':
          n, _, of = cell.split()
          got = total[2].setdefault(layout, [0, 0])
          got[0] += int(n)
          got[1] += int(of)
      print(f'| {sweep} | {os.path.basename(run)} | ' + ' | '.join(cells) +
            f' | {upside} of {episodes} |')
  print()
  print('| sweep | ' + ' | '.join(LAYOUTS) + ' | all layouts |')
  print('|---|' + '---|' * (len(LAYOUTS) + 1))
  for sweep, (upside, episodes, by_layout) in totals.items():
    cells = [f'{by_layout[l][0]} of {by_layout[l][1]}' if l in by_layout else '-'
             for l in LAYOUTS]
    print(f'| {sweep} | ' + ' | '.join(cells) + f' | {upside} of {episodes} |')


if __name__ == '__main__':
  main()
