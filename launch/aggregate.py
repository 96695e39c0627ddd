r"""Collects a sweep's evaluations into tables and learning curves.

    python launch/aggregate.py --dir=runs/table1 --out=runs/table1_summary
    python launch/aggregate.py --dir=runs/table1 --dir=runs/finetune --out=runs/all

Writes <out>.md (with --summary_baseline, first one row per method against
the baseline trained on its own layout; then per method and evaluation
layout: episode mean and std as in the report, the interquartile mean of
the runs' mean returns with a 95% stratified-bootstrap confidence interval,
the task's metrics, and the probability of improvement between methods; then per method the env steps
its runs took to reach each of --thresholds, with the options' pre-training
steps beside them; with --adaptation, the terrain benchmark's table (return
at --at_steps, env steps to --fractions_of_best of the best method's final
return) and, with --speedup_at=N, the env steps each method took to reach
the return every other method had at N; with --ablation_reference, the
ablation table; then, for evaluations that counted them, where the flips
happen: near a block (or a terrain's feature), at a switch of option,
with the base rates and the options' usage, and the seconds spent before
and on blocks, and on terrain courses which option runs at which kind of
feature) and <out>_curves.png (evaluation return vs env steps, mean over
seeds with a 95% bootstrap band), and on terrain courses
<out>_usage_by_kind.png (the options' shares of the env steps at each kind
of feature, on `train`).
With --targets=METHOD it writes only the adaptation benchmark's targets
instead, one row per terrain (each --dir one terrain's sweep) and
meta-controller method, against METHOD learning from scratch.

A method is an agent, its variant (fine-tuned or interruptible options,
see method_name) and the layout it was trained on; the evaluation layouts are the run's
eval_<layout>.json files. Several --dir flags pool their runs into one table.
With --by_arm, the runs of a sweep with named arms are grouped and named by
their arm instead (arms that differ only in their length stay apart).
"""

import argparse

