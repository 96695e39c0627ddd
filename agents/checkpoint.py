"""The one checkpoint format: a torch file of plain data, saved atomically.

A checkpoint is a dict:

    format     FORMAT (a version string)
    agent      the agent's name ('ddpg', 'dqn', 'a2c', 'dqn_meta')
    config     the experiment config, as JSON text
    env        `specs.describe_environment(...)`: observation keys and
               shapes, action spec
    state      the agent's `state_dict()` (networks, optimizers, noise, RNG,
               and the replay buffer unless saved policy-only)
    progress   training counters, RNG states of the loop, learning curve

This module is the one place that reads and writes it: `save`/`load` (the
file), `run_payload`/`restore_run` (a training run's state), `warm_start`
(a checkpoint's networks into a fresh learner: transfer, fine-tuned
options), `saved_config` (what a checkpoint was trained with; evaluation
and the option layer rebuild its policy from it).

Only tensors, numbers, strings, lists and dicts, so `torch.load(...,
weights_only=True)` reads it and a checkpoint cannot run code. Writes go to
a temporary file in the same folder, fsync'ed and renamed over the target,
so a killed process leaves the previous checkpoint intact.
"""

from __future__ import annotations

from collections.abc import Mapping
import io
import json
import os
import pickle
import re
from typing import Any
import zipfile

import numpy as np
import torch

FORMAT = 'hier-composer/1'


class CheckpointError(ValueError):
  """A checkpoint that is missing, unreadable or does not match."""


def write_atomically(path: str | os.PathLike, data: bytes) -> None:
  """Replaces `path` with the bytes `data`: a temporary file in the same
  folder, fsync'ed, renamed over it. The project's one atomic write."""
  path = os.fspath(path)
  os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
  tmp = f'{path}.tmp.{os.getpid()}'
  try:
    with open(tmp, 'wb') as f:
      f.write(data)
      f.flush()
      os.fsync(f.fileno())
    os.replace(tmp, path)
  finally:
    if os.path.exists(tmp):
      os.remove(tmp)


def save(path: str | os.PathLike, payload: Mapping[str, Any]) -> None:
  buffer = io.BytesIO()
  torch.save(dict(payload, format=FORMAT), buffer)
  write_atomically(path, buffer.getvalue())


def load(path: str | os.PathLike, agent: str | None = None,
         env: Mapping[str, Any] | None = None) -> dict[str, Any]:
  """Reads a checkpoint; `agent` and `env` (descriptions) are checked if given."""
  path = os.fspath(path)
  if not os.path.isfile(path):
    raise CheckpointError(f'checkpoint {path}: no such file')
  try:
    payload = torch.load(path, map_location='cpu', weights_only=True)
  except pickle.UnpicklingError as e:
    if 'weights only load failed' in str(e).lower():
      refused = re.search(r'unsupported (GLOBAL|global) ([\w.]+)', str(e))
      what = f' ({refused.group(2)})' if refused else ''
      raise CheckpointError(
          f'checkpoint {path}: holds objects other than tensors and plain data{what}; '
          'refused for safety, nothing in it was run (a hier-composer checkpoint holds '
          'only tensors, numbers, strings, lists and dicts)') from None
    raise CheckpointError(f'checkpoint {path}: unreadable or truncated ({e})') from None
  except (RuntimeError, EOFError, zipfile.BadZipFile) as e:
    reason = str(e).split('.')[0]
    raise CheckpointError(f'checkpoint {path}: unreadable or truncated ({reason})') from None
  if not isinstance(payload, dict) or payload.get('format') != FORMAT:
    raise CheckpointError(f'checkpoint {path}: not a {FORMAT} checkpoint')
  if agent is not None and payload['agent'] != agent:
    raise CheckpointError(f"checkpoint {path}: holds agent {payload['agent']!r}, "
                          f'expected {agent!r}')
  if env is not None:
    check_env(path, payload['env'], env)
  return payload


def run_payload(agent_name: str, config_json: str, env: Mapping[str, Any],
                state: Mapping[str, Any], progress: Mapping[str, Any]) -> dict[str, Any]:
  """A training run's checkpoint: its agent's name, config (JSON text),
  environment description, agent state and progress counters."""
  return {'agent': agent_name, 'config': config_json, 'env': dict(env), 'state': dict(state),
          'progress': dict(progress)}


def restore_run(path: str | os.PathLike, agent: Any, agent_name: str,
                env: Mapping[str, Any]) -> dict[str, Any]:
  """Loads a run's checkpoint into `agent` (checked against its name and
  environment description); returns the run's progress counters."""
  payload = load(path, agent=agent_name, env=env)
  agent.load_state_dict(payload['state'])
  progress = payload['progress']
  progress.setdefault('meta_steps', 0)  # written before the counter existed
  return progress


def saved_config(payload: Mapping[str, Any]) -> dict[str, Any]:
  """The experiment config a checkpoint was trained with, as a dict."""
  return json.loads(payload['config'])


def warm_start(learner: Any, payload: Mapping[str, Any], what: str,
               noise_from_checkpoint: bool = False, new_entries: bool = False) -> None:
  """A checkpoint's networks (actor, critics, targets) into a fresh DDPG
  `learner`, whose parameter noise then explores around the loaded actor:
  at its own initial scale, or (`noise_from_checkpoint`, where the
  checkpoint saved one) at the checkpoint's adapted scale. `new_entries`:
  the learner reads observation entries the checkpoint did not, which start
  with zero weights (DDPG.load_networks). `what` names the source in errors."""
  learner.load_networks(payload['state'], what,
                        payload['env']['observation'] if new_entries else None)
  if learner.param_noise is None:
    return
  if noise_from_checkpoint:
    if not payload['state'].get('param_noise'):
      return
    learner.param_noise.load_state_dict(payload['state']['param_noise'])
  learner.param_noise.perturb(learner.actor, learner.generator)


def check_env(path: str | os.PathLike, saved: Mapping[str, Any],
              expected: Mapping[str, Any]) -> None:
  """Names the first difference between two environment descriptions."""
  for part in ('observation', 'action'):
    if saved[part] != expected[part]:
      raise CheckpointError(
          f'checkpoint {path}: {part} spec differs: saved {_short(saved[part])}, '
          f'expected {_short(expected[part])}')


def _short(description):
  if 'shapes' in description:
    sizes = {k: v for k, v in description['shapes'].items()}
    return f'{sum(int(np.prod(s)) for s in sizes.values())} numbers from {sizes}'
  return json.dumps(description)


def numpy_rng_state(rng):
  kind, keys, pos, has_gauss, cached = rng.get_state()
  return {'kind': kind, 'keys': torch.from_numpy(keys.astype(np.int64)),
          'pos': int(pos), 'has_gauss': int(has_gauss), 'cached': float(cached)}


def set_numpy_rng_state(rng, state):
  rng.set_state((state['kind'], state['keys'].numpy().astype(np.uint32),
                 state['pos'], state['has_gauss'], state['cached']))
