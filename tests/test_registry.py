"""`hier_composer.load`: the registry and its errors."""

import pytest

import hier_composer


def test_every_task_loads_and_is_listed():
  assert set(hier_composer.ALL_TASKS) == {'run', 'jump_high', 'jump_far', 'obstacles'}
  for name in hier_composer.ALL_TASKS:
    hier_composer.load(name, random_state=0).reset()


@pytest.mark.parametrize('call,message', [
    (lambda: hier_composer.load('fly'), r"unknown task 'fly': expected one of \['run'"),
    (lambda: hier_composer.load('run', layout='train'), r"unknown argument\(s\) \['layout'\]"),
    (lambda: hier_composer.load('obstacles', layout='upside'), r"unknown layout 'upside'"),
    (lambda: hier_composer.load('obstacles', spacing=(9, 3)), r'spacing=\(9, 3\)'),
    (lambda: hier_composer.load('obstacles', num_blocks=2.5), r'num_blocks=2.5'),
    (lambda: hier_composer.load('obstacles', shift=-1.0, layout='shifted'), r'shift=-1.0'),
    (lambda: hier_composer.load('obstacles', near_block_distance=-1.0),
     r'near_block_distance=-1.0: expected a number >= 0'),
    (lambda: hier_composer.load('obstacles', stuck_window=0.0),
     r'stuck_window=0.0: expected a positive number'),
    (lambda: hier_composer.load('run', reward_weights={'speed': 1}), r"unknown reward weight\(s\) \['speed'\]"),
    (lambda: hier_composer.load('run', control_timestep=0.0), r'control_timestep=0.0'),
    (lambda: hier_composer.load('run', control_timestep=0.015), r'divisible|multiple|control_timestep'),
])
def test_bad_arguments_raise_clear_errors(call, message):
  with pytest.raises(ValueError, match=message):
    call()


def test_defaults_are_gym_timing():
  for settings in hier_composer.TASK_DEFAULTS.values():
    assert settings['control_timestep'] == 0.05
    assert settings['physics_timestep'] == 0.01
    assert settings['time_limit'] == 50.0
