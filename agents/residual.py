"""A residual learner over the options: residual policy learning (Silver et
al. 2018; Johannink et al. 2019) on top of the hierarchy.

One DDPG learner whose action is a bounded correction added to the action
of whichever option runs, so the hierarchy's low-level control is not
capped by what its options can do (their crossing of blocks, docs/experiments/composable_library/).
Unlike fine-tuning, which splits the course's transitions between the
options' learners, this one learner learns from every low-level transition.

It reads the low-level observation (the meta-controller's entries less the
option layer's own), which option runs (one-hot) and that option's action;
its actor's last layer starts at zero, so before it learns the hierarchy
acts exactly as its frozen options do (in training, plus its exploration
noise). It never acts at random: it has no random warm-up steps. Its transitions are
rebuilt from the option layer's low-level ones: the correction is the
action taken minus the option's action (the correction as applied, after
clipping to the action bounds), and the next input names the same option
(at the end of a meta step the next option is not chosen yet).
"""

import numpy as np
import torch
from dm_env import specs

from hier_composer.agents import ddpg_config
from hier_composer.agents.core import action_bounds
from hier_composer.agents.core import Transition
from hier_composer.agents.ddpg import DDPG

INPUT = 'residual/input'


class Residual:
  """The correction's learner and how it acts on an option's action.

  `options`: the training environment's options (one per meta action);
  `flatten`: the flattener of the observation entries it reads;
  `action_spec`: the low-level action spec; `config`: the agent config's
  `residual`.
  """

  def __init__(self, options, flatten, action_spec, config, seed):
    self.options = tuple(options)
    self.flatten = flatten
    self.critic_warmup = config.critic_warmup
    self.explore = config.explore
    self.low, self.high = action_bounds(action_spec)
    bound = config.scale * (self.high - self.low) / 2
    self.size = self.flatten.size + len(self.options) + int(np.prod(action_spec.shape))
    learner = ddpg_config.get_config()
    learner.update(config.learner)
    learner.update(random_steps=0, random_steps_after_reset=0)
    self.learner = DDPG({INPUT: specs.Array((self.size,), np.float32, INPUT)},
                        specs.BoundedArray(action_spec.shape, np.float32, -bound, bound),
                        learner, seed)
    with torch.no_grad():           # the correction starts at zero
      for actor in (self.learner.actor, self.learner.actor_target):
        head = actor.net[-2]
        head.weight.zero_()
        head.bias.zero_()
    if self.learner.param_noise is not None:
      self.learner.param_noise.perturb(self.learner.actor, self.learner.generator)

  def _input(self, observation, index, option_action):
    one_hot = np.zeros(len(self.options), np.float32)
    one_hot[index] = 1.0
    return {INPUT: np.concatenate([self.flatten(observation), one_hot,
                                   np.asarray(option_action, np.float32)])}

  def act(self, observation, index, option_action, explore):
    """Option `index`'s action `option_action`, corrected."""
    correction = self.learner.select_action(
        self._input(observation, index, option_action), explore)
    return np.clip(option_action + correction, self.low, self.high).astype(np.float32)

  def transition(self, index, low_level):
    """The learner's transition for a low-level one that option `index` ran."""
    option = self.options[index]
    option_action = option.base_action(low_level.observation)
    return Transition(
        self._input(low_level.observation, index, option_action),
        (np.asarray(low_level.action, np.float32) - option_action).astype(np.float32),
        low_level.reward, low_level.discount,
        self._input(low_level.next_observation, index,
                    option.base_action(low_level.next_observation)),
        low_level.last)
