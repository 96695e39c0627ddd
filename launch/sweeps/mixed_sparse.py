"""mixed.py with the terrain task's sparse reward (+1 per feature cleared):
specialists_finetune, runner_warm_td3 and td3_scratch, 3 seeds each, 200k
env steps of their own."""

from hier_composer.launch.sweeps import mixed

ARMS = ('specialists_finetune', 'runner_warm_td3', 'td3_scratch')


def get_sweep():
  sweep = mixed.get_sweep(reward='sparse')
  sweep.grid = {'arm': list(ARMS), 'seed': [0, 1, 2]}
  return sweep
