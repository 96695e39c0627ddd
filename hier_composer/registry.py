"""`load(task_name, **kwargs)`: the one way to build a task's environment.

The registry collects the tasks' specs (hier_composer/tasks/specs/, one per
task: its settings' defaults and rules, its arena and task); adding a task
is its spec and one line in `SPECS`. `TASK_DEFAULTS` is plain data: every
keyword a task accepts and its default; the launcher's task configs are
built from it, so a setting has one home. `TASK_RULES` says what each
accepts.
"""

from __future__ import annotations

from collections.abc import Mapping
import copy
from typing import Any

from hier_composer import start_states
from hier_composer import validation as v
from hier_composer.arenas.floor import Floor
from hier_composer.environment import Environment
from hier_composer.tasks.locomotion import Locomotion
from hier_composer.tasks.locomotion import RewardWeights
from hier_composer.tasks.spec import LAYOUTS  # pylint: disable=unused-import  (public)
from hier_composer.tasks.specs import flat
from hier_composer.tasks.specs import gaps
from hier_composer.tasks.specs import hurdles
from hier_composer.tasks.specs import mixed
from hier_composer.tasks.specs import obstacles
from hier_composer.tasks.specs import rough
from hier_composer.tasks.specs import stairs
from hier_composer.walkers.cheetah import Cheetah

SPECS = {spec.name: spec for spec in (
    flat.RUN, flat.JUMP_HIGH, flat.JUMP_FAR, obstacles.SPEC, rough.SPEC,
    hurdles.SPEC, gaps.SPEC, stairs.SPEC, mixed.SPEC)}

TASK_DEFAULTS: dict[str, dict[str, Any]] = {name: spec.defaults for name, spec in SPECS.items()}
TASK_RULES: dict[str, dict[str, Any]] = {name: spec.rules for name, spec in SPECS.items()}
ALL_TASKS = tuple(SPECS)
# The terrain benchmark's tasks (tasks/terrain.py).
TERRAIN_TASKS = ('hurdles', 'gaps', 'stairs', 'mixed')


def check_settings(task_name: str, settings: Mapping[str, Any],
                   prefix: str | None = None) -> None:
  """Raises `validation.ConfigError` naming the first bad setting of
  `task_name` (any subset of its keywords; `random_state` too)."""
  if task_name not in TASK_DEFAULTS:
    raise v.ConfigError(f'unknown task {task_name!r}: expected one of {list(ALL_TASKS)}')
  prefix = prefix or task_name
  rules = dict(TASK_RULES[task_name], random_state=v.SEED)
  v.check(settings, rules, prefix)
  merged = dict(TASK_DEFAULTS[task_name], **settings)
  steps = merged['control_timestep'] / merged['physics_timestep']
  if abs(steps - round(steps)) > 1e-6:
    raise v.ConfigError(
        f"{prefix}.control_timestep={merged['control_timestep']!r}: expected a whole "
        f"multiple of physics_timestep ({merged['physics_timestep']!r})")
  check = SPECS[task_name].check
  if check is not None:
    check(merged, prefix)
  if merged['start_state_probability'] > 0 and not merged['start_states']:
    raise v.ConfigError(
        f"{prefix}.start_state_probability={merged['start_state_probability']!r}: "
        f"expected 0 without a start_states file")


def load(task_name: str, **kwargs: Any) -> Environment:
  """Builds `task_name`'s `composer.Environment` (a `dm_env.Environment`).

  Args:
    task_name: one of `ALL_TASKS`.
    **kwargs: any key of `TASK_DEFAULTS[task_name]`, and `random_state`
      (an int seed or a `np.random.RandomState`). `reward_weights` may name
      only the weights to change.

  Raises:
    validation.ConfigError (a ValueError): a keyword that is unknown or
      breaks its rule in `TASK_RULES`, named in one line.
  """
  check_settings(task_name, kwargs)
  settings = copy.deepcopy(TASK_DEFAULTS[task_name])
  random_state = kwargs.pop('random_state', None)
  weights = dict(settings['reward_weights'])
  weights.update(kwargs.pop('reward_weights', None) or {})
  settings.update(kwargs)
  task_kwargs = dict(
      reward_weights=RewardWeights.from_mapping(weights),
      physics_timestep=settings['physics_timestep'],
      control_timestep=settings['control_timestep'],
      reset_noise_scale=settings['reset_noise_scale'],
      push_probability=settings['push_probability'],
      push_force=settings['push_force'],
      fall_ends_episode=settings['fall_ends_episode'],
      fall_penalty=settings['fall_penalty'],
      flip_penalty=settings['flip_penalty'],
      start_state_probability=settings['start_state_probability'])
  walker = Cheetah()
  if settings['start_states']:
    task_kwargs['start_states'] = start_states.read(
        settings['start_states'], num_joints=len(walker.all_joints))
  spec = SPECS[task_name]
  if spec.arena is None or spec.task is None:
    task = Locomotion(walker, Floor(), **task_kwargs)
  else:
    task = spec.task(walker, spec.arena(settings), settings, task_kwargs)
  # Composer compares the accumulated physics time with the limit: stop half
  # a physics step early so float round-off cannot add one control step.
  return Environment(
      task, time_limit=settings['time_limit'] - settings['physics_timestep'] / 2,
      random_state=random_state, strip_singleton_obs_buffer_dim=True,
      recompile_mjcf_every_episode=False,
      raise_exception_on_physics_error=False)
