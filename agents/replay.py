"""A uniform replay buffer in one preallocated float32 array; saved with checkpoints.

Each row packs (obs, action, reward, discount, next_obs), so a batch is one
gather instead of five; the named fields are column views of that array.
"""

import numpy as np
import torch


class ReplayBuffer:
  """Ring buffer of (obs, action, reward, discount, next_obs)."""

  def __init__(self, capacity, obs_size, action_shape, action_dtype=np.float32):
    if capacity < 1:
      raise ValueError(f'replay capacity={capacity}: expected >= 1')
    self.capacity = int(capacity)
    self.action_shape = tuple(action_shape)
    self.action_dtype = np.dtype(action_dtype)
    if self.action_dtype.kind == 'i' and self.action_shape:
      raise ValueError(f'integer actions of shape {self.action_shape}: expected scalars')
    action_size = int(np.prod(self.action_shape, dtype=int))
    # Columns: obs | action | reward | discount | next_obs. Integer actions are
    # stored as float32, exact below 2**24.
    bounds = np.cumsum([0, obs_size, action_size, 1, 1, obs_size])
    self._columns = [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:])]
    self.rows = np.zeros((capacity, bounds[-1]), np.float32)
    obs, action, reward, discount, next_obs = (self.rows[:, c] for c in self._columns)
    self.obs, self.next_obs = obs, next_obs
    self.action = action.reshape((capacity,) + self.action_shape)
    self.reward, self.discount = reward[:, 0], discount[:, 0]
    assert np.shares_memory(self.action, self.rows)  # a view, not a copy
    self.size = 0
    self.index = 0

  def add(self, obs, action, reward, discount, next_obs):
    i = self.index
    self.obs[i] = obs
    self.action[i] = action
    self.reward[i] = reward
    self.discount[i] = discount
    self.next_obs[i] = next_obs
    self.index = (i + 1) % self.capacity
    self.size = min(self.size + 1, self.capacity)

  def sample(self, batch_size, rng):
    """A batch of torch tensors, drawn uniformly with replacement."""
    idx = rng.randint(0, self.size, size=batch_size)
    batch = torch.from_numpy(self.rows[idx])
    obs, action, reward, discount, next_obs = (batch[:, c] for c in self._columns)
    action = action.reshape((batch_size,) + self.action_shape)
    if self.action_dtype.kind == 'i':
      action = action.long()
    return obs, action, reward[:, 0], discount[:, 0], next_obs

  def state_dict(self):
    n = self.size
    state = {'size': n, 'index': self.index, 'capacity': self.capacity}
    for name in ('obs', 'action', 'reward', 'discount', 'next_obs'):
      values = getattr(self, name)[:n]
      state[name] = torch.from_numpy(values.astype(
          self.action_dtype if name == 'action' else np.float32))
    return state

  def load_state_dict(self, state):
    if state['capacity'] != self.capacity or state['obs'].shape[1:] != self.obs.shape[1:]:
      raise ValueError(
          f"replay buffer of capacity {state['capacity']} with observations of "
          f"shape {tuple(state['obs'].shape[1:])}: expected capacity "
          f'{self.capacity} and shape {self.obs.shape[1:]}')
    n = state['size']
    for name in ('obs', 'action', 'reward', 'discount', 'next_obs'):
      getattr(self, name)[:n] = state[name].numpy()
    self.size, self.index = n, state['index']
