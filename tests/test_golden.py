"""Golden trajectories: every task, seeded, under fixed random actions,
gives the observations, rewards and episode metrics recorded in
tests/data/golden_trajectories.npz; and on every course, the torso placed
at points along it (random actions never reach a feature) reads the
nearest obstacle, the ground height, the features cleared and the
terrain ahead recorded there. A change meant only to make a task faster
must leave them as they were.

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
PROBE_X = np.arange(-1.0, 90.0, 0.173)  # m, along the course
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
  parts = {'obs': np.array(observations), 'reward': np.array(rewards),
           'metric_names': np.array(sorted(metrics)),
           'metrics': np.array([float(metrics[k]) for k in sorted(metrics)])}
  if hasattr(env.task, 'nearest_obstacle'):
    parts['probes'] = probes(env)
  return parts


def probes(env):
  """On a course: what the task reads with the torso moved to each of
  PROBE_X (the rest of the state as the trajectory left it)."""
  task, physics = env.task, env.physics
  rows = []
  for x in PROBE_X:
    physics.data.qpos[0] = x
    physics.forward()
    row = [task.torso_com_x(physics), *task.nearest_obstacle(physics),
           task.ground_height(physics), task.features_cleared(physics),
           task.is_over_block(physics)]
    if hasattr(task, 'terrain_ahead'):
      row += list(task.terrain_ahead(physics))
    rows.append(row)
  return np.array(rows, dtype=float)


@pytest.mark.parametrize('name', list(hier_composer.ALL_TASKS))
def test_each_task_reproduces_its_golden_trajectory(name):
  golden = np.load(GOLDEN)
  recorded = sorted(k.split('/', 1)[1] for k in golden.files if k.startswith(f'{name}/'))
  found = trajectory(name)
  assert sorted(found) == recorded
  np.testing.assert_array_equal(found.pop('metric_names'), golden[f'{name}/metric_names'])
  for part, values in found.items():
    np.testing.assert_allclose(values, golden[f'{name}/{part}'], rtol=1e-6, atol=1e-8,
                               err_msg=f'{name}: {part}')


if __name__ == '__main__':
  np.savez_compressed(GOLDEN, **{f'{name}/{part}': values
                                 for name in hier_composer.ALL_TASKS
                                 for part, values in trajectory(name).items()})
  print(f'wrote {GOLDEN}')
