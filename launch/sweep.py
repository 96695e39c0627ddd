r"""Runs a grid of experiments as Ray tasks, locally or on a cluster.

    python launch/sweep.py --sweep=launch/sweeps/table1.py --dir=runs/table1
    python launch/sweep.py --sweep=launch/sweeps/table1.py --dir=runs/table1 \
        --ray_address=auto          # or HOST:PORT of a running cluster
    python launch/sweep.py --sweep=launch/sweeps/table1.py --dir=runs/table1 \
        --status                    # each run's progress; runs nothing

A sweep file defines `get_sweep()` returning a ConfigDict:

    agent, task       the base config (launch/configs/experiment.py)
    grid              {config key: [values]}, nested like the config (e.g.
                      {'task': {'layout': [...]}, 'seed': [...]}): the cross
                      product is the sweep; lists under 'agent' and 'task'
                      themselves pick the base config
    overrides         {config key: value}, nested the same way, for every run
    agent_overrides   {agent name: {config.agent key: value}}, for the runs of
                      that agent only (after `overrides`)
    evaluate_on       layouts on which each finished run is also evaluated:
                      'train', 'shifted', 'random', or 'train@7' for the
                      fixed layout of another layout seed (train_layout_seed=7)
    arms              {arm name: {'agent': name, 'overrides': {...}}}: with
                      'arm': [names] in the grid, each run takes its arm's
                      agent and overrides (after the two above), so one
                      sweep compares variants of one agent (frozen and
                      fine-tuned options, scratch and transfer)
    evaluate_variants {name: {task settings}}: more final evaluations, on
                      variants of the task (held-out spacings, other mixes
                      of segments), each into eval_<name>.json
    evaluate_episodes episodes of each of those evaluations
    evaluate_overrides task settings for those evaluations (e.g. a run that
                      trained with fall_ends_episode evaluated without it)
    cpus, gpus        resources each run declares to Ray

Each run is one call of `launch.loop.run_experiment` (the entry point
of launch/train.py) in its own folder `<dir>/<run name>`. Re-running a sweep
skips finished runs and resumes interrupted ones from their checkpoints; a
failing run is reported with its error and the others go on.
"""

import collections
import importlib.util
import itertools
import os
import re
import shlex
import sys
import traceback

from absl import app
from absl import flags
from absl import logging

from hier_composer import check_settings
from hier_composer import LAYOUTS
from hier_composer import paths
from hier_composer.agents.registry import AGENTS
from hier_composer.launch import cli
from hier_composer.launch import factory
from hier_composer.launch import loop
from hier_composer.launch import rollouts
from hier_composer.launch import run_folder
from hier_composer.launch.configs import experiment as experiment_config
from hier_composer.launch.configs.experiment import ConfigError

RUN_SPEC = 'run.json'


DEFAULTS = dict(grid={}, overrides={}, agent_overrides={}, arms={}, evaluate_on=(),
                evaluate_variants={}, evaluate_episodes=100,
                evaluate_overrides={},
                evaluate_seed=experiment_config.EVALUATION_SEED, cpus=1, gpus=0,
                requires=())


def load_sweep(path):
  """The sweep file's `get_sweep()`, with the optional fields filled in."""
  if not os.path.exists(path):
    raise ConfigError(f'sweep file {path}: no such file')
  spec = importlib.util.spec_from_file_location('sweep_file', path)
  module = importlib.util.module_from_spec(spec)
  spec.loader.exec_module(module)
  sweep = module.get_sweep()
  for key in ('agent', 'task'):
    if key not in sweep:
      raise ConfigError(f'sweep file {path}: get_sweep() has no {key!r}')
  for key, value in DEFAULTS.items():
    if key not in sweep:
      sweep[key] = value
  # Checked now, not after hours of training: the evaluations' settings
  # and the agents that agent_overrides names.
  for name in sweep.evaluate_variants:
    if not re.fullmatch('[A-Za-z0-9_.-]+', name) or name.partition('@')[0] in LAYOUTS:
      raise ConfigError(f'sweep file {path}: evaluate_variants name {name!r}: expected '
                        f'letters, digits, _ . - (a file name), not a layout of {list(LAYOUTS)}')
  for entry, settings in evaluations(sweep, path).items():
    check_settings(sweep.task, settings, prefix=f'sweep file {path}: evaluation {entry!r}: task')
  for agent in sweep.agent_overrides:
    if agent not in AGENTS:
      raise ConfigError(f'sweep file {path}: agent_overrides names {agent!r}: expected '
                        f'one of {sorted(AGENTS)}')
  for name, arm in sweep.arms.items():
    if not hasattr(arm, 'keys') or not set(arm.keys()) <= {'agent', 'overrides'}:
      raise ConfigError(f"sweep file {path}: arm {name!r}: expected {{'agent': name, "
                        f"'overrides': {{...}}}}, got {arm!r}")
    if arm.get('agent') not in AGENTS:
      raise ConfigError(f"sweep file {path}: arm {name!r} has agent {arm.get('agent')!r}: "
                        f'expected one of {sorted(AGENTS)}')
  if 'arm' in sweep.grid and 'agent' in sweep.grid:
    raise ConfigError(f"sweep file {path}: the grid names both 'arm' and 'agent': an arm "
                      'names its agent')
  for name in sweep.grid.get('arm', ()):
    if name not in sweep.arms:
      raise ConfigError(f'sweep file {path}: the grid names arm {name!r}: the sweep\'s '
                        f'arms are {sorted(sweep.arms)}')
  return sweep


