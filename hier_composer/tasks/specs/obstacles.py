"""The block course: the report's task (tasks/obstacles.py over
arenas/blocks.py), 60 blocks on a fixed layout, the nearest block ahead in
the observation."""

from hier_composer.arenas.blocks import BlockCourse
from hier_composer.tasks.obstacles import ObstacleCourse
from hier_composer.tasks.spec import BLOCK_RULES
from hier_composer.tasks.spec import block_arena
from hier_composer.tasks.spec import COMMON
from hier_composer.tasks.spec import COMMON_RULES
from hier_composer.tasks.spec import COURSE
from hier_composer.tasks.spec import LAYOUT_RULES
from hier_composer.tasks.spec import TaskSpec


def course_task(walker, arena, settings, common):
  """An `ObstacleCourse` over `arena` with the course metrics' settings."""
  return ObstacleCourse(walker, arena, **common, **{k: settings[k] for k in COURSE})


SPEC = TaskSpec(
    'obstacles',
    dict(
        COMMON,
        layout='train',
        train_layout_seed=0,     # the fixed course of `train` and `shifted`
        num_blocks=60,           # ~600 m of course: 12 m/s for 50 s
        first_block=(5.0, 7.0),  # (low, high) ranges; equal ends fix a value
        spacing=(7.0, 11.0),     # free ground between blocks
        block_height=(0.2, 0.3),
        block_length=(0.5, 1.5),
        shift=2.0,               # `shifted`: each block moves by U(-2, 2) m
        **COURSE),
    dict(COMMON_RULES, **LAYOUT_RULES, **BLOCK_RULES),
    arena=block_arena(BlockCourse),
    task=course_task)
