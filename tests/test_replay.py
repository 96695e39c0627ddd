"""The replay buffer: ring order, sampling, saving."""

import numpy as np
import pytest
import torch

from hier_composer.agents.replay import ReplayBuffer


def test_ring_buffer_overwrites_the_oldest():
  buffer = ReplayBuffer(3, 2, (1,))
  for i in range(5):
    buffer.add(np.full(2, i), [i], i, 1.0, np.full(2, i + 1))
  assert buffer.size == 3
  assert sorted(buffer.reward.tolist()) == [2.0, 3.0, 4.0]


def test_sample_is_seeded_and_shaped():
  buffer = ReplayBuffer(10, 2, (1,))
  for i in range(10):
    buffer.add(np.full(2, i), [i], i, 1.0, np.full(2, i))
  a = buffer.sample(4, np.random.RandomState(0))
  b = buffer.sample(4, np.random.RandomState(0))
  for x, y in zip(a, b):
    np.testing.assert_array_equal(x.numpy(), y.numpy())
  assert a[0].shape == (4, 2) and a[1].shape == (4, 1) and a[2].shape == (4,)


def test_state_dict_round_trip_and_mismatch():
  buffer = ReplayBuffer(10, 2, (1,))
  for i in range(4):
    buffer.add(np.full(2, i), [i], i, 0.5, np.full(2, i))
  clone = ReplayBuffer(10, 2, (1,))
  clone.load_state_dict(buffer.state_dict())
  np.testing.assert_array_equal(clone.obs[:4], buffer.obs[:4])
  assert clone.size == 4 and clone.index == 4
  with pytest.raises(ValueError, match='capacity 10'):
    ReplayBuffer(20, 2, (1,)).load_state_dict(buffer.state_dict())


@pytest.mark.parametrize('action_shape,dtype', [((2,), np.float32), ((), np.int64)])
def test_sample_returns_what_was_added(action_shape, dtype):
  buffer = ReplayBuffer(8, 3, action_shape, action_dtype=dtype)
  for i in range(8):
    buffer.add(np.full(3, i), np.full(action_shape, i, dtype), 10 * i, i / 8,
               np.full(3, -i))
  obs, action, reward, discount, next_obs = buffer.sample(16, np.random.RandomState(1))
  i = obs[:, 0].long()
  assert action.dtype == (torch.int64 if dtype == np.int64 else torch.float32)
  assert action.shape == (16,) + action_shape
  np.testing.assert_array_equal(action.reshape(16, -1)[:, 0].numpy(), i.numpy())
  np.testing.assert_array_equal(reward.numpy(), 10 * i.numpy())
  np.testing.assert_allclose(discount.numpy(), i.numpy() / 8)
  np.testing.assert_array_equal(next_obs.numpy(), -obs.numpy())
  clone = ReplayBuffer(8, 3, action_shape, action_dtype=dtype)
  clone.load_state_dict(buffer.state_dict())
  np.testing.assert_array_equal(clone.rows, buffer.rows)
