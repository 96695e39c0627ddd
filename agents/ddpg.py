"""DDPG (Lillicrap et al. 2015), as in OpenAI Baselines: layer norm and
adaptive parameter noise by default; Gaussian or Ornstein-Uhlenbeck action
noise by config. TD3's three switches (Fujimoto et al. 2018), each off by
default: `twin_critics` (clipped double-Q: the target is the smaller of two
critics' estimates), `target_noise` (target policy smoothing: clipped
Gaussian noise on the target action) and `policy_delay` (the actor and the
targets move once every `policy_delay` critic updates).

Readable top to bottom: act, store, sample, critic step, actor step, soft
target update. Speed comes from fused Adam, one `_foreach` target update and
no gradient work on the critic's weights during the actor step; with
`compile_update`, from the same update compiled into one graph
(agents/compiled_update.py).
"""

from __future__ import annotations

from collections.abc import Mapping
import copy
from typing import Any

import numpy as np
import torch
from torch.nn import functional as F

from hier_composer.agents import checkpoint
from hier_composer.agents import compiled_update
from hier_composer.agents import noise
from hier_composer.agents.core import action_bounds
from hier_composer.agents.core import Transition
from hier_composer.agents.ddpg_config import EXPLORATION
from hier_composer.agents.networks import Actor
from hier_composer.agents.networks import Critic
from hier_composer.agents.networks import make_adam
from hier_composer.agents.networks import seeded
from hier_composer.agents.observations import ObservationFlattener
from hier_composer.agents.replay import ReplayBuffer



