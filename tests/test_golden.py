"""Golden trajectories: every task, seeded, under fixed random actions,
gives the observations, rewards and episode metrics recorded in
tests/data/golden_trajectories.npz. A change meant only to make a task
faster must leave them as they were.

    python -m tests.test_golden   # records them anew (after a deliberate change)

The horizon is short so that floating-point differences between machines
(MuJoCo's SIMD paths) cannot grow through the dynamics past the tolerance.
"""

import os

import numpy as np
import pytest

import hier_composer

GOLDEN = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data',
                      'golden_trajectories.npz')
STEPS = 60  # control steps (3 s)
TASK_SEED, ACTION_SEED = 3, 0


def trajectory(name):
  """{'obs', 'reward', 'metrics'} of `STEPS` control steps of task `name`."""
  env = hier_composer.load(name, random_state=TASK_SEED)
  spec = env.action_spec()
  actions = np.random.RandomState(ACTION_SEED).uniform(spec.minimum, spec.maximum,
                                                       size=(STEPS,) + spec.shape)
  env.reset()
  observations, rewards = [], []
  for action in actions:
    step = env.step(action)
    observations.append(np.concatenate([np.ravel(v) for v in step.observation.values()]))
    rewards.append(step.reward)
  metrics = env.episode_metrics()
  return {'obs': np.array(observations), 'reward': np.array(rewards),
          'metrics': np.array([float(metrics[k]) for k in sorted(metrics)])}


@pytest.mark.parametrize('name', list(hier_composer.ALL_TASKS))
def test_each_task_reproduces_its_golden_trajectory(name):
  golden = np.load(GOLDEN)
  for part, values in trajectory(name).items():
    np.testing.assert_allclose(values, golden[f'{name}/{part}'], rtol=1e-6, atol=1e-8,
                               err_msg=f'{name}: {part}')


if __name__ == '__main__':
  np.savez_compressed(GOLDEN, **{f'{name}/{part}': values
                                 for name in hier_composer.ALL_TASKS
                                 for part, values in trajectory(name).items()})
  print(f'wrote {GOLDEN}')
