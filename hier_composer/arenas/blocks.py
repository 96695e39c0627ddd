"""A procedural obstacle course: rectangular blocks across the cheetah's path.

The block geoms are a fixed pool built once into the MJCF at their largest
size. Each episode draws a layout from `composer.variation` distributions and
moves and resizes the pool through `physics.bind`, so a reset never recompiles
the model (a recompile costs 50-90 ms here; moving the pool well under 1 ms).
A block may be drawn smaller than the compiled size, never larger: MuJoCo's
collision bounds are computed at compile time.
Unused blocks are parked far behind the start, invisible and collision-free.

The blocks are also the course's features, what a task observes ahead and
counts as cleared (`features`); arenas whose features are not their geoms
(the pits between the platforms of `Gaps`) set them apart in `set_layout`.
An arena whose boxes stand on a floor below z = 0 (`base_z` < 0) has pits:
the floor is their bottom, and a contact with it is what a task counts as a
fall into one (`touches_pit_floor`).
"""

import bisect
import dataclasses

from dm_control.composer import variation
import numpy as np

from hier_composer.arenas.floor import Floor

_PARK_X = -1000.0  # where unused blocks wait, far behind the start
_BLOCK_RGBA = (0.55, 0.35, 0.25, 1.0)


@dataclasses.dataclass(frozen=True)
class Layout:
  """One episode's blocks, sorted by x. Arrays of shape (num_blocks,)."""
  front: np.ndarray    # x of the face the cheetah meets first
  length: np.ndarray   # extent along x
  height: np.ndarray
  back: np.ndarray = dataclasses.field(init=False)

  def __post_init__(self):
    object.__setattr__(self, 'back', self.front + self.length)
    # Plain lists for `bisect`: tasks search the layout every control step,
    # and np.searchsorted's call overhead is ten times bisect's.
    object.__setattr__(self, '_front', self.front.tolist())
    object.__setattr__(self, '_back', self.back.tolist())
    object.__setattr__(self, '_height', self.height.tolist())
    object.__setattr__(self, '_length', self.length.tolist())

  def entry(self, i):
    """(front, height, length) of entry i, as plain floats."""
    return self._front[i], self._height[i], self._length[i]

  def starting_at_or_before(self, x):
    """How many entries have front <= x (entries are sorted by x)."""
    return bisect.bisect_right(self._front, x)

  def ending_before(self, x, inclusive=False):
    """How many entries have back < x (back <= x if `inclusive`); the
    entries never overlap, so their backs are sorted too."""
    return (bisect.bisect_right if inclusive else bisect.bisect_left)(self._back, x)

  @property
  def num_blocks(self):
    return len(self.front)

  def covering(self, x):
    """Indices of the entries whose [front, back] holds x: entries never
    overlap (touching ones share a face), so at most the last two that
    start at or before x."""
    i = self.starting_at_or_before(x)
    return [j for j in (i - 1, i - 2) if j >= 0 and self._back[j] >= x]


def keep_apart(front, length, min_spacing, start=0.0):
  """Moves fronts forward, in order, so that each entry starts at least
  `min_spacing` past the previous one's back and past `start` (the start
  line). Shifts may then not reorder or overlap entries, nor crowd the
  start."""
  front = np.array(front, dtype=float)
  previous_back = float(start)
  for i in range(len(front)):
    front[i] = max(front[i], previous_back + min_spacing)
    previous_back = front[i] + length[i]
  return front


def _parked_x(indices, max_length):
  """Where unused blocks wait: far behind the start, apart from each other."""
  return _PARK_X - 2 * max_length * np.asarray(indices)


def per_block(value, num_blocks, random_state):
  """Evaluates a number or a `Variation` once per block."""
  values = variation.evaluate(
      value, initial_value=np.zeros(num_blocks), random_state=random_state)
  return np.broadcast_to(np.asarray(values, dtype=float), (num_blocks,)).copy()


