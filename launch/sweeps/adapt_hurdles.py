"""The adaptation benchmark on `hurdles` (launch.sweeps.adaptation), with two
extra arms: plain DDPG from scratch (its first runs were made before the
from-scratch arm took TD3's switches), and the frozen meta-controller
trained on random layouts (on the fixed layouts of other layout seeds the
one trained on the fixed layout keeps 31% and 73% of its return)."""

from hier_composer.launch.sweeps import adaptation


def get_sweep():
  return adaptation('hurdles', extra_arms=('ddpg', 'meta_rough_random'))
