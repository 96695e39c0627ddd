"""The learning-curve figure of a sweep's methods (matplotlib, imported
only here, only when a figure is drawn)."""

import numpy as np

from hier_composer.launch import stats
from hier_composer.launch.results.methods import runs_by_method
from hier_composer.launch.results.run_files import read_curves
from hier_composer.launch.results.run_files import require_evaluations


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
    plot.add_curve(ax, index, grid, values.mean(0), band.T, f'{method} ({len(run_dirs)} seeds)')
  ax.set_xlabel('environment steps, pre-training included' if count_pretraining else
                'environment steps (the meta-controller\'s low-level steps; '
                'primitives\' pre-training not included)', fontsize=7)
  ax.set_ylabel('evaluation return')
  ax.grid(alpha=0.3)
  plot.finish(fig, ax, len(methods), out, fontsize=7)
