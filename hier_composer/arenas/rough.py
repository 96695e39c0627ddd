"""Rough ground for pre-training: random low steps and bumps, new each episode.

Boxes of random height and length laid along the cheetah's path with
random, often zero, gaps between them: adjacent boxes of different heights
make steps up and down, isolated short ones bumps. It is the block course's
geom pool (compiled once, moved and resized on reset) with another
distribution: denser, lower on average and with steps, so that a skill
trained here has met uneven ground of every kind without having seen the
course's layouts.
"""

from hier_composer.arenas.blocks import BlockCourse


class RoughGround(BlockCourse):
  """A `BlockCourse` whose features may touch (min_spacing 0): steps and
  bumps. Arguments as `BlockCourse`'s."""

  def _build(self, num_blocks=100, first_block=2.0, spacing=5.0, height=0.15,
             length=1.0, shift=0.0, layout_seed=None, min_spacing=0.0,
             max_blocks=100, max_height=1.0, max_length=4.0, width=0.8,
             name='rough_ground'):
    super()._build(num_blocks=num_blocks, first_block=first_block, spacing=spacing,
                   height=height, length=length, shift=shift, layout_seed=layout_seed,
                   min_spacing=min_spacing, max_blocks=max_blocks, max_height=max_height,
                   max_length=max_length, width=width, name=name)
