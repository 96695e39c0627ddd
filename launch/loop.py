"""`run_experiment(config, workdir)`: the one training loop.

`launch/train.py`, the tests and the sweeps all call this function. It reads
top to bottom: validate, check the run folder and take its lock, seed,
build, (resume), then `_train`: act, step, observe, update, count env
steps. What it reports and keeps (the progress line, episodes.csv, eval.csv,
TensorBoard, evaluations, checkpoints, result.json, signals) are observers
(launch/observers.py); what differs per agent kind (how a step reaches the
learner, extra counters) is in its `factory.AgentKind`. Steps are env steps
for every agent: a meta step of the option layer counts the env steps it
ran (meta steps are logged beside them).

Checkpoints are taken at episode boundaries, so a resumed run continues
exactly where the uninterrupted one would (same networks, optimizers, noise,
replay, counters and random states, environment included). SIGINT (Ctrl-C)
and SIGTERM let the episode in progress finish, then write a checkpoint and
stop (`RunInterrupted`): nothing is lost. A SIGKILL, or a second signal,
loses the steps since the last checkpoint (at most `checkpoint_every` env
steps plus the episode in progress). The run folder's files are described
in launch/run_folder.py.
"""

import json
import os
import signal
import time

from absl import logging
import torch

from hier_composer.agents import checkpoint
from hier_composer.agents.observations import describe_environment
from hier_composer.agents.registry import AGENTS
from hier_composer.launch import factory
from hier_composer.launch import observers as observers_lib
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
  created = not os.path.exists(workdir)
  os.makedirs(workdir, exist_ok=True)
  try:
    with run_folder.Lock(workdir):
      return _run_locked(config, workdir, resume, command)
  except BaseException:
    # Stopped before writing anything (e.g. a warm start that does not fit
    # the task, found once the environment is built): no empty folder left.
    if created and os.path.isdir(workdir) and not os.listdir(workdir):
      os.rmdir(workdir)
    raise


class Run:
  """A run's state while it trains: config, folder, environments, agent,
  the agent's kind (factory.AgentKind), the progress counters (saved in the
  checkpoint), the observers, a stop signal and, at the end, the final
  evaluation and summary."""

  def __init__(self, config, workdir, env, eval_env, agent, env_description):
    self.config, self.workdir = config, workdir
    self.env, self.eval_env, self.agent = env, eval_env, agent
    self.kind = AGENTS[config.agent.name]
    self.env_description = env_description
    self.progress = {'step': 0, 'meta_steps': 0, 'episode': 0,
                     'next_eval': config.eval_every, 'next_checkpoint': config.checkpoint_every,
                     'wall_time': 0.0, 'last_eval': {}}
    self.observers = []
    self.stop_signal = None
    self.final_evaluation = self.summary = None

  def path(self, name):
    return os.path.join(self.workdir, name)

  def save_checkpoint(self):
    progress = dict(self.progress, env_rng=checkpoint.numpy_rng_state(self.env.random_state),
                    eval_env_rng=checkpoint.numpy_rng_state(self.eval_env.random_state),
                    torch_rng=torch.get_rng_state())
    checkpoint.save(self.path(run_folder.CHECKPOINT), checkpoint.run_payload(
        self.config.agent.name, self.config.to_json_best_effort(), self.env_description,
        self.agent.state_dict(), progress))

  def restore_checkpoint(self):
    progress = checkpoint.restore_run(self.path(run_folder.CHECKPOINT), self.agent,
                                      self.config.agent.name, self.env_description)
    checkpoint.set_numpy_rng_state(self.env.random_state, progress.pop('env_rng'))
    checkpoint.set_numpy_rng_state(self.eval_env.random_state, progress.pop('eval_env_rng'))
    torch.set_rng_state(progress.pop('torch_rng'))
    self.progress = progress


def eval_seed(config):
  """The evaluation environment's seed: the run's seed plus its offset."""
  return int(config.seed) + config.eval_seed_offset


def _build(config, workdir):
  """Seeds everything from config.seed (one block) and builds the run."""
  seed = int(config.seed)
  torch.set_float32_matmul_precision(config.matmul_precision)
  torch.manual_seed(seed)
  env = factory.make_environment(config, seed, explore=True)
  eval_env = factory.make_environment(config, eval_seed(config))
  agent = factory.make_agent(config, env, seed, also_acting_in=(eval_env,))
  return Run(config, workdir, env, eval_env, agent,
             describe_environment(env, factory.observation_keys(config)))


