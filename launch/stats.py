"""Few-seed statistics as in Agarwal et al. 2021 (the `rliable` package),
in numpy: interquartile mean, stratified bootstrap confidence intervals and
the probability of improvement.

Scores are arrays of shape (runs, tasks): one number per training run (its
mean evaluation return) and per task or evaluation layout. The bootstrap
resamples runs with replacement within each task (stratified by task).
"""

import numpy as np


def iqm(scores):
  """Mean of the middle 50% of all run-task scores (25% trimmed each side:
  scipy.stats.trim_mean(values, 0.25), in numpy, since the bootstrap calls
  it thousands of times)."""
  values = np.sort(np.asarray(scores, dtype=float).ravel())
  if values.size == 0:
    raise ValueError('iqm of no scores')
  cut = int(0.25 * values.size)
  return float(np.mean(values[cut:values.size - cut]))


def stratified_bootstrap_ci(scores, statistic=iqm, reps=2000, confidence=0.95, seed=0):
  """(low, high) percentile interval of `statistic` under run resampling."""
  scores = np.asarray(scores, dtype=float)
  if scores.ndim == 1:
    scores = scores[:, None]
  rng = np.random.RandomState(seed)
  runs = scores.shape[0]
  samples = np.empty(reps)
  for i in range(reps):
    idx = rng.randint(0, runs, size=scores.shape)  # per task column
    samples[i] = statistic(np.take_along_axis(scores, idx, axis=0))
  alpha = (1 - confidence) / 2
  return float(np.quantile(samples, alpha)), float(np.quantile(samples, 1 - alpha))


def probability_of_improvement(x, y):
  """P(X > Y) for a random run of each (ties count half), averaged over tasks.

  x, y: (runs_x, tasks) and (runs_y, tasks). The Mann-Whitney U statistic
  over runs_x * runs_y, as in rliable.
  """
  x = np.asarray(x, dtype=float)
  y = np.asarray(y, dtype=float)
  if x.ndim == 1:
    x, y = x[:, None], y[:, None]
  per_task = [np.mean((x[:, t, None] > y[None, :, t]) + 0.5 * (x[:, t, None] == y[None, :, t]))
              for t in range(x.shape[1])]
  return float(np.mean(per_task))


def probability_of_improvement_ci(x, y, reps=2000, confidence=0.95, seed=0):
  x = np.asarray(x, dtype=float)
  y = np.asarray(y, dtype=float)
  if x.ndim == 1:
    x, y = x[:, None], y[:, None]
  rng = np.random.RandomState(seed)
  samples = np.empty(reps)
  for i in range(reps):
    xi = np.take_along_axis(x, rng.randint(0, x.shape[0], size=x.shape), axis=0)
    yi = np.take_along_axis(y, rng.randint(0, y.shape[0], size=y.shape), axis=0)
    samples[i] = probability_of_improvement(xi, yi)
  alpha = (1 - confidence) / 2
  return float(np.quantile(samples, alpha)), float(np.quantile(samples, 1 - alpha))
