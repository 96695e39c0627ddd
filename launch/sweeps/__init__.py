"""Sweep files for launch/sweep.py."""

import ml_collections

from launch.configs.dqn_meta import REPORT_LIBRARY


def meta_variant(total_steps, agent_overrides, eval_every, layouts=('train',),
                 evaluate_on=('train', 'shifted')):
  """A meta-controller variant on the course: 5 seeds of `total_steps` env
  steps per training layout, evaluated every `eval_every` env steps and, at
  the end, like Table 1 (100 episodes on `train` and `shifted`, or on
  `evaluate_on`), fp32 matmuls like the Table 1 runs it is compared with.
  The options are the report's library unless `agent_overrides` names
  others."""
  agent_overrides = dict({'option_paths': REPORT_LIBRARY}, **agent_overrides)
  grid = {'seed': [0, 1, 2, 3, 4]}
  overrides = {
      'total_steps': total_steps, 'eval_every': eval_every,
      'checkpoint_every': eval_every,
      'matmul_precision': 'highest',
      'agent': agent_overrides,
  }
  if len(layouts) == 1:
    overrides['task'] = {'layout': layouts[0]}
  else:
    grid['task'] = {'layout': list(layouts)}
  return ml_collections.ConfigDict(dict(
      agent='dqn_meta',
      task='obstacles',
      grid=grid,
      overrides=overrides,
      evaluate_on=tuple(evaluate_on),
      evaluate_episodes=100,
      cpus=1,
  ))
