"""Builds environments and agents from a config (the agents' registry is
agents/registry.py)."""

import os

import hier_composer
from hier_composer import paths

from hier_composer.agents import checkpoint
from hier_composer.agents.registry import AGENTS

from hier_composer.agents.options import Option
from hier_composer.agents.options import OptionEnvironment
from hier_composer.launch.configs import tasks




def observation_keys(config):
  keys = config.agent.get('observation_keys')
  return None if keys is None else list(keys)


def make_options(agent_config, env):
  """The meta-controller's options, in `option_paths` order, each loaded
  from its checkpoint."""
  return [Option(name, paths.resolve_path(path), env.observation_spec(), env.action_spec())
          for name, path in zip(option_names(agent_config.option_paths),
                                agent_config.option_paths)]


def option_names(paths):
  """Each option's name: its file name without the extension; a name that
  repeats (the same checkpoint twice) gets `_2`, `_3`, ... from its second
  use on."""
  names, seen = [], {}
  for path in paths:
    name = os.path.splitext(os.path.basename(path))[0]
    seen[name] = seen.get(name, 0) + 1
    names.append(name if seen[name] == 1 else f'{name}_{seen[name]}')
  return names


def make_environment(config, seed, explore=False, from_start_states=False):
  """The task's environment, on its own; for an agent that uses options,
  wrapped in the option layer over options loaded from their checkpoints.
  `explore`: the training environment (options that follow a learner
  explore, and so does a residual learner's correction). Start-state diversity is a training curriculum: every other
  environment (evaluation during training, launch/evaluate.py, cards,
  sweeps) starts from the standing pose, unless `from_start_states` (the
  evaluation of a skill meant to start elsewhere, e.g. getting up from
  the back)."""
  settings = tasks.load_kwargs(config.task)
  if settings.get('start_states'):
    settings['start_states'] = paths.resolve_path(settings['start_states'])
  if not (explore or from_start_states):
    settings['start_state_probability'] = 0.0
  env = hier_composer.load(config.task.name, random_state=seed, **settings)
  if AGENTS[config.agent.name].uses_options:
    env = OptionEnvironment(env, make_options(config.agent, env),
                            config.agent.steps_per_option, config.agent.option_discount,
                            config.agent.interrupt_every, explore=explore)
  return env


def make_agent(config, env, seed, also_acting_in=()):
  """The agent for `env`. An agent that uses options also makes the options
  of `also_acting_in` (e.g. the evaluation environment) act with its
  weights."""
  kind = AGENTS[config.agent.name]
  if not kind.uses_options:
    return kind.agent_class(env.observation_spec(), env.action_spec(), config.agent, seed,
                            observation_keys=observation_keys(config))
  agent = kind.agent_class(env.observation_spec(), env.action_spec(), config.agent, seed,
                           observation_keys=observation_keys(config), options=env.options,
                           low_level_action_spec=env.environment.action_spec())
  for other in also_acting_in:
    agent.attach(other.options)
  return agent


def warm_start(agent, config, env_description):
  """Transfer: `agent` (a fresh DDPG) starts from the networks of the
  checkpoint `config.agent.warm_start` names. It must have been built for
  the environment `env_description` describes (the observation entries the
  agent reads, the action): on a task that offers more entries, name the
  checkpoint's in `config.agent.observation_keys`, or read them all with
  `config.agent.warm_start_new_entries` (the new ones start at zero weight)."""
  what = f'config.agent.warm_start={config.agent.warm_start}'
  path = paths.resolve_path(config.agent.warm_start)
  payload = checkpoint.load(path, agent=config.agent.name)
  saved = payload['env']
  new_entries = (config.agent.get('warm_start_new_entries', False)
                 and saved['observation'] != env_description['observation'])
  try:
    if new_entries:
      check_new_entries(path, saved, env_description)
    else:
      checkpoint.check_env(path, saved, env_description)
  except checkpoint.CheckpointError as e:
    hint = ("; set config.agent.observation_keys to the checkpoint's entries, in its order, "
            'or config.agent.warm_start_new_entries=True to read the others from zero weights'
            if saved['observation'] != env_description['observation'] and not new_entries
            else '')
    raise checkpoint.CheckpointError(f'{what}: {e}{hint}') from None
  checkpoint.warm_start(agent, payload, what, new_entries=new_entries)


def check_new_entries(path, saved, expected):
  """For warm_start_new_entries: the checkpoint's observation entries are
  among those the agent reads, of the same shapes, and the action is the same."""
  checkpoint.check_env(path, dict(saved, observation=expected['observation']), expected)
  shapes = expected['observation']['shapes']
  for key, shape in saved['observation']['shapes'].items():
    if key not in shapes:
      raise checkpoint.CheckpointError(
          f'checkpoint {path}: reads observation entry {key!r}, which this agent does not '
          f'(it reads {list(shapes)})')
    if list(shapes[key]) != list(shape):
      raise checkpoint.CheckpointError(
          f'checkpoint {path}: observation entry {key!r} has shape {list(shape)} there, '
          f'{list(shapes[key])} here')
