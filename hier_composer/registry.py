"""`load(task_name, **kwargs)`: the one way to build a task's environment.

`TASK_DEFAULTS` is plain data: every keyword a task accepts and its default.
The launcher's task configs are built from it, so a setting has one home.
The default timing is Gym's HalfCheetah: 5 physics steps of 0.01 s per
control step of 0.05 s, 1000 control steps (50 s) per episode. The suite's
timing is `control_timestep=0.01, time_limit=10.0`.
"""

from __future__ import annotations

from collections.abc import Mapping
import copy
from typing import Any

from dm_control.composer.variation import distributions
import numpy as np

from hier_composer.arenas.blocks import BlockCourse
from hier_composer.arenas.floor import Floor
from hier_composer.arenas.gaps import Gaps
from hier_composer.arenas.hurdles import Hurdles
from hier_composer.arenas.rough import RoughGround
from hier_composer.arenas.stairs import Stairs
from hier_composer.arenas import mixed
from hier_composer.environment import Environment
from hier_composer.tasks.locomotion import Locomotion
from hier_composer.tasks.locomotion import RewardWeights
from hier_composer.tasks.obstacles import ObstacleCourse
from hier_composer.tasks import terrain
from hier_composer import start_states
from hier_composer import validation as v
from hier_composer.walkers.cheetah import Cheetah

