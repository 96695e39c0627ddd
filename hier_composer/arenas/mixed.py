"""A mixed course: blocks, hurdles, flights of stairs and pits in one course,
in random order, on the block course's pool (compiled once, moved on reset).

Each segment is one block, one hurdle, one flight (`steps_per_flight` up,
one fewer down) or one pit, of a kind drawn uniformly from `kinds`; segments
are `spacing` apart and, on shifted layouts, move as one (a flight keeps its
steps together).

A course with pits is built as `Gaps` is: the floor plane lies `pit_depth`
below z = 0 and is the pits' bottom, the flat ground is boxes `pit_depth`
high (at most `max_length` each), and every feature's box reaches down to
the floor. Without pits in `kinds` the floor plane is the ground, as on the
other box terrains. Either way the features a task observes are the blocks,
hurdles, steps and pits, with their heights above (a pit's below) z = 0.
"""

from dm_control.composer import variation
import numpy as np

from hier_composer.arenas.blocks import BlockCourse
from hier_composer.arenas.blocks import keep_apart
from hier_composer.arenas.blocks import Layout
from hier_composer.arenas.blocks import per_block

KINDS = ('block', 'hurdle', 'stairs', 'gap')
_FEATURE_KIND = {'block': 'block', 'hurdle': 'hurdle', 'stairs': 'step', 'gap': 'gap'}


