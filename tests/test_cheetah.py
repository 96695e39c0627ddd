"""The Composer cheetah has the suite cheetah's body and dynamics."""

from dm_control import mjcf
from dm_control import suite
import numpy as np
import pytest

import hier_composer  # noqa: F401  (headless backend before dm_control renders)
from hier_composer.arenas.floor import Floor
from hier_composer.walkers.cheetah import Cheetah


@pytest.fixture(scope='module')
def models():
  suite_physics = suite.load('cheetah', 'run').physics
  arena = Floor()
  walker = Cheetah()
  arena.attach(walker)
  arena.mjcf_model.option.timestep = suite_physics.model.opt.timestep
  physics = mjcf.Physics.from_mjcf_model(arena.mjcf_model)
  return suite_physics, physics, walker


BODIES = ('torso', 'bthigh', 'bshin', 'bfoot', 'fthigh', 'fshin', 'ffoot')


def test_body_masses_and_inertias_match_suite(models):
  suite_physics, physics, walker = models
  for body in BODIES:
    ours = physics.bind(walker.mjcf_model.find('body', body))
    np.testing.assert_allclose(ours.mass, suite_physics.named.model.body_mass[body], rtol=1e-9)
    np.testing.assert_allclose(ours.inertia, suite_physics.named.model.body_inertia[body], rtol=1e-9)
  total = sum(float(physics.bind(walker.mjcf_model.find('body', b)).mass) for b in BODIES)
  assert total == pytest.approx(14.0)


def test_joint_ranges_and_geom_orientations_match_suite(models):
  suite_physics, physics, walker = models
  for joint in walker.leg_joints:
    np.testing.assert_allclose(physics.bind(joint).range,
                               suite_physics.named.model.jnt_range[joint.name])
  for geom in walker.body_geoms:
    np.testing.assert_allclose(physics.bind(geom).quat,
                               suite_physics.named.model.geom_quat[geom.name], atol=1e-12)
    np.testing.assert_allclose(physics.bind(geom).pos,
                               suite_physics.named.model.geom_pos[geom.name], atol=1e-12)


def test_same_actions_give_same_trajectory(models):
  suite_physics, physics, walker = models
  qpos = physics.bind(walker.all_joints)
  suite_physics.reset()
  physics.reset()
  rng = np.random.RandomState(0)
  start = rng.uniform(-0.1, 0.1, size=9)
  suite_physics.data.qpos[:] = start
  qpos.qpos = start
  suite_physics.forward()
  physics.forward()
  for _ in range(200):
    action = rng.uniform(-1, 1, size=6)
    suite_physics.set_control(action)
    physics.set_control(action)
    suite_physics.step()
    physics.step()
  np.testing.assert_allclose(qpos.qpos, suite_physics.data.qpos, atol=1e-9)
  assert abs(suite_physics.data.qpos[0]) > 0.05  # it actually moved


def test_no_free_joint_and_six_motors(models):
  _, physics, walker = models
  assert physics.model.nq == 9 and physics.model.nv == 9
  assert len(walker.actuators) == 6
