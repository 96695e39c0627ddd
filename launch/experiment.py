"""`run_experiment(config, workdir)`: the one training loop.

`launch/train.py`, the tests and the sweeps all call this function. It reads
top to bottom: validate, seed, build, (resume), then the act-observe-update
loop with episode logging, periodic evaluation and checkpoints.

Checkpoints are taken at episode boundaries, so a resumed run continues
exactly where the uninterrupted one would (same networks, optimizers, noise,
replay, counters and random states, environment included). A kill loses at
most the episode in progress.

Workdir layout:
    config.json           the config the run was started with
    checkpoint.pt         the latest checkpoint (agents/checkpoint.py)
    episodes.csv          step, episode, return, length, steps/s, wall time
    eval.csv              step, mean/std return and the task's metrics
    tensorboard/          the same curves as TensorBoard events (if installed)
    result.json           final evaluation (written when the run completes)
"""

import csv
import json
import math
import os
import time

from absl import logging
import torch

from agents import checkpoint
from agents.core import Transition
from agents.specs import describe_environment
from launch import evaluation
from launch import factory

CHECKPOINT = 'checkpoint.pt'
EPISODES_CSV = 'episodes.csv'
EVAL_CSV = 'eval.csv'
RESULT = 'result.json'
MATMUL_PRECISIONS = ('highest', 'high', 'medium')
EVAL_SEED_OFFSET = 1_000_003


def validate(config):
  """Raises a one-line ValueError naming the first bad setting."""
  for key in ('total_steps', 'eval_every', 'checkpoint_every', 'log_every'):
    value = config[key]
    if not isinstance(value, int) or value < 1:
      raise ValueError(f'config.{key}={value!r}: expected a positive integer')
  if not isinstance(config.eval_episodes, int) or config.eval_episodes < 0:
    raise ValueError(f'config.eval_episodes={config.eval_episodes!r}: expected an '
                     'integer >= 0')
  if config.matmul_precision not in MATMUL_PRECISIONS:
    raise ValueError(f'config.matmul_precision={config.matmul_precision!r}: expected '
                     f'one of {list(MATMUL_PRECISIONS)}')
  factory.validate_agent_config(config.agent)


def configure_torch(threads, matmul_precision):
  """Process-wide torch settings of a run: CPU threads, and float32 matmul
  precision ('medium' lets oneDNN use bf16 matrix units, fp32 accumulate)."""
  torch.set_num_threads(int(threads))
  torch.set_float32_matmul_precision(matmul_precision)


def _truncate_csv(path, max_step):
  """Drops rows logged after the checkpoint a run resumes from."""
  if not os.path.exists(path):
    return
  with open(path, newline='') as f:
    rows = list(csv.reader(f))
  kept = [rows[0]] + [r for r in rows[1:] if int(r[0]) <= max_step]
  tmp = f'{path}.tmp'
  with open(tmp, 'w', newline='') as f:
    csv.writer(f).writerows(kept)
  os.replace(tmp, path)


def _tensorboard_writer(workdir):
  """TensorBoard events beside the CSVs, where tensorboard is installed."""
  try:
    from torch.utils.tensorboard import SummaryWriter  # pylint: disable=g-import-not-at-top
  except ImportError:
    return None
  return SummaryWriter(os.path.join(workdir, 'tensorboard'))


class _CsvLog:
  """Appends rows; writes the header when the file is new."""

  def __init__(self, path, columns):
    self.path, self.columns = path, list(columns)

  def write(self, row):
    new = not os.path.exists(self.path)
    with open(self.path, 'a', newline='') as f:
      writer = csv.writer(f)
      if new:
        writer.writerow(self.columns)
      writer.writerow([row.get(c, '') for c in self.columns])


