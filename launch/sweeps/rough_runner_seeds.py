"""run_rough_600k's recipe trained again with other seeds: the pre-training
seed of the default library's runner, varied for the course ablation.

DDPG with TD3's switches on `rough`, 600k env steps, evaluated and
checkpointed every 20k (the card checkpoints/rough/run_rough_600k.json
records the original, seed 0: 300k steps, then resumed to 600k, which
trains exactly as one 600k run). The finished runs' checkpoints are exported
(launch/export.py) as checkpoints/rough/run_rough_600k_seed<k>.pt for
course_ablation_libraries.py.
"""

import ml_collections

from hier_composer.launch.sweeps import TD3_SWITCHES

SEEDS = (1, 2)


def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='ddpg',
      task='rough',
      grid={'seed': list(SEEDS)},
      overrides={'total_steps': 600_000, 'eval_every': 20_000, 'checkpoint_every': 20_000},
      agent_overrides={'ddpg': dict(TD3_SWITCHES)},
      cpus=1,
  ))
