"""Hurdles: thin, tall boxes across the path, after bisk's HalfCheetah
Hurdles (Gehring et al. 2021): 3-6 m apart, 0.1 m thick, tops 0.16-0.46 m
high. The block course's pool (compiled once, moved on reset) with another
distribution."""

from dm_control.composer.variation import distributions

from hier_composer.arenas.blocks import BlockCourse


class Hurdles(BlockCourse):
  """A `BlockCourse` of hurdles. Arguments as `BlockCourse`'s."""

  FEATURE_KIND = 'hurdle'

  def _build(self, num_blocks=130, first_block=4.0,
             spacing=distributions.Uniform(3.0, 6.0),
             height=distributions.Uniform(0.16, 0.46), length=0.1, shift=0.0,
             layout_seed=None, min_spacing=1.0, max_blocks=130, max_height=1.0,
             max_length=4.0, width=0.8, base_z=0.0, window=None, name='hurdles'):
    super()._build(num_blocks=num_blocks, first_block=first_block, spacing=spacing,
                   height=height, length=length, shift=shift, layout_seed=layout_seed,
                   min_spacing=min_spacing, max_blocks=max_blocks, max_height=max_height,
                   max_length=max_length, width=width, base_z=base_z, window=window,
                   name=name)
