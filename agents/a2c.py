"""A2C (Mnih et al. 2016, synchronous, one environment) with a Gaussian
policy head: the network outputs mu and log sigma; actions are sampled while
training and mu is used at test time, as in the report's first attempt.

Every `n_steps` transitions: advantages by GAE(lambda) (lambda=1 is the
plain n-step return), bootstrapping from V(next observation) at time limits
and zero at terminations, then one gradient step on
policy loss + vf_coef * value loss - ent_coef * entropy.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import torch
from torch import nn

from hier_composer.agents.core import Transition
from hier_composer.agents.networks import make_adam
from hier_composer.agents.networks import mlp
from hier_composer.agents.networks import seeded
from hier_composer.agents.observations import ObservationFlattener


class GaussianActorCritic(nn.Module):

  def __init__(self, obs_size, action_size, hidden_sizes, layer_norm,
               log_std_bounds):
    super().__init__()
    self.policy = mlp(obs_size, hidden_sizes, 2 * action_size, layer_norm)
    self.value = mlp(obs_size, hidden_sizes, 1, layer_norm)
    self.log_std_bounds = log_std_bounds

  def forward(self, obs):
    mu, log_std = self.policy(obs).chunk(2, dim=-1)
    log_std = log_std.clamp(*self.log_std_bounds)
    return torch.distributions.Normal(mu, log_std.exp()), self.value(obs).squeeze(-1)


class A2C:
  """On-policy advantage actor-critic for a bounded continuous action spec."""

  def __init__(self, observation_spec, action_spec, config, seed,
               observation_keys=None):
    self.config = config
    self.flatten = ObservationFlattener(observation_spec, observation_keys)
    self.action_low = np.asarray(action_spec.minimum, np.float32)
    self.action_high = np.asarray(action_spec.maximum, np.float32)
    action_size = int(np.prod(action_spec.shape))
    self.generator = torch.Generator().manual_seed(seed)
    with seeded(seed):
      self.net = GaussianActorCritic(self.flatten.size, action_size,
                                     tuple(config.hidden_sizes), config.layer_norm,
                                     tuple(config.log_std_bounds))
    self.opt = make_adam(self.net.parameters(), config.lr)
    self.rollout = []
    self.steps = 0
    self.updates = 0

  @torch.inference_mode()
  def _sample(self, observation, explore):
    dist, _ = self.net(torch.from_numpy(self.flatten(observation)))
    if not explore:
      return dist.mean.numpy()
    noise = torch.randn(dist.mean.shape, generator=self.generator)
    return (dist.mean + dist.stddev * noise).numpy()

  def select_action(self, observation: Mapping[str, np.ndarray], explore: bool) -> np.ndarray:
    """The raw sample; the environment clips it to the action bounds."""
    return self._sample(observation, explore).astype(np.float32)

  def observe(self, transition: Transition) -> None:
    self.rollout.append((self.flatten(transition.observation), transition.action,
                         transition.reward, transition.discount,
                         self.flatten(transition.next_observation), transition.last))
    self.steps += 1

  def update(self) -> dict[str, float]:
    c = self.config
    if len(self.rollout) < c.n_steps:
      return {}
    obs, action, reward, discount, next_obs, last = (
        torch.as_tensor(np.asarray(x), dtype=torch.float32) for x in zip(*self.rollout))
    self.rollout = []
    dist, value = self.net(obs)
    with torch.no_grad():
      _, next_value = self.net(next_obs)
      delta = reward + c.gamma * discount * next_value - value
      advantage = torch.zeros_like(reward)
      running = torch.zeros(())
      for t in reversed(range(len(reward))):
        running = delta[t] + c.gamma * c.gae_lambda * discount[t] * (1 - last[t]) * running
        advantage[t] = running
      returns = advantage + value
    policy_loss = -(dist.log_prob(action).sum(-1) * advantage).mean()
    value_loss = 0.5 * ((returns - value) ** 2).mean()
    entropy = dist.entropy().sum(-1).mean()
    loss = policy_loss + c.vf_coef * value_loss - c.ent_coef * entropy
    self.opt.zero_grad(set_to_none=True)
    loss.backward()
    nn.utils.clip_grad_norm_(self.net.parameters(), c.max_grad_norm)
    self.opt.step()
    self.updates += 1
    loss = loss.item()
    if not np.isfinite(loss):
      raise FloatingPointError(f'non-finite A2C loss at update {self.updates}: {loss}')
    return {'loss': loss, 'policy_loss': policy_loss.item(),
            'value_loss': value_loss.item(), 'entropy': entropy.item()}

  def state_dict(self, include_replay: bool = True) -> dict[str, Any]:
    del include_replay  # on-policy: nothing beyond the current rollout
    return {'net': self.net.state_dict(), 'opt': self.opt.state_dict(),
            'steps': self.steps, 'updates': self.updates,
            'generator': self.generator.get_state(),
            'rollout': [[torch.as_tensor(np.asarray(x)) for x in step]
                        for step in self.rollout]}

  def load_state_dict(self, state: Mapping[str, Any]) -> None:
    self.net.load_state_dict(state['net'])
    self.opt.load_state_dict(state['opt'])
    self.steps, self.updates = state['steps'], state['updates']
    self.generator.set_state(state['generator'])
    self.rollout = [tuple(x.numpy() if x.ndim else x.item() for x in step)
                    for step in state['rollout']]

