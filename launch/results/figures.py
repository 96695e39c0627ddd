"""The figures of a sweep's methods: learning curves, and option usage by
kind of feature (matplotlib, imported only here, only when a figure is
drawn)."""

import textwrap

import numpy as np

from hier_composer.launch import stats
from hier_composer.launch.results.methods import runs_by_method
from hier_composer.launch.results.run_files import read_curves
from hier_composer.launch.results.run_files import require_evaluations
from hier_composer.launch.results.tables import usage_by_kind


def curves(groups, out, count_pretraining=False):
  import matplotlib  # pylint: disable=g-import-not-at-top
  matplotlib.use('Agg')
  import matplotlib.pyplot as plt  # pylint: disable=g-import-not-at-top
  from hier_composer.launch import plot  # pylint: disable=g-import-not-at-top
  fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
  methods = runs_by_method(groups)
  for index, (method, run_dirs) in enumerate(sorted(methods.items())):
    runs = require_evaluations(read_curves(run_dirs, count_pretraining))
    grid, values = plot.interpolate_seeds(list(runs.values()))
    band = np.array([stats.stratified_bootstrap_ci(values[:, i], np.mean, reps=500)
                     for i in range(values.shape[1])])
    plot.add_curve(ax, index, grid, values.mean(0), band.T,
                   plot.seeds_label(method, len(run_dirs)))
  ax.set_xlabel('environment steps, pre-training included' if count_pretraining else
                'environment steps (the meta-controller\'s low-level steps; '
                'primitives\' pre-training not included)', fontsize=7)
  ax.set_ylabel('evaluation return')
  ax.grid(alpha=0.3)
  plot.finish(fig, ax, len(methods), out, fontsize=7)


def kind_usage(groups, out, layout='train'):
  """One panel per method whose evaluations on `layout` counted option
  usage by kind of feature: for each kind a bar of the options' shares of
  the env steps there, stacked. Returns False (and draws nothing) where no
  method has them."""
  usage = {m: usage_by_kind(runs) for (m, l), runs in sorted(groups.items()) if l == layout}
  usage = {m: u for m, u in usage.items() if u}
  if not usage:
    return False
  import matplotlib  # pylint: disable=g-import-not-at-top
  matplotlib.use('Agg')
  import matplotlib.pyplot as plt  # pylint: disable=g-import-not-at-top
  fig, axes = plt.subplots(1, len(usage), figsize=(3.2 * len(usage), 3.2), dpi=120,
                           squeeze=False, sharey=True)
  for ax, (method, by_kind) in zip(axes[0], usage.items()):
    kinds = list(by_kind)
    options = list(next(iter(by_kind.values()))[1])
    bottom = np.zeros(len(kinds))
    for index, option in enumerate(options):
      shares = np.array([by_kind[k][1][option] for k in kinds])
      ax.bar(kinds, shares, bottom=bottom, color=f'C{index}', label=option)
      bottom += shares
    ax.set_title(textwrap.fill(method, 40), fontsize=7)
    ax.tick_params(labelsize=7)
    ax.set_xlabel('feature kind the torso is over or before', fontsize=7)
  axes[0][0].set_ylabel(f'share of env steps there ({layout})', fontsize=7)
  axes[0][-1].legend(fontsize=6, loc='upper left', bbox_to_anchor=(1.0, 1.0))
  fig.tight_layout()
  fig.savefig(out)
  plt.close(fig)
  return True
