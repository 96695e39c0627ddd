"""`hier_composer.load`: the registry and its errors."""

import pytest

import hier_composer


def test_every_task_loads_and_is_listed():
  assert set(hier_composer.ALL_TASKS) == {'run', 'jump_high', 'jump_far', 'obstacles', 'rough',
                                          'hurdles', 'gaps', 'stairs', 'mixed'}
  for name in hier_composer.ALL_TASKS:
    hier_composer.load(name, random_state=0).reset()


@pytest.mark.parametrize('call,message', [
    (lambda: hier_composer.load('fly'), r"unknown task 'fly': expected one of \['run'"),
    (lambda: hier_composer.load('run', layout='train'), r"run.layout: unknown setting"),
    (lambda: hier_composer.load('obstacles', layout='upside'),
     r"obstacles.layout='upside': expected one of \['train', 'shifted', 'random'\]"),
    (lambda: hier_composer.load('obstacles', spacing=(9, 3)), r'spacing=\(9, 3\)'),
    (lambda: hier_composer.load('obstacles', spacing=-1.0), r'spacing=-1.0: expected a number in \[0'),
    (lambda: hier_composer.load('obstacles', block_height=(0.5, 2.0)),
     r'block_height=\(0.5, 2.0\): .*<= 1'),
    (lambda: hier_composer.load('obstacles', num_blocks=2.5), r'num_blocks=2.5: expected an integer'),
    (lambda: hier_composer.load('obstacles', shift=-1.0, layout='shifted'), r'shift=-1.0'),
    (lambda: hier_composer.load('obstacles', near_block_distance=-1.0),
     r'near_block_distance=-1.0: expected a finite number >= 0'),
    (lambda: hier_composer.load('obstacles', stuck_window=0.0),
     r'stuck_window=0.0: expected a finite number > 0'),
    (lambda: hier_composer.load('run', reward_weights={'speed': 1}),
     r"run.reward_weights.speed: unknown setting"),
    (lambda: hier_composer.load('run', reward_weights={'control': float('nan')}),
     r'run.reward_weights.control=nan: expected a finite number'),
    (lambda: hier_composer.load('run', reset_noise_scale=-0.1), r'reset_noise_scale=-0.1'),
    (lambda: hier_composer.load('run', time_limit='50'), r"time_limit='50': expected a finite number > 0"),
    (lambda: hier_composer.load('run', random_state='abc'),
     r"random_state='abc': expected None, an integer >= 0 or a numpy RandomState"),
    (lambda: hier_composer.load('run', control_timestep=0.0), r'control_timestep=0.0'),
    (lambda: hier_composer.load('run', control_timestep=0.015), r'run.control_timestep=0.015: expected a whole multiple of physics_timestep \(0.01\)'),
    (lambda: hier_composer.load('hurdles', reward='shaped'),
     r"hurdles.reward='shaped': expected one of \['dense', 'sparse'\]"),
    (lambda: hier_composer.load('gaps', gap_width=(0.0, 0.5)), r'gaps.gap_width=\(0.0, 0.5\)'),
    (lambda: hier_composer.load('stairs', steps_per_flight=0), r'stairs.steps_per_flight=0'),
    (lambda: hier_composer.load('stairs', tread=(0.5, 9.0)), r'stairs.tread=\(0.5, 9.0\): .*<= 4'),
])
def test_bad_arguments_raise_clear_errors(call, message):
  with pytest.raises(hier_composer.ConfigError, match=message) as raised:
    call()
  assert '\n' not in str(raised.value)


def test_every_setting_has_a_rule():
  for name, defaults in hier_composer.TASK_DEFAULTS.items():
    assert set(defaults) == set(hier_composer.TASK_RULES[name]), name
    hier_composer.check_settings(name, defaults)   # the defaults pass their own rules


def test_defaults_are_gym_timing():
  for settings in hier_composer.TASK_DEFAULTS.values():
    assert settings['control_timestep'] == 0.05
    assert settings['physics_timestep'] == 0.01
    assert settings['time_limit'] == 50.0
