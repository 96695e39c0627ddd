"""Composer tasks of the project."""

from hier_composer.tasks.locomotion import Locomotion
from hier_composer.tasks.locomotion import RewardWeights
from hier_composer.tasks.obstacles import ObstacleCourse
