"""Environment throughput: this project's tasks against the suite cheetah.

Every figure comes from one run on one machine, repeated `--repeats` times
(median reported), so the ratios are meaningful even on a noisy machine.
Tasks are compared with the suite at the suite's control timestep (0.01 s,
one physics step per control step); the default 0.05 s timing is reported
as physics steps/s.

    python benchmarks/env_speed.py [--steps 5000 --repeats 5]
"""

import argparse
import statistics
import time

import numpy as np

import hier_composer
from dm_control import suite
import mujoco


def _env_steps_per_second(env, steps, seed):
  rng = np.random.RandomState(seed)
  spec = env.action_spec()
  actions = rng.uniform(spec.minimum, spec.maximum, size=(steps,) + spec.shape)
  env.reset()
  start = time.perf_counter()
  for action in actions:
    if env.step(action).last():
      env.reset()
  return steps / (time.perf_counter() - start)


def _raw_mj_step_per_second(steps):
  physics = suite.load('cheetah', 'run').physics
  model, data = physics.model.ptr, physics.data.ptr
  start = time.perf_counter()
  for _ in range(steps):
    mujoco.mj_step(model, data)
  return steps / (time.perf_counter() - start)


def _reset_ms(env, resets):
  env.reset()
  start = time.perf_counter()
  for _ in range(resets):
    env.reset()
  return 1e3 * (time.perf_counter() - start) / resets


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--steps', type=int, default=5000)
  parser.add_argument('--repeats', type=int, default=5)
  parser.add_argument('--resets', type=int, default=200)
  args = parser.parse_args()

  suite_env = suite.load('cheetah', 'run', task_kwargs={'random': 0})
  envs = {f'{name} @0.01s': hier_composer.load(
      name, control_timestep=0.01, time_limit=10.0, random_state=0)
          for name in hier_composer.ALL_TASKS}
  envs.update({f'{name} @0.05s': hier_composer.load(name, random_state=0)
               for name in ('run', 'obstacles')})
  rates = {'suite cheetah-run': [], 'raw mj_step': []}
  rates.update({name: [] for name in envs})
  for repeat in range(args.repeats):
    rates['suite cheetah-run'].append(
        _env_steps_per_second(suite_env, args.steps, repeat))
    rates['raw mj_step'].append(_raw_mj_step_per_second(args.steps))
    for name, env in envs.items():
      rates[name].append(_env_steps_per_second(env, args.steps, repeat))
  median = {name: statistics.median(r) for name, r in rates.items()}
  suite_rate = median['suite cheetah-run']
  print(f'{"environment":28s} {"ctrl steps/s":>12s} {"phys steps/s":>12s} '
        f'{"x suite":>8s}')
  for name, rate in median.items():
    substeps = 5 if name.endswith('@0.05s') else 1
    print(f'{name:28s} {rate:12.0f} {rate * substeps:12.0f} '
          f'{rate * substeps / suite_rate:8.2f}')
  for name, defaults in hier_composer.TASK_DEFAULTS.items():
    course = 'layout' in defaults
    env = hier_composer.load(name, random_state=0, **({'layout': 'random'} if course else {}))
    print(f'reset {name}: {_reset_ms(env, args.resets):.2f} ms'
          + (' (a new random layout each reset)' if course else ''))
  print(f'(median of {args.repeats} repeats of {args.steps} random-action steps; '
        '"x suite" compares physics steps/s)')


if __name__ == '__main__':
  main()
