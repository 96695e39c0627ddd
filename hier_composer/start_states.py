"""Start-state diversity: episodes that begin from states other skills reach.

A primitive trained only from the standing pose meets, once composed,
states it never started from: mid-stride, mid-air, pitched, upside down,
just past a block (Lee et al. 2019; Clegg et al. 2018 fine-tune a skill on
the end states of the skill before it). A `StartStates` file holds such
states, harvested from rollouts of other policies (launch/harvest_states.py);
a task with `start_states=<file>` and `start_state_probability=p` begins an
episode from one of them with probability p, else from the standing pose.

A state is the cheetah's joint positions and velocities (root x, z, pitch,
then the six leg joints) with the root x set to 0, the start line, and the
root z counted from the ground under the torso, so that a state captured on
a block starts at the same height above the ground it starts on.
The file is a plain `.npz` (numeric arrays and one string array, read
without pickle).
"""

import dataclasses
import io
import os

import numpy as np

from hier_composer.validation import ConfigError

_ROOT_X, _ROOT_Z = 0, 1  # indices of the planar root joints in the state


@dataclasses.dataclass(frozen=True)
class StartStates:
  """`qpos`, `qvel`: (num_states, num_joints) arrays; `sources`: one label
  per state (the policy and task it was captured from)."""
  qpos: np.ndarray
  qvel: np.ndarray
  sources: np.ndarray

  def __len__(self):
    return len(self.qpos)

  def sample(self, random_state):
    """One state, (qpos, qvel), drawn uniformly."""
    i = random_state.randint(len(self))
    return self.qpos[i].copy(), self.qvel[i].copy()

  def to_bytes(self):
    buffer = io.BytesIO()
    np.savez_compressed(buffer, qpos=self.qpos, qvel=self.qvel,
             sources=np.asarray(self.sources, dtype=str))
    return buffer.getvalue()


def capture(walker, physics, ground_height):
  """The walker's current state as a start state: (qpos, qvel)."""
  joints = physics.bind(walker.all_joints)
  qpos = np.array(joints.qpos, dtype=float)
  qpos[_ROOT_X] = 0.0
  qpos[_ROOT_Z] -= ground_height
  return qpos, np.array(joints.qvel, dtype=float)


def penetration(walker, physics, qpos):
  """How deep (m) the walker, set to `qpos` in `physics` (flat ground),
  sits inside what it touches; 0 without contact. Restores nothing:
  `physics` is a scratch environment's."""
  physics.bind(walker.all_joints).qpos = qpos
  physics.forward()
  data = physics.data
  if not data.ncon:
    return 0.0
  return float(max(0.0, -np.min(data.contact.dist[:data.ncon])))


def read(path, num_joints):
  """Reads and checks a start-state file; `ConfigError` names what is wrong."""
  path = os.fspath(path)
  if not os.path.isfile(path):
    raise ConfigError(f'start_states={path!r}: no such file (expected an .npz '
                      'written by launch/harvest_states.py)')
  try:
    with np.load(path, allow_pickle=False) as data:
      arrays = {key: data[key] for key in ('qpos', 'qvel', 'sources')}
  except (KeyError, ValueError, OSError) as e:
    raise ConfigError(f'start_states={path!r}: not a start-state file ({e}); expected '
                      'an .npz with qpos, qvel and sources') from None
  qpos, qvel, sources = arrays['qpos'], arrays['qvel'], arrays['sources']
  expected = (len(qpos), num_joints)
  if (qpos.ndim != 2 or qpos.shape != expected or qvel.shape != expected
      or len(qpos) == 0 or sources.shape != (len(qpos),)):
    raise ConfigError(
        f'start_states={path!r}: qpos {qpos.shape}, qvel {qvel.shape}, sources '
        f'{sources.shape}: expected (n, {num_joints}) twice and (n,), n >= 1')
  if not (np.all(np.isfinite(qpos)) and np.all(np.isfinite(qvel))):
    raise ConfigError(f'start_states={path!r}: holds NaN or infinite values')
  return StartStates(qpos.astype(float), qvel.astype(float), sources)
