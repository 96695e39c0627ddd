"""MLPs shared by every agent; layer norm optional (parameter noise needs it)."""

import contextlib

import torch
from torch import nn


@contextlib.contextmanager
def seeded(seed):
  """Networks built inside draw their initial weights from `seed`, leaving
  the process's torch random state as it was (an agent never reseeds the
  process: the experiment seeds it once)."""
  with torch.random.fork_rng(devices=[]):
    torch.manual_seed(seed)
    yield


def mlp(input_size, hidden_sizes, output_size, layer_norm=False,
        output_activation=None):
  """Linear -> [LayerNorm] -> ReLU for each hidden layer, then a linear head."""
  layers = []
  size = input_size
  for hidden in hidden_sizes:
    layers.append(nn.Linear(size, hidden))
    if layer_norm:
      layers.append(nn.LayerNorm(hidden))
    layers.append(nn.ReLU())
    size = hidden
  layers.append(nn.Linear(size, output_size))
  if output_activation is not None:
    layers.append(output_activation)
  return nn.Sequential(*layers)


class Actor(nn.Module):
  """Deterministic policy: tanh squashed, then scaled to the action bounds."""

  def __init__(self, obs_size, action_size, hidden_sizes, layer_norm,
               action_low, action_high):
    super().__init__()
    self.net = mlp(obs_size, hidden_sizes, action_size, layer_norm, nn.Tanh())
    low = torch.as_tensor(action_low, dtype=torch.float32)
    high = torch.as_tensor(action_high, dtype=torch.float32)
    self.register_buffer('action_scale', (high - low) / 2)
    self.register_buffer('action_bias', (high + low) / 2)

  def forward(self, obs):
    return self.net(obs) * self.action_scale + self.action_bias


class Critic(nn.Module):
  """Q(s, a) from the concatenated observation and action."""

  def __init__(self, obs_size, action_size, hidden_sizes, layer_norm):
    super().__init__()
    self.net = mlp(obs_size + action_size, hidden_sizes, 1, layer_norm)

  def forward(self, obs, action):
    return self.net(torch.cat([obs, action], dim=-1)).squeeze(-1)


def make_adam(params, lr):
  """Fused Adam (one kernel for all parameters) where this torch build has it
  on CPU, else the foreach implementation."""
  try:
    return torch.optim.Adam(params, lr=lr, fused=True)
  except (RuntimeError, TypeError):
    return torch.optim.Adam(params, lr=lr, foreach=True)
