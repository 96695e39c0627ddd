r"""The hurdles of the `hurdles` task's fixed layouts (`train`, layout seeds
0, 1 and 2): the tallest near the start, where a frozen library's runner
meets them first.

    python docs/experiments/adaptation_benchmark/hurdle_layouts.py > docs/experiments/adaptation_benchmark/hurdle_layouts.md
"""

import hier_composer

LAYOUT_SEEDS = (0, 1, 2)
FIRST = 7  # hurdles listed per layout
WITHIN = 65.0  # m: the tallest hurdle before this distance


def main():
  print('| layout seed | first hurdles: position (m), height (m) | tallest before '
        f'{WITHIN:.0f} m |')
  print('|---|---|---|')
  for seed in LAYOUT_SEEDS:
    env = hier_composer.load('hurdles', layout='train', train_layout_seed=seed, random_state=0)
    env.reset()
    features = env.task.arena.features
    entries = [features.entry(i) for i in range(features.num_blocks)]
    first = ', '.join(f'{front:.1f} ({height:.2f})' for front, height, _ in entries[:FIRST])
    near = [(height, front) for front, height, _ in entries if front < WITHIN]
    height, front = max(near)
    print(f'| {seed} | {first} | {height:.2f} at {front:.1f} |')


if __name__ == '__main__':
  main()
