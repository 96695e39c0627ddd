"""A mixed course: blocks, hurdles and flights of stairs in one course, in
random order, on the block course's pool (compiled once, moved on reset).

Each segment is one block, one hurdle or one flight (`steps_per_flight` up,
one fewer down), of a kind drawn uniformly from `kinds`; segments are
`spacing` apart and, on shifted layouts, move as one (a flight keeps its
steps together). Pits are not mixed in: their floor is the floor plane of
the gaps arena, which the other features stand on.
"""

from dm_control.composer import variation
import numpy as np

from hier_composer.arenas.blocks import BlockCourse
from hier_composer.arenas.blocks import keep_apart
from hier_composer.arenas.blocks import Layout
from hier_composer.arenas.blocks import per_block

KINDS = ('block', 'hurdle', 'stairs')
_FEATURE_KIND = {'block': 'block', 'hurdle': 'hurdle', 'stairs': 'step'}


class MixedCourse(BlockCourse):
  """Blocks, hurdles and flights of stairs; a new layout each episode (or a
  fixed one).

  Args:
    num_segments: segments on the course.
    kinds: the kinds of segment drawn from (some of `KINDS`).
    first_feature: x of the first segment's front face.
    spacing: flat ground between segments (drawn per segment).
    block_height, block_length: a block's size (drawn per block).
    hurdle_height, hurdle_length: a hurdle's (drawn per hurdle).
    steps_per_flight, rise, tread: a flight's steps up (one fewer down),
      their rise, and each step's length (drawn per step).
    max_height, max_length: the pool's compiled size.
    shift, layout_seed, min_spacing, width, window: as `BlockCourse`'s;
      `shift` moves whole segments.
  """

  FEATURE_KIND = 'block'

  def _build(self, num_segments=60, kinds=KINDS, first_feature=4.0, spacing=4.5,
             block_height=0.25, block_length=1.0, hurdle_height=0.3, hurdle_length=0.1,
             steps_per_flight=3, rise=0.2, tread=0.75, shift=0.0, layout_seed=None,
             min_spacing=2.0, max_height=1.0, max_length=4.0, width=0.8, window=None,
             name='mixed_course'):
    unknown = sorted(set(kinds) - set(KINDS))
    if not kinds or unknown:
      raise ValueError(f'kinds={tuple(kinds)!r}: expected some of {KINDS}')
    self._kinds = tuple(kinds)
    self._segments = dict(num_segments=int(num_segments), first_feature=first_feature,
                          spacing=spacing, block_height=block_height,
                          block_length=block_length, hurdle_height=hurdle_height,
                          hurdle_length=hurdle_length, tread=tread, shift=shift)
    self._steps_per_flight = int(steps_per_flight)
    self._rise = float(rise)
    self._entry_kinds = []
    most = num_segments * (2 * self._steps_per_flight - 1 if 'stairs' in kinds else 1)
    super()._build(num_blocks=most, layout_seed=layout_seed, min_spacing=min_spacing,
                   max_blocks=max(most, 1), max_height=max_height, max_length=max_length,
                   width=width, window=window, name=name)

  def feature_kind(self, i):
    """The kind (of `tasks.terrain.KINDS`) of this episode's feature i."""
    return self._entry_kinds[i]

  def draw_layout(self, random_state):
    base_random_state = self.base_random_state(random_state)
    params = self._segments
    n = params['num_segments']
    kinds = [self._kinds[i] for i in base_random_state.randint(len(self._kinds), size=n)]
    first = float(variation.evaluate(params['first_feature'], random_state=base_random_state))
    spacing = per_block(params['spacing'], n, base_random_state)
    k = self._steps_per_flight
    count = np.arange(1, k + 1)
    flight_heights = self._rise * np.concatenate([count, count[-2::-1]])
    lengths, heights, entry_kinds = [], [], []
    for kind in kinds:  # each segment's entries, relative to its front
      if kind == 'stairs':
        length = per_block(params['tread'], len(flight_heights), base_random_state)
        height = flight_heights
      else:
        length = per_block(params[f'{kind}_length'], 1, base_random_state)
        height = per_block(params[f'{kind}_height'], 1, base_random_state)
      lengths.append(length)
      heights.append(height)
      entry_kinds += [_FEATURE_KIND[kind]] * len(length)
    if n == 0:
      self._entry_kinds = []
      return Layout(front=np.zeros(0), length=np.zeros(0), height=np.zeros(0))
    self.check_sizes(np.concatenate(heights), np.concatenate(lengths))
    segment_length = np.array([length.sum() for length in lengths])
    segment_front = first + np.concatenate(
        [[0.0], np.cumsum(segment_length[:-1] + np.maximum(spacing[1:], 0.0))])
    segment_front = keep_apart(segment_front + per_block(params['shift'], n, random_state),
                               segment_length, self._min_spacing)
    front = np.concatenate([f + np.cumsum(length) - length
                            for f, length in zip(segment_front, lengths)])
    self._entry_kinds = entry_kinds
    return Layout(front=front, length=np.concatenate(lengths), height=np.concatenate(heights))
