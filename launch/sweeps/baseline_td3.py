"""The from-scratch baseline with TD3's three switches on the DDPG agent
(clipped double-Q, target smoothing 0.2, policy delay 2): 5 seeds on the
fixed training course and on random courses, 300k env steps each (Table 1's
budget and evaluation cadence), evaluated like the library sweeps (launch/sweeps/rough_library.py).
If it beats Table 1's DDPG baseline, it is the baseline the hierarchy is
compared with. fp32 matmuls, as the Table 1 runs."""

import ml_collections

from hier_composer.launch.sweeps import TD3_SWITCHES
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON


def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='ddpg',
      task='obstacles',
      grid={'task': {'layout': ['train', 'random']}, 'seed': [0, 1, 2, 3, 4]},
      overrides={
          'total_steps': 300_000, 'eval_every': 10_000, 'checkpoint_every': 10_000,
          'matmul_precision': 'highest',
          'agent': dict(TD3_SWITCHES),
      },
      evaluate_on=EVALUATE_ON,
      evaluate_episodes=100,
      cpus=1,
  ))