from hier_composer.launch import run_folder
from hier_composer.launch.results.figures import curves
from hier_composer.launch.results.figures import kind_usage
from hier_composer.launch.results.methods import collect
from hier_composer.launch.results.run_files import archive
from hier_composer.launch.results.tables import ablation_table
from hier_composer.launch.results.tables import adaptation_table
from hier_composer.launch.results.tables import block_time_table
from hier_composer.launch.results.tables import flips_table
from hier_composer.launch.results.tables import kind_usage_table
from hier_composer.launch.results.tables import MEDIAN_OVER_RUNS
from hier_composer.launch.results.tables import speedup_table
from hier_composer.launch.results.tables import steps_table
from hier_composer.launch.results.tables import summary_table
from hier_composer.launch.results.tables import table
from hier_composer.launch.results.tables import targets_table


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--dir', required=True, action='append',
                      help='a sweep folder; repeat to pool several')
  parser.add_argument('--out', required=True, help='output path without extension')
  parser.add_argument('--thresholds', default='500,1000,2000,3000',
                      help='comma-separated returns for the env-steps-to-reach table')
  parser.add_argument('--adaptation', action='store_true',
                      help='add the adaptation table (the terrain benchmark\'s)')
  parser.add_argument('--at_steps', default='50000,200000',
                      help='comma-separated env steps for the adaptation table\'s returns')
  parser.add_argument('--speedup_at', type=int,
                      help='with --adaptation: the table of env steps each method took to '
                      'reach the return every other method had at this many env steps')
  parser.add_argument('--fractions_of_best', default='0.5,0.9',
                      help='comma-separated fractions of the best final return for the '
                      'adaptation table')
  parser.add_argument('--by_arm', action='store_true',
                      help='group and name the runs of sweeps with named arms by arm')
  parser.add_argument('--ablation_reference',
                      help='add the ablation table: every method trained on the same '
                      'layout against this one, e.g. "dqn_meta[rough] (trained on train)"')
  parser.add_argument('--baseline', help='with --ablation_reference: the method whose '
                      'train return the table gives multiples of')
  parser.add_argument('--summary_baseline', action='append',
                      help='put the summary table first (one row per method, each against '
                      'the baseline trained on its own layout); repeat for each training '
                      'layout, e.g. "ddpg+td3 (trained on train)"')
  parser.add_argument('--count_pretraining', action='store_true',
                      help='count each run\'s options\' (or warm start\'s) pre-training in '
                      'its env steps, in the env-step tables and the curves (equal total '
                      'env steps)')
  parser.add_argument('--archive', help='also copy the runs\' small files to '
                      '<archive>/<sweep folder name>/')
  parser.add_argument('--targets', metavar='METHOD',
                      help='write only the adaptation targets\' table instead: each --dir '
                      'is one terrain\'s sweep, every meta-controller method there against '
                      'this from-scratch method, e.g. "ddpg+td3 (trained on train)"; '
                      '--speedup_at gives the env steps (default 50000)')
  args = parser.parse_args()
  if args.targets:
    try:
      targets = targets_table(args.dir, args.targets, args.speedup_at or 50_000)
    except ValueError as e:
      parser.exit(2, f'error: {e}\n')
    run_folder.write_text(f'{args.out}.md', targets)
    print(targets)
    return
  if args.speedup_at and not args.adaptation:
    parser.error('--speedup_at: expected with --adaptation')
  numbers = {}
  for flag in ('thresholds', 'at_steps', 'fractions_of_best'):
    text = getattr(args, flag)
    try:
      numbers[flag] = [float(t) for t in text.split(',')]
    except ValueError:
      parser.exit(2, f'error: --{flag}={text!r}: expected comma-separated numbers\n')
  count = args.count_pretraining
  try:
    groups = collect(args.dir, args.by_arm)
    steps = steps_table(groups, numbers['thresholds'], count)
  except ValueError as e:
    parser.exit(2, f'error: {e}\n')
  markdown, _ = table(groups)
  if args.summary_baseline:
    try:
      summary = summary_table(groups, args.summary_baseline)
    except ValueError as e:
      parser.exit(2, f'error: {e}\n')
    markdown = ('Summary (100 evaluation episodes per run and layout; return mean +- std '
                'over all the runs\' episodes):\n\n' + summary + '\n' + markdown)
  markdown += ('\nEnv steps to the first evaluation during training at or '
               f'above each return: {MEDIAN_OVER_RUNS}; '
               + ('the options\' pre-training counted in them.\n\n' if count else
                  'the pre-training steps of the options come on top.\n\n')
               + steps)
  if args.adaptation:
    try:
      adaptation = adaptation_table(groups, [int(s) for s in numbers['at_steps']],
                                    numbers['fractions_of_best'], count)
    except ValueError as e:
      parser.exit(2, f'error: {e}\n')
    markdown += ('\nAdaptation speed (mean evaluation return during training at given '
                 'env steps; env steps to fractions of the best method\'s final return, '
                 f'{MEDIAN_OVER_RUNS}):\n\n' + adaptation)
    speedup = speedup_table(groups, args.speedup_at, count) if args.speedup_at else ''
    if speedup:
      markdown += (f'\nSpeed-up: the env steps each method B took to reach the return '
                   f'method A had at {args.speedup_at:,} (first evaluation at or above '
                   f'it; {MEDIAN_OVER_RUNS}):\n\n' + speedup)
  if args.ablation_reference:
    try:
      ablation = ablation_table(groups, args.ablation_reference, args.baseline)
    except ValueError as e:
      parser.exit(2, f'error: {e}\n')
    markdown += ('\nAblation (the evaluation episodes of each run pooled; the change and '
                 'the probability of improvement are against the reference row):\n\n'
                 + ablation)
  flips = flips_table(groups)
  if flips:
    markdown += ('\nWhere the evaluation episodes flip (shares of all flips; '
                 'the base rates in brackets):\n\n' + flips)
  by_kind = kind_usage_table(groups)
  if by_kind:
    markdown += ('\nWhich option runs at which kind of feature (means over the runs of '
                 'the env steps per episode over or just before each kind, and each '
                 'option\'s share of them):\n\n' + by_kind)
  block_time = block_time_table(groups)
  if block_time:
    markdown += ('\nWhere the evaluation episodes spend their time (means over the '
                 'runs):\n\n' + block_time)
  if args.archive:  # only once every table could be made
    for sweep_dir in args.dir:
      archive(sweep_dir, args.archive)
  run_folder.write_text(f'{args.out}.md', markdown)
  curves(groups, f'{args.out}_curves.png', count)
  kind_usage(groups, f'{args.out}_usage_by_kind.png')
  print(markdown)


def run():
  """The console command's entry point."""
  main()


if __name__ == '__main__':
  run()
