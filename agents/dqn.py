"""DQN (Mnih et al. 2015) with double-Q targets (van Hasselt et al. 2016),
Huber loss, a linearly decaying epsilon-greedy policy and a target network
(hard copies every `target_update_every` updates, or Polyak averaging when
`tau` < 1). Takes any `dm_env` whose action spec is a `DiscreteArray`; the
meta-controller is this agent on the option layer's environment.
"""

from __future__ import annotations

from collections.abc import Mapping
import copy
from typing import Any

from dm_env import specs
import numpy as np
import torch
from torch.nn import functional as F

from hier_composer.agents import checkpoint
from hier_composer.agents.core import Transition
from hier_composer.agents.networks import make_adam
from hier_composer.agents.networks import mlp
from hier_composer.agents.networks import seeded
from hier_composer.agents.observations import ObservationFlattener
from hier_composer.agents.replay import ReplayBuffer


class DQN:
  """Q-learning for a discrete action spec."""

  def __init__(self, observation_spec, action_spec, config, seed,
               observation_keys=None):
    if not isinstance(action_spec, specs.DiscreteArray):
      raise ValueError(f'DQN needs a DiscreteArray action spec, got {action_spec!r}')
    self.config = config
    self.num_actions = int(action_spec.num_values)
    self.flatten = ObservationFlattener(observation_spec, observation_keys)
    self.rng = np.random.RandomState(seed)
    with seeded(seed):
      self.q = mlp(self.flatten.size, tuple(config.hidden_sizes), self.num_actions,
                   config.layer_norm)
    self.q_target = copy.deepcopy(self.q).requires_grad_(False)
    self.opt = make_adam(self.q.parameters(), config.lr)
    self._online = list(self.q.parameters())
    self._target = list(self.q_target.parameters())
    self.replay = ReplayBuffer(config.replay_capacity, self.flatten.size, (),
                               action_dtype=np.int64)
    self.steps = 0
    self.updates = 0

  def epsilon(self):
    c = self.config
    fraction = min(1.0, self.steps / max(1, c.epsilon_decay_steps))
    return c.epsilon_start + fraction * (c.epsilon_end - c.epsilon_start)

  @torch.inference_mode()
  def q_values(self, observation):
    return self.q(torch.from_numpy(self.flatten(observation))).numpy()

  @property
  def warmup_env_steps(self):
    """Env steps without updates at the start."""
    return self.config.learning_starts

  def select_action(self, observation: Mapping[str, np.ndarray], explore: bool) -> np.int64:
    if explore and self.rng.uniform() < self.epsilon():
      return np.int64(self.rng.randint(self.num_actions))
    return np.int64(np.argmax(self.q_values(observation)))

  def observe(self, transition: Transition) -> None:
    self.replay.add(self.flatten(transition.observation), transition.action,
                    transition.reward, transition.discount,
                    self.flatten(transition.next_observation))
    self.steps += 1

  def update(self) -> dict[str, float]:
    c = self.config
    if (self.steps < c.learning_starts or self.replay.size < c.batch_size
        or self.steps % c.train_every):
      return {}
    obs, action, reward, discount, next_obs = self.replay.sample(c.batch_size, self.rng)
    with torch.no_grad():
      next_q_target = self.q_target(next_obs)
      if c.double_q:
        next_action = self.q(next_obs).argmax(dim=1, keepdim=True)
        next_q = next_q_target.gather(1, next_action).squeeze(1)
      else:
        next_q = next_q_target.max(dim=1).values
      target = reward + c.gamma * discount * next_q
    q = self.q(obs).gather(1, action.unsqueeze(1)).squeeze(1)
    loss = F.smooth_l1_loss(q, target)
    self.opt.zero_grad(set_to_none=True)
    loss.backward()
    if c.max_grad_norm:
      torch.nn.utils.clip_grad_norm_(self.q.parameters(), c.max_grad_norm)
    self.opt.step()
    self.updates += 1
    with torch.no_grad():
      if c.tau < 1.0:
        torch._foreach_lerp_(self._target, self._online, c.tau)
      elif self.updates % c.target_update_every == 0:
        self.q_target.load_state_dict(self.q.state_dict())
    value = loss.item()
    if not np.isfinite(value):
      raise FloatingPointError(f'non-finite DQN loss at update {self.updates}: {value}')
    return {'loss': value, 'epsilon': self.epsilon()}

  def state_dict(self, include_replay: bool = True) -> dict[str, Any]:
    state = {'q': self.q.state_dict(), 'q_target': self.q_target.state_dict(),
             'opt': self.opt.state_dict(), 'steps': self.steps,
             'updates': self.updates, 'rng': checkpoint.numpy_rng_state(self.rng)}
    if include_replay:
      state['replay'] = self.replay.state_dict()
    return state

  def load_state_dict(self, state: Mapping[str, Any]) -> None:
    self.q.load_state_dict(state['q'])
    self.q_target.load_state_dict(state['q_target'])
    self.opt.load_state_dict(state['opt'])
    self.steps, self.updates = state['steps'], state['updates']
    checkpoint.set_numpy_rng_state(self.rng, state['rng'])
    if 'replay' in state:
      self.replay.load_state_dict(state['replay'])
