"""A2C with a Gaussian policy head (mu, log sigma from the network)."""

import ml_collections
from ml_collections import config_dict


def get_config():
  return ml_collections.ConfigDict(dict(
      name='a2c',
      hidden_sizes=(64, 64),
      layer_norm=False,
      lr=7e-4,
      gamma=0.99,
      gae_lambda=1.0,            # 1.0: plain n-step returns, as in A2C
      n_steps=16,
      vf_coef=0.5,
      ent_coef=0.0,
      max_grad_norm=0.5,
      log_std_bounds=(-5.0, 1.0),
      observation_keys=config_dict.placeholder(tuple),  # None: every key
  ))


def experiment_overrides():
  return dict(total_steps=1_000_000, eval_every=20_000, checkpoint_every=20_000)
