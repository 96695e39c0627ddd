"""bisk's Gaps: platforms 0.5-2.5 m long, pits 0.2-0.7 m wide; touching the
pit floor ends the episode."""

from hier_composer import validation as v
from hier_composer.arenas.gaps import Gaps
from hier_composer.tasks.spec import high
from hier_composer.tasks.spec import layout_args
from hier_composer.tasks.spec import MAX_BLOCK_LENGTH
from hier_composer.tasks.spec import POSITIVE_RANGE
from hier_composer.tasks.spec import TaskSpec
from hier_composer.tasks.spec import variation
from hier_composer.tasks.specs import terrain_common as terrain


def arena(settings):
  return Gaps(
      num_platforms=int(settings['num_platforms']),
      first_gap=variation(settings['first_gap']),
      platform_length=variation(settings['platform_length']),
      gap_width=variation(settings['gap_width']),
      pit_depth=float(settings['pit_depth']),
      max_platform_length=high(settings['platform_length']),
      max_first_gap=high(settings['first_gap']), **layout_args(settings))


SPEC = TaskSpec(
    'gaps',
    dict(terrain.DEFAULTS,
         num_platforms=200,       # ~390 m
         first_gap=(3.0, 5.0),
         platform_length=(0.5, 2.5),
         gap_width=(0.2, 0.7),
         pit_depth=0.5,
         shift=0.2,
         pit_ends_episode=True,
         pit_penalty=0.0),
    dict(terrain.RULES, num_platforms=v.NONNEGATIVE_INT,
         first_gap=v.NONNEGATIVE_RANGE,
         platform_length=v.range_up_to(MAX_BLOCK_LENGTH, positive=True),
         gap_width=POSITIVE_RANGE, pit_depth=v.POSITIVE,
         pit_ends_episode=v.BOOLEAN, pit_penalty=v.NONNEGATIVE),
    arena=arena,
    task=terrain.terrain_task)
