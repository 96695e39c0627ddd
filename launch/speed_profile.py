r"""Where on a course a policy is slow: its forward speed and the share of
env steps in each zone by the distance to the next feature ahead (on top of
one, within 1 m before one, 1-4 m before, farther), and, under the option
layer, which option ran there and how fast.

    python launch/speed_profile.py --checkpoint=checkpoints/hierarchy/meta_rough_finetune.pt \
        --layout=train --episodes=20 --markdown=docs/experiments/speed/speed_profile_hierarchy.md

A runner that hesitates at blocks shows it as a low speed in the zones at
and on them. Each env step counts in the zone where it ended: the course's
episode metrics `time_before_block` and `time_on_block` count the same
steps (at their default near_block_distance of 1 m); this says which
option spent them. Deterministic episodes, seeded like launch/evaluate.py's.
"""

import os
import sys

from absl import app
from absl import flags
import torch

from hier_composer.launch import cli
from hier_composer.launch import rollouts
from hier_composer.launch import run_folder
from hier_composer.launch.configs import experiment as experiment_config

flags.DEFINE_string('checkpoint', None, 'Checkpoint to profile.', required=True)
flags.DEFINE_string('task', None, 'A course task (default: the checkpoint\'s).')
flags.DEFINE_string('layout', 'train', 'Layout of the course.')
flags.DEFINE_integer('episodes', 20, 'Episodes to run (>= 1).')
flags.DEFINE_integer('seed', experiment_config.EVALUATION_SEED,
                     'Seed of the evaluation environment.')
flags.DEFINE_string('json', None, 'Write the profile here as JSON.')
flags.DEFINE_string('markdown', None, 'Write its table here (.md).')


def main(argv):
  del argv
  f = flags.FLAGS
  torch.set_num_threads(1)
  with cli.one_line_errors():
    cli.check_evaluation_outputs(f.episodes, f.json, None, 1)
    if f.markdown:
      cli.check_writable('--markdown', f.markdown)
    summary = rollouts.speed_profile(f.checkpoint, f.task, f.layout, f.episodes, f.seed)
  markdown = profile_table(summary)
  print(markdown)
  if f.markdown:
    run_folder.write_text(f.markdown, markdown)
  if f.json:
    run_folder.write_json(f.json, summary)


def profile_table(summary):
  """The profile as a markdown table (one row per zone)."""
  lines = [f"`{summary['checkpoint']}` on `{summary['task']}` ({summary['layout']}), "
           f"{summary['episodes']} episodes: return {summary['return_mean']:.1f}, "
           f"mean speed {summary['speed']:.2f} m/s", '',
           '| zone | share of env steps | speed (m/s) | options there: share of the zone, speed |',
           '|---|---|---|---|']
  for name, entry in summary['zones'].items():
    speed = '-' if entry['speed'] is None else f"{entry['speed']:.2f}"
    options = ', '.join(f"{o} {v['share']:.0%} at {v['speed']:.2f}"
                        for o, v in entry.get('options', {}).items()) or '-'
    lines.append(f"| {name} | {entry['share']:.0%} | {speed} | {options} |")
  return '\n'.join(lines) + '\n'


def run():
  """The console command's entry point."""
  app.run(main)


if __name__ == '__main__':
  run()
