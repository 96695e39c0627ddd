"""Small dm_env environments with known optimal behaviour, and the loops
the agents' unit tests drive them with (the agents alone, no launcher)."""

import dm_env
from dm_env import specs
import numpy as np

from hier_composer.agents.core import Transition


def train(env, agent, steps):
  """`steps` agent steps of act, observe, update, resetting at episode ends."""
  timestep = env.reset()
  for _ in range(steps):
    action = agent.select_action(timestep.observation, explore=True)
    next_timestep = env.step(action)
    agent.observe(Transition(timestep.observation, action, next_timestep.reward,
                             next_timestep.discount, next_timestep.observation,
                             next_timestep.last()))
    agent.update()
    timestep = env.reset() if next_timestep.last() else next_timestep


def returns(env, agent, episodes):
  """The returns of `episodes` episodes with explore=False."""
  totals = []
  for _ in range(episodes):
    timestep, total = env.reset(), 0.0
    while not timestep.last():
      timestep = env.step(agent.select_action(timestep.observation, explore=False))
      total += timestep.reward
    totals.append(total)
  return totals


class Chain(dm_env.Environment):
  """Walk right along a chain of `length` cells to the goal.

  Each step costs `step_cost`; reaching the last cell pays 1 and terminates
  (discount 0); `time_limit` steps truncate (discount 1). Optimal return:
  1 - step_cost * (length - 2).
  """

  def __init__(self, length=8, step_cost=0.05, time_limit=20):
    self.length, self.step_cost, self.time_limit = length, step_cost, time_limit
    self._position = 0
    self._t = 0

  @property
  def optimal_return(self):
    return 1.0 - self.step_cost * (self.length - 2)

  def _observation(self):
    one_hot = np.zeros(self.length, np.float32)
    one_hot[self._position] = 1.0
    return {'position': one_hot}

  def reset(self):
    self._position, self._t = 0, 0
    return dm_env.restart(self._observation())

  def step(self, action):
    self._t += 1
    self._position = int(np.clip(self._position + (1 if action == 1 else -1),
                                 0, self.length - 1))
    if self._position == self.length - 1:
      return dm_env.termination(1.0, self._observation())
    if self._t >= self.time_limit:
      return dm_env.truncation(-self.step_cost, self._observation())
    return dm_env.transition(-self.step_cost, self._observation())

  def observation_spec(self):
    return {'position': specs.Array((self.length,), np.float32, 'position')}

  def action_spec(self):
    return specs.DiscreteArray(2, name='action')


class PointTarget(dm_env.Environment):
  """A point on a line moves by 0.1 * action toward a random goal.

  Reward -(x - goal)^2 per step over 50 steps; the observation is
  (x, goal). Moving straight to the goal is optimal.
  """

  def __init__(self, seed=0, episode_length=50):
    self._rng = np.random.RandomState(seed)
    self._length = episode_length
    self._x = self._goal = 0.0
    self._t = 0

  def _observation(self):
    return {'state': np.array([self._x, self._goal], np.float32)}

  def reset(self):
    self._x, self._goal, self._t = 0.0, self._rng.uniform(-1, 1), 0
    return dm_env.restart(self._observation())

  def step(self, action):
    self._t += 1
    self._x += 0.1 * float(np.clip(action, -1, 1)[0])
    reward = -(self._x - self._goal) ** 2
    if self._t >= self._length:
      return dm_env.truncation(reward, self._observation())
    return dm_env.transition(reward, self._observation())

  def observation_spec(self):
    return {'state': specs.Array((2,), np.float32, 'state')}

  def action_spec(self):
    return specs.BoundedArray((1,), np.float32, -1.0, 1.0, 'action')
