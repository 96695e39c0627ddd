"""A method, described by data: the agent, its options' library, the
switches that make it a variant (a transfer with its source), the layout it
was trained on; its name
(what the tables print and the command line takes) is made from them."""

import collections
import glob
import os

from hier_composer import paths
from hier_composer.agents.meta_config import REPORT_LIBRARY
from hier_composer.agents.meta_config import ROUGH_600K_LIBRARY
from hier_composer.agents.meta_config import ROUGH_LIBRARY
from hier_composer.launch.configs import experiment as experiment_config
from hier_composer.launch.results.run_files import evaluation
from hier_composer.launch.results.run_files import finished_runs
from hier_composer.launch.results.run_files import run_config


class Method(str):
  """A method's name, e.g. 'dqn_meta[rough]+finetune (trained on train)',
  carrying what it is made of: `agent`, `library` ('' for the report's),
  `variant` (its switches, '+finetune(lr=0.0003)+td3', ...) and `layout`
  (the layout it was trained on; '' where the sweep has none). `name`, where
  given (a sweep's arm), is printed in place of the agent, library and
  variant: arms that differ in what no switch names (their length) keep
  rows of their own."""

  agent: str
  library: str
  variant: str
  layout: str

  def __new__(cls, agent, library='', variant='', layout='', name=''):
    name = name or agent + (f'[{library}]' if library else '') + variant
    self = super().__new__(cls, f'{name} (trained on {layout})' if layout else name)
    self.agent, self.library, self.variant, self.layout = agent, library, variant, layout
    return self


def find(methods, name, what):
  """The Method among `methods` called `name` (as the command line gives
  it); ValueError naming `what` and the methods otherwise."""
  for method in methods:
    if method == name:
      return method
  raise ValueError(f'{what} {name!r}: no such method evaluated on train; '
                   f'methods: {sorted(set(methods))}')


# '': named by the agent alone.
LIBRARIES = {'': REPORT_LIBRARY, 'rough': ROUGH_LIBRARY, 'rough_600k': ROUGH_600K_LIBRARY}


def _library_name(option_paths):
  """'' for the report's library (in checkpoints/report/, or checkpoints/
  before it moved there); a library's name for the whole of another named
  library ('rough'); else the options' file names
  ('run_rough_ss,jump_far_rough,run_td3'), so that an ablation which drops,
  swaps or reorders options gets a row of its own."""
  if not option_paths:
    return ''
  normalised = [paths.MOVED_CHECKPOINTS.get(os.path.normpath(p), os.path.normpath(p))
                for p in option_paths]
  for name, library in LIBRARIES.items():
    if normalised == [os.path.normpath(p) for p in library]:
      return name
  return ','.join(os.path.splitext(os.path.basename(p))[0] for p in option_paths)


def _transfer_source(warm_start):
  """'' for a warm start from the course baseline (the adaptation
  benchmark's transfer arm), else the checkpoint's file name in brackets,
  '(run_rough_600k)', so that transfers from different sources get rows of
  their own."""
  from hier_composer.launch.sweeps import COURSE_BASELINE  # pylint: disable=g-import-not-at-top
  if os.path.normpath(warm_start) == os.path.normpath(COURSE_BASELINE):
    return ''
  return f'({os.path.splitext(os.path.basename(warm_start))[0]})'


def _differing(saved, defaults, prefix=''):
  """{dotted key: saved value} where a saved setting differs from its
  default (a setting saved before it existed has its default)."""
  differ = {}
  for key in sorted(defaults):
    if key == 'enabled' or key not in saved:
      continue
    default, value = defaults[key], saved[key]
    if hasattr(default, 'keys'):
      differ.update(_differing(value, default, f'{prefix}{key}.'))
    elif (list(value) if isinstance(value, (list, tuple)) else value) != (
        list(default) if isinstance(default, (list, tuple)) else default):
      differ[prefix + key] = value
  return differ


