"""Interruptible options (issue 5, variant a): the meta-controller decides
every 5 env steps instead of 10; 5 seeds on the training course, 40k meta
steps (200k env steps, the frozen runs' budget), evaluated like Table 1."""

import ml_collections


def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='dqn_meta',
      task='obstacles',
      grid={'seed': [0, 1, 2, 3, 4]},
      overrides={
          'total_steps': 40_000, 'eval_every': 4_000, 'checkpoint_every': 4_000,
          'matmul_precision': 'highest',    # as the Table 1 runs
          'task': {'layout': 'train'},
          'agent': {'interrupt_every': 5},
      },
      evaluate_on=('train', 'shifted'),
      evaluate_episodes=100,
      cpus=1,
  ))
