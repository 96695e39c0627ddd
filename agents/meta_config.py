"""The meta-controller: DQN over the shipped locomotion primitives.

Each meta action runs one option (a low-level policy) for `steps_per_option`
env steps. The experiment's step counts (`total_steps`, `eval_every`, ...)
are env steps, as for every agent; the DQN's own counters
(`learning_starts`, `epsilon_decay_steps`, `target_update_every`, replay
sizes) count its own transitions, meta steps. Relative checkpoint paths are
taken from the repository root when they do not exist from the working
directory.
"""

import os

import ml_collections

from hier_composer import paths
from hier_composer import validation as v
from hier_composer.agents import ddpg_config as ddpg
from hier_composer.agents import dqn_config as dqn


# The report's flat-ground primitives (its experiment, Table 1); the
# rough-ground library (docs/experiments/composable_library/: 860k env steps of pre-training in
# all); the same with `run_rough` trained on to 600k env steps (1.16M in all;
# same page), the default: its frozen meta-controller returned the most
# on the course.
REPORT_LIBRARY = ('checkpoints/report/run.pt', 'checkpoints/report/jump_high.pt',
                  'checkpoints/report/jump_far.pt')
ROUGH_LIBRARY = ('checkpoints/rough/run_rough.pt', 'checkpoints/rough/jump_far_rough.pt',
                 'checkpoints/rough/run_td3.pt')
ROUGH_600K_LIBRARY = ('checkpoints/rough/run_rough_600k.pt',) + ROUGH_LIBRARY[1:]
META_POLICIES = ('dqn', 'uniform')


def get_config():
  config = dqn.get_config()
  config.update(dict(
      name='dqn_meta',
      hidden_sizes=(256, 256),
      lr=5e-4,
      gamma=0.99,                 # per meta step (0.5 s of simulated time)
      batch_size=128,
      replay_capacity=100_000,    # meta steps
      learning_starts=500,        # meta steps
      target_update_every=250,    # updates
      epsilon_decay_steps=5_000,  # meta steps
  ))
  # One option per checkpoint, named by its file name; meta action i runs
  # option i.
  config.option_paths = ROUGH_600K_LIBRARY
  config.steps_per_option = 10
  config.option_discount = 1.0      # sum the low-level rewards within an option
  # k > 0: the meta-controller may interrupt the running option every k
  # low-level steps (agents/options.py); 0: options run their N steps.
  config.interrupt_every = 0
  # How the option is chosen at each decision: 'dqn', the learned
  # meta-controller; 'uniform', drawn uniformly at random in training and
  # evaluation alike, the DQN never updated (an ablation: fine-tuning and
  # the library without meta-learning).
  config.meta_policy = 'dqn'
  # Fine-tuning the options while the meta-controller learns: each option's
  # DDPG learner (warm-started from its checkpoint) trains on the low-level
  # transitions of the steps it ran, with the course's reward; the
  # meta-controller's update hands them over (agents/meta.py).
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
      updates_per_step=1,         # an option learner's updates per env step it ran
      compile_update=False,       # each learner's update compiled (agents/ddpg_config.py)
  ))
  # A residual learner instead (agents/residual.py): one DDPG learner adds a
  # correction of at most `scale` half action ranges to whichever option
  # runs, learning from every low-level transition with the course's
  # reward; the options stay frozen. It starts at zero correction.
  learner = ddpg.get_config()
  for key in RESIDUAL_LEARNER_OMITS:
    del learner[key]
  learner.update(
      twin_critics=True, target_noise=0.2, policy_delay=2,   # TD3's switches
      actor_lr=1e-4, critic_lr=3e-4, replay_capacity=300_000,
      exploration='gaussian',
      action_noise_stddev=0.2,    # of the correction's range: 0.1 half action ranges at scale 0.5
  )
  config.residual = ml_collections.ConfigDict(dict(
      enabled=False,
      scale=0.5,
      explore=True,               # its exploration noise in the training environment
      # Updates of its fresh critic before its actor follows.
      critic_warmup=10_000,
      learner=learner,
  ))
  return config


# DDPG settings that mean nothing for the residual learner: it reads one
# input the option layer makes, starts from zero, not a checkpoint, and
# never acts at random (its correction starts at zero, the options act).
RESIDUAL_LEARNER_OMITS = ('name', 'observation_keys', 'warm_start', 'warm_start_new_entries',
                          'random_steps', 'random_steps_after_reset')


RULES = dict(
    dqn.RULES,
    name=v.one_of('dqn_meta'),
    option_paths=v.STRINGS,
    steps_per_option=v.POSITIVE_INT,
    option_discount=v.UNIT_INTERVAL,
    interrupt_every=v.NONNEGATIVE_INT,
    meta_policy=v.one_of(*META_POLICIES),
    finetune=dict(
        enabled=v.BOOLEAN,
        actor_lr=ddpg.RULES['actor_lr'],
        critic_lr=ddpg.RULES['critic_lr'],
        batch_size=v.POSITIVE_INT,
        replay_capacity=v.POSITIVE_INT,
        learning_starts=v.NONNEGATIVE_INT,
        critic_warmup=v.NONNEGATIVE_INT,
        explore=v.BOOLEAN,
        updates_per_step=v.POSITIVE_INT,
        compile_update=v.BOOLEAN,
    ),
    residual=dict(
        enabled=v.BOOLEAN,
        scale=v.Rule('a number in (0, 1]', lambda x: v.UNIT_INTERVAL.accepts(x) and x > 0),
        explore=v.BOOLEAN,
        critic_warmup=v.NONNEGATIVE_INT,
        learner={k: rule for k, rule in ddpg.RULES.items() if k not in RESIDUAL_LEARNER_OMITS},
    ),
)


def check(config, prefix='config.agent'):
  """What one key's rule cannot say."""
  dqn.check(config, prefix)
  if config.interrupt_every >= config.steps_per_option:
    raise v.ConfigError(
        f'{prefix}.interrupt_every={config.interrupt_every}: expected 0 (off) or '
        f'1..{config.steps_per_option - 1} (below steps_per_option)')
  v.check_batch_fits(config.finetune, f'{prefix}.finetune')
  v.check_batch_fits(config.residual.learner, f'{prefix}.residual.learner')
  ddpg.check_compiler(config.finetune, f'{prefix}.finetune')
  ddpg.check_compiler(config.residual.learner, f'{prefix}.residual.learner')
  if config.finetune.enabled and config.residual.enabled:
    raise v.ConfigError(f'{prefix}.finetune.enabled=True and {prefix}.residual.enabled=True: '
                        'expected at most one (the residual corrects frozen options)')
  if not config.option_paths:
    raise v.ConfigError(f'{prefix}.option_paths=(): expected at least one option checkpoint')
  for path in config.option_paths:
    if not os.path.isfile(paths.resolve_path(path)):
      raise v.ConfigError(f'{prefix}.option_paths: {path}: no such checkpoint '
                          f'({paths.where_expected(path)})')

