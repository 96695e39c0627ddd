"""A two-run sweep of a few hundred steps: checks a Ray set-up end to end."""

import ml_collections


def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='ddpg',
      task='run',
      grid={'seed': [0, 1]},
      overrides={
          'total_steps': 300, 'eval_every': 300, 'checkpoint_every': 100,
          'eval_episodes': 1, 'log_every': 100,
          'task': {'time_limit': 5.0},
          'agent': {'hidden_sizes': (32, 32), 'batch_size': 32,
                    'random_steps': 100, 'learning_starts': 100},
      },
      evaluate_on=(),
      cpus=1,
  ))
