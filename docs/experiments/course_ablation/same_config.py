r"""Checks that the archived fine-tuned runs the ablation reuses for its
hierarchy_finetune arm (docs/runs/rough_library_long_run/arm=finetune-seed=*)
were trained with the config launch/sweeps/course_ablation.py gives that arm
now, but for keys added since at their defaults.

    python docs/experiments/course_ablation/same_config.py

Prints, per seed, every key whose value differs (a key missing from the
archived config.json reads <absent>); exits 1 if any differs other than
ADDED_SINCE.
"""

import json
import os
import sys

from hier_composer.launch import sweep as sweep_lib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
ADDED_SINCE = {'task.flip_penalty': 0.0, 'agent.finetune.compile_update': False,
               'agent.residual.learner.compile_update': False, 'agent.meta_policy': 'dqn'}


def flat(tree, prefix=''):
  for key, value in tree.items():
    if isinstance(value, dict):
      yield from flat(value, f'{prefix}{key}.')
    else:
      yield prefix + key, list(value) if isinstance(value, tuple) else value


def main():
  sweep = sweep_lib.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', 'course_ablation.py'))
  unexpected = False
  for seed in range(5):
    new = dict(flat(json.loads(sweep_lib.build_config(
        sweep, {'arm': 'hierarchy_finetune', 'seed': seed}).to_json())))
    with open(os.path.join(ROOT, 'docs', 'runs', 'rough_library_long_run',
                           f'arm=finetune-seed={seed}', 'config.json')) as f:
      old = dict(flat(json.load(f)))
    differ = {k: (old.get(k, '<absent>'), new.get(k, '<absent>'))
              for k in sorted(set(old) | set(new)) if old.get(k, '<absent>') != new.get(k, '<absent>')}
    print(f'seed {seed}: {differ}')
    unexpected |= any(k not in ADDED_SINCE or v != ('<absent>', ADDED_SINCE[k])
                      for k, v in differ.items())
  sys.exit(1 if unexpected else 0)


if __name__ == '__main__':
  main()
