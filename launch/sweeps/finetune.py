"""Fine-tuning the primitives while the meta-controller learns (issue 5,
variant b): 5 seeds on the training course, 10k meta steps (100k env steps,
half the frozen runs' budget), evaluated like Table 1."""

import ml_collections


def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='dqn_meta',
      task='obstacles',
      grid={'seed': [0, 1, 2, 3, 4]},
      overrides={
          'total_steps': 10_000, 'eval_every': 2_000, 'checkpoint_every': 2_000,
          'matmul_precision': 'highest',    # as the Table 1 runs
          'task': {'layout': 'train'},
          'agent': {'finetune': {'enabled': True}},
      },
      evaluate_on=('train', 'shifted'),
      evaluate_episodes=100,
      cpus=1,
  ))
