"""The obstacle course: forward progress over a `BlockCourse`.

The reward is the `run` reward (forward speed minus control cost). The
observation adds, to the walker's proprioception, the horizontal distance
from the torso's center of mass to the nearest block not yet passed (zero
while above it) and that block's height; past the last block they read
`max_obstacle_distance` and 0.

Beside the flat-ground metrics an episode reports the blocks cleared,
whether it ended stuck on a block, how many of its flips began within
`near_block_distance` of a block (in front of, on or just past one) and
the fraction of its steps spent that close to one (the base rate those
flips compare with): where a flip begins hints at its cause, a block or
(counted by the option layer) a switch of primitive. It also reports the
seconds spent within `near_block_distance` before a block's front and on
top of blocks: a runner that hesitates at blocks spends them there (the
distance those zones cover is fixed by the layout).
"""

import collections

from dm_control.composer.observation import observable
import numpy as np

from hier_composer.tasks.locomotion import Locomotion


class ObstacleCourse(Locomotion):
  """Run as far as possible through a course of blocks."""

  def __init__(self, walker, arena, max_obstacle_distance=20.0,
               stuck_window=2.0, stuck_distance=0.5, near_block_distance=1.0,
               **kwargs):
    super().__init__(walker, arena, **kwargs)
    self._max_obstacle_distance = float(max_obstacle_distance)
    self._stuck_window = float(stuck_window)
    self._stuck_distance = float(stuck_distance)
    self._near_block_distance = float(near_block_distance)
    self._flips_near_block = self._steps_near_block = 0
    self._steps_before_block = self._steps_on_block = 0
    self._recent_x = collections.deque()
    self._torso_x = 0.0
    self._nearest = np.array([self._max_obstacle_distance, 0.0])
    # Both read the value computed once per control step (after_step).
    self._obstacle_observables = collections.OrderedDict(
        obstacle_distance=observable.Generic(lambda _: self._nearest[0:1]),
        obstacle_height=observable.Generic(lambda _: self._nearest[1:2]))
    for obs in self._obstacle_observables.values():
      obs.enabled = True

  @property
  def task_observables(self):
    return self._obstacle_observables

  def torso_com_x(self, physics):
    return float(self._walker.torso_com(physics)[0])

  def nearest_obstacle(self, physics):
    """[distance, height] of the first block whose back face is ahead."""
    return self._locate(self.torso_com_x(physics))[0]

  def _locate(self, x):
    """For a torso at x, from one search of the arena's features: the
    nearest obstacle (as above), and the distance to the closest feature
    ahead or behind (0 over one; inf without features)."""
    layout = self._arena.features
    i = layout.ending_before(x, inclusive=True)  # the block ahead or below
    if i > 0:
      front, _, length = layout.entry(i - 1)
      behind = x - (front + length)
    else:
      behind = np.inf
    if i == layout.num_blocks:
      return np.array([self._max_obstacle_distance, 0.0]), behind
    front, height, _ = layout.entry(i)
    ahead = max(front - x, 0.0)
    return np.array([min(ahead, self._max_obstacle_distance), height]), min(ahead, behind)

  def initialize_episode(self, physics, random_state):
    super().initialize_episode(physics, random_state)
    self._arena.regenerate(physics, random_state)
    self._nearest = self.nearest_obstacle(physics)
    window_steps = max(1, int(round(self._stuck_window / self.control_timestep)))
    self._recent_x = collections.deque(maxlen=window_steps + 1)
    self._recent_x.append(self.torso_com_x(physics))
    self._flips_near_block = self._steps_near_block = 0
    self._steps_before_block = self._steps_on_block = 0

  def after_step(self, physics, random_state):
    flips = self.flips
    super().after_step(physics, random_state)
    x = self._torso_x = self.torso_com_x(physics)  # for subclasses' after_step
    self._arena.follow(physics, x)
    self._nearest, closest = self._locate(x)
    self._recent_x.append(x)
    near = closest <= self._near_block_distance
    self._steps_near_block += near
    self._flips_near_block += near and self.flips > flips
    if self._arena.features.covering(x):
      self._steps_on_block += 1
    elif self._nearest[0] <= self._near_block_distance:
      self._steps_before_block += 1

  def ground_height(self, physics):
    """The arena's ground under the torso's center of mass (a block's top,
    a pit's floor, else 0)."""
    return self._arena.ground_height(self.torso_com_x(physics))

  def is_over_block(self, physics):
    """Over one of the arena's features (a block, a step, a pit)."""
    return bool(self._arena.features.covering(self.torso_com_x(physics)))

  def is_stuck_on_block(self, physics):
    """Over a block and (nearly) no progress within the last stuck_window."""
    full = len(self._recent_x) == self._recent_x.maxlen
    progress = self._recent_x[-1] - self._recent_x[0]
    return full and progress < self._stuck_distance and self.is_over_block(physics)

  def features_cleared(self, physics):
    """The arena's features wholly behind the torso's center of mass (they
    are sorted and never overlap, so their backs are sorted too)."""
    return self._arena.features.ending_before(self.torso_com_x(physics))

  def episode_metrics(self, physics):
    metrics = super().episode_metrics(physics)
    metrics['blocks_cleared'] = self.features_cleared(physics)
    metrics['stuck_on_block'] = self.is_stuck_on_block(physics)
    metrics['flips_near_block'] = self._flips_near_block
    metrics['near_block_fraction'] = self._steps_near_block / max(self._gait['steps'], 1)
    metrics['time_before_block'] = self._steps_before_block * self.control_timestep
    metrics['time_on_block'] = self._steps_on_block * self.control_timestep
    return metrics
