"""Gaps: platforms separated by pits (after bisk's Gaps: platforms 0.5-2.5 m
long, pits 0.2-0.7 m wide).

The platforms are the block course's pool of boxes, their tops at z = 0
(where every arena's start line is) and their bottoms at -`pit_depth`; the
floor plane lies at -`pit_depth` and is the pits' bottom, so a task can
tell a fall into a pit by a contact with the floor geom. A long platform
holds the start. The features a task observes and counts are the pits.
"""

from dm_control.composer import variation
import numpy as np

from hier_composer.arenas.blocks import BlockCourse
from hier_composer.arenas.blocks import keep_apart
from hier_composer.arenas.blocks import Layout
from hier_composer.arenas.blocks import per_block


class Gaps(BlockCourse):
  """Platforms and pits; a new layout each episode (or a fixed one).

  Args:
    num_platforms: platforms after the start platform.
    first_gap: x where the first pit begins (the start platform's end).
    platform_length, gap_width: numbers or `Variation`s, drawn per platform
      and per pit; `platform_length` at most `max_platform_length`.
    pit_depth: how far below the platforms the pits' floor is.
    shift: an extra x offset per platform, drawn after the layout; pits
      stay at least `min_gap` wide.
    start_back: how far behind the start line the start platform begins.
    layout_seed, width, window: as `BlockCourse`'s.
  """

  FEATURE_KIND = 'gap'

  def _build(self, num_platforms=150, first_gap=4.0, platform_length=1.5,
             gap_width=0.45, pit_depth=0.5, shift=0.0, layout_seed=None, min_gap=0.1,
             max_platform_length=2.5, max_first_gap=6.0, start_back=5.0, width=0.8,
             window=None, name='gaps'):
    self._platforms = dict(num_platforms=int(num_platforms), first_gap=first_gap,
                           platform_length=platform_length, gap_width=gap_width,
                           shift=shift)
    self._pit_depth = float(pit_depth)
    self._start_back = float(start_back)
    super()._build(num_blocks=num_platforms + 1, layout_seed=layout_seed,
                   min_spacing=min_gap, max_blocks=num_platforms + 1,
                   max_height=self._pit_depth,
                   max_length=max(max_platform_length, start_back + max_first_gap),
                   width=width, base_z=-self._pit_depth, window=window, name=name)

  def draw_layout(self, random_state):
    base_random_state = self.base_random_state(random_state)
    n = self._platforms['num_platforms']
    first_gap = float(variation.evaluate(self._platforms['first_gap'],
                                         random_state=base_random_state))
    length = per_block(self._platforms['platform_length'], n, base_random_state)
    gap = per_block(self._platforms['gap_width'], n, base_random_state)
    start_length = self._start_back + first_gap
    length = np.concatenate([[start_length], length])
    self.check_sizes(np.full(n + 1, self._pit_depth), length)
    front = np.concatenate([[-self._start_back],
                            first_gap + np.cumsum(gap) + np.cumsum(length[:-1]) - start_length])
    front[1:] = keep_apart(front[1:] + per_block(self._platforms['shift'], n, random_state),
                           length[1:], self._min_spacing, start=first_gap)
    return Layout(front=front, length=length, height=np.full(n + 1, self._pit_depth))

  def set_layout(self, physics, layout):
    """Places the platforms; the features are the pits between them, from a
    platform's back face to the next one's front, at the floor's height."""
    super().set_layout(physics, layout)
    pit_front = layout.back[:-1]
    self._features = Layout(front=pit_front, length=layout.front[1:] - pit_front,
                            height=np.full(len(pit_front), -self._pit_depth))