def evaluation_overrides(entry, sweep_path=None):
  """The task settings of an `evaluate_on` entry ('shifted', 'train@7')."""
  layout, at, seed = str(entry).partition('@')
  if layout not in LAYOUTS or (at and not re.fullmatch('[0-9]+', seed)):
    raise ConfigError(f'sweep file {sweep_path}: evaluate_on entry {entry!r}: expected a '
                      f'layout of {list(LAYOUTS)}, optionally @<layout seed> (e.g. train@7)')
  return dict(layout=layout, **({'train_layout_seed': int(seed)} if at else {}))


def evaluations(sweep, sweep_path=None):
  """{name: task settings} of a finished run's evaluations, in order: the
  layouts of `evaluate_on`, then `evaluate_variants`, each over
  `evaluate_overrides`."""
  found = {entry: dict(sweep.evaluate_overrides, **evaluation_overrides(entry, sweep_path))
           for entry in sweep.evaluate_on}
  for name, settings in sweep.evaluate_variants.items():
    settings = settings.to_dict() if hasattr(settings, 'to_dict') else dict(settings)
    found[name] = dict(sweep.evaluate_overrides, **settings)
  return found


def _set(config, path, value):
  node = config
  *parents, leaf = path.split('.')
  for key in parents:
    node = node[key]
  if leaf not in node:
    raise ConfigError(f'sweep override {path}: the config has no such key')
  node[leaf] = value


def _flatten(tree, prefix=''):
  """Nested dicts to {'a.b': leaf}; the sweep files nest config paths."""
  tree = tree.to_dict() if hasattr(tree, 'to_dict') else dict(tree)
  flat = {}
  for key, value in tree.items():
    path = f'{prefix}{key}'
    if isinstance(value, dict) or hasattr(value, 'to_dict'):
      flat.update(_flatten(value, f'{path}.'))
    else:
      flat[path] = value
  return flat


def _name(assignment):
  parts = []
  for path, value in assignment.items():
    text = ','.join(map(str, value)) if isinstance(value, (list, tuple)) else str(value)
    parts.append(f"{path.split('.')[-1]}={text}")
  return re.sub(r'[^A-Za-z0-9_.,=-]+', '_', '-'.join(parts))


def expand(sweep):
  """The runs of a sweep: [(name, assignment)] in grid order."""
  grid = _flatten(sweep.grid)
  paths = list(grid)
  runs = []
  for values in itertools.product(*(grid[p] for p in paths)):
    assignment = dict(zip(paths, values))
    runs.append((_name(assignment), assignment))
  return runs


def check_requirements(sweep, sweep_path, runs=None):
  """Raises ConfigError naming the files the sweep's `requires` lists
  ((path, the sweep file that makes it) pairs) that are not there yet.
  With `runs` (a selection of `expand(...)`), only the files those runs'
  settings name count: the other runs can start before they exist."""
  def text(tree):
    return repr(tree.to_dict() if hasattr(tree, 'to_dict') else tree)
  settings = [text(sweep.overrides), text(sweep.agent_overrides)]
  for _, assignment in runs or ():
    settings += [text(assignment)] + ([text(sweep.arms[assignment['arm']])]
                                      if 'arm' in assignment else [])
  def needed(path):
    return runs is None or any(path in s for s in settings)
  missing = {path: maker for path, maker in sweep.requires
             if needed(path) and not os.path.isfile(paths.resolve_path(path))}
  if missing:
    needs = '; '.join(f'{path} (made by {maker})' for path, maker in missing.items())
    raise ConfigError(f'sweep file {sweep_path} needs files not made yet: {needs}')


