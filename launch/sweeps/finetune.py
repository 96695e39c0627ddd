"""Fine-tuning the primitives while the meta-controller learns (a variant of
Table 1): 5 seeds on the training course, 100k env steps (10k meta
steps, half the frozen runs' budget), evaluated like Table 1."""

from hier_composer.launch.sweeps import meta_variant


def get_sweep():
  return meta_variant(100_000, {'finetune': {'enabled': True}}, eval_every=20_000)
