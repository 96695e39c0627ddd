"""DQN: double-Q, Huber loss, epsilon-greedy, hard target updates."""

import ml_collections
from ml_collections import config_dict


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


def experiment_overrides():
  return dict(total_steps=100_000, eval_every=10_000, checkpoint_every=10_000)
