"""What the training loop reports and keeps, as observers it calls.

The loop (launch/loop.py) steps the environment and the agent and counts
env steps; everything else is an observer, called in order at these points
(each method optional, as stable-baselines3's callbacks):

    on_start(run)               before the first step (after a resume too)
    on_step(run)                after each agent step
    on_episode(run, row, last)  after each training episode (`row`: its
                                episodes.csv row; `last`: the run's final one)
    on_evaluation(run, row)     after each evaluation (`row`: its eval.csv row)
    on_end(run)                 after the last episode, in order: the final
                                evaluation, the checkpoint, result.json
    close()                     always, last (also after an error)

`run` is the loop's `Run`: config, workdir, environments, agent, progress
counters (`run.progress`, saved in the checkpoint) and `run.stop_signal`.
"""

import os
import signal
import threading
import time

from absl import logging

from hier_composer.launch import rollouts
from hier_composer.launch import run_folder


class Observer:
  """The no-op base: subclasses override what they need."""

  def on_start(self, run):
    pass

  def on_step(self, run):
    pass

  def on_episode(self, run, row, last):
    pass

  def on_evaluation(self, run, row):
    pass

  def on_end(self, run):
    pass

  def close(self):
    pass


class StopOnSignals(Observer):
  """SIGINT and SIGTERM set `run.stop_signal`: the loop finishes the
  episode, `Checkpoints` writes one, and the loop stops (RunInterrupted). A
  second signal acts as by default. Only in the main thread, where Python
  delivers signals."""

  def __init__(self):
    self._previous = {}

  def on_start(self, run):
    if threading.current_thread() is not threading.main_thread():
      return
    self._previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

    def handler(signum, frame):
      del frame
      run.stop_signal = signum
      self.close()

    for s in self._previous:
      signal.signal(s, handler)

  def close(self):
    for s, h in self._previous.items():
      signal.signal(s, h)
    self._previous = {}


class ProgressLog(Observer):
  """Every `log_every` env steps, one line: the step, the env steps per
  second over the steps since the previous line, the last evaluation's
  return, and the time left at that rate (not while the agent is still in
  its warm-up, whose random actions and missing updates run faster)."""

  def __init__(self, log_every, total_steps):
    self._every, self._total = log_every, total_steps
    self._window = None

  def on_start(self, run):
    self._window = (time.time(), run.progress['step'])
    self._next = (run.progress['step'] // self._every + 1) * self._every

  def on_step(self, run):
    step = run.progress['step']
    if step < self._next:
      return
    started, first = self._window
    now = time.time()
    rate = (step - first) / max(now - started, 1e-9)
    self._window = (now, step)
    last_eval = run.progress['last_eval'].get('return_mean')
    warmup = getattr(run.agent, 'warmup_env_steps', 0)
    if first < warmup:
      eta = f'ETA after the warm-up ({warmup} env steps)'
    else:
      seconds = int((self._total - step) / max(rate, 1e-9))
      eta = f'ETA {seconds // 3600}h{seconds // 60 % 60:02d}m' if seconds >= 3600 else \
          f'ETA {seconds // 60}m{seconds % 60:02d}s'
    logging.info('step %d/%d | %.0f env steps/s over the last %d | last eval %s | %s', step,
                 self._total, rate, step - first,
                 'none yet' if last_eval is None else f'{last_eval:.1f}', eta)
    while self._next <= step:
      self._next += self._every


class EpisodeLog(Observer):
  """episodes.csv: one row per training episode."""

  def __init__(self, path, columns):
    self._log = run_folder.CsvLog(path, columns)

  def on_episode(self, run, row, last):
    self._log.write(row)


class EvaluationLog(Observer):
  """eval.csv: one row per evaluation (its columns are the first row's)."""

  def __init__(self, path):
    self._path, self._log = path, None

  def on_evaluation(self, run, row):
    if self._log is None:
      self._log = run_folder.CsvLog(self._path, list(row))
    self._log.write(row)
    logging.info('eval at step %d: return %.1f +- %.1f', row['step'], row['return_mean'],
                 row['return_std'])


class TensorBoardLog(Observer):
  """The same curves as TensorBoard events under `folder` (needs the
  `tensorboard` extra)."""

  def __init__(self, folder):
    from torch.utils.tensorboard import SummaryWriter  # pylint: disable=g-import-not-at-top
    self._writer = SummaryWriter(folder)

  def on_episode(self, run, row, last):
    self._writer.add_scalar('train/episode_return', row['return'], row['step'])

  def on_evaluation(self, run, row):
    for key, value in row.items():
      if key != 'step':
        self._writer.add_scalar(f'eval/{key}', value, row['step'])

  def close(self):
    self._writer.close()


def tensorboard_log(workdir):
  """A TensorBoardLog in the run folder where tensorboard is installed,
  else None; the log says which, once."""
  folder = os.path.join(workdir, run_folder.TENSORBOARD)
  try:
    observer = TensorBoardLog(folder)
  except ImportError:
    logging.info('TensorBoard: not installed, no events written (pip install '
                 "'hier-composer[tensorboard]' to write them)")
    return None
  logging.info('TensorBoard: writing events to %s', folder)
  return observer


class Evaluation(Observer):
  """Evaluates every `every` env steps (at the first episode end at or past
  each multiple) and once at the end, `episodes` episodes in the evaluation
  environment, seeded from `seed` and the env step (so evaluations do not
  depend on where a run was stopped and resumed). The final result is
  `run.final_evaluation`."""

  def __init__(self, every, episodes, seed):
    self._every, self._episodes, self._seed = every, episodes, seed

  def evaluate(self, run, observers):
    progress = run.progress
    result = rollouts.evaluate(run.eval_env, run.agent, self._episodes,
                               seed=rollouts.evaluation_seed(self._seed, progress['step']))
    row = {'step': progress['step'], **rollouts.summarize(result)}
    progress['last_eval'] = row
    for observer in observers:
      observer.on_evaluation(run, row)
    # The next one is due `every` on, also after the final one: a run
    # trained on later goes on at the uninterrupted run's schedule.
    while progress['next_eval'] <= progress['step']:
      progress['next_eval'] += self._every
    return result

  def on_episode(self, run, row, last):
    if not last and run.progress['step'] >= run.progress['next_eval']:
      self.evaluate(run, run.observers)

  def on_end(self, run):
    run.final_evaluation = self.evaluate(run, run.observers)


class Checkpoints(Observer):
  """Writes the checkpoint every `every` env steps (at episode ends), when
  a signal asks the run to stop, and at the end."""

  def __init__(self, every):
    self._every = every

  def on_episode(self, run, row, last):
    progress = run.progress
    if not last and (progress['step'] >= progress['next_checkpoint'] or run.stop_signal):
      run.save_checkpoint()
      while progress['next_checkpoint'] <= progress['step']:
        progress['next_checkpoint'] += self._every

  def on_end(self, run):
    run.save_checkpoint()


class ResultFile(Observer):
  """result.json: the final evaluation's summary, the run's counters."""

  def __init__(self, path):
    self._path = path

  def on_end(self, run):
    result, progress = run.final_evaluation, run.progress
    summary = dict(rollouts.summarize(result), steps=progress['step'],
                   train_episodes=progress['episode'], wall_time=progress['wall_time'],
                   returns=result['returns'])
    for key in run.kind.extra_columns:
      summary[key] = progress[key]
    run_folder.write_json(self._path, summary)
    run.summary = summary
