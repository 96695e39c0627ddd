"""The adaptation benchmark on `stairs` (launch.sweeps.adaptation)."""

from hier_composer.launch.sweeps import adaptation


def get_sweep():
  return adaptation('stairs')