def select(runs, only):
  """The runs of `expand(...)` whose name the regular expression `only`
  matches (all of them without it)."""
  return [(n, a) for n, a in runs if not only or re.search(only, n)]


def build_config(sweep, assignment):
  arm = sweep.arms[assignment['arm']] if 'arm' in assignment else {}
  agent = arm.get('agent') or assignment.get('agent', sweep.agent)
  task = assignment.get('task', sweep.task)
  config = experiment_config.get_config(task, agent)
  for path, value in _flatten(sweep.overrides).items():
    _set(config, path, value)
  for path, value in _flatten(sweep.agent_overrides.get(agent, {})).items():
    _set(config, f'agent.{path}', value)
  for path, value in _flatten(arm.get('overrides', {})).items():
    _set(config, path, value)
  for path, value in assignment.items():
    if path not in ('agent', 'task', 'arm'):
      _set(config, path, value)
  experiment_config.validate(config)
  return config


def is_finished(run_dir, sweep):
  return not run_folder.missing_results(run_dir, evaluations(sweep))


def run_status(sweep, run_dir, total_steps):
  """One run's progress, read from its files alone (no checkpoint is
  loaded, no lock taken, so it is safe beside a running sweep): its state
  ('not started', 'training', 'evaluating', 'stopped': started, unfinished
  and held by no live process, so a rerun resumes it; or 'finished'), how
  many of the sweep's final evaluations it has, the env steps of its logged
  episodes (a resume continues from the last checkpoint, which may be behind
  them) and its last evaluation during training."""
  from hier_composer.launch import plot  # pylint: disable=g-import-not-at-top  (matplotlib)
  def last_point(train):
    exists = os.path.exists(os.path.join(
        run_dir, run_folder.EPISODES_CSV if train else run_folder.EVAL_CSV))
    steps, returns = plot.read_curve(run_dir, train) if exists else ((), ())
    return (int(steps[-1]), float(returns[-1])) if len(steps) else None
  episode, evaluation = last_point(train=True), last_point(train=False)
  names = list(evaluations(sweep))
  missing = run_folder.missing_results(run_dir, names)
  if not missing:
    state = 'finished'
  elif run_folder.RESULT not in missing:
    state = 'evaluating'
  else:
    state = 'training' if episode else 'not started'
  if state in ('training', 'evaluating') and not run_folder.lock_holder(run_dir):
    state = 'stopped'
  evaluated = len(names) - len([m for m in missing if m != run_folder.RESULT])
  return {'state': state, 'evaluated': (evaluated, len(names)),
          'steps': episode[0] if episode else 0, 'total_steps': total_steps,
          'last_eval': evaluation}


def sweep_status(sweep_path, sweep_dir, only=None):
  """{run name: run_status(...)} for the sweep's runs (`only`: as run_sweep's)."""
  sweep = load_sweep(sweep_path)
  runs = select(expand(sweep), only)
  check_requirements(sweep, sweep_path, runs)
  return {name: run_status(sweep, os.path.join(sweep_dir, name),
                           build_config(sweep, assignment).total_steps)
          for name, assignment in runs}


def format_status(statuses):
  """One line per run, then the count of runs per state."""
  width = max(map(len, statuses), default=0)
  lines = []
  for name, s in statuses.items():
    state = s['state']
    if state == 'evaluating' or (state == 'stopped' and s['evaluated'][0]):
      state += ' ({} of {} done)'.format(*s['evaluated'])
    line = f"{name:<{width}}  {state:<26} {s['steps']:>9,} of {s['total_steps']:,} env steps"
    if s['last_eval']:
      line += f"  last evaluation {s['last_eval'][1]:.1f} at {s['last_eval'][0]:,}"
    lines.append(line)
  states = collections.Counter(s['state'] for s in statuses.values())
  lines.append(f'{len(statuses)} runs: ' + ', '.join(
      f'{states[k]} {k}' for k in ('finished', 'evaluating', 'training', 'stopped',
                                   'not started')))
  return '\n'.join(lines)


def rerun_command(sweep_path, sweep_dir, name):
  """The command that reruns (or resumes) one run of a sweep alone."""
  return ' '.join(['python', 'launch/sweep.py', f'--sweep={shlex.quote(sweep_path)}',
                   f'--dir={shlex.quote(sweep_dir)}',
                   f"--only={shlex.quote('^' + re.escape(name) + '$')}"])


