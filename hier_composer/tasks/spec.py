"""What a task is to the registry: a `TaskSpec` (its settings' defaults and
rules, its arena and task builders), and the pieces the specs share.

Each task's spec lives in hier_composer/tasks/specs/<task>.py; the registry
(hier_composer/registry.py) only collects them. The default timing is Gym's
HalfCheetah: 5 physics steps of 0.01 s per control step of 0.05 s, 1000
control steps (50 s) per episode.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

from dm_control.composer.variation import distributions
import numpy as np

from hier_composer import validation as v

LAYOUTS = ('train', 'shifted', 'random')
# The block pool's compiled size: a block may be drawn smaller, never larger.
MAX_BLOCK_HEIGHT = 1.0
MAX_BLOCK_LENGTH = 4.0


@dataclasses.dataclass(frozen=True)
class TaskSpec:
  """A task: `defaults` (every keyword it accepts, plain data), `rules`
  (what each accepts, hier_composer.validation), `arena(settings)` (its
  course arena; None: flat ground), `task(walker, arena, settings,
  common_kwargs)` (the Composer task; None: `Locomotion`), and `check(merged,
  prefix)` for rules between settings."""
  name: str
  defaults: dict[str, Any]
  rules: dict[str, Any]
  arena: Callable[[dict[str, Any]], Any] | None = None
  task: Callable[..., Any] | None = None
  check: Callable[[dict[str, Any], str], None] | None = None


COMMON: dict[str, Any] = dict(
    time_limit=50.0,            # seconds: 1000 control steps at 0.05 s
    control_timestep=0.05,
    physics_timestep=0.01,
    reset_noise_scale=0.1,      # Gym's start-state jitter
    # Robust training, off by default (tasks/locomotion.py): random pushes
    # on the torso, episodes that end when the cheetah lies on its back, and
    # a cost per flip.
    push_probability=0.0,
    push_force=0.0,             # newtons, the largest push along x and z
    fall_ends_episode=False,
    fall_penalty=0.0,           # the reward of the step that ends in a fall
    flip_penalty=0.0,           # subtracted from the reward of each step that flips
    # Start-state diversity, off by default (hier_composer/start_states.py):
    # an .npz of harvested states (launch/harvest_states.py), and the
    # probability that an episode starts from one of them.
    start_states='',
    start_state_probability=0.0,
    reward_weights=dict(forward_velocity=1.0, height_squared=0.0,
                        vertical_velocity=0.0, abs_pitch=0.0, control=0.1, upright=0.0),
)

COMMON_RULES = dict(
    time_limit=v.POSITIVE,
    control_timestep=v.POSITIVE,
    physics_timestep=v.POSITIVE,
    reset_noise_scale=v.NONNEGATIVE,
    push_probability=v.UNIT_INTERVAL,
    push_force=v.NONNEGATIVE,
    fall_ends_episode=v.BOOLEAN,
    fall_penalty=v.NONNEGATIVE,
    flip_penalty=v.NONNEGATIVE,
    start_states=v.STRING,
    start_state_probability=v.UNIT_INTERVAL,
    reward_weights={name: v.FINITE for name in COMMON['reward_weights']},
)

# A course's layout and the course metrics' settings.
COURSE = dict(
    max_obstacle_distance=20.0,
    stuck_window=2.0,        # seconds without stuck_distance of progress
    stuck_distance=0.5,
    near_block_distance=1.0,  # a flip this close to a feature is "near" one
)
LAYOUT_RULES = dict(
    layout=v.one_of(*LAYOUTS),
    train_layout_seed=v.NONNEGATIVE_INT,
    shift=v.NONNEGATIVE,
    max_obstacle_distance=v.POSITIVE,
    stuck_window=v.POSITIVE,
    stuck_distance=v.NONNEGATIVE,
    near_block_distance=v.NONNEGATIVE,
)
BLOCK_RULES = dict(
    num_blocks=v.NONNEGATIVE_INT,
    first_block=v.NONNEGATIVE_RANGE,
    spacing=v.NONNEGATIVE_RANGE,
    block_height=v.range_up_to(MAX_BLOCK_HEIGHT, positive=True),
    block_length=v.range_up_to(MAX_BLOCK_LENGTH, positive=True),
)
POSITIVE_RANGE = v.range_up_to(positive=True)


def variation(value: Any) -> Any:
  """A number, or a (low, high) range as a uniform `Variation`."""
  if np.ndim(value) == 0:
    return float(value)
  low, high = float(value[0]), float(value[1])
  return low if low == high else distributions.Uniform(low, high)


def high(value: Any) -> float:
  """The largest value a number or (low, high) range can take."""
  return float(np.max(value))


def layout_shift(settings: dict[str, Any]) -> float:
  """The most a feature moves per episode: `shift` on shifted layouts."""
  return float(settings['shift']) if settings['layout'] == 'shifted' else 0.0


def layout_args(settings: dict[str, Any]) -> dict[str, Any]:
  """The layout keywords every course arena takes (and the geom window of
  the terrains')."""
  layout = settings['layout']
  shift = layout_shift(settings)
  args = dict(shift=distributions.Uniform(-shift, shift) if shift else 0.0,
              layout_seed=None if layout == 'random' else settings['train_layout_seed'])
  if 'geom_window' in settings:
    args['window'] = int(settings['geom_window'])
  return args


def block_arena(arena_class: type) -> Callable[[dict[str, Any]], Any]:
  """The builder of a course of blocks (`BlockCourse` and its kin)."""
  def build(settings):
    num_blocks = int(settings['num_blocks'])
    return arena_class(
        num_blocks=num_blocks,
        first_block=variation(settings['first_block']),
        spacing=variation(settings['spacing']),
        height=variation(settings['block_height']),
        length=variation(settings['block_length']),
        max_blocks=max(num_blocks, 1),
        max_height=MAX_BLOCK_HEIGHT, max_length=MAX_BLOCK_LENGTH,
        **layout_args(settings))
  return build
