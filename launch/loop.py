"""`run_experiment(config, workdir)`: the one training loop.

`launch/train.py`, the tests and the sweeps all call this function. It reads
top to bottom: validate, check the run folder and take its lock, seed,
build, (resume), then the act-observe-update loop with episode logging,
periodic evaluation and checkpoints. Steps are env steps for every agent: a
meta step of the option layer counts the env steps it ran (meta steps are
logged beside them).

Checkpoints are taken at episode boundaries, so a resumed run continues
exactly where the uninterrupted one would (same networks, optimizers, noise,
replay, counters and random states, environment included). SIGINT (Ctrl-C)
and SIGTERM let the episode in progress finish, then write a checkpoint and
stop (`RunInterrupted`): nothing is lost. A SIGKILL, or a second signal,
loses the steps since the last checkpoint (at most `checkpoint_every` env
steps plus the episode in progress). The run folder's files are described
in launch/run_folder.py.
"""

import contextlib
import json
import math
import os
import signal
import threading
import time

from absl import logging
import torch

from hier_composer.agents import checkpoint
from hier_composer.agents.core import Transition
from hier_composer.agents.observations import describe_environment
from hier_composer.launch import factory
from hier_composer.launch import rollouts
from hier_composer.launch import run_folder
from hier_composer.launch.configs import experiment as experiment_config
from hier_composer.launch.configs.experiment import ConfigError
from hier_composer.launch.run_folder import RunFolderError

RESUMABLE_KEYS = ('total_steps',)  # may change on --resume (and only grow)


class RunInterrupted(Exception):
  """SIGINT or SIGTERM stopped the run after writing a checkpoint."""

  def __init__(self, message, signum):
    super().__init__(message)
    self.signum = signum


def configure_torch_threads(config):
  """The CPU threads of the process, from the (validated) config: every
  run sets them, the launcher's, a sweep's and a test's alike."""
  torch.set_num_threads(int(config.torch_threads))


def _flat(tree, prefix='config'):
  flat = {}
  for key, value in tree.items():
    if isinstance(value, dict):
      flat.update(_flat(value, f'{prefix}.{key}'))
    else:
      flat[f'{prefix}.{key}'] = list(value) if isinstance(value, tuple) else value
  return flat


def check_resume_config(saved, config):
  """Raises ConfigError naming every key where `config` differs from the
  run's saved config; only total_steps (and only grow) and the speed
  settings (experiment_config.SPEED_SETTINGS, anywhere in the config) may
  change."""
  before = _flat(json.loads(experiment_config.from_saved(saved).to_json()))
  after = _flat(json.loads(config.to_json()))
  differ = sorted(k for k in set(before) | set(after)
                  if before.get(k) != after.get(k)
                  and k[len('config.'):] not in RESUMABLE_KEYS
                  and k.split('.')[-1] not in experiment_config.SPEED_SETTINGS)
  if differ:
    details = ', '.join(f'{k} (saved {before.get(k)!r}, now {after.get(k)!r})' for k in differ)
    raise ConfigError(f'--resume with a config that differs from the saved one: {details}; '
                      'only total_steps (growing) and the speed settings '
                      f'{list(experiment_config.SPEED_SETTINGS)} may change on resume')
  if config.total_steps < saved['total_steps']:
    raise ConfigError(f'config.total_steps={config.total_steps}: expected >= the saved '
                      f"{saved['total_steps']} on resume (a run may only grow)")


@contextlib.contextmanager
def _stop_on_signals(stop):
  """SIGINT / SIGTERM set `stop['signal']` (the loop then finishes the
  episode, checkpoints and raises RunInterrupted); a second signal acts as
  by default. Only in the main thread, where Python delivers signals."""
  if threading.current_thread() is not threading.main_thread():
    yield
    return
  previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

  def handler(signum, frame):
    del frame
    stop['signal'] = signum
    for s, h in previous.items():
      signal.signal(s, h)

  for s in previous:
    signal.signal(s, handler)
  try:
    yield
  finally:
    for s, h in previous.items():
      signal.signal(s, h)


def _tensorboard_writer(workdir):
  """TensorBoard events beside the CSVs, where tensorboard is installed."""
  try:
    from torch.utils.tensorboard import SummaryWriter  # pylint: disable=g-import-not-at-top
  except ImportError:
    return None
  return SummaryWriter(os.path.join(workdir, run_folder.TENSORBOARD))


