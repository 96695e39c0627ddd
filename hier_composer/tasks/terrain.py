"""Terrain courses, the benchmark's tasks: hurdles, gaps, stairs and the mixed course.

An `ObstacleCourse` over any course arena, with what a benchmark needs
beside it:

- one more observable, `terrain_ahead`, beside the course's two
  (`obstacle_distance`, `obstacle_height` of the nearest feature, which the
  primitives and the baseline trained on the block course read, so they
  transfer): the height of the ground under the
  torso, then for each of the next `features_ahead` features whose front is
  ahead of the torso its distance, its height relative to that ground (a
  pit's is negative), its length along x and its kind (one-hot over
  `KINDS`); past the last feature, the distance reads
  `max_obstacle_distance` and the rest 0;
- two rewards: `dense`, the report's v_x - 0.1|u|^2, and `sparse`, bisk's
  +1 per feature cleared (each counted once);
- pits: on an arena with a pit floor (`Gaps`, a mixed course with pits), touching it counts as
  `fell_in_gap` and, if `pit_ends_episode`, ends the episode with reward
  -`pit_penalty` for that step;
- the course's metrics under the terrain's names: features cleared, stuck
  on a feature, flips near one, fell in a gap.
"""

import collections

from dm_control.composer.observation import observable
import numpy as np

from hier_composer.tasks.obstacles import ObstacleCourse

KINDS = ('block', 'hurdle', 'step', 'gap')
REWARDS = ('dense', 'sparse')
_PER_FEATURE = 3 + len(KINDS)  # distance, relative height, length, kind


class TerrainCourse(ObstacleCourse):
  """Forward progress over a terrain; see the module docstring."""

  def __init__(self, walker, arena, features_ahead=2, reward='dense',
               pit_ends_episode=True, pit_penalty=0.0, max_obstacle_distance=20.0,
               **kwargs):
    if reward not in REWARDS:
      raise ValueError(f'reward={reward!r}: expected one of {REWARDS}')
    super().__init__(walker, arena, max_obstacle_distance=max_obstacle_distance, **kwargs)
    self._features_ahead = int(features_ahead)
    self._sparse = reward == 'sparse'
    self._pit_ends_episode = bool(pit_ends_episode)
    self._pit_penalty = float(pit_penalty)
    self._one_hot = {kind: [float(kind == k) for k in KINDS] for kind in KINDS}
    self._no_feature = [float(max_obstacle_distance)] + [0.0] * (_PER_FEATURE - 1)
    self._ahead = np.zeros(1 + self._features_ahead * _PER_FEATURE)
    self._cleared = 0
    self._in_pit = False     # touched a pit's floor this episode
    self._pit_ended = False  # ... and that ended it
    self._terrain_observables = collections.OrderedDict(
        super().task_observables,
        terrain_ahead=observable.Generic(lambda _: self._ahead))
    self._terrain_observables['terrain_ahead'].enabled = True

  @property
  def task_observables(self):
    return self._terrain_observables

  def terrain_ahead(self, physics):
    """The `terrain_ahead` observation for the torso's current position."""
    return self._terrain_ahead_at(self.torso_com_x(physics))

  def _terrain_ahead_at(self, x):
    """(Plain floats: a few features, read every control step.)"""
    features = self._arena.features
    ground = self._arena.ground_height(x)
    values = [ground]
    first = features.starting_at_or_before(x)
    for i in range(first, first + self._features_ahead):
      if i < features.num_blocks:
        front, height, length = features.entry(i)
        values += [min(front - x, self._max_obstacle_distance), height - ground, length]
        values += self._one_hot[self._arena.feature_kind(i)]
      else:
        values += self._no_feature
    return np.array(values)

  def initialize_episode(self, physics, random_state):
    super().initialize_episode(physics, random_state)
    self._ahead = self.terrain_ahead(physics)
    self._cleared = self.features_cleared(physics)
    self._in_pit = self._pit_ended = False

  def after_step(self, physics, random_state):
    super().after_step(physics, random_state)
    self._ahead = self._terrain_ahead_at(self._torso_x)
    cleared = self._arena.features.ending_before(self._torso_x)
    newly_cleared = max(cleared - self._cleared, 0)
    self._cleared = max(cleared, self._cleared)
    if self._sparse and not self._fallen:
      self._reward = float(newly_cleared)
    if self._arena.touches_pit_floor(physics):
      self._in_pit = True
      if self._pit_ends_episode:
        self._pit_ended = True
        self._reward = -self._pit_penalty

  def should_terminate_episode(self, physics):
    return super().should_terminate_episode(physics) or self._pit_ended

  def get_discount(self, physics):
    return 0.0 if self._pit_ended else super().get_discount(physics)

  # The kinds `feature_kind_at` names: a feature's, or none past the last.
  SEGMENT_KINDS = KINDS + ('none',)

  def feature_kind_at(self, physics):
    """The kind of the feature the torso is over, else of the next one
    ahead ('none' past the last): where on a mixed course an option runs."""
    x = self.torso_com_x(physics)
    features = self._arena.features
    over = features.covering(x)
    if over:
      return self._arena.feature_kind(over[0])
    ahead = features.starting_at_or_before(x)
    return self._arena.feature_kind(ahead) if ahead < features.num_blocks else 'none'

  def episode_metrics(self, physics):
    """The course's metrics under the terrain's names, and fell_in_gap."""
    metrics = super().episode_metrics(physics)
    for course_name, name in (('blocks_cleared', 'features_cleared'),
                              ('stuck_on_block', 'stuck'),
                              ('flips_near_block', 'flips_near_feature'),
                              ('near_block_fraction', 'near_feature_fraction'),
                              ('time_before_block', 'time_before_feature'),
                              ('time_on_block', 'time_on_feature')):
      metrics[name] = metrics.pop(course_name)
    metrics['fell_in_gap'] = self._in_pit
    return metrics
