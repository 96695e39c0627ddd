"""Headless frames and animations (offscreen OpenGL; no viewer, no display).

Importing `hier_composer` picks EGL or OSMesa when no display is present, so
these work on CPU-only machines (Mesa's software rasterizer).
"""

import os

from dm_control import mujoco as dm_mujoco
import numpy as np
from PIL import Image


GIF_COLORS = 128  # palette entries of each GIF frame (at most 256)


def course_frame(env, height=240, width=640, distance=7.0, elevation=-12.0,
                 lookahead=3.0):
  """One RGB frame from the side: the cheetah and the blocks ahead of it.

  A free camera looks at a point `lookahead` metres ahead of the torso, so
  the next obstacles are in view (the report's figure 1).
  """
  physics = env.physics
  torso = env.task.walker.torso_com(physics)
  camera = dm_mujoco.MovableCamera(physics, height=height, width=width)
  camera.set_pose(lookat=np.array([torso[0] + lookahead, 0.0, 0.4]),
                  distance=distance, azimuth=90.0, elevation=elevation)
  return camera.render()


def save_animation(frames, path, fps=20):
  """Writes frames (H x W x 3 uint8) as a GIF, atomically."""
  if not frames:
    raise ValueError(f'no frames to write to {path}')
  if not str(path).endswith('.gif'):
    raise ValueError(f'animation path {path!r}: expected a .gif file name')
  # An adaptive palette per frame without dithering: dithering's noise is
  # what makes a rendered GIF large.
  images = [Image.fromarray(np.asarray(f, dtype=np.uint8)).convert(
      'P', palette=Image.Palette.ADAPTIVE, colors=GIF_COLORS, dither=Image.Dither.NONE)
            for f in frames]
  os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
  tmp = f'{path}.tmp'
  images[0].save(tmp, format='GIF', save_all=True, append_images=images[1:],
                 duration=int(1000 / fps), loop=0)
  os.replace(tmp, path)


def save_frame(frame, path):
  """Writes one frame as a PNG, atomically."""
  tmp = f'{path}.tmp'
  Image.fromarray(np.asarray(frame, dtype=np.uint8)).save(tmp, format='PNG')
  os.replace(tmp, path)
