"""Flat ground, identical to the suite cheetah's `ground` geom."""

from dm_control import composer

# The suite's ground: a plane whose rendered extent starts just behind the
# cheetah (the collision plane itself is infinite).
_GROUND_POS = (98.0, 0.0, 0.0)
_GROUND_SIZE = (100.0, 0.8, 0.5)


class Floor(composer.Arena):
  """A flat plane with the suite cheetah's solver options.

  Composer's base arena asks for an elliptic friction cone and noslip
  iterations; the suite runs MuJoCo's defaults. With the arena's options the
  same actions give different trajectories, so they are reset here.
  """

  def _build(self, name='floor', ground_length=None, ground_z=0.0):
    super()._build(name=name)
    self._mjcf_root.option.set_attributes(
        cone='pyramidal', noslip_iterations=0, noslip_tolerance=None)
    self._mjcf_root.visual.headlight.set_attributes(
        ambient=(0.4, 0.4, 0.4), diffuse=(0.8, 0.8, 0.8),
        specular=(0.1, 0.1, 0.1))
    self._mjcf_root.visual.quality.shadowsize = 2048
    # Clipping planes scale with the model's extent: keep the suite's, not
    # one computed from a course hundreds of metres long.
    self._mjcf_root.statistic.set_attributes(center=(0, 0, 0.7), extent=2.0)
    self._mjcf_root.asset.add(
        'texture', name='skybox', type='skybox', builtin='gradient',
        rgb1=(0.4, 0.6, 0.8), rgb2=(0, 0, 0), width=800, height=800,
        mark='random', markrgb=(1, 1, 1))
    grid = self._mjcf_root.asset.add(
        'texture', name='grid', type='2d', builtin='checker',
        rgb1=(0.1, 0.2, 0.3), rgb2=(0.2, 0.3, 0.4), width=300, height=300,
        mark='edge', markrgb=(0.2, 0.3, 0.4))
    material = self._mjcf_root.asset.add(
        'material', name='grid', texture=grid, texrepeat=(1, 1),
        texuniform=True, reflectance=0.2)
    pos, size = list(_GROUND_POS), list(_GROUND_SIZE)
    pos[2] = ground_z
    if ground_length is not None:
      size[0] = ground_length / 2 + 2.0
      pos[0] = ground_length / 2
    self._ground = self._mjcf_root.worldbody.add(
        'geom', name='ground', type='plane', conaffinity=1, pos=pos,
        size=size, material=material)

  @property
  def ground_geom(self):
    return self._ground
