"""The meta-controller: DQN over options, and the learners of the options it
fine-tunes.

Acting and learning are split as in acme: the option layer
(`OptionEnvironment`) only simulates, running each option's policy; this
agent learns. Its transitions carry the meta step's low-level transitions
(`Transition.low_level`); with `finetune.enabled` each option has a DDPG
learner, warm-started from the option's checkpoint, that learns from the
transitions its option ran: `observe` queues them, `update` feeds them to
the learner one at a time, each followed by one of its updates (the order
of a DDPG agent training on those steps itself). The options `follow` their learners, so every environment whose
options are attached (`attach`: training and evaluation) acts with the
weights as they train. With `residual.enabled` instead, one residual
learner (agents/residual.py) learns a correction of every option's action
from all the low-level transitions, the options themselves frozen. The
checkpoint carries the learners (networks, optimizers, replay, counters,
RNG); with frozen options and no residual it is exactly the DQN's.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import ml_collections
import numpy as np

from hier_composer.agents import checkpoint
from hier_composer.agents import ddpg_config
from hier_composer.agents.core import Transition
from hier_composer.agents.ddpg import DDPG
from hier_composer.agents.dqn import DQN
from hier_composer.agents.observations import ObservationFlattener
from hier_composer.agents.options import OPTION_LAYER_KEYS
from hier_composer.agents.residual import Residual


def option_learner(option, finetune, observation_spec, action_spec, seed):
  """A DDPG learner holding the option checkpoint's actor, critic(s) and
  targets (the rest of its settings the option's own), with fresh
  optimizers at the fine-tuning learning rates, fine-tuning's updates per
  step (not the option's), an empty replay, step counters at 0 and
  randomness of its own seed."""
  payload = option.checkpoint
  config = ddpg_config.get_config()  # the defaults of settings saved before they existed
  config.update(ml_collections.ConfigDict(checkpoint.saved_config(payload)).agent)
  config.update(actor_lr=finetune.actor_lr, critic_lr=finetune.critic_lr,
                batch_size=finetune.batch_size, replay_capacity=finetune.replay_capacity,
                random_steps=0, random_steps_after_reset=0,
                learning_starts=finetune.learning_starts,
                updates_per_step=finetune.updates_per_step,
                compile_update=finetune.compile_update)
  learner = DDPG(observation_spec, action_spec, config, seed,
                 observation_keys=option.observation_keys)
  checkpoint.warm_start(learner, payload, f'option {option.name!r}', noise_from_checkpoint=True)
  return learner


class MetaController(DQN):
  """DQN over the options; with `config.finetune.enabled`, their learners
too; with `config.residual.enabled`, the residual learner.

  `options`: the training environment's options (one per meta action);
  `low_level_action_spec`: the wrapped environment's action spec.
  """

  def __init__(self, observation_spec, action_spec, config, seed,
               observation_keys=None, options=(), low_level_action_spec=None):
    super().__init__(observation_spec, action_spec, config, seed, observation_keys)
    self.options = tuple(options)
    if len(self.options) != self.num_actions:
      raise ValueError(f'{len(self.options)} options for {self.num_actions} meta '
                       'actions: expected one option per action')
    self.finetune = config.finetune
    self.learners = {}
    if self.finetune.enabled:
      for i, option in enumerate(self.options):
        self.learners[option.name] = option_learner(
            option, self.finetune, observation_spec, low_level_action_spec, seed + i)
    self.residual = None
    if config.residual.enabled:
      if self.finetune.enabled:
        raise ValueError('finetune.enabled and residual.enabled: expected at most one')
      # It learns from low-level transitions: the meta-controller's entries
      # less the option layer's own (it reads the running option itself).
      low_level_keys = [k for k in self.flatten.keys if k not in OPTION_LAYER_KEYS]
      if not low_level_keys:
        raise ValueError(f'observation_keys={self.flatten.keys}: the residual learner needs '
                         'at least one entry of the wrapped environment')
      self.residual = Residual(self.options, ObservationFlattener(observation_spec, low_level_keys),
                               low_level_action_spec, config.residual, seed + len(self.options))
    # 'uniform': every decision draws an option uniformly at random (in
    # evaluation too) and the DQN never updates; the options still fine-tune.
    self.uniform = config.get('meta_policy', 'dqn') == 'uniform'
    # Evaluation's own draws (uniform), reseeded for each evaluation
    # (seed_evaluation), so that evaluating never moves training's stream.
    self.evaluation_rng = np.random.RandomState(seed)
    self.attach(self.options, explore=True)
    self._pending = []  # (learner, its transition, its critic warm-up) not yet learned from

  def attach(self, options, explore=False):
    """Makes `options` (any environment's, in meta-action order) act with
    the fine-tuned weights or the residual's correction; `explore` for a
    training environment (then as `finetune.explore` / `residual.explore`
    say)."""
    for index, option in enumerate(options):
      if option.name in self.learners:
        option.follow(self.learners[option.name], explore and self.finetune.explore)
      if self.residual is not None:
        option.corrected_by(self.residual, index, explore and self.residual.explore)

  @property
  def warmup_env_steps(self):
    """Env steps before the first update: the DQN counts meta steps."""
    return self.config.learning_starts * self.config.steps_per_option

  def select_action(self, observation: Mapping[str, np.ndarray], explore: bool) -> np.int64:
    if self.uniform:
      rng = self.rng if explore else self.evaluation_rng
      return np.int64(rng.randint(self.num_actions))
    return super().select_action(observation, explore)

  def seed_evaluation(self, seed):
    """Seeds the draws of the evaluation policy (`rollouts.evaluate`)."""
    self.evaluation_rng.seed(seed)

  def observe(self, transition: Transition) -> None:
    super().observe(transition)
    for index, low_level in transition.low_level:
      learner = self.learners.get(self.options[index].name)
      if learner is not None:
        self._pending.append((learner, low_level, self.finetune.critic_warmup))
      if self.residual is not None:
        self._pending.append((self.residual.learner,
                              self.residual.transition(index, low_level),
                              self.residual.critic_warmup))

  def update(self) -> dict[str, float]:
    metrics = {} if self.uniform else super().update()
    for learner, low_level, critic_warmup in self._pending:
      learner.observe(low_level)
      learner.update(train_actor=learner.updates >= critic_warmup)
    self._pending = []
    return metrics

  def state_dict(self, include_replay: bool = True) -> dict[str, Any]:
    state = super().state_dict(include_replay)
    if self.learners:
      state['options'] = {name: learner.state_dict(include_replay)
                          for name, learner in self.learners.items()}
    if self.residual is not None:
      state['residual'] = self.residual.learner.state_dict(include_replay)
    return state

  def load_state_dict(self, state: Mapping[str, Any]) -> None:
    saved = state.get('options', {})
    if sorted(saved) != sorted(self.learners):
      raise ValueError(f'checkpoint holds fine-tuned options {sorted(saved)}: this '
                       f'meta-controller fine-tunes {sorted(self.learners)}')
    if 'residual' in state and self.residual is None:
      raise ValueError('checkpoint holds a residual learner: this meta-controller has none')
    if 'residual' not in state and self.residual is not None:
      raise ValueError('checkpoint has no residual learner: this meta-controller has one')
    super().load_state_dict({k: v for k, v in state.items()
                             if k not in ('options', 'residual')})
    for name, learner in self.learners.items():
      learner.load_state_dict(saved[name])
    if self.residual is not None:
      self.residual.learner.load_state_dict(state['residual'])
