"""Generic rough ground for pre-training skills (arenas/rough.py): low steps
and bumps, a new ground every episode, the course's observation and
metrics, the `run` reward (shaped rewards by override)."""

from hier_composer.arenas.rough import RoughGround
from hier_composer.tasks.spec import BLOCK_RULES
from hier_composer.tasks.spec import block_arena
from hier_composer.tasks.spec import COMMON
from hier_composer.tasks.spec import COMMON_RULES
from hier_composer.tasks.spec import COURSE
from hier_composer.tasks.spec import LAYOUT_RULES
from hier_composer.tasks.spec import TaskSpec
from hier_composer.tasks.specs.obstacles import course_task

SPEC = TaskSpec(
    'rough',
    dict(
        COMMON,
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
        **COURSE),
    dict(COMMON_RULES, **LAYOUT_RULES, **BLOCK_RULES),
    arena=block_arena(RoughGround),
    task=course_task)
