"""ml_collections configs: one file per agent, one for the tasks."""

from hier_composer.validation import ConfigError


def check_batch_fits(config, prefix):
  """A replay smaller than a batch never yields one: the agent would not learn."""
  if config.replay_capacity < config.batch_size:
    raise ConfigError(f'{prefix}.replay_capacity={config.replay_capacity}: expected >= '
                      f'{prefix}.batch_size ({config.batch_size}), or no batch is ever drawn')
