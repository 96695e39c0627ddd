"""The terrains in one course: segments of one block, one hurdle, one flight
of stairs or one pit, in random order (arenas/mixed.py); as on `gaps`,
touching a pit's floor ends the episode."""

from hier_composer import validation as v
from hier_composer.arenas import mixed
from hier_composer.tasks.spec import high
from hier_composer.tasks.spec import layout_args
from hier_composer.tasks.spec import layout_shift
from hier_composer.tasks.spec import MAX_BLOCK_HEIGHT
from hier_composer.tasks.spec import MAX_BLOCK_LENGTH
from hier_composer.tasks.spec import TaskSpec
from hier_composer.tasks.spec import variation
from hier_composer.tasks.specs import terrain_common as terrain


def arena(settings):
  shift = layout_shift(settings)
  return mixed.MixedCourse(
      num_segments=int(settings['num_segments']),
      kinds=tuple(settings['segment_kinds']),
      first_feature=variation(settings['first_feature']),
      spacing=variation(settings['spacing']),
      block_height=variation(settings['block_height']),
      block_length=variation(settings['block_length']),
      hurdle_height=variation(settings['hurdle_height']),
      hurdle_length=variation(settings['hurdle_length']),
      steps_per_flight=int(settings['steps_per_flight']),
      rise=float(settings['rise']),
      tread=variation(settings['tread']),
      gap_width=variation(settings['gap_width']),
      pit_depth=float(settings['pit_depth']),
      # Shifts move neighbouring segments apart by up to twice the shift.
      max_spacing=high(settings['spacing']) + 2 * shift,
      max_first_feature=high(settings['first_feature']) + shift,
      max_height=MAX_BLOCK_HEIGHT, max_length=MAX_BLOCK_LENGTH, **layout_args(settings))


def check(merged, prefix):
  """A flight's top step is a box of the pool: at most MAX_BLOCK_HEIGHT."""
  if 'stairs' in merged['segment_kinds']:
    if merged['rise'] * merged['steps_per_flight'] > MAX_BLOCK_HEIGHT:
      raise v.ConfigError(
          f"{prefix}.steps_per_flight={merged['steps_per_flight']!r}: expected a flight's "
          f"top (rise {merged['rise']!r} x steps_per_flight) at most {MAX_BLOCK_HEIGHT} m")


SPEC = TaskSpec(
    'mixed',
    dict(terrain.DEFAULTS,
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
    dict(terrain.RULES, num_segments=v.NONNEGATIVE_INT,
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
    arena=arena,
    task=terrain.terrain_task,
    check=check)
