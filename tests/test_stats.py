"""Few-seed statistics: IQM, bootstrap intervals, probability of improvement."""

import numpy as np
import pytest

from hier_composer.launch import stats


def test_iqm_trims_a_quarter_each_side():
  assert stats.iqm([1, 2, 3, 4, 100, -100, 5, 6]) == pytest.approx(np.mean([2, 3, 4, 5]))
  assert stats.iqm([[1, 2], [3, 4]]) == pytest.approx(2.5)
  with pytest.raises(ValueError, match='no scores'):
    stats.iqm([])


def test_bootstrap_interval_brackets_the_estimate_and_shrinks_with_runs():
  rng = np.random.RandomState(0)
  few, many = rng.normal(size=5), rng.normal(size=200)
  low, high = stats.stratified_bootstrap_ci(few)
  assert low <= stats.iqm(few) <= high
  many_low, many_high = stats.stratified_bootstrap_ci(many)
  assert many_high - many_low < high - low
  assert stats.stratified_bootstrap_ci([3.0, 3.0, 3.0]) == (3.0, 3.0)


def test_probability_of_improvement():
  assert stats.probability_of_improvement([2, 3], [0, 1]) == 1.0
  assert stats.probability_of_improvement([0, 1], [2, 3]) == 0.0
  assert stats.probability_of_improvement([1, 1], [1, 1]) == 0.5
  assert stats.probability_of_improvement([0, 2], [1, 1]) == 0.5
  low, high = stats.probability_of_improvement_ci([2, 3, 4], [0, 1, 5])
  assert 0.0 <= low <= stats.probability_of_improvement([2, 3, 4], [0, 1, 5]) <= high <= 1.0
