r"""Learning curves to PNG: evaluation return vs env steps, mean and spread
over the seeds of each group of runs.

    python launch/plot.py --out=runs/run_curve.png runs/run_ddpg_s*
    python launch/plot.py --out=curves.png --group=ddpg:runs/obst_ddpg_s* \
        --group=hier:runs/obst_meta_s*

Each run folder contributes its eval.csv (or, with --train, episodes.csv).
"""

import argparse
import csv
import glob
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # pylint: disable=g-import-not-at-top
import numpy as np


def read_curve(run_dir, train=False):
  """(steps, returns) of one run."""
  name, column = ('episodes.csv', 'return') if train else ('eval.csv', 'return_mean')
  path = os.path.join(run_dir, name)
  if not os.path.exists(path):
    raise ValueError(f'{path}: no such file (is {run_dir} a run folder?)')
  with open(path, newline='') as f:
    rows = list(csv.DictReader(f))
  return (np.array([float(r['step']) for r in rows]),
          np.array([float(r[column]) for r in rows]))


def seed_curves(run_dirs, train=False, points=100):
  """Seeds interpolated onto one step grid: (grid, values of shape (seeds, points))."""
  return interpolate_seeds([read_curve(d, train) for d in run_dirs], points)


def interpolate_seeds(curves, points=100):
  """(steps, returns) curves onto one step grid, where all of them have
  evaluations: (grid, values of shape (seeds, points))."""
  end = min(c[0][-1] for c in curves)
  start = max(c[0][0] for c in curves)
  grid = np.linspace(start, end, points)
  return grid, np.stack([np.interp(grid, s, r) for s, r in curves])


def group_curve(run_dirs, train=False, points=100):
  """(grid, mean, min, max) over seeds."""
  grid, values = seed_curves(run_dirs, train, points)
  return grid, values.mean(0), values.min(0), values.max(0)


# More groups than this: the legend goes beside the axes, not over the curves.
LEGEND_INSIDE_AT_MOST = 4


def seeds_label(label, seeds):
  """A group's legend entry: its label and how many seeds it averages."""
  return f'{label} ({seeds} seed{"" if seeds == 1 else "s"})'


def add_curve(ax, index, grid, mean, band, label):
  """Group `index`'s mean and, if `band` is (low, high), its band in the
  same colour (left to itself the band would take the next colour of the
  cycle). Past the colour cycle's length the lines are dashed, then dotted,
  so no two groups look alike."""
  colours = len(plt.rcParams['axes.prop_cycle'])
  line, = ax.plot(grid, mean, label=label,
                  linestyle=('-', '--', ':')[index // colours % 3])
  if band is not None:
    ax.fill_between(grid, band[0], band[1], alpha=0.25, color=line.get_color())


def finish(fig, ax, count, out, fontsize=None):
  """Legend (beside the axes for more than LEGEND_INSIDE_AT_MOST groups),
  layout, save, close."""
  fig.tight_layout()   # before the legend, so an outside one widens the picture
  if count > LEGEND_INSIDE_AT_MOST:
    ax.legend(loc='upper left', bbox_to_anchor=(1.02, 1.0), fontsize=fontsize or 'small')
  else:
    ax.legend(fontsize=fontsize)
  os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
  fig.savefig(out, bbox_inches='tight')
  plt.close(fig)


def plot(groups, out, train=False, title=None):
  fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
  for index, (label, run_dirs) in enumerate(groups.items()):
    grid, mean, low, high = group_curve(run_dirs, train)
    add_curve(ax, index, grid, mean, (low, high) if len(run_dirs) > 1 else None,
              seeds_label(label, len(run_dirs)))
  ax.set_xlabel('environment steps')
  ax.set_ylabel('training episode return' if train else 'evaluation return')
  if title:
    ax.set_title(title)
  ax.grid(alpha=0.3)
  finish(fig, ax, len(groups), out)


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('runs', nargs='*', help='run folders of one group')
  parser.add_argument('--group', action='append', default=[],
                      help='LABEL:GLOB, repeatable')
  parser.add_argument('--out', required=True)
  parser.add_argument('--train', action='store_true', help='plot training episodes')
  parser.add_argument('--title')
  args = parser.parse_args()
  groups = {}
  if args.runs:
    groups['runs'] = sorted(args.runs)
  for spec in args.group:
    label, _, pattern = spec.partition(':')
    matches = sorted(glob.glob(pattern))
    if not matches:
      parser.error(f'--group {spec!r}: no run folder matches {pattern!r}')
    groups[label] = matches
  if not groups:
    parser.error('no runs given')
  try:
    plot(groups, args.out, args.train, args.title)
  except ValueError as e:
    parser.exit(2, f'error: {e}\n')
  print(f'wrote {args.out}')


def run():
  """The console command's entry point."""
  main()


if __name__ == '__main__':
  run()
