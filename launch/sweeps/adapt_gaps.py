"""The adaptation benchmark on `gaps` (launch.sweeps.adaptation)."""

from launch.sweeps import adaptation


def get_sweep():
  return adaptation('gaps')
