"""The adaptation benchmark on `hurdles` (launch.sweeps.adaptation), with
plain DDPG from scratch as an extra arm: its first runs were made before
the from-scratch arm took TD3's switches."""

from launch.sweeps import adaptation


def get_sweep():
  return adaptation('hurdles', extra_arms=('ddpg',))
