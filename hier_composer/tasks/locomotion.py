"""Locomotion: the cheetah on an arena, scored by the shaped reward, whose
weights are data; the base of every task of the project.

Every task of the project scores a control step with the report's shaped
reward

    r = c1 * v_x + c2 * z**2 + c3 * v_z - c4 * |theta| - c5 * |u|**2 + c6 * up_z

where v_x is the torso's forward speed averaged over the control step (the
distance covered divided by the control timestep, as in Gym's HalfCheetah),
z the torso height above the ground under it, v_z the torso's vertical velocity and theta its pitch,
all read after the step, u the action clipped to the actuators' range, and
up_z the world z of the torso's up axis (1 upright, -1 on its back: unlike
the pitch, it does not grow with each full turn; a get-up skill is paid
by it). The report's weightings leave c6 at 0.
`run` is the special case c1=1, c5=0.1: Gym's HalfCheetah reward. The
forward speed is not capped.

Three settings make a task harder to learn and its skills sturdier, all
off by default (the report's tasks): random pushes (with probability
`push_probability` a control step gets a force of up to `push_force` N on
the torso, forward/backward and up/down, as Lee et al. 2019 push their
primitives); `fall_ends_episode`: lying on its back ends the episode
(discount 0) with reward -`fall_penalty` for that step (bisk's
termination); and `flip_penalty`: each flip (a turn from upright to upside
down, as the `flips` metric counts them) costs that much reward on the step
it happens, on top of whatever else that step pays (a fall's penalty, a
terrain's sparse reward), and the episode goes on, so a policy trained
with it still sees the states after a flip and can learn to get back up.

Start-state diversity (hier_composer/start_states.py), also off by default:
with probability `start_state_probability` an episode begins from one of
`start_states` (states other policies reached: mid-stride, mid-air,
upside down), jittered like the standing start. A state's height is
counted from the ground under the torso where it was captured and restored
above z = 0, the start line's height in every arena of the project (with
their default settings no feature reaches the start line). Only the
training environment uses them (launch/factory.make_environment):
evaluations start from the standing pose.
"""

import dataclasses

from dm_control import composer
import numpy as np


REWARD_TERMS = ('forward_velocity', 'height_squared', 'vertical_velocity', 'abs_pitch',
                'control', 'upright')


def check_finite(action):
  """Raises ValueError naming the NaN and infinite entries of `action` (an
  agent that emits them has a bug; huge finite values are clipped)."""
  action = np.asarray(action, dtype=np.float64)
  finite = np.isfinite(action)
  if not finite.all():
    bad = {int(i): float(action.flat[i]) for i in np.flatnonzero(~finite)}
    raise ValueError(f'action entries {bad} are not finite: expected finite numbers '
                     f'for all {action.size} entries (huge values are clipped to the '
                     'actuators\' range)')


@dataclasses.dataclass(frozen=True)
class RewardWeights:
  """c1..c6 of the shaped reward (see the module docstring)."""
  forward_velocity: float = 1.0
  height_squared: float = 0.0
  vertical_velocity: float = 0.0
  abs_pitch: float = 0.0
  control: float = 0.1
  upright: float = 0.0

  @classmethod
  def from_mapping(cls, mapping):
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(mapping) - names)
    if unknown:
      raise ValueError(f'unknown reward weight(s) {unknown}: expected some of '
                       f'{sorted(names)}')
    return cls(**{k: float(v) for k, v in mapping.items()})