def _variant_settings(agent, section):
  """The settings of the agent config's `section` (a meta-controller's
  'finetune' or 'residual') that differ from the defaults, e.g.
  '(lr=0.0003)', '(updates_per_step=2)' or '(learner.actor_lr=0.0003)'; ''
  for the defaults."""
  from hier_composer.agents import meta_config as dqn_meta  # pylint: disable=g-import-not-at-top
  differ = {k: v for k, v in _differing(agent[section], dqn_meta.get_config()[section]).items()
            if k.split('.')[-1] not in experiment_config.SPEED_SETTINGS}
  if 'actor_lr' in differ and differ.get('critic_lr') == differ['actor_lr']:
    differ = dict(lr=differ.pop('actor_lr'), **{k: v for k, v in differ.items()
                                                 if k != 'critic_lr'})
  return '(' + ','.join(f'{k}={v:g}' if isinstance(v, float) else f'{k}={v}'
                        for k, v in differ.items()) + ')' if differ else ''


def runs_by_method(groups):
  by_method = collections.defaultdict(set)
  for (method, _), runs in groups.items():
    by_method[method].update(r['run'] for r in runs)
  return {method: sorted(run_dirs) for method, run_dirs in by_method.items()}


def method_name(run_dir, spec, by_arm=False):
  """E.g. 'dqn_meta+finetune (trained on train)': the agent, the options'
  library when it is not the report's ('dqn_meta[rough]'), then each switch
  that makes a variant: fine-tuned options (with their settings that are not
  the defaults, '+finetune(lr=0.0003)'), a residual learner over frozen
  options (likewise, '+residual(scale=0.25)'), interruptible options, TD3's switches
  on DDPG, a warm start from another run's networks (transfer), a fall
  ending the training episode, a cost per flip, harvested start states.
  `by_arm`: a run of a sweep with named arms is called by its arm
  ('td3_scratch (trained on train)')."""
  config = run_config(run_dir)
  agent, task = config['agent'], config.get('task', {})
  variant = ''
  library = _library_name(agent.get('option_paths'))
  if agent.get('finetune', {}).get('enabled'):
    variant += '+finetune' + _variant_settings(agent, 'finetune')
  if agent.get('residual', {}).get('enabled'):
    variant += '+residual' + _variant_settings(agent, 'residual')
  if agent.get('meta_policy') == 'uniform':
    variant += '+uniform'
  if agent.get('interrupt_every'):
    variant += f"+interrupt{agent['interrupt_every']}"
  if agent.get('twin_critics'):
    variant += '+td3'
  if agent.get('warm_start'):
    variant += '+transfer' + _transfer_source(agent['warm_start'])
  if task.get('fall_ends_episode'):
    variant += '+fall_ends'
  if task.get('flip_penalty'):
    variant += f"+flip_cost({task['flip_penalty']:g})"
  if task.get('start_state_probability'):
    variant += '+start_states'
  arm = spec.get('arm', '') if by_arm else ''
  return Method(spec['agent'], library, variant, spec['layout'] or '', arm)


def collect(sweep_dirs, by_arm=False):
  """{(method, eval layout): [run summaries]} from the finished runs of
  sweep folders; `by_arm`: runs of sweeps with named arms grouped by arm
  (see method_name)."""
  if isinstance(sweep_dirs, (str, os.PathLike)):
    sweep_dirs = [sweep_dirs]
  groups = collections.defaultdict(list)
  runs = sorted((run for d in sweep_dirs for run in finished_runs(d)), key=lambda r: r[0])
  for run_dir, spec in runs:
    method = method_name(run_dir, spec, by_arm)
    for path in sorted(glob.glob(os.path.join(run_dir, 'eval_*.json'))):
      layout = os.path.basename(path)[len('eval_'):-len('.json')]
      groups[(method, layout)].append(dict(evaluation(path), run=run_dir))
  if not groups:
    raise ValueError(f'{", ".join(map(os.fspath, sweep_dirs))}: no finished runs with eval_<layout>.json files')
  return groups
