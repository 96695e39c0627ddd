"""A2C with a Gaussian policy head (mu, log sigma from the network)."""

import ml_collections
from ml_collections import config_dict

from hier_composer import validation as v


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


RULES = dict(
    name=v.one_of('a2c'),
    hidden_sizes=v.LAYER_SIZES,
    layer_norm=v.BOOLEAN,
    lr=v.POSITIVE,
    gamma=v.UNIT_INTERVAL,
    gae_lambda=v.UNIT_INTERVAL,
    n_steps=v.POSITIVE_INT,
    vf_coef=v.NONNEGATIVE,
    ent_coef=v.NONNEGATIVE,
    max_grad_norm=v.POSITIVE,
    log_std_bounds=v.Rule('a (low, high) pair of finite numbers with low < high',
                          lambda x: len(x) == 2 and all(v.FINITE.accepts(y) for y in x)
                          and x[0] < x[1]),
    observation_keys=v.optional(v.STRINGS),
)


def check(config, prefix='config.agent'):
  del config, prefix  # every constraint is one key's

