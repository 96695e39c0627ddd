"""bisk's HalfCheetah Hurdles: 3-6 m apart, 0.1 m thick, tops 0.16-0.46 m."""

from hier_composer.arenas.hurdles import Hurdles
from hier_composer.tasks.spec import BLOCK_RULES
from hier_composer.tasks.spec import block_arena
from hier_composer.tasks.spec import TaskSpec
from hier_composer.tasks.specs import terrain_common as terrain

SPEC = TaskSpec(
    'hurdles',
    dict(terrain.DEFAULTS,
         num_blocks=130,          # ~600 m
         first_block=(3.0, 5.0),
         spacing=(3.0, 6.0),
         block_height=(0.16, 0.46),
         block_length=(0.1, 0.1),
         shift=1.0),
    dict(terrain.RULES, **BLOCK_RULES),
    arena=block_arena(Hurdles),
    task=terrain.terrain_task)
