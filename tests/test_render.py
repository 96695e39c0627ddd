"""Headless rendering on a CPU-only machine."""

import os

import numpy as np
from PIL import Image
import pytest

import hier_composer
from hier_composer import render


@pytest.fixture(scope='module')
def env():
  if os.environ.get('MUJOCO_GL') == 'disable':
    pytest.fail('no OpenGL library for headless rendering (EGL or OSMesa): install Mesa\'s '
                'software EGL (libegl1 libegl-mesa0 libgl1-mesa-dri), as .ci/run does')
  env = hier_composer.load('obstacles', random_state=0)
  env.reset()
  return env


def test_course_frame_shows_the_cheetah_and_a_block(env):
  frame = render.course_frame(env, height=120, width=320)
  assert frame.shape == (120, 320, 3) and frame.dtype == np.uint8
  # The block's colour (brown: red well above blue) appears in the frame.
  r, b = frame[..., 0].astype(int), frame[..., 2].astype(int)
  assert np.sum((r - b) > 60) > 50
  assert frame.std() > 5


def test_save_frame_and_animation(env, tmp_path):
  frames = [render.course_frame(env, height=48, width=64) for _ in range(3)]
  render.save_frame(frames[0], tmp_path / 'frame.png')
  assert Image.open(tmp_path / 'frame.png').size == (64, 48)
  render.save_animation(frames, str(tmp_path / 'roll.gif'))
  assert Image.open(tmp_path / 'roll.gif').n_frames >= 1
  with pytest.raises(ValueError, match='expected a .gif'):
    render.save_animation(frames, str(tmp_path / 'roll.mp4'))
  assert sorted(os.listdir(tmp_path)) == ['frame.png', 'roll.gif']