def _observers(run):
  """The loop's observers, in the order they are called."""
  config, path = run.config, run.path
  columns = ['step', 'episode', 'return', 'length', *run.kind.extra_columns,
             'episode_steps_per_second', 'wall_time']
  observers = [observers_lib.StopOnSignals(),
               observers_lib.ProgressLog(config.log_every, config.total_steps),
               observers_lib.EpisodeLog(path(run_folder.EPISODES_CSV), columns),
               observers_lib.EvaluationLog(path(run_folder.EVAL_CSV))]
  tensorboard = observers_lib.tensorboard_log(run.workdir)
  if tensorboard is not None:
    observers.append(tensorboard)
  return observers + [
      observers_lib.Evaluation(config.eval_every, config.eval_episodes, eval_seed(config)),
      observers_lib.Checkpoints(config.checkpoint_every),
      observers_lib.ResultFile(path(run_folder.RESULT))]


def _run_locked(config, workdir, resume, command):
  def path(name):
    return os.path.join(workdir, name)

  found = run_folder.existing_run_files(workdir)
  if found and not resume:  # made while we waited for the lock
    raise RunFolderError(f'{workdir} already holds a run ({", ".join(found)}): pass '
                         '--resume to continue it or choose another --workdir')
  if resume and os.path.exists(path(run_folder.CONFIG)):
    with open(path(run_folder.CONFIG)) as f:
      check_resume_config(json.load(f), config)
  if resume and os.path.exists(path(run_folder.RESULT)):
    with open(path(run_folder.RESULT)) as f:
      finished = json.load(f)
    if finished['steps'] >= config.total_steps:
      return dict(finished, already_finished=True)  # nothing to redo

  run = _build(config, workdir)
  run_folder.remove_partial_writes(workdir)
  if resume and os.path.exists(path(run_folder.CHECKPOINT)):
    run.restore_checkpoint()
    logging.info('resumed %s at step %d', workdir, run.progress['step'])
  elif config.agent.get('warm_start'):
    factory.warm_start(run.agent, config, run.env_description)
  # Rows logged after the checkpoint (or, without one, every row) will be
  # logged again.
  for name in (run_folder.EPISODES_CSV, run_folder.EVAL_CSV):
    run_folder.truncate_csv(path(name), run.progress['step'])
  run_folder.write_text(path(run_folder.CONFIG), config.to_json_best_effort(indent=2))
  if command:
    run_folder.append_line(path(run_folder.COMMAND), command)
  run.observers = _observers(run)
  try:
    _train(run)
  finally:
    for observer in run.observers:
      observer.close()
  return dict(run.summary, already_finished=False)


def _train(run):
  """The loop: act, step, observe, update; count env steps; call the
  observers."""
  env, agent, progress, observers = run.env, run.agent, run.progress, run.observers
  transition_of = run.kind.transition   # imported once, not on every step
  total = run.config.total_steps
  start_time = time.time() - progress['wall_time']
  for observer in observers:
    observer.on_start(run)
  while progress['step'] < total:
    timestep = env.reset()
    episode_start = time.time()
    episode_return, episode_length, episode_meta_steps = 0.0, 0, 0
    while not timestep.last():
      action = agent.select_action(timestep.observation, explore=True)
      next_timestep = env.step(action)
      transition, env_steps = transition_of(env, timestep, action, next_timestep)
      agent.observe(transition)
      agent.update()
      timestep = next_timestep
      episode_return += timestep.reward
      episode_length += env_steps
      episode_meta_steps += 1
      progress['step'] += env_steps
      progress['meta_steps'] += 1
      for observer in observers:
        observer.on_step(run)
    progress['episode'] += 1
    progress['wall_time'] = time.time() - start_time
    row = {'step': progress['step'], 'episode': progress['episode'],
           'return': round(episode_return, 4), 'length': episode_length,
           'meta_steps': episode_meta_steps,
           'episode_steps_per_second': round(
               episode_length / max(time.time() - episode_start, 1e-9), 1),
           'wall_time': round(progress['wall_time'], 2)}
    last = progress['step'] >= total
    for observer in observers:
      observer.on_episode(run, row, last)
    if run.stop_signal and not last:
      name = signal.Signals(run.stop_signal).name
      raise RunInterrupted(
          f"{run.workdir}: stopped by {name} at env step {progress['step']}; checkpoint "
          'written, continue with --resume', run.stop_signal)
  progress['wall_time'] = time.time() - start_time
  for observer in observers:
    observer.on_end(run)
