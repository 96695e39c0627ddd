"""As rough_library_finetune.py on the training course, with two updates
of each option's learner per env step it ran (`finetune.updates_per_step=2`,
against 1): whether more learning from the same 200k env steps moves the
fine-tuned hierarchy further. Costs about twice the fine-tuning's compute.
The critic-only warm-up (`finetune.critic_warmup`, 5,000) counts updates,
as it does at 1 per step, so here the actors start after half as many of
their option's env steps (2,500). Run for seed 0 only: it
returned less than the default's seed 0 for twice the compute."""

from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON
from hier_composer.launch.sweeps.rough_library import LIBRARY


def get_sweep():
  return meta_variant(200_000, {'option_paths': LIBRARY, 'finetune': {
      'enabled': True, 'updates_per_step': 2}}, eval_every=20_000, evaluate_on=EVALUATE_ON)
