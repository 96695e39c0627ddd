"""What the command-line entry points share: reading --task/--agent before
flags are parsed, unknown --config keys and bad input as one-line errors.

Bad input (a `ConfigError`, a `CheckpointError`, a `RunFolderError`, an
`ObservationKeyError`) exits
non-zero with one line naming it; every other exception, a bug included,
keeps its traceback.
"""

import contextlib
import os
import sys
import tempfile

from absl import flags

from hier_composer.agents.checkpoint import CheckpointError
from hier_composer.agents.observations import ObservationKeyError
from hier_composer.validation import ConfigError
from hier_composer.launch.run_folder import RunFolderError

USER_ERRORS = (ConfigError, CheckpointError, RunFolderError, ObservationKeyError)


def peek(name, default):
  """The value of --name in sys.argv, before absl parses it."""
  for i, arg in enumerate(sys.argv):
    if arg.startswith(f'--{name}='):
      return arg.split('=', 1)[1]
    if arg == f'--{name}' and i + 1 < len(sys.argv):
      return sys.argv[i + 1]
  return default


HELP_FLAGS = ('--help', '-h', '-?', '--helpshort', '--helpfull')


def _shown(value):
  """A default as one types it after --config.<key>=."""
  if isinstance(value, str):
    return value if value else "''"
  return repr(tuple(value)) if isinstance(value, (tuple, list)) else repr(value)


def config_help(config, prefix='config'):
  """The config's keys as `--config.a.b=default` lines, a section per
  nested dict (its scalars first), in key order."""
  scalars = [k for k in config.keys() if not hasattr(config[k], 'keys')]
  nested = [k for k in config.keys() if hasattr(config[k], 'keys')]
  lines = [f'  [{prefix}]'] if scalars else []
  lines += [f'    --{prefix}.{k}={_shown(config[k])}' for k in scalars]
  for key in nested:
    lines += config_help(config[key], f'{prefix}.{key}')
  return lines


def print_help_if_asked(doc, config, flag_names):
  """For --help (and its aliases): the module's usage, its own flags and
  the config as a flat `--config.<key>=<default>` list grouped by section,
  then exits 0. (absl's help would print the config as a YAML dump.)"""
  if not any(arg in HELP_FLAGS for arg in sys.argv[1:]):
    return
  lines = [doc.strip(), '', 'flags:']
  for name in flag_names:
    flag = flags.FLAGS[name]
    lines.append(f'  --{name}: {flag.help} (default: {flag.default!r})')
  lines += ['', 'config (the defaults of these --task/--agent; any key overrides as '
            '--config.<key>=<value>):']
  lines += config_help(config)
  print('\n'.join(lines))
  sys.exit(0)


def check_override_keys(config):
  """config_flags raises a traceback on an unknown key; say it in one line."""
  for arg in sys.argv[1:]:
    if not arg.startswith('--config.'):
      continue
    path = arg[len('--config.'):].split('=', 1)[0].split('.')
    node = config
    for depth, key in enumerate(path):
      if not hasattr(node, 'keys') or key not in node:
        where = '.'.join(['config'] + path[:depth])
        choices = sorted(node.keys()) if hasattr(node, 'keys') else []
        sys.exit(f"error: unknown config key --config.{'.'.join(path)}: {where} "
                 f'has {choices}')
      node = node[key]


def check_writable(flag, path):
  """Raises ConfigError unless a file `path` can be created: a scratch file
  is made (and removed) in its folder, or in the nearest existing folder
  above it when the folder is still to be made."""
  if os.path.isdir(path):
    raise ConfigError(f'{flag}={path}: is a folder, expected a file name')
  existing = os.path.dirname(os.path.abspath(path))
  while not os.path.exists(existing):
    existing = os.path.dirname(existing)
  if not os.path.isdir(existing):
    raise ConfigError(f'{flag}={path}: cannot write into {existing} (not a folder)')
  try:
    with tempfile.TemporaryFile(dir=existing):
      pass
  except OSError as e:
    raise ConfigError(f'{flag}={path}: cannot write into {existing} ({e.strerror})') from None


def check_evaluation_outputs(episodes, json_path, gif_path, gif_every, gif_width=None):
  """Raises ConfigError for an evaluation that could not write its results
  (checked before its first episode)."""
  if episodes < 1:
    raise ConfigError(f'--episodes={episodes}: expected >= 1')
  if gif_every < 1:
    raise ConfigError(f'--gif_every={gif_every}: expected >= 1')
  if gif_width is not None and gif_width < 16:
    raise ConfigError(f'--gif_width={gif_width}: expected >= 16 pixels')
  if gif_path and not gif_path.endswith('.gif'):
    raise ConfigError(f'--gif={gif_path}: expected a .gif file name')
  for flag, out in (('--json', json_path), ('--gif', gif_path)):
    if out:
      check_writable(flag, out)


@contextlib.contextmanager
def one_line_errors():
  """Bad input exits with `error: <message>`; anything else propagates."""
  try:
    yield
  except USER_ERRORS as e:
    sys.exit(f'error: {e}')
