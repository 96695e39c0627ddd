r"""Exports a finished run as a shippable checkpoint with a JSON card.

    python launch/export.py --workdir=runs/primitives/run_s0 --out=checkpoints/report/run.pt

The exported file is the run's checkpoint without its replay buffer (same
format, loads with weights_only=True). The card beside it (run.json) holds
the command that trained it, its seed, env steps (its own, and those that
pre-trained its options or its warm start, from their cards), wall time,
and a fresh evaluation (return, speed, upright / airborne fractions, peak
height) on its own task and on each `--also_on` task: `task`, `task:layout` or
`task:key=value,...` (task settings), e.g. `--also_on=obstacles:num_blocks=0
--also_on=obstacles:train`: a primitive that reads the course's
observation on flat ground and alone on the course. Nothing is written
unless every evaluation succeeds.
"""

import ast
import hashlib
import json
import os
import sys

from absl import app
from absl import flags
import torch

from hier_composer.agents import checkpoint
from hier_composer import check_settings
from hier_composer.launch import cli
from hier_composer.launch import rollouts
from hier_composer.launch import run_folder
from hier_composer.launch.results import run_files
from hier_composer.launch.configs import experiment as experiment_config

flags.DEFINE_string('workdir', None, 'Finished run folder.', required=True)
flags.DEFINE_string('out', None, 'Exported checkpoint path (.pt).', required=True)
flags.DEFINE_integer('episodes', 10, 'Evaluation episodes for the card.')
flags.DEFINE_integer('seed', experiment_config.CARD_EVALUATION_SEED,
                     'Seed of the card\'s evaluation.')
flags.DEFINE_multi_string('also_on', [], 'Also evaluate on this task: task, task:layout '
                          'or task:key=value,... (task settings).')


def _evaluation(summary):
  return {k: v for k, v in summary.items() if k not in ('checkpoint', 'returns')}


def parse_also_on(entry):
  """'obstacles:train' -> ('obstacles', {'layout': 'train'});
  'obstacles:num_blocks=0' -> ('obstacles', {'num_blocks': 0})."""
  task, _, rest = entry.partition(':')
  if not rest:
    return task, {}
  if '=' not in rest:
    return task, {'layout': rest}
  overrides = {}
  for item in rest.split(','):
    key, equals, value = item.partition('=')
    if not equals or not key:
      raise experiment_config.ConfigError(
          f'--also_on={entry!r}: expected task, task:layout or task:key=value,...')
    try:
      overrides[key] = ast.literal_eval(value)
    except (ValueError, SyntaxError):
      overrides[key] = value
  return task, overrides


def export(workdir, out, episodes, seed, also_on=()):
  also_on = {entry: parse_also_on(entry) for entry in also_on}
  for entry, (task, overrides) in also_on.items():  # before any evaluation
    check_settings(task, overrides, prefix=f'--also_on={entry!r}: {task}')
  source = os.path.join(workdir, run_folder.CHECKPOINT)
  payload = checkpoint.load(source)
  payload['state'] = policy_only(payload['state'])
  # Evaluated from a temporary file beside `out`; the checkpoint and its
  # card are renamed into place together once every evaluation succeeded.
  staged = f'{out}.export.{os.getpid()}'
  card_path = os.path.splitext(out)[0] + '.json'
  staged_card = f'{card_path}.export.{os.getpid()}'
  try:
    checkpoint.save(staged, payload)
    summary = rollouts.evaluate_checkpoint(staged, episodes, seed)
    others = {entry: rollouts.evaluate_checkpoint(staged, episodes, seed, task, overrides)
              for entry, (task, overrides) in also_on.items()}
    command_file = os.path.join(workdir, run_folder.COMMAND)
    commands = open(command_file).read().splitlines() if os.path.exists(command_file) else []
    with open(staged, 'rb') as f:
      digest = hashlib.sha256(f.read()).hexdigest()
    card = {
        'checkpoint': os.path.basename(out),
        'sha256': digest,
        'agent': payload['agent'],
        'task': checkpoint.saved_config(payload)['task'],
        'command': commands[0] if commands else None,
        'resumed_with': commands[1:],
        'seed': checkpoint.saved_config(payload)['seed'],
        'env_steps': payload['progress']['step'],
        # What trained its options or its warm start, from their cards
        # (None when one has none): env_steps + this is what it cost in all.
        'pretraining_env_steps': run_files.pretraining_env_steps(workdir),
        'wall_time_s': round(payload['progress']['wall_time'], 1),
        'evaluation': _evaluation(summary),
        'evaluation_returns': summary['returns'],
    }
    if others:
      card['also_evaluated_on'] = {entry: dict(_evaluation(other), returns=other['returns'])
                                   for entry, other in others.items()}
    run_folder.write_json(staged_card, card)
    os.replace(staged, out)
    os.replace(staged_card, card_path)
  finally:
    for path in (staged, staged_card):
      if os.path.exists(path):
        os.remove(path)
  return card


def policy_only(state):
  """An agent state without its replay buffers (the meta-controller's
  fine-tuned options' and residual learner's too)."""
  state = {k: v for k, v in state.items() if k != 'replay'}
  if 'options' in state:
    state['options'] = {name: policy_only(s) for name, s in state['options'].items()}
  if 'residual' in state:
    state['residual'] = policy_only(state['residual'])
  return state


def main(argv):
  del argv
  f = flags.FLAGS
  torch.set_num_threads(1)
  with cli.one_line_errors():
    if f.episodes < 1:
      raise experiment_config.ConfigError(f'--episodes={f.episodes}: expected >= 1')
    cli.check_writable('--out', f.out)
    card = export(f.workdir, f.out, f.episodes, f.seed, f.also_on)
  print(json.dumps(card['evaluation'], indent=2))


def run():
  """The console command's entry point."""
  app.run(main)


if __name__ == '__main__':
  run()
