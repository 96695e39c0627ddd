"""A uniform replay buffer in preallocated numpy arrays; saved with checkpoints."""

import numpy as np
import torch


class ReplayBuffer:
  """Ring buffer of (obs, action, reward, discount, next_obs)."""

  def __init__(self, capacity, obs_size, action_shape, action_dtype=np.float32):
    if capacity < 1:
      raise ValueError(f'replay capacity={capacity}: expected >= 1')
    self.capacity = int(capacity)
    self.obs = np.zeros((capacity, obs_size), np.float32)
    self.next_obs = np.zeros((capacity, obs_size), np.float32)
    self.action = np.zeros((capacity,) + tuple(action_shape), action_dtype)
    self.reward = np.zeros(capacity, np.float32)
    self.discount = np.zeros(capacity, np.float32)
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
    return tuple(torch.from_numpy(a[idx]) for a in (
        self.obs, self.action, self.reward, self.discount, self.next_obs))

  def state_dict(self):
    n = self.size
    return {'size': n, 'index': self.index, 'capacity': self.capacity,
            **{name: torch.from_numpy(getattr(self, name)[:n].copy())
               for name in ('obs', 'action', 'reward', 'discount', 'next_obs')}}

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