class DDPG:
  """Deterministic actor-critic for a bounded continuous action spec."""

  def __init__(self, observation_spec, action_spec, config, seed,
               observation_keys=None):
    if config.exploration not in EXPLORATION:
      raise ValueError(f'exploration={config.exploration!r}: expected one of '
                       f'{list(EXPLORATION)}')
    self.config = config
    self.flatten = ObservationFlattener(observation_spec, observation_keys)
    self.action_low, self.action_high = action_bounds(action_spec)
    action_size = int(np.prod(action_spec.shape))
    obs_size = self.flatten.size
    self.rng = np.random.RandomState(seed)
    self.generator = torch.Generator().manual_seed(seed)

    hidden = tuple(config.hidden_sizes)
    with seeded(seed):
      self.actor = Actor(obs_size, action_size, hidden, config.layer_norm,
                         self.action_low, self.action_high)
      self.critic = Critic(obs_size, action_size, hidden, config.layer_norm)
      # The second critic of clipped double-Q; None for plain DDPG.
      self.critic2 = (Critic(obs_size, action_size, hidden, config.layer_norm)
                      if config.twin_critics else None)
    self.actor_target = copy.deepcopy(self.actor).requires_grad_(False)
    self.critic_target = copy.deepcopy(self.critic).requires_grad_(False)
    self.critic2_target = (copy.deepcopy(self.critic2).requires_grad_(False)
                           if self.critic2 is not None else None)
    critics = [m for m in (self.critic, self.critic2) if m is not None]
    self.actor_opt = make_adam(self.actor.parameters(), config.actor_lr)
    self.critic_opt = make_adam([p for m in critics for p in m.parameters()],
                                config.critic_lr)
    targets = [m for m in (self.critic_target, self.critic2_target) if m is not None]
    self._online = list(self.actor.parameters()) + [p for m in critics for p in m.parameters()]
    self._target = (list(self.actor_target.parameters())
                    + [p for m in targets for p in m.parameters()])
    self._action_scale = torch.as_tensor((self.action_high - self.action_low) / 2)
    self._action_low = torch.as_tensor(self.action_low)
    self._action_high = torch.as_tensor(self.action_high)

    self.replay = ReplayBuffer(config.replay_capacity, obs_size, (action_size,))
    self.action_noise = None
    self.param_noise = None
    if config.exploration == 'gaussian':
      self.action_noise = noise.GaussianActionNoise(config.action_noise_stddev, action_size)
    elif config.exploration == 'ou':
      self.action_noise = noise.OrnsteinUhlenbeckActionNoise(
          config.action_noise_stddev, action_size)
    else:
      self.param_noise = noise.AdaptiveParameterNoise(
          self.actor, config.param_noise_initial_stddev,
          config.param_noise_target_stddev, config.param_noise_adaptation)
      self.param_noise.perturb(self.actor, self.generator)
    # The same update compiled into one graph, or None: the eager one.
    self._compiled_update = (compiled_update.CompiledUpdate(self)
                             if config.compile_update else None)
    self.steps = 0
    self.updates = 0
    self.episode_steps = 0  # env steps of the training episode in progress

  # Acting -----------------------------------------------------------------

  @property
  def warmup_env_steps(self):
    """Env steps of random actions or without updates at the start."""
    return max(self.config.random_steps, self.config.learning_starts)

  @torch.inference_mode()
  def select_action(self, observation: Mapping[str, np.ndarray], explore: bool) -> np.ndarray:
    if explore and (self.steps < self.config.random_steps
                    or self.episode_steps < self.config.random_steps_after_reset):
      return self.rng.uniform(self.action_low, self.action_high).astype(np.float32)
    obs = torch.from_numpy(self.flatten(observation))
    actor = self.param_noise.perturbed_actor if (explore and self.param_noise) else self.actor
    action = actor(obs).numpy()
    if explore and self.action_noise is not None:
      action = action + self.action_noise.sample(self.rng) * (
          self.action_high - self.action_low) / 2
    return np.clip(action, self.action_low, self.action_high)

  def observe(self, transition: Transition) -> None:
    self.replay.add(self.flatten(transition.observation), transition.action,
                    transition.reward, transition.discount,
                    self.flatten(transition.next_observation))
    self.steps += 1
    self.episode_steps = 0 if transition.last else self.episode_steps + 1
    if transition.last:
      if self.action_noise is not None:
        self.action_noise.reset()
      if self.param_noise is not None:
        self.param_noise.perturb(self.actor, self.generator)

  # Learning ---------------------------------------------------------------

  def update(self, train_actor: bool = True) -> dict[str, float]:
    """`train_actor=False`: a critic-only step (e.g. while a warm-started
    critic catches up with a new reward before the policy follows it)."""
    config = self.config
    if self.steps < config.learning_starts or self.replay.size < config.batch_size:
      return {}
    metrics = {}
    for _ in range(config.updates_per_step):
      metrics = self._update_once(train_actor)
    if self.param_noise is not None and self.steps % config.param_noise_adapt_every == 0:
      obs = self.replay.sample(config.batch_size, self.rng)[0]
      metrics['param_noise_distance'] = self.param_noise.adapt(
          self.actor, obs, self.generator)
      metrics['param_noise_stddev'] = self.param_noise.stddev
    return metrics

  def _update_once(self, train_actor):
    config = self.config
    batch = self.replay.sample(config.batch_size, self.rng)
    smoothing = None
    if config.target_noise > 0:  # target policy smoothing, in half action ranges
      smoothing = torch.randn((config.batch_size, self._action_scale.shape[0]),
                              generator=self.generator)
      smoothing = (smoothing * config.target_noise).clamp_(
          -config.target_noise_clip, config.target_noise_clip)
    # TD3's delay: the actor and the targets follow every policy_delay-th
    # critic update (counting this one).
    delayed = (self.updates + 1) % config.policy_delay != 0
    step = self._compiled_update or self._eager_update
    critic_loss, actor_loss = step(batch, smoothing, train_actor, delayed)
    self.updates += 1
    losses = {'critic_loss': critic_loss.item()}
    if actor_loss is not None:
      losses['actor_loss'] = actor_loss.item()
    if not np.all(np.isfinite(list(losses.values()))):
      raise FloatingPointError(f'non-finite DDPG loss at update {self.updates}: ' + ', '.join(
          f'{name[:-len("_loss")]} {value}' for name, value in losses.items()))
    return losses

  def _eager_update(self, batch, smoothing, train_actor, delayed):
    """Critic step; unless `delayed`, actor step and soft target update.
    Returns the losses as tensors (the actor's None when delayed)."""
    config = self.config
    obs, action, reward, discount, next_obs = batch
    with torch.no_grad():
      next_action = self.actor_target(next_obs)
      if smoothing is not None:
        next_action = torch.maximum(torch.minimum(
            next_action + smoothing * self._action_scale, self._action_high),
                                    self._action_low)
      next_q = self.critic_target(next_obs, next_action)
      if self.critic2 is not None:  # clipped double-Q
        next_q = torch.minimum(next_q, self.critic2_target(next_obs, next_action))
      target_q = reward + config.gamma * discount * next_q
    critic_loss = F.mse_loss(self.critic(obs, action), target_q)
    if self.critic2 is not None:
      critic_loss = critic_loss + F.mse_loss(self.critic2(obs, action), target_q)
    self.critic_opt.zero_grad(set_to_none=True)
    critic_loss.backward()
    self.critic_opt.step()
    if delayed:
      return critic_loss.detach(), None

    if train_actor:
      self.critic.requires_grad_(False)  # the actor step needs dQ/da only
      actor_loss = -self.critic(obs, self.actor(obs)).mean()
      self.actor_opt.zero_grad(set_to_none=True)
      actor_loss.backward()
      self.actor_opt.step()
      self.critic.requires_grad_(True)
    else:
      with torch.no_grad():
        actor_loss = -self.critic(obs, self.actor(obs)).mean()
    with torch.no_grad():
      torch._foreach_lerp_(self._target, self._online, config.tau)
    return critic_loss.detach(), actor_loss.detach()

  # Saving -----------------------------------------------------------------

  def state_dict(self, include_replay: bool = True) -> dict[str, Any]:
    state = {
        'actor': self.actor.state_dict(), 'critic': self.critic.state_dict(),
        'actor_target': self.actor_target.state_dict(),
        'critic_target': self.critic_target.state_dict(),
        **({'critic2': self.critic2.state_dict(),
            'critic2_target': self.critic2_target.state_dict()}
           if self.critic2 is not None else {}),
        'actor_opt': self.actor_opt.state_dict(),
        'critic_opt': self.critic_opt.state_dict(),
        'steps': self.steps, 'updates': self.updates, 'episode_steps': self.episode_steps,
        'rng': checkpoint.numpy_rng_state(self.rng),
        'generator': self.generator.get_state(),
        'action_noise': self.action_noise.state_dict() if self.action_noise else {},
        'param_noise': self.param_noise.state_dict() if self.param_noise else {},
    }
    if include_replay:
      state['replay'] = self.replay.state_dict()
    return state

  def load_state_dict(self, state: Mapping[str, Any]) -> None:
    for name in self.network_names() + ('actor_opt', 'critic_opt'):
      getattr(self, name).load_state_dict(state[name])
    self.steps, self.updates = state['steps'], state['updates']
    self.episode_steps = state.get('episode_steps', 0)  # 0: saved before it was kept
    checkpoint.set_numpy_rng_state(self.rng, state['rng'])
    self.generator.set_state(state['generator'])
    if self.action_noise:
      self.action_noise.load_state_dict(state['action_noise'])
    if self.param_noise:
      self.param_noise.load_state_dict(state['param_noise'])
    if 'replay' in state:
      self.replay.load_state_dict(state['replay'])

  def load_networks(self, state, source, observation=None):
    """Starts from the networks of a DDPG `state` (a checkpoint's, whose
    path `source` names in errors): actor, critic(s) and their targets;
    optimizers, replay and counters stay fresh. A missing network or one of
    other shapes is a CheckpointError.

    `observation` (the checkpoint's observation description) is for a
    checkpoint that read some of this agent's entries, not all: each
    network's first layer gets the checkpoint's weights on the entries both
    read and zeros on the others, so the networks start out computing the
    checkpoint's functions and learn to use the new entries."""
    if observation is not None:
      state = self._widened(state, observation)
    for name in self.network_names():
      if name not in state:
        raise checkpoint.CheckpointError(
            f'{source}: holds no {name!r} network (twin_critics differs?)')
      try:
        getattr(self, name).load_state_dict(state[name])
      except RuntimeError as e:
        first = str(e).strip().splitlines()[-1].strip()
        raise checkpoint.CheckpointError(
            f'{source}: its {name} does not fit this agent ({first})') from None

  def _widened(self, state, observation):
    """`state` with each network's first-layer weights laid out for this
    agent's observation entries, zeros on those `observation` lacks."""
    columns = self.flatten.columns(observation['keys'])
    old_size = len(columns)
    state = dict(state)
    for name in self.network_names():
      if name not in state:
        continue  # load_networks names it
      weights = dict(state[name])
      first = weights['net.0.weight']
      widened = first.new_zeros(first.shape[0], first.shape[1] - old_size + self.flatten.size)
      widened[:, columns] = first[:, :old_size]
      widened[:, self.flatten.size:] = first[:, old_size:]  # a critic's action inputs
      weights['net.0.weight'] = widened
      state[name] = weights
    return state

  def network_names(self):
    """The attributes holding networks (a checkpoint's keys for them)."""
    names = ('actor', 'critic', 'actor_target', 'critic_target')
    if self.critic2 is not None:
      names += ('critic2', 'critic2_target')
    return names
