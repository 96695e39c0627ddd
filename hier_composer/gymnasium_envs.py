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
frames come from the walker's side camera, rendered offscreen;
`multi_camera` tiles every camera; there is no `human` mode (no viewer).
`env.spec.max_episode_steps` is the task's time limit in control steps.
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


class DmControlEnv(dm_control_compatibility.DmControlCompatibilityV0):
  """shimmy's adapter, headless: `rgb_array` and `depth_array` from the side
  camera (`render_kwargs` set its size), `multi_camera` tiles every camera
  of the model. No `human` mode: there is no viewer (render `rgb_array`
  frames and show or save them)."""

  metadata = {'render_modes': ['rgb_array', 'depth_array', 'multi_camera'], 'render_fps': 20}

  def __init__(self, env, render_mode=None, render_kwargs=None):
    if render_mode is not None and render_mode not in self.metadata['render_modes']:
      raise ValueError(f'render_mode={render_mode!r}: expected None or one of '
                       f"{self.metadata['render_modes']}")
    render_kwargs = dict(RENDER_KWARGS, **(render_kwargs or {}))
    if render_mode == 'multi_camera':
      render_kwargs.pop('camera_id')   # every camera, one tile each
    super().__init__(env, render_mode=render_mode, render_kwargs=render_kwargs)
    # Frames per second of the rendered episode: one frame per control step.
    self.metadata = dict(self.metadata, render_fps=1.0 / env.control_timestep())
    self._closed = False

  def close(self):
    """Frees the physics once; closing again does nothing (Gymnasium's rule)."""
    if not self._closed:
      self._closed = True
      super().close()


def make(task_name, render_mode=None, render_kwargs=None, **task_settings):
  """The Gymnasium environment of `task_name` (what each id makes): the
  flattened observation, and a `TimeLimit` at the task's own time limit, so
  that `env.spec.max_episode_steps` says where episodes truncate."""
  env = hier_composer.load(task_name, **task_settings)
  steps = int(round(env._time_limit / env.control_timestep()))  # pylint: disable=protected-access
  env = DmControlEnv(env, render_mode=render_mode, render_kwargs=render_kwargs)
  return wrappers.TimeLimit(wrappers.FlattenObservation(env), steps)


def register():
  """Registers every task's id (done on import; idempotent)."""
  for name in hier_composer.ALL_TASKS:
    if env_id(name) not in gymnasium.registry:
      gymnasium.register(id=env_id(name), entry_point=make, kwargs={'task_name': name})


ENV_IDS = tuple(env_id(name) for name in hier_composer.ALL_TASKS)
register()
