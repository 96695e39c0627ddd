"""Importing the package on a machine without a display prints nothing."""

import ctypes.util
import os
import subprocess
import sys


def test_import_without_display_prints_no_gl_warnings():
  env = {k: v for k, v in os.environ.items()
         if k not in ('DISPLAY', 'MUJOCO_GL', 'PYOPENGL_PLATFORM')}
  result = subprocess.run(
      [sys.executable, '-c',
       'import hier_composer, os; from dm_control import composer; '
       'env = hier_composer.load("run"); env.reset(); '
       'print(os.environ["MUJOCO_GL"])'],
      env=env, capture_output=True, text=True, timeout=120, check=True)
  assert 'GLFW' not in result.stderr and 'DISPLAY' not in result.stderr, result.stderr
  # The first library present, in the package's order of preference.
  expected = next((backend for backend, library in (('egl', 'EGL'), ('osmesa', 'OSMesa'))
                   if ctypes.util.find_library(library)), 'disable')
  assert result.stdout.strip() == expected


def test_explicit_backend_is_respected():
  env = dict(os.environ, MUJOCO_GL='disable')
  env.pop('DISPLAY', None)
  result = subprocess.run(
      [sys.executable, '-c', 'import hier_composer, os; print(os.environ["MUJOCO_GL"])'],
      env=env, capture_output=True, text=True, timeout=120, check=True)
  assert result.stdout.strip() == 'disable'
