"""The report's Tables 1 and 2: hierarchy vs from-scratch DDPG, 5 seeds,
trained on the fixed course and on random courses, each evaluated on the
training layout and on shifted layouts."""

import ml_collections

from hier_composer.agents.meta_config import REPORT_LIBRARY


def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='dqn_meta',
      task='obstacles',
      grid={
          'agent': ['dqn_meta', 'ddpg'],
          'task': {'layout': ['train', 'random']},
          'seed': [0, 1, 2, 3, 4],
      },
      # fp32 matmuls: the runs made before the default became 'medium'.
      overrides={'matmul_precision': 'highest'},
      agent_overrides={'dqn_meta': {'option_paths': REPORT_LIBRARY}},
      evaluate_on=('train', 'shifted'),
      evaluate_episodes=100,
      cpus=1,
  ))
