"""The course ablation: what each part of the fine-tuned hierarchy adds.

On the block course (`obstacles`, the fixed `train` layout), 200k env steps
of each arm's own, evaluated every 20k env steps during training and at the
end with 100 episodes (seed 12345) on `train` and `shifted`:

  hierarchy_finetune      the meta-controller over the default library
                          (run_rough_600k, jump_far_rough, run_td3), options
                          fine-tuned: the same config as the fine-tuned arm of
                          rough_library_long_run.py
  runner_only_finetune    the option layer over run_rough_600k alone,
                          fine-tuned the same way (nothing to choose)
  runner_copies_finetune  three copies of run_rough_600k as the library
                          (as many options, no diversity)
  runner_warm_td3         flat DDPG with TD3's switches (the course
                          baseline's settings), actor, critics and targets
                          started from run_rough_600k
  random_choice_finetune  the default library fine-tuned, the option drawn
                          uniformly at random at every decision

The library's own pre-training seed is varied in course_ablation_libraries.py.

fp32 matmuls, as the runs it is compared with.
"""

import ml_collections

from hier_composer.agents.meta_config import ROUGH_600K_LIBRARY
from hier_composer.launch.sweeps import TD3_SWITCHES

RUNNER = ROUGH_600K_LIBRARY[0]


def meta_arm(library, **agent):
  """The fine-tuned meta-controller over `library`."""
  return {'agent': 'dqn_meta', 'overrides': {'agent': dict(
      {'option_paths': tuple(library), 'finetune': {'enabled': True}}, **agent)}}


def arms():
  arms = {
      'hierarchy_finetune': meta_arm(ROUGH_600K_LIBRARY),
      'runner_only_finetune': meta_arm((RUNNER,)),
      'runner_copies_finetune': meta_arm((RUNNER,) * 3),
      'runner_warm_td3': {'agent': 'ddpg', 'overrides': {'agent': dict(
          TD3_SWITCHES, warm_start=RUNNER)}},
      'random_choice_finetune': meta_arm(ROUGH_600K_LIBRARY, meta_policy='uniform'),
  }
  return arms


def get_sweep():
  return ml_collections.ConfigDict(dict(
      agent='dqn_meta',
      task='obstacles',
      grid={'arm': list(arms()), 'seed': [0, 1, 2, 3, 4]},
      overrides={
          'total_steps': 200_000, 'eval_every': 20_000, 'checkpoint_every': 20_000,
          'matmul_precision': 'highest',
          'task': {'layout': 'train'},
      },
      arms=arms(),
      evaluate_on=('train', 'shifted'),
      evaluate_episodes=100,
      cpus=1,
  ))
