"""Cost of the option layer per low-level step on the obstacle course.

Three loops over the same number of low-level steps, repeated `--repeats`
times (median reported) in one run, so their ratios hold on a noisy machine:

- env:      the obstacle task stepped with a fixed action (the floor);
- policy:   env plus one shipped primitive's actor per step, called
            directly (torch.inference_mode, one observation);
- options:  `OptionEnvironment` meta steps over the three shipped
            primitives, counted in low-level steps.

The layer's own overhead is options minus policy; the policy's cost is
policy minus env. Fine-tuning adds one DDPG update per low-level step
(benchmarks/train_speed.py measures that).

    python benchmarks/option_overhead.py [--steps 5000 --repeats 5]
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np
import torch

import hier_composer
from hier_composer.launch import factory
from hier_composer.launch.configs import experiment as experiment_config


def _env_loop(env, steps, policy=None):
  action = np.zeros(env.action_spec().shape, np.float32)
  ts = env.reset()
  start = time.perf_counter()
  for _ in range(steps):
    if policy is not None:
      action = policy.act(ts.observation)
    ts = env.step(action)
    if ts.last():
      ts = env.reset()
  return (time.perf_counter() - start) / steps


def _option_loop(meta, steps, seed):
  rng = np.random.RandomState(seed)
  meta.reset()
  meta.low_level_steps = 0
  start = time.perf_counter()
  while meta.low_level_steps < steps:
    if meta.step(rng.randint(len(meta.options))).last():
      meta.reset()
  return (time.perf_counter() - start) / meta.low_level_steps


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--steps', type=int, default=5000)
  parser.add_argument('--repeats', type=int, default=5)
  args = parser.parse_args()
  torch.set_num_threads(1)
  config = experiment_config.get_config('obstacles', 'dqn_meta')
  meta = factory.make_environment(config, seed=0)
  env = hier_composer.load('obstacles', random_state=0)
  policy = meta.options[0]
  times = {'env': [], 'policy': [], 'options': []}
  for r in range(args.repeats):
    times['env'].append(_env_loop(env, args.steps))
    times['policy'].append(_env_loop(env, args.steps, policy))
    times['options'].append(_option_loop(meta, args.steps, r))
  median = {k: 1e6 * statistics.median(v) for k, v in times.items()}
  for name, value in median.items():
    print(f'{name:8s} {value:7.1f} us per low-level step  {value / median["env"]:.2f}x env')
  print(f'policy inference: {median["policy"] - median["env"]:.1f} us per step; '
        f'option layer beyond it: {median["options"] - median["policy"]:.1f} us per step '
        f'({args.steps} steps, median of {args.repeats}, 1 torch thread)')


if __name__ == '__main__':
  main()
