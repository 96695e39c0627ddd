"""The run folder: its files, its lock, and writes that are all atomic.

A run folder holds one training run (launch/loop.py):

    config.json      the run's config
    command.txt      every command line that started or resumed it, one a line
    checkpoint.pt    the latest checkpoint (agents/checkpoint.py)
    episodes.csv     one row per training episode
    eval.csv         one row per evaluation during training
    result.json      the final evaluation, once the run is complete
    tensorboard/     the same curves as TensorBoard events (if installed)
    .lock            while a process trains in the folder: its lock (removed
                     when the run ends; a killed run leaves it, harmless)

Every file is replaced whole (written to a temporary file in the folder,
fsync'ed, renamed over the old one), so a killed process leaves each file
as it was before the write or after it, never half-written; a CSV row is
added by rewriting its file. Temporary files left by a kill in the middle
of a write are removed when a run starts or resumes.
"""

import csv
import fcntl
import glob
import io
import json
import os
import socket

from hier_composer.agents import checkpoint

CONFIG = 'config.json'
COMMAND = 'command.txt'
CHECKPOINT = 'checkpoint.pt'
EPISODES_CSV = 'episodes.csv'
EVAL_CSV = 'eval.csv'
RESULT = 'result.json'
TENSORBOARD = 'tensorboard'
LOCK = '.lock'
RUN_FILES = (CONFIG, COMMAND, CHECKPOINT, EPISODES_CSV, EVAL_CSV, RESULT, TENSORBOARD)


class RunFolderError(ValueError):
  """A run folder that cannot be used as asked (message: one line)."""


def write_text(path, text):
  checkpoint.write_atomically(path, text.encode())


def write_json(path, data):
  write_text(path, json.dumps(data, indent=2) + '\n')


def append_line(path, line):
  """Adds one line to a text file by replacing it whole."""
  old = open(path).read() if os.path.exists(path) else ''
  write_text(path, old + line.rstrip('\n') + '\n')


def missing_results(workdir, evaluate_on):
  """The files a finished sweep run has and this one lacks: result.json and
  eval_<name>.json for each evaluation name of `evaluate_on` (a layout, or a
  sweep's evaluate_variants name)."""
  needed = [RESULT] + [f'eval_{layout}.json' for layout in evaluate_on]
  return [name for name in needed if not os.path.exists(os.path.join(workdir, name))]


def existing_run_files(workdir):
  """The run files already in `workdir` (any of RUN_FILES)."""
  return [name for name in RUN_FILES if os.path.exists(os.path.join(workdir, name))]


def remove_partial_writes(workdir):
  """Deletes the temporary files of writes a kill interrupted."""
  for path in glob.glob(os.path.join(glob.escape(workdir), '*.tmp.*')):
    os.remove(path)


def lock_holder(workdir):
  """Who holds the folder's lock, read without taking it (so it is safe
  beside a running process): its holder text ('process N on HOST'), or None
  when no live process holds it. The holder writes that text when it takes
  the lock and clears it when it ends; a process killed outright leaves it,
  so a holder on this machine counts only while its process lives (a reused
  process id would be taken for it), and one on another machine, which this
  one cannot see, counts while its text is there."""
  path = os.path.join(workdir, LOCK)
  holder = open(path).read().strip() if os.path.exists(path) else ''
  words = holder.split()
  if len(words) != 4 or words[0] != 'process' or not words[1].isdigit():
    return None
  if words[3] != socket.gethostname():
    return holder
  try:
    os.kill(int(words[1]), 0)
  except ProcessLookupError:
    return None
  except PermissionError:  # alive, another user's
    pass
  return holder


class Lock:
  """An exclusive lock on a run folder for the life of one process: an
  advisory `flock` on `.lock` (released by the kernel whatever way the
  process ends), the file holding 'process N on HOST'. A run that ends
  removes the file; one killed outright leaves it, stale and harmless (the
  next run takes it)."""

  def __init__(self, workdir):
    self.path = os.path.join(workdir, LOCK)
    self._file = None

  def __enter__(self):
    while True:
      file = open(self.path, 'a+')
      try:
        fcntl.flock(file, fcntl.LOCK_EX | fcntl.LOCK_NB)
      except BlockingIOError:
        file.seek(0)
        holder = file.read().strip() or 'another process'
        file.close()
        raise RunFolderError(f'{os.path.dirname(self.path)} is in use by {holder}: '
                             'wait for it to end or choose another --workdir') from None
      try:  # the file may have been removed by its last holder after we opened it
        same = os.stat(self.path).st_ino == os.fstat(file.fileno()).st_ino
      except FileNotFoundError:
        same = False
      if same:
        break
      file.close()
    self._file = file
    self._file.seek(0)
    self._file.truncate()
    self._file.write(f'process {os.getpid()} on {socket.gethostname()}\n')
    self._file.flush()
    return self

  def __exit__(self, *exc_info):
    os.remove(self.path)   # while still held: a waiting opener retries on a new file
    fcntl.flock(self._file, fcntl.LOCK_UN)
    self._file.close()


class CsvLog:
  """A CSV file of rows keyed by their first column, the env step. An
  existing file keeps its columns (a resumed run's rows line up with it)."""

  def __init__(self, path, columns):
    self.path, self.columns = path, list(columns)
    if os.path.exists(path):
      with open(path, newline='') as f:
        header = next(csv.reader(f), None)
      if header:
        self.columns = header

  def write(self, row):
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    if not os.path.exists(self.path):
      writer.writerow(self.columns)
    writer.writerow([row.get(c, '') for c in self.columns])
    old = open(self.path).read() if os.path.exists(self.path) else ''
    write_text(self.path, old + buffer.getvalue())


def truncate_csv(path, max_step):
  """Drops the rows logged after env step `max_step` (those a resumed run
  will log again); with max_step 0, every row."""
  if not os.path.exists(path):
    return
  with open(path, newline='') as f:
    rows = list(csv.reader(f))
  kept = rows[:1] + [r for r in rows[1:] if int(r[0]) <= max_step]
  buffer = io.StringIO()
  csv.writer(buffer).writerows(kept)
  write_text(path, buffer.getvalue())
