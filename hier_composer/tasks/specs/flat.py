"""The flat-ground tasks: running and two jumping weightings of the shaped
reward, on a plain floor (the report's primitives)."""

from hier_composer.tasks.spec import COMMON
from hier_composer.tasks.spec import COMMON_RULES
from hier_composer.tasks.spec import TaskSpec

RUN = TaskSpec('run', dict(COMMON), COMMON_RULES)
# Two weightings of the shaped reward. jump_high pays mostly for height and
# upward speed with a little forward speed; jump_far pays for forward speed
# with enough height to leave the ground in long bounds. Rearing up on the
# hind legs is kept below hopping by the pitch term.
JUMP_HIGH = TaskSpec('jump_high', dict(COMMON, reward_weights=dict(
    forward_velocity=0.25, height_squared=8.0, vertical_velocity=1.0,
    abs_pitch=2.0, control=0.1, upright=0.0)), COMMON_RULES)
JUMP_FAR = TaskSpec('jump_far', dict(COMMON, reward_weights=dict(
    forward_velocity=1.0, height_squared=5.0, vertical_velocity=0.5,
    abs_pitch=1.5, control=0.1, upright=0.0)), COMMON_RULES)
