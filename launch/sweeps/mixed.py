"""Where composition must pay: the `mixed` course (blocks, hurdles, stairs
and pits in one episode), dense reward, 200k env steps of each arm's own on
the fixed `train` layout, evaluated every 10k env steps (the learning
curves) and at the end with 100 episodes on `train`, `shifted`, the
fixed layouts of two other layout seeds, and held-out variants (HELD_OUT:
a new random layout every episode with wider or tighter spacing, or with
other mixes of segment kinds); DDPG updates compiled (compile_update):

  specialists_finetune       the meta-controller over run_rough_600k and
                             the three terrain specialists
                             (terrain_specialists.py), options fine-tuned
  specialists_frozen         the same, options frozen
  default_library_finetune   the default library, fine-tuned
  random_choice_specialists  the specialists' library fine-tuned, the
                             option drawn uniformly at random
  runner_warm_td3            flat DDPG with TD3's switches started from
                             run_rough_600k, reading all of mixed's entries
                             (terrain_ahead from zero weights)
  td3_transfer               the same started from the course baseline
  td3_scratch                DDPG with TD3's switches from scratch
  generalist_equal_steps     td3_scratch for as many env steps as
                             specialists_finetune used in all, its options'
                             pre-training counted (GENERALIST_STEPS)
"""

import ml_collections

from hier_composer.agents.meta_config import ROUGH_600K_LIBRARY
from hier_composer.launch.sweeps import COURSE_BASELINE
from hier_composer.launch.sweeps import TD3_SWITCHES
from hier_composer.launch.sweeps import terrain_specialists

RUNNER = ROUGH_600K_LIBRARY[0]
SPECIALISTS = (RUNNER,) + tuple(terrain_specialists.checkpoint(t)
                                for t in terrain_specialists.TERRAINS)
OWN_STEPS = 200_000
# run_rough_600k's 600k, the three specialists' own pre-training (each
# warm-started from run_rough_600k), the 200k here.
GENERALIST_STEPS = 600_000 + len(terrain_specialists.TERRAINS) * terrain_specialists.STEPS \
    + OWN_STEPS


# Held-out evaluations, each on a new random layout every episode.
HELD_OUT = {
    'wide_spacing': {'layout': 'random', 'spacing': (6.0, 12.0)},
    'tight_spacing': {'layout': 'random', 'spacing': (2.0, 4.0)},
    'no_pits': {'layout': 'random', 'segment_kinds': ('block', 'hurdle', 'stairs')},
    'hurdles_and_pits': {'layout': 'random', 'segment_kinds': ('hurdle', 'gap')},
}


def _meta(library, finetune=True, **agent):
  return {'agent': 'dqn_meta', 'overrides': {'agent': dict(
      {'option_paths': tuple(library),
       'finetune': {'enabled': finetune, 'compile_update': finetune}}, **agent)}}


def _td3(**agent):
  return {'agent': 'ddpg', 'overrides': {'agent': dict(TD3_SWITCHES, compile_update=True,
                                                        **agent)}}


def arms():
  return {
      'specialists_finetune': _meta(SPECIALISTS),
      'specialists_frozen': _meta(SPECIALISTS, finetune=False),
      'default_library_finetune': _meta(ROUGH_600K_LIBRARY),
      'random_choice_specialists': _meta(SPECIALISTS, meta_policy='uniform'),
      'runner_warm_td3': _td3(warm_start=RUNNER, warm_start_new_entries=True),
      'td3_transfer': _td3(warm_start=COURSE_BASELINE, warm_start_new_entries=True),
      'td3_scratch': _td3(),
      'generalist_equal_steps': {'agent': 'ddpg', 'overrides': {
          'total_steps': GENERALIST_STEPS,
          'agent': dict(TD3_SWITCHES, compile_update=True)}},
  }


def get_sweep(reward='dense'):
  return ml_collections.ConfigDict(dict(
      agent='dqn_meta',
      task='mixed',
      grid={'arm': list(arms()), 'seed': [0, 1, 2, 3, 4]},
      overrides={'total_steps': OWN_STEPS, 'eval_every': 10_000, 'checkpoint_every': 20_000,
                 'eval_episodes': 5, 'task': {'layout': 'train', 'reward': reward}},
      arms=arms(),
      evaluate_on=('train', 'shifted', 'train@1', 'train@2'),
      evaluate_variants=HELD_OUT,
      evaluate_episodes=100,
      cpus=1,
      requires=tuple((terrain_specialists.checkpoint(t), 'launch/sweeps/terrain_specialists.py')
                     for t in terrain_specialists.TERRAINS),
  ))
