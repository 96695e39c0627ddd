"""Gymnasium ids for every task (the optional `gym` extra:
`pip install -e '.[gym]'`), so that any Gymnasium agent (stable-baselines3,
CleanRL, ...) trains on them with no code of ours:

    import gymnasium
    import hier_composer.gymnasium_envs  # registers the ids
    env = gymnasium.make('hier_composer/Hurdles-v0', render_mode='rgb_array')
    env = gymnasium.make('hier_composer/Gaps-v0', reward='sparse')  # any setting

Each id is shimmy's maintained dm_control adapter over
`hier_composer.load(task)`, with the observation dict flattened into one
Box by Gymnasium's `FlattenObservation` (its keys in sorted order).
Keyword arguments of `gymnasium.make` are the task's settings
(`hier_composer.TASK_DEFAULTS`), checked by `load`. Episodes end where the
dm_env episode ends: 1000 control steps are a truncation (discount 1), a
fall or a pit with termination on is a termination. `reset(seed=...)`
reseeds the task's random state (layouts, start jitter). `rgb_array`
frames come from the walker's side camera, rendered offscreen.
"""

import gymnasium
from gymnasium import wrappers
from shimmy import dm_control_compatibility

import hier_composer

NAMESPACE = 'hier_composer'
RENDER_KWARGS = dict(camera_id='walker/side', height=240, width=320)


def env_id(task_name):
  """'jump_high' -> 'hier_composer/JumpHigh-v0'."""
  return f'{NAMESPACE}/{"".join(p.title() for p in task_name.split("_"))}-v0'


def make(task_name, render_mode=None, render_kwargs=None, **task_settings):
  """The Gymnasium environment of `task_name` (what each id makes)."""
  env = hier_composer.load(task_name, **task_settings)
  env = dm_control_compatibility.DmControlCompatibilityV0(
      env, render_mode=render_mode, render_kwargs=dict(RENDER_KWARGS, **(render_kwargs or {})))
  return wrappers.FlattenObservation(env)


def register():
  """Registers every task's id (done on import; idempotent)."""
  for name in hier_composer.ALL_TASKS:
    if env_id(name) not in gymnasium.registry:
      gymnasium.register(id=env_id(name), entry_point=make, kwargs={'task_name': name})


ENV_IDS = tuple(env_id(name) for name in hier_composer.ALL_TASKS)
register()
