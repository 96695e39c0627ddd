"""hier-composer: HalfCheetah locomotion tasks built with dm_control Composer.

Importing this package picks a headless OpenGL backend before dm_control is
imported: without a display and without `MUJOCO_GL`, dm_control would try
GLFW and print an X11 warning. EGL (Mesa's software EGL works on CPU-only
machines) is taken where libEGL exists, else OSMesa, else rendering is off.
An explicit `MUJOCO_GL` is always respected.
"""

import ctypes.util
import os


def _choose_headless_backend():
  if os.environ.get('MUJOCO_GL') or os.environ.get('DISPLAY'):
    return
  for backend, library in (('egl', 'EGL'), ('osmesa', 'OSMesa')):
    if ctypes.util.find_library(library):
      os.environ['MUJOCO_GL'] = backend
      os.environ.setdefault('PYOPENGL_PLATFORM', backend)
      return
  os.environ['MUJOCO_GL'] = 'disable'


_choose_headless_backend()

from hier_composer.registry import ALL_TASKS
from hier_composer.registry import check_settings
from hier_composer.registry import LAYOUTS
from hier_composer.registry import TASK_DEFAULTS
from hier_composer.registry import TASK_RULES
from hier_composer.registry import load
from hier_composer.validation import ConfigError

__all__ = ['ALL_TASKS', 'ConfigError', 'LAYOUTS', 'TASK_DEFAULTS', 'TASK_RULES',
           'check_settings', 'load']
