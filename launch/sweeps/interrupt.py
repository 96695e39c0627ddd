"""Interruptible options (a variant of Table 1): the meta-controller decides
every 5 env steps instead of 10; 5 seeds on the training course, 200k env
steps (40k meta steps, the frozen runs' budget), evaluated like Table 1."""

from hier_composer.launch.sweeps import meta_variant


def get_sweep():
  return meta_variant(200_000, {'interrupt_every': 5}, eval_every=20_000)