def run_one(sweep, name, assignment, sweep_dir, command=None):
  """Trains (or resumes) one run, then its extra evaluations; `command`
  (default: the run's name) goes into its command.txt."""
  run_dir = os.path.join(sweep_dir, name)
  command = command or f'python launch/sweep.py ({name})'
  config = build_config(sweep, assignment)
  run_folder.write_json(os.path.join(run_dir, RUN_SPEC), {
      'name': name, 'assignment': assignment, 'arm': assignment.get('arm'),
      'agent': config.agent.name,
      'task': config.task.name, 'layout': config.task.get('layout'), 'seed': config.seed,
      'evaluate_on': list(evaluations(sweep))})
  loop.run_experiment(config, run_dir, resume=True, command=command)
  with run_folder.Lock(run_dir):  # as training does: one process at a time, seen by --status
    for entry, settings in evaluations(sweep).items():
      out = os.path.join(run_dir, f'eval_{entry}.json')
      if os.path.exists(out):
        continue
      summary = rollouts.evaluate_checkpoint(
          os.path.join(run_dir, run_folder.CHECKPOINT), sweep.evaluate_episodes,
          seed=sweep.evaluate_seed, task_overrides=settings)
      run_folder.write_json(out, summary)
  return name


def run_sweep(sweep_path, sweep_dir, ray_address=None, num_cpus=None, only=None):
  """Schedules the sweep's unfinished runs on Ray; returns {name: error}.

  `only`: a regular expression; only runs whose name it matches are run.
  """
  import ray  # pylint: disable=g-import-not-at-top  (an optional extra)
  sweep = load_sweep(sweep_path)
  runs = select(expand(sweep), only)
  check_requirements(sweep, sweep_path, runs)
  for _, assignment in runs:
    build_config(sweep, assignment)  # every run's config is valid before any starts
  todo = [(n, a) for n, a in runs if not is_finished(os.path.join(sweep_dir, n), sweep)]
  logging.info('%d runs, %d finished, %d to run', len(runs), len(runs) - len(todo), len(todo))
  if not todo:
    return {}
  if ray_address:
    ray.init(address=ray_address)
  else:
    # 'local': always a fresh local instance, never someone else's cluster.
    ray.init(address='local', num_cpus=num_cpus or os.cpu_count(), include_dashboard=False)
  remote = ray.remote(num_cpus=sweep.cpus, num_gpus=sweep.gpus, max_retries=0)(_ray_task)
  pending = {remote.remote(sweep.to_dict(), n, a, os.path.abspath(sweep_dir),
                          rerun_command(sweep_path, sweep_dir, n)): n
             for n, a in todo}
  errors = {}
  while pending:
    done, _ = ray.wait(list(pending), num_returns=1)
    name = pending.pop(done[0])
    ok, message = ray.get(done[0])
    if ok:
      logging.info('finished %s (%d left)', name, len(pending))
    else:
      errors[name] = message
      logging.error('run %s failed: %s', name, message.strip().splitlines()[-1])
  ray.shutdown()
  return errors


def _ray_task(sweep_dict, name, assignment, sweep_dir, command):
  import ml_collections  # pylint: disable=g-import-not-at-top
  sweep = ml_collections.ConfigDict(sweep_dict)
  try:
    run_one(sweep, name, assignment, sweep_dir, command)
    return True, ''
  except Exception:  # pylint: disable=broad-except  (reported, the sweep goes on)
    return False, traceback.format_exc()


flags.DEFINE_string('sweep', None, 'Sweep file (defines get_sweep()).', required=True)
flags.DEFINE_string('dir', None, 'Sweep folder (default runs/<sweep file name>).')
flags.DEFINE_string('ray_address', None, 'Ray cluster address (HOST:PORT or auto); '
                    'default: start a local Ray with this machine\'s cores.')
flags.DEFINE_integer('num_cpus', None, 'CPUs of the local Ray (default: all).')
flags.DEFINE_string('only', None, 'Regular expression: run only the matching run names.')
flags.DEFINE_bool('status', False, "Print each run's progress from its folder and exit; "
                  'runs nothing (safe beside a running sweep).')


def main(argv):
  del argv
  f = flags.FLAGS
  sweep_dir = f.dir or os.path.join(
      'runs', os.path.splitext(os.path.basename(f.sweep))[0])
  with cli.one_line_errors():
    if f.status:
      print(format_status(sweep_status(f.sweep, sweep_dir, f.only)))
      return
    errors = run_sweep(f.sweep, sweep_dir, f.ray_address, f.num_cpus, f.only)
  if errors:
    sys.exit(f'error: {len(errors)} run(s) failed: {sorted(errors)} (see the log above)')
  print(f'{sweep_dir}: all runs finished')


def run():
  """The console command's entry point."""
  app.run(main)


if __name__ == '__main__':
  run()
