"""Sweep files for launch/sweep.py."""

import ml_collections

from hier_composer.agents.meta_config import REPORT_LIBRARY
from hier_composer.agents.meta_config import ROUGH_600K_LIBRARY

# TD3's three switches on the DDPG agent (clipped double-Q, target policy
# smoothing, delayed actor updates): the strongest flat learner here on the
# block course (launch/sweeps/baseline_td3.py), so the from-scratch and
# transfer arms use it.
TD3_SWITCHES = {'twin_critics': True, 'target_noise': 0.2, 'policy_delay': 2}
# The flat baseline trained on the block course, exported (policy-only, with
# its card): the transfer arm of the adaptation benchmark starts from it.
COURSE_BASELINE = 'checkpoints/baseline/td3_course.pt'
ADAPTATION_ARMS = ('meta_rough', 'meta_report', 'meta_rough_finetune', 'td3',
                   'td3_transfer', 'meta_report_finetune')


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


def _course_observation_keys():
  """The block course's observation entries, in its order: what the course
  baseline read (a terrain offers `terrain_ahead` beside them)."""
  import hier_composer  # pylint: disable=g-import-not-at-top
  return tuple(hier_composer.load('obstacles').observation_spec())


def adaptation(terrain, total_steps=200_000, eval_every=10_000, extra_arms=()):
  """The adaptation benchmark on one terrain (docs/experiments/adaptation_benchmark/): each arm of
  ADAPTATION_ARMS, 5 seeds of `total_steps` env steps on the terrain's fixed
  training layout, evaluated during training every `eval_every` env steps
  (the learning curves) and at the end with 100 episodes on it, on shifted
  layouts and on the fixed layouts of two other layout seeds. The arms: the
  meta-controller over the default library (the rough library with
  `run_rough_600k`) and over the report's, frozen and fine-tuned; DDPG with
  TD3's switches from scratch; the course's TD3 baseline fine-tuned on the
  terrain (it reads the course's observations only). `extra_arms` adds
  arms after these: 'ddpg', plain DDPG from scratch (its runs on hurdles
  predate the compiled update, so it keeps the eager one);
  'meta_rough_random', the frozen meta-controller over the default library
  trained on `random` layouts (a new course each episode) instead of the
  fixed one, to tell whether its return on layouts not trained on is lost
  to the layout it learned or to the terrain. The arms that
  make DDPG updates compile them (`compile_update`: the same updates, about
  10% faster here)."""
  meta = lambda library, finetune: {'agent': 'dqn_meta', 'overrides': {'agent': {
      'option_paths': library,
      'finetune': {'enabled': True, 'compile_update': True} if finetune else {'enabled': False}}}}
  arms = {
      'meta_rough': meta(ROUGH_600K_LIBRARY, False),
      'meta_rough_random': {'agent': 'dqn_meta', 'overrides': dict(
          meta(ROUGH_600K_LIBRARY, False)['overrides'], task={'layout': 'random'})},
      'meta_report': meta(REPORT_LIBRARY, False),
      'meta_rough_finetune': meta(ROUGH_600K_LIBRARY, True),
      'meta_report_finetune': meta(REPORT_LIBRARY, True),
      'td3': {'agent': 'ddpg', 'overrides': {'agent': dict(TD3_SWITCHES, compile_update=True)}},
      'td3_transfer': {'agent': 'ddpg', 'overrides': {'agent': dict(
          TD3_SWITCHES, compile_update=True, warm_start=COURSE_BASELINE,
          observation_keys=_course_observation_keys())}},
      'ddpg': {'agent': 'ddpg'},
  }
  return ml_collections.ConfigDict(dict(
      agent='ddpg',
      task=terrain,
      grid={'arm': list(ADAPTATION_ARMS) + list(extra_arms), 'seed': [0, 1, 2, 3, 4]},
      overrides={'total_steps': total_steps, 'eval_every': eval_every,
                 'checkpoint_every': 20_000, 'eval_episodes': 5,
                 'task': {'layout': 'train'}},
      arms=arms,
      evaluate_on=('train', 'shifted', 'train@1', 'train@2'),
      evaluate_episodes=100,
      cpus=1,
  ))