class Locomotion(composer.Task):
  """The cheetah on an arena, scored by the shaped reward."""

  def __init__(self, walker, arena, reward_weights=RewardWeights(),
               physics_timestep=0.01, control_timestep=0.05,
               reset_noise_scale=0.1, push_probability=0.0, push_force=0.0,
               fall_ends_episode=False, fall_penalty=0.0, flip_penalty=0.0,
               start_states=None, start_state_probability=0.0):
    self._walker = walker
    self._start_states = start_states
    self._start_state_probability = float(start_state_probability)
    self._push_probability = float(push_probability)
    self._push_force = float(push_force)
    self._fall_ends_episode = bool(fall_ends_episode)
    self._fall_penalty = float(fall_penalty)
    self._flip_penalty = float(flip_penalty)
    self._flipped = False
    self._fallen = False
    self._arena = arena
    self._arena.attach(self._walker)
    self._weights = reward_weights
    self._reset_noise_scale = reset_noise_scale
    for obs in self._walker.observables.proprioception:
      obs.enabled = True
    self.set_timesteps(control_timestep=control_timestep,
                       physics_timestep=physics_timestep)
    self._x_before = 0.0
    self._x_start = 0.0
    self._reward = 0.0
    self._action = None
    # The terms the reward weighs, signed: only those with a nonzero weight
    # are computed each step (on a course the ground height is a search).
    signs = {'abs_pitch': -1.0, 'control': -1.0}
    self._weighted_terms = tuple(
        (signs.get(name, 1.0) * getattr(reward_weights, name), getattr(self, f'_{name}'))
        for name in REWARD_TERMS if getattr(reward_weights, name))

  @property
  def root_entity(self):
    return self._arena

  @property
  def walker(self):
    return self._walker

  @property
  def arena(self):
    return self._arena

  def initialize_episode(self, physics, random_state):
    # Gym's HalfCheetah start: the zero pose, jittered; or a harvested
    # state, jittered the same way.
    noise = self._reset_noise_scale
    joints = physics.bind(self._walker.all_joints)
    qpos, qvel = np.zeros(len(joints.qpos)), np.zeros(len(joints.qvel))
    if (self._start_states is not None and self._start_state_probability > 0
        and random_state.uniform() < self._start_state_probability):
      qpos, qvel = self._start_states.sample(random_state)
    joints.qpos = qpos + random_state.uniform(-noise, noise, size=len(qpos))
    joints.qvel = qvel + noise * random_state.standard_normal(size=len(qvel))
    physics.forward()  # derived quantities (xpos, xipos) for what follows
    self._x_start = self._x_before = self.torso_x(physics)
    self._reward = 0.0
    self._gait = {'steps': 0, 'upright': 0, 'airborne': 0, 'flips': 0,
                  'peak_height': float(self._walker.torso_height(physics))}
    self._upside_down = bool(self._walker.is_upside_down(physics))
    self._flipped = self._fallen = False
    self._walker.push(physics, (0.0, 0.0))

  def torso_x(self, physics):
    return float(self._walker.root_qpos(physics)[0])

  def after_compile(self, physics, random_state):
    self._ctrl_range = np.array(physics.model.actuator_ctrlrange).T

  def before_step(self, physics, action, random_state):
    check_finite(action)
    self._action = np.clip(action, *self._ctrl_range)
    physics.set_control(self._action)
    self._x_before = self.torso_x(physics)
    if self._push_probability:
      pushed = random_state.uniform() < self._push_probability
      force = random_state.uniform(-self._push_force, self._push_force, size=2)
      self._walker.push(physics, force if pushed else (0.0, 0.0))

  def after_step(self, physics, random_state):
    gait = self._gait
    gait['steps'] += 1
    upside_down = bool(self._walker.is_upside_down(physics))
    self._flipped = upside_down and not self._upside_down
    gait['upright'] += not upside_down
    gait['flips'] += self._flipped
    self._upside_down = upside_down
    gait['airborne'] += physics.data.ncon == 0  # touching nothing at all
    gait['peak_height'] = max(gait['peak_height'],
                              float(self._walker.torso_height(physics)))
    self._reward = 0.0
    for weight, term in self._weighted_terms:
      self._reward += weight * term(physics)
    if self._fall_ends_episode and self._walker.has_fallen(physics):
      self._fallen = True
      self._reward = -self._fall_penalty

  def should_terminate_episode(self, physics):
    return self._fallen

  def get_discount(self, physics):
    return 0.0 if self._fallen else 1.0

  def reward_terms(self, physics):
    """The unweighted terms of the reward for the step just taken."""
    return {name: getattr(self, f'_{name}')(physics) for name in REWARD_TERMS}

  def _forward_velocity(self, physics):
    return (self.torso_x(physics) - self._x_before) / self.control_timestep

  def _height_squared(self, physics):
    return (float(self._walker.torso_height(physics)) - self.ground_height(physics)) ** 2

  def _vertical_velocity(self, physics):
    return float(self._walker.root_qvel(physics)[1])

  def _abs_pitch(self, physics):
    return abs(float(self._walker.root_qpos(physics)[2]))

  def _control(self, physics):
    del physics
    return float(np.dot(self._action, self._action))

  def _upright(self, physics):
    return float(self._walker.up_z(physics))

  def ground_height(self, physics):
    """Height of the ground under the torso: the height term of the reward
    counts from it, so standing on a box is not jumping. Flat: 0."""
    del physics
    return 0.0

  @property
  def flips(self):
    """Turns from upright to upside down so far this episode; read live
    (e.g. by the option layer, to tell which options flip the walker)."""
    return self._gait['flips']

  def get_reward(self, physics):
    # The flip cost comes last, so subclasses that set the step's reward
    # (sparse rewards, pit penalties) keep it.
    return self._reward - self._flip_penalty * self._flipped

  def episode_metrics(self, physics):
    """Per-episode figures beside the return; read at the episode's end.

    distance: forward progress of the torso; mean_speed: distance per second;
    upside_down: at the end; flips: turns from upright to upside down (an
    episode may flip, recover and flip again); upright_fraction,
    airborne_fraction (no contact at all): over the control steps;
    peak_height: of the torso.
    """
    gait = self._gait
    steps = max(gait['steps'], 1)
    distance = self.torso_x(physics) - self._x_start
    return {'distance': distance,
            'mean_speed': distance / (steps * self.control_timestep),
            'upside_down': bool(self._walker.is_upside_down(physics)),
            'fell': self._fallen,
            'flips': gait['flips'],
            'upright_fraction': gait['upright'] / steps,
            'airborne_fraction': gait['airborne'] / steps,
            'peak_height': gait['peak_height']}
