"""The planar half-cheetah of `dm_control.suite`, as a Composer entity.

The suite's `cheetah.xml` is written for a standalone model. Attached to a
Composer arena it hits four silent traps, each fixed here:

* angles: the XML is in degrees, Composer arenas compile in radians, so the
  hinge ranges and geom eulers are converted on the walker's own model;
* mass: `settotalmass` would rescale the whole merged model, so it is replaced
  by the uniform geom density that gives the suite's total mass;
* lighting: the walker's headlight would clash with the arena's;
* root joints: rootx/rootz/rooty already sit in the torso, so no free joint.
"""

import functools
import os

from dm_control import composer
from dm_control import mjcf
from dm_control.composer.observation import observable
from dm_control.suite import common as suite_common
import mujoco
import numpy as np

_SUITE_XML = os.path.join(os.path.dirname(suite_common.__file__), '..', 'cheetah.xml')
_MUJOCO_DEFAULT_DENSITY = 1000.0
ROOT_JOINTS = ('rootx', 'rootz', 'rooty')
LEG_JOINTS = ('bthigh', 'bshin', 'bfoot', 'fthigh', 'fshin', 'ffoot')


@functools.lru_cache(maxsize=None)
def _suite_xml_and_mass():
  """The suite XML without `settotalmass`, and the total mass it asked for."""
  with open(_SUITE_XML) as f:
    xml = f.read()
  root = mjcf.from_xml_string(xml, assets=suite_common.ASSETS)
  total_mass = float(root.compiler.settotalmass)
  root.compiler.settotalmass = None
  model = mujoco.MjModel.from_xml_string(
      root.to_xml_string(), assets=root.get_assets())
  unscaled_mass = float(np.sum(model.body_mass))
  return xml, total_mass, unscaled_mass


def _build_mjcf(name):
  xml, total_mass, unscaled_mass = _suite_xml_and_mass()
  root = mjcf.from_xml_string(xml, assets=suite_common.ASSETS)
  root.model = name
  root.compiler.settotalmass = None
  root.compiler.angle = 'radian'
  for joint in root.find_all('joint'):
    if joint.range is not None and joint.type in (None, 'hinge'):
      joint.range = np.deg2rad(joint.range)
  for geom in root.find_all('geom'):
    if geom.euler is not None:
      geom.euler = np.deg2rad(geom.euler)
  # Uniform density scaling is exactly what `settotalmass` does to a model
  # whose bodies get their mass from their geoms.
  root.default.default['cheetah'].geom.density = (
      _MUJOCO_DEFAULT_DENSITY * total_mass / unscaled_mass)
  root.visual.headlight.set_attributes(ambient=None, diffuse=None, specular=None)
  # The floor belongs to the arena; the skybox to whoever owns the scene.
  root.find('geom', 'ground').remove()
  for texture in root.asset.texture:
    if texture.type == 'skybox':
      texture.remove()
  root.statistic.remove()
  root.option.remove()
  return root


class Cheetah(composer.Entity):
  """A planar half-cheetah: 9 DoF (3 root, 6 legs), 6 torque motors."""

  def _build(self, name='walker'):
    self._mjcf_root = _build_mjcf(name)

  def _build_observables(self):
    return CheetahObservables(self)

  def create_root_joints(self, attachment_frame):
    del attachment_frame  # The torso carries its own planar root joints.

  @property
  def mjcf_model(self):
    return self._mjcf_root

  @composer.cached_property
  def actuators(self):
    return tuple(self._mjcf_root.find_all('actuator'))

  @composer.cached_property
  def root_body(self):
    return self._mjcf_root.find('body', 'torso')

  @composer.cached_property
  def root_joints(self):
    return tuple(self._mjcf_root.find('joint', j) for j in ROOT_JOINTS)

  @composer.cached_property
  def leg_joints(self):
    return tuple(self._mjcf_root.find('joint', j) for j in LEG_JOINTS)

  @composer.cached_property
  def all_joints(self):
    return self.root_joints + self.leg_joints

  @composer.cached_property
  def body_geoms(self):
    return tuple(self._mjcf_root.find_all('geom'))

  def after_compile(self, physics, random_state):
    # Plain indices into mjData: `physics.bind` on every step costs more
    # than the physics of a control step here.
    self._torso_id = int(physics.bind(self.root_body).element_id)
    self._root_qpos = _index(physics.bind(self.root_joints).qposadr)
    self._root_qvel = _index(physics.bind(self.root_joints).dofadr)
    self._leg_qpos = _index(physics.bind(self.leg_joints).qposadr)
    self._leg_qvel = _index(physics.bind(self.leg_joints).dofadr)

  # The accessors below give views into mjData (the state as it is now).

  def root_qpos(self, physics):
    """(x, z, pitch) of the planar root joints."""
    return physics.data.qpos[self._root_qpos]

  def root_qvel(self, physics):
    """(v_x, v_z, pitch rate) of the planar root joints."""
    return physics.data.qvel[self._root_qvel]

  def leg_qpos(self, physics):
    return physics.data.qpos[self._leg_qpos]

  def leg_qvel(self, physics):
    return physics.data.qvel[self._leg_qvel]

  def torso_height(self, physics):
    return physics.data.xpos[self._torso_id, 2]

  def torso_com(self, physics):
    """The torso body's center of mass in world coordinates."""
    return physics.data.xipos[self._torso_id]

  def up_z(self, physics):
    """World z of the torso's up axis: 1 upright, -1 on its back."""
    return physics.data.xmat[self._torso_id, 8]

  def is_upside_down(self, physics):
    """Whether the torso's up axis points below the horizon."""
    return physics.data.xmat[self._torso_id, 8] < 0.0

  def has_fallen(self, physics, up_axis_z=-0.8):
    """Lying on its back: the torso's up axis points nearly straight down
    (its world z below `up_axis_z`; bisk's HalfCheetah test uses -0.8)."""
    return physics.data.xmat[self._torso_id, 8] < up_axis_z

  def push(self, physics, force):
    """Applies `force` (x, z, in newtons) at the torso's center of mass
    until changed; zeros clear it."""
    physics.data.xfrc_applied[self._torso_id, [0, 2]] = force


def _index(addresses):
  """A slice for consecutive addresses (a view, several times cheaper to
  take than fancy indexing's copy), else the addresses."""
  addresses = np.asarray(addresses)
  if addresses.size and np.array_equal(addresses, np.arange(addresses[0], addresses[0] + addresses.size)):
    return slice(int(addresses[0]), int(addresses[0]) + addresses.size)
  return addresses


class CheetahObservables(composer.Observables):
  """Proprioception: 17 numbers, the same content as Gym's HalfCheetah.
  Each reads a copy: the walker's accessors give views into mjData, and a
  buffered observable keeps what it is given."""

  @composer.observable
  def joints_pos(self):
    return observable.Generic(lambda physics: self._entity.leg_qpos(physics).copy())

  @composer.observable
  def joints_vel(self):
    return observable.Generic(lambda physics: self._entity.leg_qvel(physics).copy())

  @composer.observable
  def torso_height(self):
    return observable.Generic(
        lambda physics: np.array([self._entity.torso_height(physics)]))

  @composer.observable
  def torso_pitch(self):
    return observable.Generic(
        lambda physics: self._entity.root_qpos(physics)[2:3].copy())

  @composer.observable
  def torso_velocity(self):
    """Forward, vertical and pitch velocity of the torso."""
    return observable.Generic(lambda physics: self._entity.root_qvel(physics).copy())

  @property
  def proprioception(self):
    return [self.joints_pos, self.joints_vel, self.torso_height,
            self.torso_pitch, self.torso_velocity]
