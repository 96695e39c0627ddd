"""DQN: double-Q, Huber loss, epsilon-greedy, hard target updates."""

import ml_collections
from ml_collections import config_dict

from hier_composer import validation as v


def get_config():
  return ml_collections.ConfigDict(dict(
      name='dqn',
      hidden_sizes=(256, 256),
      layer_norm=False,
      lr=5e-4,
      gamma=0.99,
      batch_size=128,
      replay_capacity=200_000,
      learning_starts=1_000,
      train_every=1,
      double_q=True,
      tau=1.0,                   # < 1: Polyak averaging instead of hard copies
      target_update_every=500,   # updates between hard target copies
      max_grad_norm=10.0,
      epsilon_start=1.0,
      epsilon_end=0.05,
      epsilon_decay_steps=20_000,
      observation_keys=config_dict.placeholder(tuple),  # None: every key
  ))


RULES = dict(
    name=v.one_of('dqn'),
    hidden_sizes=v.LAYER_SIZES,
    layer_norm=v.BOOLEAN,
    lr=v.POSITIVE,
    gamma=v.UNIT_INTERVAL,
    batch_size=v.POSITIVE_INT,
    replay_capacity=v.POSITIVE_INT,
    learning_starts=v.NONNEGATIVE_INT,
    train_every=v.POSITIVE_INT,
    double_q=v.BOOLEAN,
    tau=v.Rule('a number in (0, 1]', lambda x: v.UNIT_INTERVAL.accepts(x) and x > 0),
    target_update_every=v.POSITIVE_INT,
    max_grad_norm=v.NONNEGATIVE,
    epsilon_start=v.UNIT_INTERVAL,
    epsilon_end=v.UNIT_INTERVAL,
    epsilon_decay_steps=v.POSITIVE_INT,
    observation_keys=v.optional(v.STRINGS),
)


def check(config, prefix='config.agent'):
  """What one key's rule cannot say."""
  v.check_batch_fits(config, prefix)