_COMMON: dict[str, Any] = dict(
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

LAYOUTS = ('train', 'shifted', 'random')
MIN_GEOM_WINDOW = 16
# The block pool's compiled size: a block may be drawn smaller, never larger.
MAX_BLOCK_HEIGHT = 1.0
MAX_BLOCK_LENGTH = 4.0

TASK_DEFAULTS: dict[str, dict[str, Any]] = {
    'run': dict(_COMMON),
    # Two weightings of the shaped reward. jump_high pays mostly for height
    # and upward speed with a little forward speed; jump_far pays for forward
    # speed with enough height to leave the ground in long bounds.
    # Rearing up on the hind legs is kept below hopping by the pitch term.
    'jump_high': dict(_COMMON, reward_weights=dict(
        forward_velocity=0.25, height_squared=8.0, vertical_velocity=1.0,
        abs_pitch=2.0, control=0.1, upright=0.0)),
    'jump_far': dict(_COMMON, reward_weights=dict(
        forward_velocity=1.0, height_squared=5.0, vertical_velocity=0.5,
        abs_pitch=1.5, control=0.1, upright=0.0)),
    'obstacles': dict(
        _COMMON,
        layout='train',
        train_layout_seed=0,     # the fixed course of `train` and `shifted`
        num_blocks=60,           # ~600 m of course: 12 m/s for 50 s
        first_block=(5.0, 7.0),  # (low, high) ranges; equal ends fix a value
        spacing=(7.0, 11.0),     # free ground between blocks
        block_height=(0.2, 0.3),
        block_length=(0.5, 1.5),
        shift=2.0,               # `shifted`: each block moves by U(-2, 2) m
        max_obstacle_distance=20.0,
        stuck_window=2.0,        # seconds without stuck_distance of progress
        stuck_distance=0.5,
        near_block_distance=1.0,  # a flip this close to a block is "near" one
    ),
    # Generic rough ground for pre-training skills (arenas/rough.py): low
    # steps and bumps, a new ground every episode, the course's observation
    # and metrics, the `run` reward (shaped rewards by override).
    'rough': dict(
        _COMMON,
        layout='random',
        train_layout_seed=0,
        num_blocks=100,          # ~640 m: 12 m/s for 50 s
        first_block=(1.0, 3.0),
        # 0: boxes touch, a step up or down; up to 10 m of flat ground, so
        # that the distances seen on the course (up to 11 m) are seen here.
        spacing=(0.0, 10.0),
        block_height=(0.05, 0.3),
        block_length=(0.3, 2.5),
        shift=1.0,
        max_obstacle_distance=20.0,
        stuck_window=2.0,
        stuck_distance=0.5,
        near_block_distance=1.0,
    ),
}

# The terrain benchmark (issue: new terrains; tasks/terrain.py): one
# observable of the features ahead, a dense or sparse reward.
_TERRAIN_COMMON: dict[str, Any] = dict(
    _COMMON,
    layout='train',
    train_layout_seed=0,
    max_obstacle_distance=20.0,
    stuck_window=2.0,
    stuck_distance=0.5,
    near_block_distance=1.0,  # a flip this close to a feature is "near" one
    features_ahead=2,         # features described in `terrain_ahead`
    reward='dense',           # 'dense': v_x - 0.1|u|^2; 'sparse': +1 per feature
    # Box geoms compiled (the features', or the platforms' on `gaps`), moved
    # along with the cheetah (arenas/blocks.py): fewer bodies make MuJoCo's
    # step faster. At least MIN_GEOM_WINDOW, so that the boxes ahead always
    # reach past what the cheetah can meet within a control step.
    geom_window=48,
)
TASK_DEFAULTS.update({
    # bisk's HalfCheetah Hurdles: 3-6 m apart, 0.1 m thick, tops 0.16-0.46 m.
    'hurdles': dict(
        _TERRAIN_COMMON,
        num_blocks=130,          # ~600 m
        first_block=(3.0, 5.0),
        spacing=(3.0, 6.0),
        block_height=(0.16, 0.46),
        block_length=(0.1, 0.1),
        shift=1.0),
    # bisk's Gaps: platforms 0.5-2.5 m long, pits 0.2-0.7 m wide; touching
    # the pit floor ends the episode.
    'gaps': dict(
        _TERRAIN_COMMON,
        num_platforms=200,       # ~390 m
        first_gap=(3.0, 5.0),
        platform_length=(0.5, 2.5),
        gap_width=(0.2, 0.7),
        pit_depth=0.5,
        shift=0.2,
        pit_ends_episode=True,
        pit_penalty=0.0),
    # bisk's Stairs (0.2 m rise, 0.5-1.0 m treads), in flights of
    # steps_per_flight up and steps_per_flight - 1 down (the top step is
    # shared), flat ground between flights.
    'stairs': dict(
        _TERRAIN_COMMON,
        num_flights=30,          # ~340 m
        first_flight=(3.0, 5.0),
        spacing=(3.0, 6.0),
        steps_per_flight=5,
        rise=0.2,
        tread=(0.5, 1.0),
        shift=1.0),
    # The terrains in one course: segments of one block, one hurdle, one
    # flight of stairs or one pit, in random order (arenas/mixed.py); as on
    # `gaps`, touching a pit's floor ends the episode.
    'mixed': dict(
        _TERRAIN_COMMON,
        num_segments=80,         # ~500 m
        segment_kinds=mixed.KINDS,
        first_feature=(3.0, 5.0),
        spacing=(3.0, 8.0),
        block_height=(0.2, 0.3),
        block_length=(0.5, 1.5),
        hurdle_height=(0.16, 0.46),
        hurdle_length=(0.1, 0.1),
        steps_per_flight=3,
        rise=0.2,
        tread=(0.5, 1.0),
        gap_width=(0.2, 0.7),
        pit_depth=0.5,
        shift=1.0,
        pit_ends_episode=True,
        pit_penalty=0.0),
})

ALL_TASKS = tuple(TASK_DEFAULTS)

_COMMON_RULES = dict(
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
    reward_weights={name: v.FINITE for name in _COMMON['reward_weights']},
)

_BLOCK_RULES = dict(
    num_blocks=v.NONNEGATIVE_INT,
    first_block=v.NONNEGATIVE_RANGE,
    spacing=v.NONNEGATIVE_RANGE,
    block_height=v.range_up_to(MAX_BLOCK_HEIGHT, positive=True),
    block_length=v.range_up_to(MAX_BLOCK_LENGTH, positive=True),
)

_LAYOUT_RULES = dict(
    layout=v.one_of(*LAYOUTS),
    train_layout_seed=v.NONNEGATIVE_INT,
    shift=v.NONNEGATIVE,
    max_obstacle_distance=v.POSITIVE,
    stuck_window=v.POSITIVE,
    stuck_distance=v.NONNEGATIVE,
    near_block_distance=v.NONNEGATIVE,
)
_TERRAIN_RULES = dict(
    _COMMON_RULES,
    **_LAYOUT_RULES,
    features_ahead=v.POSITIVE_INT,
    reward=v.one_of(*terrain.REWARDS),
    geom_window=v.Rule(f'an integer >= {MIN_GEOM_WINDOW}',
                       lambda n: isinstance(n, int) and not isinstance(n, bool)
                       and n >= MIN_GEOM_WINDOW),
)
_POSITIVE_RANGE = v.range_up_to(positive=True)

# What each setting accepts (hier_composer.validation); `load` checks every
# keyword against these before building anything.
TASK_RULES = {
    'run': _COMMON_RULES,
    'jump_high': _COMMON_RULES,
    'jump_far': _COMMON_RULES,
    'obstacles': dict(_COMMON_RULES, **_LAYOUT_RULES, **_BLOCK_RULES),
    'rough': dict(_COMMON_RULES, **_LAYOUT_RULES, **_BLOCK_RULES),
    'hurdles': dict(_TERRAIN_RULES, **_BLOCK_RULES),
    'gaps': dict(_TERRAIN_RULES, num_platforms=v.NONNEGATIVE_INT,
                 first_gap=v.NONNEGATIVE_RANGE,
                 platform_length=v.range_up_to(MAX_BLOCK_LENGTH, positive=True),
                 gap_width=_POSITIVE_RANGE, pit_depth=v.POSITIVE,
                 pit_ends_episode=v.BOOLEAN, pit_penalty=v.NONNEGATIVE),
    'stairs': dict(_TERRAIN_RULES, num_flights=v.NONNEGATIVE_INT,
                   first_flight=v.NONNEGATIVE_RANGE, spacing=v.NONNEGATIVE_RANGE,
                   steps_per_flight=v.POSITIVE_INT, rise=v.POSITIVE,
                   tread=v.range_up_to(MAX_BLOCK_LENGTH, positive=True)),
    'mixed': dict(_TERRAIN_RULES, num_segments=v.NONNEGATIVE_INT,
                  segment_kinds=v.Rule(f'a non-empty tuple of some of {mixed.KINDS}',
                                       lambda kinds: isinstance(kinds, (tuple, list))
                                       and len(kinds) > 0 and set(kinds) <= set(mixed.KINDS)),
                  first_feature=v.NONNEGATIVE_RANGE, spacing=v.NONNEGATIVE_RANGE,
                  block_height=v.range_up_to(MAX_BLOCK_HEIGHT, positive=True),
                  block_length=v.range_up_to(MAX_BLOCK_LENGTH, positive=True),
                  hurdle_height=v.range_up_to(MAX_BLOCK_HEIGHT, positive=True),
                  hurdle_length=v.range_up_to(MAX_BLOCK_LENGTH, positive=True),
                  steps_per_flight=v.POSITIVE_INT, rise=v.POSITIVE,
                  tread=v.range_up_to(MAX_BLOCK_LENGTH, positive=True),
                  gap_width=v.range_up_to(MAX_BLOCK_LENGTH, positive=True),
                  pit_depth=v.POSITIVE, pit_ends_episode=v.BOOLEAN,
                  pit_penalty=v.NONNEGATIVE),
}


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
  if task_name == 'mixed' and 'stairs' in merged['segment_kinds']:
    top = merged['rise'] * merged['steps_per_flight']
    if top > MAX_BLOCK_HEIGHT:  # a flight's top step is a box of the pool
      raise v.ConfigError(
          f"{prefix}.steps_per_flight={merged['steps_per_flight']!r}: expected a flight's "
          f"top (rise {merged['rise']!r} x steps_per_flight) at most {MAX_BLOCK_HEIGHT} m")
  if merged['start_state_probability'] > 0 and not merged['start_states']:
    raise v.ConfigError(
        f"{prefix}.start_state_probability={merged['start_state_probability']!r}: "
        f"expected 0 without a start_states file")


def _variation(value, name):
  """A number, or a (low, high) range as a uniform `Variation`."""
  del name  # checked by TASK_RULES
  if np.ndim(value) == 0:
    return float(value)
  low, high = float(value[0]), float(value[1])
  return low if low == high else distributions.Uniform(low, high)


def _high(value):
  """The largest value a number or (low, high) range can take."""
  return float(np.max(value))


def _layout_shift(settings):
  """The most a feature moves per episode: `shift` on shifted layouts."""
  return float(settings['shift']) if settings['layout'] == 'shifted' else 0.0


def _layout_args(settings):
  """The layout keywords every course arena takes (and the geom window of
  the terrains')."""
  layout = settings['layout']
  shift = _layout_shift(settings)
  args = dict(shift=distributions.Uniform(-shift, shift) if shift else 0.0,
              layout_seed=None if layout == 'random' else settings['train_layout_seed'])
  if 'geom_window' in settings:
    args['window'] = int(settings['geom_window'])
  return args


def _block_arena(arena_class):
  def build(settings):
    num_blocks = int(settings['num_blocks'])
    return arena_class(
        num_blocks=num_blocks,
        first_block=_variation(settings['first_block'], 'first_block'),
        spacing=_variation(settings['spacing'], 'spacing'),
        height=_variation(settings['block_height'], 'block_height'),
        length=_variation(settings['block_length'], 'block_length'),
        max_blocks=max(num_blocks, 1),
        max_height=MAX_BLOCK_HEIGHT, max_length=MAX_BLOCK_LENGTH,
        **_layout_args(settings))
  return build


def _gaps_arena(settings):
  return Gaps(
      num_platforms=int(settings['num_platforms']),
      first_gap=_variation(settings['first_gap'], 'first_gap'),
      platform_length=_variation(settings['platform_length'], 'platform_length'),
      gap_width=_variation(settings['gap_width'], 'gap_width'),
      pit_depth=float(settings['pit_depth']),
      max_platform_length=_high(settings['platform_length']),
      max_first_gap=_high(settings['first_gap']), **_layout_args(settings))


def _stairs_arena(settings):
  return Stairs(
      num_flights=int(settings['num_flights']),
      first_flight=_variation(settings['first_flight'], 'first_flight'),
      spacing=_variation(settings['spacing'], 'spacing'),
      steps_per_flight=int(settings['steps_per_flight']),
      rise=float(settings['rise']),
      tread=_variation(settings['tread'], 'tread'),
      max_tread=_high(settings['tread']), **_layout_args(settings))


def _mixed_arena(settings):
  shift = _layout_shift(settings)
  return mixed.MixedCourse(
      num_segments=int(settings['num_segments']),
      kinds=tuple(settings['segment_kinds']),
      first_feature=_variation(settings['first_feature'], 'first_feature'),
      spacing=_variation(settings['spacing'], 'spacing'),
      block_height=_variation(settings['block_height'], 'block_height'),
      block_length=_variation(settings['block_length'], 'block_length'),
      hurdle_height=_variation(settings['hurdle_height'], 'hurdle_height'),
      hurdle_length=_variation(settings['hurdle_length'], 'hurdle_length'),
      steps_per_flight=int(settings['steps_per_flight']),
      rise=float(settings['rise']),
      tread=_variation(settings['tread'], 'tread'),
      gap_width=_variation(settings['gap_width'], 'gap_width'),
      pit_depth=float(settings['pit_depth']),
      # Shifts move neighbouring segments apart by up to twice the shift.
      max_spacing=_high(settings['spacing']) + 2 * shift,
      max_first_feature=_high(settings['first_feature']) + shift,
      max_height=MAX_BLOCK_HEIGHT, max_length=MAX_BLOCK_LENGTH, **_layout_args(settings))


# The tasks that run over a course of features, and how their arena is built.
COURSE_ARENAS = {
    'obstacles': _block_arena(BlockCourse),
    'rough': _block_arena(RoughGround),
    'hurdles': _block_arena(Hurdles),
    'gaps': _gaps_arena,
    'stairs': _stairs_arena,
    'mixed': _mixed_arena,
}
TERRAIN_TASKS = ('hurdles', 'gaps', 'stairs', 'mixed')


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
  if task_name not in COURSE_ARENAS:
    task = Locomotion(walker, Floor(), **task_kwargs)
  else:
    course_kwargs = dict(
        task_kwargs,
        max_obstacle_distance=settings['max_obstacle_distance'],
        stuck_window=settings['stuck_window'],
        stuck_distance=settings['stuck_distance'],
        near_block_distance=settings['near_block_distance'])
    arena = COURSE_ARENAS[task_name](settings)
    if task_name in TERRAIN_TASKS:
      task = terrain.TerrainCourse(
          walker, arena, features_ahead=settings['features_ahead'],
          reward=settings['reward'],
          pit_ends_episode=settings.get('pit_ends_episode', False),
          pit_penalty=settings.get('pit_penalty', 0.0), **course_kwargs)
    else:
      task = ObstacleCourse(walker, arena, **course_kwargs)
  # Composer compares the accumulated physics time with the limit: stop half
  # a physics step early so float round-off cannot add one control step.
  return Environment(
      task, time_limit=settings['time_limit'] - settings['physics_timestep'] / 2,
      random_state=random_state, strip_singleton_obs_buffer_dim=True,
      recompile_mjcf_every_episode=False,
      raise_exception_on_physics_error=False)
