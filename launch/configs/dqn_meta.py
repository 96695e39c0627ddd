"""The meta-controller: DQN over the shipped locomotion primitives.

Each action runs one option (a frozen low-level policy) for
`steps_per_option` control steps; `total_steps` counts meta steps (one
meta step = 10 env steps by default). Relative checkpoint paths are taken
from the repository root when they do not exist from the working directory.
"""

import ml_collections

from launch.configs import dqn


def get_config():
  config = dqn.get_config()
  config.update(dict(
      name='dqn_meta',
      hidden_sizes=(256, 256),
      lr=5e-4,
      gamma=0.99,                 # per meta step (0.5 s of simulated time)
      batch_size=128,
      replay_capacity=100_000,
      learning_starts=500,
      target_update_every=250,
      epsilon_decay_steps=5_000,
  ))
  # One option per checkpoint, named by its file name; meta action i runs
  # option i.
  config.option_paths = ('checkpoints/run.pt', 'checkpoints/jump_high.pt',
                         'checkpoints/jump_far.pt')
  config.steps_per_option = 10
  config.option_discount = 1.0      # sum the low-level rewards within an option
  # k > 0: the meta-controller may interrupt the running option every k
  # low-level steps (agents/options.py); 0: options run their N steps.
  config.interrupt_every = 0
  # Fine-tuning the options while the meta-controller learns: each option's
  # DDPG learner (warm-started from its checkpoint) trains on the low-level
  # transitions of the steps it runs, with the course's reward.
  config.finetune = ml_collections.ConfigDict(dict(
      enabled=False,
      actor_lr=1e-4,
      critic_lr=1e-4,
      batch_size=256,
      replay_capacity=300_000,
      learning_starts=2_000,      # an option's transitions before its first update
      # Critic-only updates before the actor follows: a primitive's critic
      # learned its own reward (a jump's), not the course's.
      critic_warmup=5_000,
      explore=True,               # the option's own exploration (parameter noise)
  ))
  return config


def experiment_overrides():
  return dict(total_steps=20_000, eval_every=2_000, eval_episodes=5,
              checkpoint_every=2_000, log_every=1_000)
