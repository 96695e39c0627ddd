"""The baseline at the hierarchy's total env steps (pre-training
counted): baseline_td3.py's runs on the fixed training course (DDPG with
TD3's switches, the stronger flat learner here) for 1.36M env steps, the
default library's 1.16M of pre-training plus the meta-controller's 200k,
3 seeds; evaluated like the library sweeps. Its learning curves (eval.csv,
every 10k env steps) also give its return at the 860k + 200k of the library
before it, and at every budget in between. Same settings as
baseline_td3.py's runs but the total, so one of them (its folder copied to
`<dir>/seed=<n>` without result.json and the eval_*.json files) trains on
from its 300k env steps to the same run. Its updates are compiled
(`compile_update`, a speed setting: the same updates, about 10% faster
here; a run begun without it goes on with it)."""

from hier_composer.launch.sweeps import baseline_td3

HIERARCHY_TOTAL_ENV_STEPS = 1_160_000 + 200_000


def get_sweep():
  sweep = baseline_td3.get_sweep()
  sweep.grid = {'seed': [0, 1, 2]}
  sweep.overrides.total_steps = HIERARCHY_TOTAL_ENV_STEPS
  sweep.overrides.task = {'layout': 'train'}
  sweep.overrides.agent.compile_update = True
  return sweep
