"""The checkpoint format: atomic, weights-only, checked on load."""

import hashlib
import json
import os
import pickle

import pytest
import torch

from hier_composer.agents import checkpoint

ENV = {'observation': {'keys': ['a'], 'shapes': {'a': [3]}},
       'action': {'kind': 'discrete', 'num_values': 2}}


def _payload():
  return {'agent': 'dqn', 'config': '{}', 'env': ENV,
          'state': {'w': torch.ones(3)}, 'progress': {'step': 5}}


def test_round_trip_with_weights_only(tmp_path):
  path = tmp_path / 'c.pt'
  checkpoint.save(path, _payload())
  assert torch.load(path, weights_only=True)['format'] == checkpoint.FORMAT
  loaded = checkpoint.load(path, agent='dqn', env=ENV)
  torch.testing.assert_close(loaded['state']['w'], torch.ones(3))
  assert os.listdir(tmp_path) == ['c.pt']


def test_missing_truncated_and_mismatched_files_name_the_problem(tmp_path):
  path = tmp_path / 'c.pt'
  with pytest.raises(checkpoint.CheckpointError, match='no such file'):
    checkpoint.load(path)
  checkpoint.save(path, _payload())
  data = path.read_bytes()
  (tmp_path / 't.pt').write_bytes(data[: len(data) // 2])
  with pytest.raises(checkpoint.CheckpointError, match='t.pt: unreadable or truncated'):
    checkpoint.load(tmp_path / 't.pt')
  with pytest.raises(checkpoint.CheckpointError, match="holds agent 'dqn', expected 'ddpg'"):
    checkpoint.load(path, agent='ddpg')
  other = {'observation': {'keys': ['a'], 'shapes': {'a': [4]}}, 'action': ENV['action']}
  with pytest.raises(checkpoint.CheckpointError, match='observation spec differs: saved 3'):
    checkpoint.load(path, env=other)


def test_code_in_a_pickle_is_refused(tmp_path):
  class Evil:
    def __reduce__(self):
      return (os.system, (f'touch {tmp_path / "pwned"}',))
  torch.save({'format': checkpoint.FORMAT, 'x': Evil()}, tmp_path / 'evil.pt')
  with pytest.raises(checkpoint.CheckpointError) as raised:
    checkpoint.load(tmp_path / 'evil.pt')
  message = str(raised.value)
  assert 'evil.pt: holds objects other than tensors and plain data (posix.system)' in message
  assert 'refused for safety' in message
  assert 'weights_only' not in message and '\n' not in message
  assert not (tmp_path / 'pwned').exists()


def test_a_failed_write_keeps_the_previous_checkpoint(tmp_path):
  path = tmp_path / 'c.pt'
  checkpoint.save(path, _payload())
  with pytest.raises((AttributeError, pickle.PicklingError), match='lambda'):
    checkpoint.save(path, {'agent': 'dqn', 'bad': lambda: None})
  assert checkpoint.load(path)['progress']['step'] == 5
  assert os.listdir(tmp_path) == ['c.pt']


SHIPPED = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'checkpoints')


@pytest.mark.parametrize('card_path', sorted(
    os.path.join(folder, name) for folder, _, names in os.walk(SHIPPED)
    for name in names if name.endswith('.json')))
def test_every_shipped_checkpoint_is_the_one_its_card_describes(card_path):
  with open(card_path) as f:
    card = json.load(f)
  path = os.path.join(os.path.dirname(card_path), card['checkpoint'])
  with open(path, 'rb') as f:
    assert hashlib.sha256(f.read()).hexdigest() == card['sha256'], f'{path} is not its card\'s'
  payload = checkpoint.load(path, agent=card['agent'])
  assert payload['progress']['step'] == card['env_steps']
  assert 'replay' not in payload['state'], f'{path} ships its replay buffer'
