"""Stairs: flights of steps up and then down, with flat ground between
flights (after bisk's Stairs: 0.2 m rise, treads of 0.5-1.0 m).

A flight of k steps up is k touching boxes, each `rise` higher than the one
before, then k - 1 boxes down again: the top step is the landing. The
block course's pool (compiled once, moved on reset) holds every step.
"""

from dm_control.composer import variation
import numpy as np

from hier_composer.arenas.blocks import BlockCourse
from hier_composer.arenas.blocks import keep_apart
from hier_composer.arenas.blocks import Layout
from hier_composer.arenas.blocks import per_block


class Stairs(BlockCourse):
  """Flights of stairs; a new layout each episode (or a fixed one).

  Args:
    num_flights: flights on the course.
    first_flight: x of the first step's front face.
    spacing: flat ground between one flight's last step and the next
      flight's first (a number or a `Variation`, drawn per flight).
    steps_per_flight: steps up (as many down, the top one shared).
    rise: height of each step above the one before.
    tread: length of each step (drawn per step); at most `max_tread`.
    shift: an extra x offset per flight, drawn after the layout.
    layout_seed, min_spacing, width, window: as `BlockCourse`'s;
      `min_spacing` is the flat ground kept between flights after shifting.
  """

  FEATURE_KIND = 'step'

  def _build(self, num_flights=30, first_flight=4.0, spacing=4.5, steps_per_flight=5,
             rise=0.2, tread=0.75, shift=0.0, layout_seed=None, min_spacing=2.0,
             max_tread=1.0, width=0.8, window=None, name='stairs'):
    self._flights = dict(num_flights=int(num_flights), first_flight=first_flight,
                         spacing=spacing, tread=tread, shift=shift)
    self._steps_per_flight = int(steps_per_flight)
    self._rise = float(rise)
    steps = 2 * self._steps_per_flight - 1
    super()._build(num_blocks=num_flights * steps, layout_seed=layout_seed,
                   min_spacing=min_spacing, max_blocks=max(num_flights * steps, 1),
                   max_height=self._rise * self._steps_per_flight, max_length=max_tread,
                   width=width, window=window, name=name)

  def draw_layout(self, random_state):
    base_random_state = self.base_random_state(random_state)
    k = self._steps_per_flight
    count = np.arange(1, k + 1)
    heights = self._rise * np.concatenate([count, count[-2::-1]])  # up, then down
    num_flights = self._flights['num_flights']
    first = float(variation.evaluate(self._flights['first_flight'],
                                     random_state=base_random_state))
    spacing = per_block(self._flights['spacing'], num_flights, base_random_state)
    treads = per_block(self._flights['tread'], num_flights * len(heights),
                       base_random_state).reshape(num_flights, len(heights))
    self.check_sizes(np.tile(heights, num_flights), treads.ravel())
    flight_length = treads.sum(axis=1)
    flight_front = first + np.concatenate(
        [[0.0], np.cumsum(flight_length[:-1] + np.maximum(spacing[1:], 0.0))])
    flight_front = keep_apart(
        flight_front + per_block(self._flights['shift'], num_flights, random_state),
        flight_length, self._min_spacing)
    step_front = flight_front[:, None] + np.cumsum(treads, axis=1) - treads
    return Layout(front=step_front.ravel(), length=treads.ravel(),
                  height=np.tile(heights, num_flights))
