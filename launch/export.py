r"""Exports a finished run as a shippable checkpoint with a JSON card.

    python launch/export.py --workdir=runs/primitives/run_s0 --out=checkpoints/run.pt

The exported file is the run's checkpoint without its replay buffer (same
format, loads with weights_only=True). The card beside it (run.json) holds
the command that trained it, its seed, env steps, wall time, and a fresh
evaluation (return, speed, upright / airborne fractions, peak height).
"""

import hashlib
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# pylint: disable=wrong-import-position
from absl import app
from absl import flags

from agents import checkpoint
from launch import evaluation
from launch import experiment

flags.DEFINE_string('workdir', None, 'Finished run folder.', required=True)
flags.DEFINE_string('out', None, 'Exported checkpoint path (.pt).', required=True)
flags.DEFINE_integer('episodes', 10, 'Evaluation episodes for the card.')
flags.DEFINE_integer('seed', 54321, 'Seed of the card\'s evaluation.')


def export(workdir, out, episodes, seed):
  source = os.path.join(workdir, experiment.CHECKPOINT)
  payload = checkpoint.load(source)
  payload['state'] = {k: v for k, v in payload['state'].items() if k != 'replay'}
  checkpoint.save(out, payload)
  summary = evaluation.evaluate_checkpoint(out, episodes, seed)
  command_file = os.path.join(workdir, 'command.txt')
  with open(out, 'rb') as f:
    digest = hashlib.sha256(f.read()).hexdigest()
  card = {
      'checkpoint': os.path.basename(out),
      'sha256': digest,
      'agent': payload['agent'],
      'task': json.loads(payload['config'])['task'],
      'command': open(command_file).read().strip() if os.path.exists(command_file) else None,
      'seed': json.loads(payload['config'])['seed'],
      'env_steps': payload['progress']['step'],
      'wall_time_s': round(payload['progress']['wall_time'], 1),
      'evaluation': {k: v for k, v in summary.items()
                     if k not in ('checkpoint', 'returns')},
      'evaluation_returns': summary['returns'],
  }
  checkpoint.save_json(os.path.splitext(out)[0] + '.json', card)
  return card


def main(argv):
  del argv
  f = flags.FLAGS
  try:
    card = export(f.workdir, f.out, f.episodes, f.seed)
  except ValueError as e:
    sys.exit(f'error: {e}')
  print(json.dumps(card['evaluation'], indent=2))


if __name__ == '__main__':
  app.run(main)