class MixedCourse(BlockCourse):
  """Blocks, hurdles, flights of stairs and pits; a new layout each episode
  (or a fixed one).

  Args:
    num_segments: segments on the course.
    kinds: the kinds of segment drawn from (some of `KINDS`).
    first_feature: x of the first segment's front face.
    spacing: flat ground between segments (drawn per segment).
    block_height, block_length: a block's size (drawn per block).
    hurdle_height, hurdle_length: a hurdle's (drawn per hurdle).
    steps_per_flight, rise, tread: a flight's steps up (one fewer down),
      their rise, and each step's length (drawn per step).
    gap_width: a pit's width (drawn per pit).
    pit_depth: how far below the ground the pits' floor is (with pits).
    start_back: flat ground behind the start line, and after the last
      segment (with pits; without, the floor plane goes on).
    max_spacing, max_first_feature: the most flat ground between two
      segments (shifts included) and the furthest first segment: with pits
      they bound the number of ground boxes, and so the pool's size.
    max_height, max_length: the pool's compiled size (a feature's height
      above the ground; the ground boxes are split to `max_length`).
    shift, layout_seed, min_spacing, width, window: as `BlockCourse`'s;
      `shift` moves whole segments.
  """

  FEATURE_KIND = 'block'

  def _build(self, num_segments=60, kinds=KINDS, first_feature=4.0, spacing=4.5,
             block_height=0.25, block_length=1.0, hurdle_height=0.3, hurdle_length=0.1,
             steps_per_flight=3, rise=0.2, tread=0.75, gap_width=0.45, pit_depth=0.5,
             start_back=5.0, shift=0.0, layout_seed=None, min_spacing=2.0,
             max_spacing=10.0, max_first_feature=6.0, max_height=1.0, max_length=4.0,
             width=0.8, window=None, name='mixed_course'):
    unknown = sorted(set(kinds) - set(KINDS))
    if not kinds or unknown:
      raise ValueError(f'kinds={tuple(kinds)!r}: expected some of {KINDS}')
    self._kinds = tuple(kinds)
    self._segments = dict(num_segments=int(num_segments), first_feature=first_feature,
                          spacing=spacing, block_height=block_height,
                          block_length=block_length, hurdle_height=hurdle_height,
                          hurdle_length=hurdle_length, tread=tread, gap_width=gap_width,
                          shift=shift)
    self._steps_per_flight = int(steps_per_flight)
    self._rise = float(rise)
    if 'gap' in self._kinds:
      for label, value in (('pit_depth', pit_depth), ('min_spacing', min_spacing)):
        if not value > 0:  # a pit needs a floor below, and ground between pits
          raise ValueError(f'{label}={value!r}: expected > 0 on a course with pits')
    self._pit_depth = float(pit_depth) if 'gap' in self._kinds else 0.0
    self._start_back = float(start_back)
    self._feature_max_height = float(max_height)
    self._entry_kinds = []
    self._drawn = None  # (boxes, features, kinds) of the last draw_layout
    most = num_segments * (2 * self._steps_per_flight - 1 if 'stairs' in kinds else 1)
    if self._pit_depth:  # ground boxes: each stretch of flat ground in pieces
      longest = max(float(max_spacing), self._start_back + float(max_first_feature))
      most += (num_segments + 1) * int(np.ceil(longest / max_length))
    super()._build(num_blocks=most, layout_seed=layout_seed, min_spacing=min_spacing,
                   max_blocks=max(most, 1), max_height=max_height + self._pit_depth,
                   max_length=max_length, width=width, base_z=-self._pit_depth,
                   window=window, name=name)

  def feature_kind(self, i):
    """The kind (of `tasks.terrain.KINDS`) of this episode's feature i."""
    return self._entry_kinds[i]

  def draw_layout(self, random_state):
    """The boxes of a course drawn from `random_state`: the features' and,
    with pits, the ground's. Its features and their kinds are kept for
    `set_layout`."""
    boxes, features, kinds = self._draw(random_state)
    self._drawn = boxes, features, kinds
    return boxes

  def set_layout(self, physics, layout):
    """Places the boxes of `layout`. The features are those drawn with it by
    `draw_layout`; for any other layout, its boxes, as blocks (heights from
    the floor, which is the pits' bottom on a course with pits)."""
    super().set_layout(physics, layout)
    if self._drawn is not None and self._drawn[0] is layout:
      _, self._features, self._entry_kinds = self._drawn
    else:
      self._entry_kinds = ['block'] * layout.num_blocks
    self._drawn = None

  def _draw(self, random_state):
    """(boxes, features, each feature's kind) of one course, drawn a kind at
    a time rather than a segment at a time (per-segment draws would cost
    most of a reset)."""
    base_random_state = self.base_random_state(random_state)
    params = self._segments
    n = params['num_segments']
    kind = np.array(self._kinds)[base_random_state.randint(len(self._kinds), size=n)]
    first = float(variation.evaluate(params['first_feature'], random_state=base_random_state))
    spacing = per_block(params['spacing'], n, base_random_state)
    k = self._steps_per_flight
    count = np.arange(1, k + 1)
    flight_heights = self._rise * np.concatenate([count, count[-2::-1]])
    # Entries (a flight's steps, or the one block, hurdle or pit) in course
    # order; `segment` numbers each entry's segment.
    per_segment = np.where(kind == 'stairs', len(flight_heights), 1)
    entry_kind = np.repeat(kind, per_segment)
    segment = np.repeat(np.arange(n), per_segment)
    length, height = np.zeros(len(segment)), np.zeros(len(segment))
    for name in self._kinds:
      entries = entry_kind == name
      number = int(entries.sum())
      if name == 'stairs':
        length[entries] = per_block(params['tread'], number, base_random_state)
        height[entries] = np.tile(flight_heights, number // len(flight_heights))
      elif name == 'gap':
        length[entries] = per_block(params['gap_width'], number, base_random_state)
        height[entries] = -self._pit_depth
      else:
        length[entries] = per_block(params[f'{name}_length'], number, base_random_state)
        height[entries] = per_block(params[f'{name}_height'], number, base_random_state)
    entry_kinds = [_FEATURE_KIND[name] for name in entry_kind.tolist()]
    solid = entry_kind != 'gap'
    self.check_sizes(height[solid], length, max_height=self._feature_max_height)
    segment_length = np.bincount(segment, weights=length, minlength=n)
    segment_front = first + np.concatenate(
        [[0.0], np.cumsum(segment_length[:-1] + np.maximum(spacing[1:], 0.0))])[:n]
    segment_front = keep_apart(segment_front + per_block(params['shift'], n, random_state),
                               segment_length, self._min_spacing)
    before = np.cumsum(length) - length  # entries' length before each entry
    first_entry = np.cumsum(per_segment) - per_segment
    front = segment_front[segment] + before - before[first_entry][segment]
    features = Layout(front=front, length=length, height=height)
    if not self._pit_depth:
      return features, features, entry_kinds
    # The boxes: every feature but the pits, down to the floor, and the flat
    # ground between segments (and around the course) in pieces.
    segment_back = segment_front + segment_length
    starts = np.concatenate([[-self._start_back], segment_back])
    last_back = segment_back[-1] if n else 0.0  # the start line, without segments
    ends = np.concatenate([segment_front, [last_back + self._start_back]])
    pieces = np.ceil((ends - starts) / self._max_length - 1e-9).astype(int)
    ground_length = np.repeat((ends - starts) / pieces, pieces)
    piece = np.arange(pieces.sum()) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    ground_front = np.repeat(starts, pieces) + piece * ground_length
    box_front = np.concatenate([front[solid], ground_front])
    box_length = np.concatenate([length[solid], ground_length])
    box_height = np.concatenate([height[solid] + self._pit_depth,
                                 np.full(len(ground_front), self._pit_depth)])
    order = np.argsort(box_front, kind='stable')
    boxes = Layout(front=box_front[order], length=box_length[order], height=box_height[order])
    return boxes, features, entry_kinds
