"""Sweep wall time: 8 tiny runs on a local Ray against the same runs one
after another in this process, and Ray's start-up cost.

    python benchmarks/sweep_speed.py [--runs 8 --steps 1000]
"""

import argparse
import os
import shutil
import sys
import tempfile
import time

import ray
import torch

from hier_composer.launch import sweep

SWEEP = '''
import ml_collections

def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='ddpg', task='run', grid={{'seed': list(range({runs}))}},
      overrides={{'total_steps': {steps}, 'eval_every': {steps},
                 'checkpoint_every': {steps}, 'eval_episodes': 1, 'log_every': {steps},
                 'task': {{'time_limit': 5.0}},
                 'agent': {{'hidden_sizes': (64, 64), 'batch_size': 64,
                           'random_steps': 100, 'learning_starts': 100}}}},
      cpus=1))
'''


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--runs', type=int, default=8)
  parser.add_argument('--steps', type=int, default=1000)
  args = parser.parse_args()
  root = tempfile.mkdtemp(prefix='sweep_speed_')
  path = os.path.join(root, 'bench.py')
  with open(path, 'w') as f:
    f.write(SWEEP.format(runs=args.runs, steps=args.steps))
  spec = sweep.load_sweep(path)

  torch.set_num_threads(1)
  start = time.perf_counter()
  for name, assignment in sweep.expand(spec):
    sweep.run_one(spec, name, assignment, os.path.join(root, 'sequential'))
  sequential = time.perf_counter() - start

  start = time.perf_counter()
  ray.init(address='local', num_cpus=os.cpu_count(), include_dashboard=False)
  ray.get(ray.remote(lambda: None).remote())
  ray.shutdown()
  startup = time.perf_counter() - start

  start = time.perf_counter()
  errors = sweep.run_sweep(path, os.path.join(root, 'ray'))
  parallel = time.perf_counter() - start
  shutil.rmtree(root)
  if errors:
    sys.exit(f'error: runs failed: {sorted(errors)}')
  print(f'{args.runs} runs of {args.steps} DDPG steps on {os.cpu_count()} cores')
  print(f'one after another: {sequential:7.1f} s')
  print(f'Ray sweep:         {parallel:7.1f} s  (speed-up {sequential / parallel:.2f}x, '
        'Ray start-up included)')
  print(f'Ray start-up and shutdown alone: {startup:.1f} s')


if __name__ == '__main__':
  main()
