"""Declared constraints on settings, and the one error a bad setting raises.

Every setting of a task (`hier_composer.load`'s keywords) and of the
launcher's configs (launch/configs/) is declared next to its default with a
`Rule`: what values it accepts, said in words for the error message. `check`
walks a whole (nested) mapping of settings against its rules and raises a
`ConfigError` naming the first bad key, its value and what was expected, in
one line, before anything is built or written.
"""

import math
import numbers

import numpy as np


class ConfigError(ValueError):
  """A setting that breaks its declared constraint (message: one line)."""


class Rule:
  """A predicate on a value, and what it expects, in words."""

  def __init__(self, expected, accepts):
    self.expected = expected
    self._accepts = accepts

  def accepts(self, value):
    try:
      return bool(self._accepts(value))
    except (TypeError, ValueError):
      return False

  def __repr__(self):
    return f'Rule({self.expected!r})'


def _int(v):
  return isinstance(v, numbers.Integral) and not isinstance(v, bool)


def _real(v):
  return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)


def _sequence(v):
  return isinstance(v, (tuple, list))


POSITIVE_INT = Rule('an integer >= 1', lambda v: _int(v) and v >= 1)
NONNEGATIVE_INT = Rule('an integer >= 0', lambda v: _int(v) and v >= 0)
POSITIVE = Rule('a finite number > 0', lambda v: _real(v) and v > 0)
NONNEGATIVE = Rule('a finite number >= 0', lambda v: _real(v) and v >= 0)
FINITE = Rule('a finite number', _real)
UNIT_INTERVAL = Rule('a number in [0, 1]', lambda v: _real(v) and 0 <= v <= 1)
BOOLEAN = Rule('True or False', lambda v: isinstance(v, (bool, np.bool_)))
STRING = Rule('a string', lambda v: isinstance(v, str))
LAYER_SIZES = Rule('a non-empty tuple of integers >= 1, e.g. (256, 256)',
                   lambda v: _sequence(v) and len(v) > 0 and all(_int(x) and x >= 1 for x in v))
STRINGS = Rule('a non-empty tuple of strings',
               lambda v: _sequence(v) and len(v) > 0 and all(isinstance(x, str) for x in v))


def range_up_to(limit=math.inf, positive=False):
  """A number, or a (low, high) range of `composer.variation.Uniform`, in
  [0, limit] ((0, limit] if `positive`)."""
  bound = '' if limit == math.inf else f' <= {limit:g}'
  low_side, low_word = ('(0', '0 < low') if positive else ('[0', '0 <= low')

  def low_ok(x):
    return x > 0 if positive else x >= 0

  return Rule(
      f'a number in {low_side}, {limit:g}] or a (low, high) pair with {low_word} <= high{bound}',
      lambda v: (_real(v) and low_ok(v) and v <= limit) or (
          _sequence(v) and len(v) == 2 and all(_real(x) for x in v)
          and low_ok(v[0]) and v[0] <= v[1] <= limit))


NONNEGATIVE_RANGE = range_up_to()
SEED = Rule('None, an integer >= 0 or a numpy RandomState',
            lambda v: v is None or isinstance(v, np.random.RandomState) or (_int(v) and v >= 0))


def one_of(*choices):
  return Rule(f'one of {list(choices)}', lambda v: isinstance(v, str) and v in choices)


def optional(rule):
  return Rule(f'None or {rule.expected}', lambda v: v is None or rule.accepts(v))


def check(settings, rules, prefix='config'):
  """Raises `ConfigError` at the first key of `settings` (a nested mapping)
  that has no rule or whose value its rule rejects; nested mappings of
  rules check nested settings."""
  for key in settings:
    name = f'{prefix}.{key}'
    if key not in rules:
      raise ConfigError(f'{name}: unknown setting: expected some of {sorted(rules)}')
    value, rule = settings[key], rules[key]
    if isinstance(rule, dict):
      if not hasattr(value, 'keys'):
        raise ConfigError(f'{name}={value!r}: expected a mapping of {sorted(rule)}')
      check(value, rule, name)
    elif not rule.accepts(value):
      raise ConfigError(f'{name}={value!r}: expected {rule.expected}')


def check_batch_fits(config, prefix):
  """A replay smaller than a batch never yields one: the agent would not learn."""
  if config.replay_capacity < config.batch_size:
    raise ConfigError(f'{prefix}.replay_capacity={config.replay_capacity}: expected >= '
                      f'{prefix}.batch_size ({config.batch_size}), or no batch is ever drawn')