class BlockCourse(Floor):
  """A floor with up to `max_blocks` blocks; a new layout each episode.

  Every parameter below is a number or a `composer.variation.Variation`
  (e.g. `distributions.Uniform(0.2, 0.3)`); per-block parameters are drawn
  once per block.

  Args:
    num_blocks: how many blocks the course has (at most `max_blocks`).
    first_block: x of the first block's front face (the cheetah starts at 0).
    spacing: free ground between one block's back face and the next block's
      front face.
    height, length: block size; the width spans the floor.
    shift: an extra x offset per block, drawn after the layout. With
      `layout_seed` set, blocks keep their sizes and order and only move:
      the report's "moved obstacles" setting.
    layout_seed: if set, the base layout is drawn from this seed every
      episode, whatever the environment's seed (a fixed training course);
      if `None`, from the environment's random state (a new course each
      episode).
    min_spacing: the free ground kept between blocks after shifting, and
      before the first block.
    max_blocks: the most blocks a layout may have, and the size of the geom
      pool compiled into the model unless `window` is set.
    max_height, max_length: the pool's compiled size; draws above it are an
      error.
    base_z: height of the blocks' bottom faces (and of the floor plane); below
      0, the floor is a pit floor (a block of height h then tops out at
      base_z + h).
    window: if set, only this many geoms are compiled, and they hold the
      blocks from `behind` metres behind the walker onwards, moved along as
      it advances (`follow`): MuJoCo's step costs grow with the number of
      bodies, and a long course of small features (stairs, platforms) would
      otherwise be several times slower than the suite's cheetah. `None`:
      every block has its own geom for the whole episode.
    behind: see `window`.
  """

  FEATURE_KIND = 'block'

  def _build(self, num_blocks=60, first_block=6.0, spacing=9.0, height=0.25,
             length=1.0, shift=0.0, layout_seed=None, min_spacing=2.0,
             max_blocks=64, max_height=1.0, max_length=4.0, width=0.8,
             base_z=0.0, window=None, behind=2.0, name='block_course'):
    self._params = dict(num_blocks=num_blocks, first_block=first_block,
                        spacing=spacing, height=height, length=length,
                        shift=shift)
    self._layout_seed = layout_seed
    self._min_spacing = float(min_spacing)
    self._max_blocks = int(max_blocks)
    self._max_height = float(max_height)
    self._max_length = float(max_length)
    self._width = float(width)
    self._base_z = float(base_z)
    self._pool_size = self._max_blocks if window is None else min(int(window), self._max_blocks)
    self._behind = float(behind)
    self._window_start = 0
    # Upper bound on the course's extent, for the rendered floor.
    ground_length = max_blocks * (max_length + 20.0) + 50.0
    super()._build(name=name, ground_length=ground_length, ground_z=base_z)
    # One body per block: MuJoCo's midphase keeps a bounding volume per body,
    # computed at compile time in the body's frame, so blocks are moved by
    # their body and only shrink below the compiled size, never grow past it.
    self._block_bodies = []
    self._blocks = []
    for i in range(self._pool_size):
      body = self._mjcf_root.worldbody.add(
          'body', name=f'block_{i}', pos=(_parked_x(i, max_length), 0, 0))
      self._block_bodies.append(body)
      self._blocks.append(body.add(
          'geom', name=f'block_{i}', type='box',
          size=(max_length / 2, width / 2, max_height / 2),
          pos=(0.0, 0.0, max_height / 2), rgba=_BLOCK_RGBA,
          contype=1, conaffinity=1))
    self._layout = self._features = Layout(np.zeros(0), np.zeros(0), np.zeros(0))
    self._pit_floor_touches = None
    if self._base_z < 0:
      # Counts the floor's contacts inside mj_step, cheaper than a scan of
      # the contact list from Python on every control step.
      self._pit_floor_touches = self._mjcf_root.sensor.add(
          'contact', name='pit_floor_touches', geom1=self.ground_geom, num=1, data='found')

  def after_compile(self, physics, random_state):
    super().after_compile(physics, random_state)
    if self._pit_floor_touches is not None:
      sensor_id = int(physics.bind(self._pit_floor_touches).element_id)
      self._touches_address = int(physics.model.sensor_adr[sensor_id])

  @property
  def block_geoms(self):
    return tuple(self._blocks)

  @property
  def layout(self):
    """This episode's blocks (the geom pool's placement)."""
    return self._layout

  @property
  def features(self):
    """What a task observes ahead and counts as cleared: the blocks, unless
    `set_layout` sets other features apart (a course with pits)."""
    return self._features

  def feature_kind(self, i):
    """The kind (of `tasks.terrain.KINDS`) of this episode's feature i: one
    kind for a whole course here; a mixed course has several."""
    del i
    return self.FEATURE_KIND

  def touches_pit_floor(self, physics):
    """Whether anything (the walker: the blocks are static) touches the
    floor of a pit; never without pits."""
    if self._pit_floor_touches is None:
      return False
    return physics.data.sensordata[self._touches_address] > 0

  def ground_height(self, x):
    """Height of the ground at x: the top of the highest block over it, else
    the floor (0, or a pit's bottom)."""
    covering = self._layout.covering(x)
    if not covering:
      return self._base_z
    return self._base_z + max(self._layout.entry(j)[1] for j in covering)

  def base_random_state(self, random_state):
    """Where the base layout is drawn from: the fixed layout seed's own
    random state if set (the same course every episode), else the
    environment's."""
    return (np.random.RandomState(self._layout_seed)
            if self._layout_seed is not None else random_state)

  def check_sizes(self, height, length, max_height=None):
    """Raises a ValueError unless every size fits the compiled pool (heights
    at most `max_height` if given: an arena whose boxes stand below z = 0
    checks its features' heights above the ground)."""
    max_height = self._max_height if max_height is None else max_height
    for label, values, limit in (('height', height, max_height),
                                 ('length', length, self._max_length)):
      if np.any(values <= 0) or np.any(values > limit):
        raise ValueError(f'block {label} drawn as {values.min():.3g}..'
                         f'{values.max():.3g}: expected in (0, {limit}] '
                         f'(max_{label} of the compiled pool)')

  def draw_layout(self, random_state):
    """Samples a layout: the base course, then the per-block shift."""
    base_random_state = self.base_random_state(random_state)
    num_blocks = int(variation.evaluate(
        self._params['num_blocks'], random_state=base_random_state))
    if not 0 <= num_blocks <= self._max_blocks:
      raise ValueError(f'num_blocks={num_blocks}: expected 0..{self._max_blocks} '
                       '(the pool size max_blocks)')
    first = float(variation.evaluate(
        self._params['first_block'], random_state=base_random_state))
    spacing = per_block(self._params['spacing'], num_blocks, base_random_state)
    height = per_block(self._params['height'], num_blocks, base_random_state)
    length = per_block(self._params['length'], num_blocks, base_random_state)
    self.check_sizes(height, length)
    # Front faces: first block, then back face + free ground, cumulatively.
    front = first + np.concatenate(
        [[0.0], np.cumsum(length[:-1] + np.maximum(spacing[1:], 0.0))])
    front = front[:num_blocks] + per_block(
        self._params['shift'], num_blocks, random_state)
    front = keep_apart(front, length, self._min_spacing)
    return Layout(front=front, length=length, height=height)

  def regenerate(self, physics, random_state):
    """Draws this episode's layout and moves the block pool to it."""
    self.set_layout(physics, self.draw_layout(random_state))

  def set_layout(self, physics, layout):
    """Moves and resizes the block pool to `layout` (its first `window`
    blocks if windowed)."""
    n = layout.num_blocks
    if n > self._max_blocks:
      raise ValueError(f'layout has {n} blocks: expected at most {self._max_blocks}')
    self._layout = self._features = layout
    self._window_start = 0
    self._place_pool(physics)

  def follow(self, physics, x):
    """Keeps a windowed pool on the blocks from `behind` metres behind x
    onwards; moves it in steps of a quarter of the window (or back at once
    when the walker goes back), so most control steps move nothing."""
    if self._pool_size == self._max_blocks:
      return
    n = self._layout.num_blocks
    start = self._layout.ending_before(x - self._behind)
    last_start = max(n - self._pool_size, 0)
    start = min(start, last_start)
    if (start < self._window_start or start >= self._window_start + self._pool_size // 4
        or (start == last_start != self._window_start)):
      self._window_start = start
      self._place_pool(physics)

  def _place_pool(self, physics):
    layout, pool = self._layout, self._pool_size
    shown = slice(self._window_start, self._window_start + pool)
    front, length, height = layout.front[shown], layout.length[shown], layout.height[shown]
    n = len(front)
    bodies = physics.bind(self._block_bodies)
    geoms = physics.bind(self._blocks)
    size = np.tile((self._max_length / 2, self._width / 2, self._max_height / 2), (pool, 1))
    size[:n, 0] = length / 2
    size[:n, 2] = height / 2
    body_pos = np.zeros((pool, 3))
    body_pos[:, 2] = self._base_z
    body_pos[:n, 0] = front + length / 2
    body_pos[n:, 0] = _parked_x(np.arange(pool - n), self._max_length)
    geom_pos = np.zeros((pool, 3))
    geom_pos[:, 2] = size[:, 2]
    active = (np.arange(pool) < n).astype(np.int32)
    bodies.pos = body_pos
    geoms.size = size
    geoms.pos = geom_pos
    # The geom's own bounding sphere and box are compile-time values too.
    geoms.rbound = np.linalg.norm(size, axis=1)
    geoms.aabb = np.concatenate([np.zeros_like(size), size], axis=1)
    geoms.contype = active
    geoms.conaffinity = active
    rgba = np.tile(_BLOCK_RGBA, (pool, 1))
    rgba[:, 3] = active
    geoms.rgba = rgba
