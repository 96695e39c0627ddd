"""The course ablation's hierarchy_finetune arm over libraries whose runner
was pre-trained with another seed (rough_runner_seeds.py): the spread that
one library's meta seeds leave out. Two meta seeds per library; everything
else as course_ablation.py.
"""

import ml_collections

from hier_composer.agents.meta_config import ROUGH_600K_LIBRARY
from hier_composer.launch.sweeps import course_ablation
from hier_composer.launch.sweeps import rough_runner_seeds


def runner(seed):
  return course_ablation.RUNNER.replace('.pt', f'_seed{seed}.pt')


def get_sweep():
  sweep = course_ablation.get_sweep()
  arms = {f'hierarchy_library{seed}': course_ablation.meta_arm(
      (runner(seed),) + tuple(ROUGH_600K_LIBRARY[1:])) for seed in rough_runner_seeds.SEEDS}
  sweep.arms = ml_collections.ConfigDict(arms)
  sweep.grid = {'arm': list(arms), 'seed': [0, 1]}
  # Made by another sweep: the runs wait for them.
  sweep.requires = tuple((runner(seed), 'launch/sweeps/rough_runner_seeds.py')
                         for seed in rough_runner_seeds.SEEDS)
  return sweep
