"""Learning-curve plots from run folders."""

import csv
import os

import numpy as np
import pytest
from PIL import Image

from launch import plot


def _fake_run(path, steps, returns):
  os.makedirs(path)
  with open(os.path.join(path, 'eval.csv'), 'w', newline='') as f:
    writer = csv.writer(f)
    writer.writerow(['step', 'return_mean'])
    writer.writerows(zip(steps, returns))


def test_group_curve_interpolates_seeds_onto_one_grid(tmp_path):
  _fake_run(tmp_path / 'a', [0, 10, 20], [0, 10, 20])
  _fake_run(tmp_path / 'b', [0, 20], [10, 30])
  grid, mean, low, high = plot.group_curve([tmp_path / 'a', tmp_path / 'b'], points=3)
  np.testing.assert_allclose(grid, [0, 10, 20])
  np.testing.assert_allclose(mean, [5, 15, 25])
  np.testing.assert_allclose(low, [0, 10, 20])
  np.testing.assert_allclose(high, [10, 20, 30])


def test_plot_writes_a_png(tiny_ddpg_run, tmp_path):
  out = tmp_path / 'curve.png'
  plot.plot({'ddpg': [tiny_ddpg_run]}, str(out))
  assert Image.open(out).size[0] > 300


def test_missing_eval_csv_is_named(tmp_path):
  with pytest.raises(ValueError, match='eval.csv: no such file'):
    plot.read_curve(tmp_path)
