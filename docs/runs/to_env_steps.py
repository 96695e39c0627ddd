r"""One-time conversion of the archived meta-controller runs to env steps.

Runs made before the training loop counted env steps for every agent logged
the meta-controller's steps (meta steps) in episodes.csv, eval.csv,
result.json and config.json. This rewrites them in env steps, keeping the
meta steps beside them (episodes.csv's `meta_steps`, result.json's
`meta_steps`), as the loop now writes them:

    python docs/runs/to_env_steps.py docs/runs

Every archived run has episodes of 1000 env steps and options of N=10 env
steps (or k=5, a divisor of N, when interruptible), so one meta step is
exactly N (or k) env steps there; the script checks that on every episode
and refuses otherwise. Runs already converted (episodes.csv has a
`meta_steps` column) are left alone.
"""

import csv
import glob
import io
import json
import os
import sys

from hier_composer.launch import run_folder

LOOP_STEP_KEYS = ('total_steps', 'eval_every', 'checkpoint_every', 'log_every')


def _rows(path):
  with open(path, newline='') as f:
    return list(csv.reader(f))


def _write_rows(path, rows):
  buffer = io.StringIO()
  csv.writer(buffer).writerows(rows)
  run_folder.write_text(path, buffer.getvalue())


def convert(run_dir):
  """Rewrites one run folder; returns False when there is nothing to do."""
  with open(os.path.join(run_dir, 'config.json')) as f:
    config = json.load(f)
  agent = config['agent']
  if agent['name'] != 'dqn_meta':
    return False
  episodes = _rows(os.path.join(run_dir, 'episodes.csv'))
  if 'meta_steps' in episodes[0]:
    return False
  factor = agent.get('interrupt_every') or agent['steps_per_option']
  episode_steps = round(config['task']['time_limit'] / config['task']['control_timestep'])
  header = episodes[0]
  step, length = header.index('step'), header.index('length')
  converted = [header[:length + 1] + ['meta_steps'] + header[length + 1:]]
  for row in episodes[1:]:
    if int(row[length]) * factor != episode_steps:
      raise SystemExit(f'{run_dir}: an episode of {row[length]} meta steps is not '
                       f'{episode_steps} env steps at {factor} a meta step')
    new = list(row)
    new[step] = str(int(row[step]) * factor)
    new[length] = str(int(row[length]) * factor)
    converted.append(new[:length + 1] + [row[length]] + new[length + 1:])
  _write_rows(os.path.join(run_dir, 'episodes.csv'), converted)
  evals = _rows(os.path.join(run_dir, 'eval.csv'))
  _write_rows(os.path.join(run_dir, 'eval.csv'),
              evals[:1] + [[str(int(r[0]) * factor)] + r[1:] for r in evals[1:]])
  result_path = os.path.join(run_dir, 'result.json')
  with open(result_path) as f:
    result = json.load(f)
  result['meta_steps'] = result['steps']
  result['steps'] *= factor
  run_folder.write_json(result_path, result)
  for key in LOOP_STEP_KEYS:
    config[key] *= factor
  run_folder.write_json(os.path.join(run_dir, 'config.json'), config)
  return True


def main(root):
  for config_path in sorted(glob.glob(os.path.join(root, '*', '*', 'config.json'))):
    run_dir = os.path.dirname(config_path)
    if convert(run_dir):
      print(f'{run_dir}: converted to env steps')


if __name__ == '__main__':
  main(sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__)))
