"""DDPG: OpenAI Baselines' variant (layer norm + adaptive parameter noise)."""

import ml_collections
from ml_collections import config_dict


def get_config():
  return ml_collections.ConfigDict(dict(
      name='ddpg',
      hidden_sizes=(256, 256),
      layer_norm=True,
      actor_lr=3e-4,
      critic_lr=3e-4,
      gamma=0.99,
      tau=0.005,
      batch_size=256,
      replay_capacity=1_000_000,
      random_steps=5_000,        # uniform random actions before the policy acts
      learning_starts=5_000,
      updates_per_step=1,
      exploration='param',       # 'param' | 'gaussian' | 'ou'
      action_noise_stddev=0.1,   # gaussian / ou, in units of half the action range
      param_noise_initial_stddev=0.2,
      param_noise_target_stddev=0.2,
      param_noise_adaptation=1.01,
      param_noise_adapt_every=50,
      observation_keys=config_dict.placeholder(tuple),  # None: every key
  ))


def experiment_overrides():
  return dict(total_steps=300_000, eval_every=10_000, checkpoint_every=10_000)
