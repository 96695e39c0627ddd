"""bisk's Stairs (0.2 m rise, 0.5-1.0 m treads), in flights of
steps_per_flight up and steps_per_flight - 1 down (the top step is shared),
flat ground between flights."""

from hier_composer import validation as v
from hier_composer.arenas.stairs import Stairs
from hier_composer.tasks.spec import high
from hier_composer.tasks.spec import layout_args
from hier_composer.tasks.spec import MAX_BLOCK_LENGTH
from hier_composer.tasks.spec import TaskSpec
from hier_composer.tasks.spec import variation
from hier_composer.tasks.specs import terrain_common as terrain


def arena(settings):
  return Stairs(
      num_flights=int(settings['num_flights']),
      first_flight=variation(settings['first_flight']),
      spacing=variation(settings['spacing']),
      steps_per_flight=int(settings['steps_per_flight']),
      rise=float(settings['rise']),
      tread=variation(settings['tread']),
      max_tread=high(settings['tread']), **layout_args(settings))


SPEC = TaskSpec(
    'stairs',
    dict(terrain.DEFAULTS,
         num_flights=30,          # ~340 m
         first_flight=(3.0, 5.0),
         spacing=(3.0, 6.0),
         steps_per_flight=5,
         rise=0.2,
         tread=(0.5, 1.0),
         shift=1.0),
    dict(terrain.RULES, num_flights=v.NONNEGATIVE_INT,
         first_flight=v.NONNEGATIVE_RANGE, spacing=v.NONNEGATIVE_RANGE,
         steps_per_flight=v.POSITIVE_INT, rise=v.POSITIVE,
         tread=v.range_up_to(MAX_BLOCK_LENGTH, positive=True)),
    arena=arena,
    task=terrain.terrain_task)
