"""The meta-controller: DQN over options, owning the options it fine-tunes.

The options act inside the `OptionEnvironment`, which also trains those with
a learner; the meta-controller holds the same objects so that its checkpoint
carries their state (networks, optimizers, replay, counters) and a resumed or
evaluated run acts with the fine-tuned weights. With frozen options its
checkpoint is exactly the DQN's.
"""

from agents.dqn import DQN


class MetaController(DQN):
  """DQN whose state also holds the fine-tuned options' learners."""

  def __init__(self, observation_spec, action_spec, config, seed,
               observation_keys=None, options=()):
    super().__init__(observation_spec, action_spec, config, seed, observation_keys)
    self.options = tuple(options)
    if len(self.options) != self.num_actions:
      raise ValueError(f'{len(self.options)} options for {self.num_actions} meta '
                       'actions: expected one option per action')

  def _learning_options(self):
    return [o for o in self.options if o.learner is not None]

  def state_dict(self, include_replay=True):
    state = super().state_dict(include_replay)
    learning = self._learning_options()
    if learning:
      state['options'] = {o.name: o.learner.state_dict(include_replay) for o in learning}
    return state

  def load_state_dict(self, state):
    saved = state.get('options', {})
    names = sorted(o.name for o in self._learning_options())
    if sorted(saved) != names:
      raise ValueError(f'checkpoint holds fine-tuned options {sorted(saved)}: this '
                       f'meta-controller fine-tunes {names}')
    super().load_state_dict({k: v for k, v in state.items() if k != 'options'})
    for option in self._learning_options():
      option.learner.load_state_dict(saved[option.name])
