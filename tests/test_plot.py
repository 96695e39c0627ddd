"""Learning-curve plots from run folders."""

import csv
import os

import numpy as np
import pytest
from PIL import Image

from hier_composer.launch import plot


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


def test_bands_take_their_lines_colour_and_many_groups_put_the_legend_beside(tmp_path):
  import matplotlib.pyplot as plt  # pylint: disable=g-import-not-at-top
  fig, ax = plt.subplots()
  for index in range(12):   # the first group has one seed: no band
    band = ([index - 1] * 2, [index + 1] * 2) if index else None
    plot.add_curve(ax, index, [0, 1], [index, index], band, f'g{index}')
  for line, band in zip(ax.lines[1:], ax.collections):
    np.testing.assert_allclose(band.get_facecolor()[0][:3],
                               plt.matplotlib.colors.to_rgb(line.get_color()))
  assert [l.get_linestyle() for l in ax.lines[9:11]] == ['-', '--']  # past the 10 colours
  plt.close(fig)
  for count in (2, 6):
    groups = {}
    for g in range(count):
      _fake_run(tmp_path / f'{count}_{g}', [0, 10], [g, g + 1])
      groups[f'group {g}'] = [tmp_path / f'{count}_{g}']
    plot.plot(groups, str(tmp_path / f'{count}.png'))
  inside, beside = (Image.open(tmp_path / f'{c}.png').size[0] for c in (2, 6))
  assert beside > inside + 100   # the legend widened the picture instead of hiding curves


def test_a_legend_entry_counts_its_seeds():
  assert plot.seeds_label('td3_scratch', 1) == 'td3_scratch (1 seed)'
  assert plot.seeds_label('td3_scratch', 3) == 'td3_scratch (3 seeds)'