def run_experiment(config, workdir, resume=False, command=None):
  """Trains `config.agent` on `config.task`; returns the final evaluation.

  `command`, if given, is the command line that started the run; it is
  recorded in the workdir (command.txt) for the run's card.
  """
  validate(config)
  workdir = os.fspath(workdir)
  checkpoint_path = os.path.join(workdir, CHECKPOINT)
  if os.path.exists(checkpoint_path) and not resume:
    raise ValueError(f'{workdir} already holds a run ({CHECKPOINT}): pass '
                     '--resume to continue it or choose another --workdir')

  # Seeding: one block, every source of randomness derived from config.seed.
  seed = int(config.seed)
  configure_torch(config.torch_threads, config.matmul_precision)
  torch.manual_seed(seed)
  env = factory.make_environment(config, seed, training=True)
  eval_env = factory.make_environment(config, seed + EVAL_SEED_OFFSET,
                                      options=getattr(env, 'options', None))
  agent = factory.make_agent(config, env, seed)
  env_description = describe_environment(env, factory.observation_keys(config))

  progress = {'step': 0, 'episode': 0, 'next_eval': config.eval_every,
              'next_checkpoint': config.checkpoint_every, 'wall_time': 0.0,
              'last_eval': {}}
  result_path = os.path.join(workdir, RESULT)
  if resume and os.path.exists(result_path):
    with open(result_path) as f:
      return json.load(f)  # finished: nothing to redo
  if resume and os.path.exists(checkpoint_path):
    payload = checkpoint.load(checkpoint_path, agent=config.agent.name,
                              env=env_description)
    agent.load_state_dict(payload['state'])
    progress = payload['progress']
    checkpoint.set_numpy_rng_state(env.random_state, progress.pop('env_rng'))
    checkpoint.set_numpy_rng_state(eval_env.random_state, progress.pop('eval_env_rng'))
    torch.set_rng_state(progress.pop('torch_rng'))
    for name in (EPISODES_CSV, EVAL_CSV):
      _truncate_csv(os.path.join(workdir, name), progress['step'])
    logging.info('resumed %s at step %d', workdir, progress['step'])
  os.makedirs(workdir, exist_ok=True)
  with open(os.path.join(workdir, 'config.json'), 'w') as f:
    f.write(config.to_json_best_effort(indent=2))
  if command and not resume:
    with open(os.path.join(workdir, 'command.txt'), 'w') as f:
      f.write(command + '\n')

  episodes_log = _CsvLog(os.path.join(workdir, EPISODES_CSV),
                         ['step', 'episode', 'return', 'length', 'steps_per_second',
                          'wall_time'])
  eval_log = None
  tensorboard = _tensorboard_writer(workdir)

  def save_checkpoint():
    state = dict(progress, env_rng=checkpoint.numpy_rng_state(env.random_state),
                 eval_env_rng=checkpoint.numpy_rng_state(eval_env.random_state),
                 torch_rng=torch.get_rng_state())
    checkpoint.save(checkpoint_path, {
        'agent': config.agent.name, 'config': config.to_json_best_effort(),
        'env': env_description, 'state': agent.state_dict(), 'progress': state})

  def run_evaluation():
    nonlocal eval_log
    result = evaluation.evaluate(eval_env, agent, config.eval_episodes)
    row = {'step': progress['step'], **evaluation.summarize(result)}
    if eval_log is None:
      eval_log = _CsvLog(os.path.join(workdir, EVAL_CSV), list(row))
    eval_log.write(row)
    progress['last_eval'] = row
    if tensorboard:
      for key, value in row.items():
        if key != 'step':
          tensorboard.add_scalar(f'eval/{key}', value, progress['step'])
    logging.info('eval at step %d: return %.1f +- %.1f', progress['step'],
                 row['return_mean'], row['return_std'])
    return result

  total = config.total_steps
  start_time = time.time() - progress['wall_time']
  window_start, window_steps = time.time(), 0
  while progress['step'] < total:
    timestep = env.reset()
    episode_return, episode_length = 0.0, 0
    while not timestep.last():
      action = agent.select_action(timestep.observation, explore=True)
      next_timestep = env.step(action)
      agent.observe(Transition(
          timestep.observation, action, next_timestep.reward,
          next_timestep.discount, next_timestep.observation, next_timestep.last()))
      agent.update()
      timestep = next_timestep
      episode_return += timestep.reward
      episode_length += 1
      progress['step'] += 1
      window_steps += 1
      if progress['step'] % config.log_every == 0:
        rate = window_steps / max(time.time() - window_start, 1e-9)
        window_start, window_steps = time.time(), 0
        eta = (total - progress['step']) / max(rate, 1e-9)
        logging.info('step %d/%d | %.0f steps/s | last eval %s | ETA %dm%02ds',
                     progress['step'], total, rate,
                     f"{progress['last_eval'].get('return_mean', math.nan):.1f}",
                     eta // 60, eta % 60)
    progress['episode'] += 1
    progress['wall_time'] = time.time() - start_time
    episodes_log.write({
        'step': progress['step'], 'episode': progress['episode'],
        'return': round(episode_return, 4), 'length': episode_length,
        'steps_per_second': round(progress['step'] / max(progress['wall_time'], 1e-9), 1),
        'wall_time': round(progress['wall_time'], 2)})
    if tensorboard:
      tensorboard.add_scalar('train/episode_return', episode_return, progress['step'])
    if progress['step'] >= total:
      break  # the final evaluation and checkpoint follow the loop
    if progress['step'] >= progress['next_eval']:
      run_evaluation()
      while progress['next_eval'] <= progress['step']:
        progress['next_eval'] += config.eval_every
    if progress['step'] >= progress['next_checkpoint']:
      save_checkpoint()
      while progress['next_checkpoint'] <= progress['step']:
        progress['next_checkpoint'] += config.checkpoint_every

  result = run_evaluation()
  progress['wall_time'] = time.time() - start_time
  save_checkpoint()
  summary = dict(evaluation.summarize(result), steps=progress['step'],
                 train_episodes=progress['episode'], wall_time=progress['wall_time'],
                 returns=result['returns'])
  if tensorboard:
    tensorboard.close()
  checkpoint.save_json(result_path, summary)
  return summary
