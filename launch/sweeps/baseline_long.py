"""The baseline at the hierarchy's total env steps: Table 1's DDPG (the
same settings) on the fixed training course for 1.06M env steps, the rough
library's 860k of pre-training plus the meta-controller's 200k, 3 seeds;
evaluated like the library sweeps. Its learning curves also give its return
at every budget in between (eval.csv, every 10k env steps, as Table 1's).
Same settings as Table 1's runs but the total, so a Table 1 run with its
checkpoint (e.g. table1.py's `agent=ddpg-seed=0-layout=train`, copied to
`<dir>/seed=0`) trains on from its 300k env steps to the same run."""

import ml_collections

from launch.sweeps.rough_library import EVALUATE_ON

HIERARCHY_TOTAL_ENV_STEPS = 860_000 + 200_000


def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='ddpg',
      task='obstacles',
      grid={'seed': [0, 1, 2]},
      overrides={
          'total_steps': HIERARCHY_TOTAL_ENV_STEPS, 'eval_every': 10_000,
          'checkpoint_every': 10_000, 'matmul_precision': 'highest',
          'task': {'layout': 'train'},
      },
      evaluate_on=EVALUATE_ON,
      evaluate_episodes=100,
      cpus=1,
  ))
