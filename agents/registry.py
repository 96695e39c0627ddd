"""The one registry of agents: a name, its config module (defaults, rules,
check) and where its class is. Importing it imports no torch: the agent's
class and its step function load when first used.

Adding an agent: its module (agents/<name>.py, the class with
`select_action`/`observe`/`update`/`state_dict`/`load_state_dict`, see
agents/core.py), its config module beside it (agents/<name>_config.py:
`get_config()`, `RULES`, `check(config, prefix)`), and one line below.
"""

from __future__ import annotations

import dataclasses
import importlib
import types
from typing import Any, Callable

from hier_composer.agents import a2c_config
from hier_composer.agents import ddpg_config
from hier_composer.agents import dqn_config
from hier_composer.agents import meta_config


def _load(target: str) -> Any:
  module, name = target.split(':')
  return getattr(importlib.import_module(module), name)


@dataclasses.dataclass(frozen=True)
class AgentKind:
  """An agent: its config module; its class ('module:Class'); whether it
  acts through the option layer; how one of its steps reaches its learner
  ('module:function', (env, timestep, action, next_timestep) -> (Transition,
  env steps)); the progress counters its episodes.csv rows and result add."""
  config: types.ModuleType
  agent: str
  uses_options: bool = False
  step: str = 'hier_composer.agents.core:transition'
  extra_columns: tuple[str, ...] = ()

  @property
  def agent_class(self) -> type:
    return _load(self.agent)

  @property
  def transition(self) -> Callable[..., Any]:
    return _load(self.step)


AGENTS = {
    'ddpg': AgentKind(ddpg_config, 'hier_composer.agents.ddpg:DDPG'),
    'dqn': AgentKind(dqn_config, 'hier_composer.agents.dqn:DQN'),
    'a2c': AgentKind(a2c_config, 'hier_composer.agents.a2c:A2C'),
    'dqn_meta': AgentKind(meta_config, 'hier_composer.agents.meta:MetaController',
                          uses_options=True, step='hier_composer.agents.options:transition',
                          extra_columns=('meta_steps',)),
}