def run_experiment(config, workdir, resume=False, command=None):
  """Trains `config.agent` on `config.task`; returns the final evaluation.

  `command`, if given, is the command line of this invocation; it is added
  to the run folder's command.txt. Raises ConfigError (a bad config, or a
  resume with a changed one) or RunFolderError (the folder holds another
  run or is in use) before anything is written, and RunInterrupted after a
  signal's checkpoint.
  """
  experiment_config.validate(config)
  configure_torch_threads(config)
  workdir = os.fspath(workdir)
  found = run_folder.existing_run_files(workdir)
  if found and not resume:
    raise RunFolderError(f'{workdir} already holds a run ({", ".join(found)}): pass '
                         '--resume to continue it or choose another --workdir')
  os.makedirs(workdir, exist_ok=True)
  with run_folder.Lock(workdir):
    return _run_locked(config, workdir, resume, command)


def _run_locked(config, workdir, resume, command):
  def path(name):
    return os.path.join(workdir, name)

  found = run_folder.existing_run_files(workdir)
  if found and not resume:  # made while we waited for the lock
    raise RunFolderError(f'{workdir} already holds a run ({", ".join(found)}): pass '
                         '--resume to continue it or choose another --workdir')
  saved = None
  if resume and os.path.exists(path(run_folder.CONFIG)):
    with open(path(run_folder.CONFIG)) as f:
      saved = json.load(f)
    check_resume_config(saved, config)
  if resume and os.path.exists(path(run_folder.RESULT)):
    with open(path(run_folder.RESULT)) as f:
      finished = json.load(f)
    if finished['steps'] >= config.total_steps:
      return dict(finished, already_finished=True)  # nothing to redo

  # Seeding: one block, every source of randomness derived from config.seed.
  seed = int(config.seed)
  torch.set_float32_matmul_precision(config.matmul_precision)
  torch.manual_seed(seed)
  uses_options = factory.AGENTS[config.agent.name].uses_options
  env = factory.make_environment(config, seed, explore=True)
  eval_seed = seed + config.eval_seed_offset
  eval_env = factory.make_environment(config, eval_seed)
  agent = factory.make_agent(config, env, seed, also_acting_in=(eval_env,))
  env_description = describe_environment(env, factory.observation_keys(config))

  progress = {'step': 0, 'meta_steps': 0, 'episode': 0, 'next_eval': config.eval_every,
              'next_checkpoint': config.checkpoint_every, 'next_log': config.log_every,
              'wall_time': 0.0, 'last_eval': {}}
  run_folder.remove_partial_writes(workdir)
  if resume and os.path.exists(path(run_folder.CHECKPOINT)):
    payload = checkpoint.load(path(run_folder.CHECKPOINT), agent=config.agent.name,
                              env=env_description)
    agent.load_state_dict(payload['state'])
    progress = payload['progress']
    # Counters of checkpoints written before they existed.
    progress.setdefault('meta_steps', 0)
    progress.setdefault('next_log', (progress['step'] // config.log_every + 1) * config.log_every)
    checkpoint.set_numpy_rng_state(env.random_state, progress.pop('env_rng'))
    checkpoint.set_numpy_rng_state(eval_env.random_state, progress.pop('eval_env_rng'))
    torch.set_rng_state(progress.pop('torch_rng'))
    logging.info('resumed %s at step %d', workdir, progress['step'])
  elif config.agent.get('warm_start'):
    factory.warm_start(agent, config, env_description)
  # Rows logged after the checkpoint (or, without one, every row) will be
  # logged again.
  for name in (run_folder.EPISODES_CSV, run_folder.EVAL_CSV):
    run_folder.truncate_csv(path(name), progress['step'])
  run_folder.write_text(path(run_folder.CONFIG), config.to_json_best_effort(indent=2))
  if command:
    run_folder.append_line(path(run_folder.COMMAND), command)

  episode_columns = ['step', 'episode', 'return', 'length']
  episode_columns += ['meta_steps'] if uses_options else []
  episodes_log = run_folder.CsvLog(path(run_folder.EPISODES_CSV),
                                   episode_columns + ['steps_per_second', 'wall_time'])
  eval_log = None
  tensorboard = _tensorboard_writer(workdir)

  def save_checkpoint():
    state = dict(progress, env_rng=checkpoint.numpy_rng_state(env.random_state),
                 eval_env_rng=checkpoint.numpy_rng_state(eval_env.random_state),
                 torch_rng=torch.get_rng_state())
    checkpoint.save(path(run_folder.CHECKPOINT), {
        'agent': config.agent.name, 'config': config.to_json_best_effort(),
        'env': env_description, 'state': agent.state_dict(), 'progress': state})

  def run_evaluation():
    nonlocal eval_log
    result = rollouts.evaluate(eval_env, agent, config.eval_episodes,
                               seed=rollouts.evaluation_seed(eval_seed, progress['step']))
    row = {'step': progress['step'], **rollouts.summarize(result)}
    if eval_log is None:
      eval_log = run_folder.CsvLog(path(run_folder.EVAL_CSV), list(row))
    eval_log.write(row)
    progress['last_eval'] = row
    if tensorboard:
      for key, value in row.items():
        if key != 'step':
          tensorboard.add_scalar(f'eval/{key}', value, progress['step'])
    logging.info('eval at step %d: return %.1f +- %.1f', progress['step'],
                 row['return_mean'], row['return_std'])
    # The next one is due eval_every on, also after the final one: a run
    # trained on later goes on at the uninterrupted run's schedule.
    while progress['next_eval'] <= progress['step']:
      progress['next_eval'] += config.eval_every
    return result

  total = config.total_steps
  stop = {'signal': None}
  start_time = time.time() - progress['wall_time']
  window_start, window_steps = time.time(), 0
  with _stop_on_signals(stop):
    while progress['step'] < total:
      timestep = env.reset()
      episode_return, episode_length, episode_meta_steps = 0.0, 0, 0
      while not timestep.last():
        action = agent.select_action(timestep.observation, explore=True)
        next_timestep = env.step(action)
        low_level = env.last_transitions if uses_options else ()
        agent.observe(Transition(
            timestep.observation, action, next_timestep.reward, next_timestep.discount,
            next_timestep.observation, next_timestep.last(), low_level))
        agent.update()
        timestep = next_timestep
        env_steps = len(low_level) if uses_options else 1
        episode_return += timestep.reward
        episode_length += env_steps
        episode_meta_steps += 1
        progress['step'] += env_steps
        progress['meta_steps'] += 1
        window_steps += env_steps
        if progress['step'] >= progress['next_log']:
          rate = window_steps / max(time.time() - window_start, 1e-9)
          window_start, window_steps = time.time(), 0
          eta = (total - progress['step']) / max(rate, 1e-9)
          logging.info('step %d/%d | %.0f env steps/s | last eval %s | ETA %dm%02ds',
                       progress['step'], total, rate,
                       f"{progress['last_eval'].get('return_mean', math.nan):.1f}",
                       eta // 60, eta % 60)
          while progress['next_log'] <= progress['step']:
            progress['next_log'] += config.log_every
      progress['episode'] += 1
      progress['wall_time'] = time.time() - start_time
      episodes_log.write({
          'step': progress['step'], 'episode': progress['episode'],
          'return': round(episode_return, 4), 'length': episode_length,
          'meta_steps': episode_meta_steps,
          'steps_per_second': round(progress['step'] / max(progress['wall_time'], 1e-9), 1),
          'wall_time': round(progress['wall_time'], 2)})
      if tensorboard:
        tensorboard.add_scalar('train/episode_return', episode_return, progress['step'])
      if progress['step'] >= total:
        break  # the final evaluation and checkpoint follow the loop
      if progress['step'] >= progress['next_eval']:
        run_evaluation()
      if progress['step'] >= progress['next_checkpoint'] or stop['signal']:
        save_checkpoint()
        while progress['next_checkpoint'] <= progress['step']:
          progress['next_checkpoint'] += config.checkpoint_every
      if stop['signal']:
        if tensorboard:
          tensorboard.close()
        name = signal.Signals(stop['signal']).name
        raise RunInterrupted(
            f"{workdir}: stopped by {name} at env step {progress['step']}; checkpoint "
            'written, continue with --resume', stop['signal'])

  result = run_evaluation()
  progress['wall_time'] = time.time() - start_time
  save_checkpoint()
  summary = dict(rollouts.summarize(result), steps=progress['step'],
                 train_episodes=progress['episode'], wall_time=progress['wall_time'],
                 returns=result['returns'])
  if uses_options:
    summary['meta_steps'] = progress['meta_steps']
  if tensorboard:
    tensorboard.close()
  run_folder.write_json(path(run_folder.RESULT), summary)
  return dict(summary, already_finished=False)
