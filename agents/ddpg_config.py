"""DDPG's defaults and rules: OpenAI Baselines' variant (layer norm +
adaptive parameter noise), with TD3's switches. No torch: listing and
checking configs imports no agent."""

import os

import ml_collections
from ml_collections import config_dict

from hier_composer import paths
from hier_composer import validation as v

# How the actor explores in training.
EXPLORATION = ('param', 'gaussian', 'ou')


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
      # Uniform random actions for the first this many env steps of every
      # training episode (Lee et al. 2019 use 5): the policy learns to go on
      # from the perturbed states they leave, not only from the standing start.
      random_steps_after_reset=0,
      learning_starts=5_000,
      updates_per_step=1,
      # TD3's switches (Fujimoto et al. 2018); off: the report's DDPG.
      twin_critics=False,        # clipped double-Q
      target_noise=0.0,          # target policy smoothing, stddev in half action ranges
      target_noise_clip=0.5,
      policy_delay=1,            # critic updates per actor and target update
      exploration='param',       # 'param' | 'gaussian' | 'ou'
      action_noise_stddev=0.1,   # gaussian / ou, in units of half the action range
      param_noise_initial_stddev=0.2,
      param_noise_target_stddev=0.2,
      param_noise_adaptation=1.01,
      param_noise_adapt_every=50,
      observation_keys=config_dict.placeholder(tuple),  # None: every key
      # Transfer: a DDPG checkpoint (a run's or an export) whose actor,
      # critic(s) and targets the agent starts from; observation_keys must
      # then name the observations that checkpoint read, in its order.
      warm_start='',
      # With warm_start: the agent may read observation entries the
      # checkpoint did not (a terrain's terrain_ahead on a course runner); the
      # checkpoint's entries must be among them, of the same shapes. Their
      # first-layer weights start at zero, so the networks start out
      # computing the checkpoint's functions.
      warm_start_new_entries=False,
      # The update compiled into one graph by torch.compile (agents/compiled_update.py):
      # faster per update, 10-80 s of compilation at the start, needs a C++ compiler.
      compile_update=False,
  ))


RULES = dict(
    name=v.one_of('ddpg'),
    hidden_sizes=v.LAYER_SIZES,
    layer_norm=v.BOOLEAN,
    actor_lr=v.POSITIVE,
    critic_lr=v.POSITIVE,
    gamma=v.UNIT_INTERVAL,
    tau=v.UNIT_INTERVAL,
    batch_size=v.POSITIVE_INT,
    replay_capacity=v.POSITIVE_INT,
    random_steps=v.NONNEGATIVE_INT,
    random_steps_after_reset=v.NONNEGATIVE_INT,
    learning_starts=v.NONNEGATIVE_INT,
    updates_per_step=v.POSITIVE_INT,
    twin_critics=v.BOOLEAN,
    target_noise=v.NONNEGATIVE,
    target_noise_clip=v.NONNEGATIVE,
    policy_delay=v.POSITIVE_INT,
    exploration=v.one_of(*EXPLORATION),
    action_noise_stddev=v.NONNEGATIVE,
    param_noise_initial_stddev=v.POSITIVE,
    param_noise_target_stddev=v.POSITIVE,
    param_noise_adaptation=v.Rule('a finite number > 1', lambda x: v.POSITIVE.accepts(x) and x > 1),
    param_noise_adapt_every=v.POSITIVE_INT,
    observation_keys=v.optional(v.STRINGS),
    warm_start=v.STRING,
    warm_start_new_entries=v.BOOLEAN,
    compile_update=v.BOOLEAN,
)


def check(config, prefix='config.agent'):
  """What one key's rule cannot say."""
  v.check_batch_fits(config, prefix)
  check_compiler(config, prefix)
  if config.warm_start:
    if not os.path.isfile(paths.resolve_path(config.warm_start)):
      raise v.ConfigError(f'{prefix}.warm_start={config.warm_start}: no such checkpoint '
                          f'({paths.where_expected(config.warm_start)})')


def check_compiler(config, prefix):
  """`compile_update` needs inductor's C++ compiler: say so before a run starts."""
  from hier_composer.agents import compiled_update  # pylint: disable=g-import-not-at-top  (torch)
  if config.compile_update and not compiled_update.compiler_available():
    raise v.ConfigError(f'{prefix}.compile_update=True: no C++ compiler (c++, g++ or '
                        'clang++) on PATH for torch.compile; install one or set it False')

