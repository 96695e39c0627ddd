"""Specialist skills: one DDPG agent with TD3's switches pre-trained per
terrain (hurdles, gaps, stairs), on that terrain alone with its task's full
observation (the course's two entries and `terrain_ahead`), warm-started
from run_rough_600k (its networks read `terrain_ahead` from zero weights:
`warm_start_new_entries`), 200k env steps on random layouts (a new course
each episode: a skill for the terrain, not one layout), evaluated every 20k
env steps and at the end with 100 episodes on the terrain's fixed `train`
layout. Each specialist's pre-training counts its 200k and the runner's 600k.
Updates are compiled (compile_update: the same updates to float rounding,
faster). The finished runs are exported
(launch/export.py) as checkpoints/terrains/<terrain>_td3.pt with their
cards, which add the evaluation on `mixed`; they are the options of
launch/sweeps/mixed.py.
"""

import ml_collections

from hier_composer.agents.meta_config import ROUGH_600K_LIBRARY
from hier_composer.launch.sweeps import TD3_SWITCHES

TERRAINS = ('hurdles', 'gaps', 'stairs')
STEPS = 200_000
RUNNER = ROUGH_600K_LIBRARY[0]


def checkpoint(terrain):
  return f'checkpoints/terrains/{terrain}_td3.pt'


def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='ddpg',
      task='hurdles',
      grid={'task': list(TERRAINS), 'seed': [0]},
      overrides={'total_steps': STEPS, 'eval_every': 20_000, 'checkpoint_every': 20_000,
                 'eval_episodes': 5, 'task': {'layout': 'random'}},
      agent_overrides={'ddpg': dict(TD3_SWITCHES, warm_start=RUNNER,
                                            warm_start_new_entries=True,
                                            compile_update=True)},
      evaluate_on=('train',),
      evaluate_episodes=100,
      cpus=1,
  ))
