"""As rough_library_finetune.py on the training course, with the options
fine-tuned at the DDPG baseline's learning rates (3e-4 for actor and
critic, against fine-tuning's default 1e-4): whether the options adapt to
the course faster within the hierarchy's 200k env steps."""

from hier_composer.agents import ddpg_config as ddpg
from hier_composer.launch.sweeps import meta_variant
from hier_composer.launch.sweeps.rough_library import EVALUATE_ON
from hier_composer.launch.sweeps.rough_library import LIBRARY


def get_sweep():
  baseline = ddpg.get_config()
  return meta_variant(200_000, {'option_paths': LIBRARY, 'finetune': {
      'enabled': True, 'actor_lr': baseline.actor_lr, 'critic_lr': baseline.critic_lr}},
                      eval_every=20_000, evaluate_on=EVALUATE_ON)
