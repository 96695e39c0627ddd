"""The adaptation benchmark on `hurdles` (launch.sweeps.adaptation)."""

from launch.sweeps import adaptation


def get_sweep():
  return adaptation('hurdles')
