"""Sweep files for launch/sweep.py."""

import ml_collections


def meta_variant(total_steps, agent_overrides, eval_every):
  """A meta-controller variant on the training course: 5 seeds of
  `total_steps` env steps, evaluated every `eval_every` env steps and, at
  the end, like Table 1 (100 episodes on `train` and `shifted`), fp32
  matmuls like the Table 1 runs it is compared with."""
  return ml_collections.ConfigDict(dict(
      agent='dqn_meta',
      task='obstacles',
      grid={'seed': [0, 1, 2, 3, 4]},
      overrides={
          'total_steps': total_steps, 'eval_every': eval_every,
          'checkpoint_every': eval_every,
          'matmul_precision': 'highest',
          'task': {'layout': 'train'},
          'agent': agent_overrides,
      },
      evaluate_on=('train', 'shifted'),
      evaluate_episodes=100,
      cpus=1,
  ))
