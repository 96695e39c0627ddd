"""Exploration for deterministic policies: action noise and parameter noise.

Parameter noise follows Plappert et al. 2017 (OpenAI Baselines' DDPG): act
with a copy of the actor whose weights are perturbed by N(0, sigma^2), and
adapt sigma so that the perturbed policy's actions differ from the
unperturbed ones by about `target_action_stddev` (RMS in action space).
Layer norm in the actor keeps a weight perturbation's effect comparable
across layers, which is why it is the default pairing.
"""

import copy

import numpy as np
import torch


class GaussianActionNoise:

  def __init__(self, stddev, action_size):
    self.stddev = float(stddev)
    self.action_size = action_size

  def sample(self, rng):
    return self.stddev * rng.standard_normal(self.action_size).astype(np.float32)

  def reset(self):
    pass

  def state_dict(self):
    return {}

  def load_state_dict(self, state):
    del state


class OrnsteinUhlenbeckActionNoise:
  """Temporally correlated noise: dx = theta (mu - x) dt + sigma sqrt(dt) dW."""

  def __init__(self, stddev, action_size, theta=0.15, dt=1e-2):
    self.sigma = float(stddev)
    self.theta = float(theta)
    self.dt = float(dt)
    self.state = np.zeros(action_size, np.float32)

  def sample(self, rng):
    self.state = (self.state - self.theta * self.state * self.dt
                  + self.sigma * np.sqrt(self.dt)
                  * rng.standard_normal(self.state.shape)).astype(np.float32)
    return self.state.copy()

  def reset(self):
    self.state[:] = 0.0

  def state_dict(self):
    return {'state': torch.from_numpy(self.state.copy())}

  def load_state_dict(self, state):
    self.state = state['state'].numpy().copy()


class AdaptiveParameterNoise:
  """A perturbed actor copy, with sigma adapted to a target action distance."""

  def __init__(self, actor, initial_stddev, target_action_stddev,
               adaptation_coefficient):
    self.stddev = float(initial_stddev)
    self.target = float(target_action_stddev)
    self.coefficient = float(adaptation_coefficient)
    self.perturbed_actor = copy.deepcopy(actor).requires_grad_(False)
    self._measure_actor = copy.deepcopy(actor).requires_grad_(False)

  @staticmethod
  def _perturbable(module):
    """Weights and biases of the linear layers (not the layer-norm gains)."""
    return [p for m in module.modules() if isinstance(m, torch.nn.Linear)
            for p in m.parameters()]

  @torch.no_grad()
  def _perturb_into(self, actor, target, generator):
    target.load_state_dict(actor.state_dict())
    for p in self._perturbable(target):
      p.add_(torch.randn(p.shape, generator=generator) * self.stddev)

  def perturb(self, actor, generator):
    """Draws a new perturbation of the current actor (each episode)."""
    self._perturb_into(actor, self.perturbed_actor, generator)

  @torch.no_grad()
  def adapt(self, actor, observations, generator):
    """Measures the action distance of a fresh perturbation and adapts sigma."""
    self._perturb_into(actor, self._measure_actor, generator)
    distance = torch.sqrt(torch.mean(
        (actor(observations) - self._measure_actor(observations)) ** 2)).item()
    if distance > self.target:
      self.stddev /= self.coefficient
    else:
      self.stddev *= self.coefficient
    return distance

  def state_dict(self):
    return {'stddev': self.stddev, 'perturbed_actor': self.perturbed_actor.state_dict()}

  def load_state_dict(self, state):
    self.stddev = state['stddev']
    self.perturbed_actor.load_state_dict(state['perturbed_actor'])
