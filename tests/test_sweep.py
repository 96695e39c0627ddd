"""Sweeps on a local Ray: complete, survive a killed driver, report failures."""

import json
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import time

import pytest

from hier_composer import paths
from hier_composer.launch import run_folder
from hier_composer.launch import sweep
from hier_composer.launch.configs import experiment as experiment_config
from hier_composer.launch.configs.experiment import ConfigError
from hier_composer.launch.sweeps import ADAPTATION_ARMS
from hier_composer.launch.sweeps import COURSE_BASELINE

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SMOKE = os.path.join(ROOT, 'launch', 'sweeps', 'smoke.py')


def _sweep(sweep_file, sweep_dir):
  return subprocess.Popen(
      [sys.executable, os.path.join(ROOT, 'launch', 'sweep.py'), f'--sweep={sweep_file}',
       f'--dir={sweep_dir}', '--num_cpus=2'],
      stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)


SHIPPED_SWEEPS = sorted(f for f in os.listdir(os.path.join(ROOT, 'launch', 'sweeps'))
                        if f.endswith('.py') and f != '__init__.py')


@pytest.mark.parametrize('name', SHIPPED_SWEEPS)
def test_every_shipped_sweep_expands_into_valid_configs(name):
  path = os.path.join(ROOT, 'launch', 'sweeps', name)
  spec = sweep.load_sweep(path)
  runs = sweep.expand(spec)
  assert runs and len({run_name for run_name, _ in runs}) == len(runs)
  missing = [p for p, _ in spec.requires if not os.path.isfile(paths.resolve_path(p))]
  if missing:   # made by another sweep, not yet: said in one line, before any run
    with pytest.raises(ConfigError, match='needs files not made yet') as raised:
      sweep.check_requirements(spec, path)
    assert all(p in str(raised.value) for p in missing)
    return
  for _, assignment in runs:
    experiment_config.validate(sweep.build_config(spec, assignment))


def test_requirements_count_only_for_the_runs_that_name_them(tmp_path):
  spec = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', 'mixed.py'))
  missing = str(tmp_path / 'not_made.pt')
  spec.requires = ((missing, 'launch/sweeps/terrain_specialists.py'),)
  spec.arms['specialists_finetune'].overrides.agent.option_paths = (missing,)
  runs = sweep.expand(spec)
  flat = sweep.select(runs, '^arm=td3_scratch-')
  assert len(flat) == 5
  sweep.check_requirements(spec, 'mixed.py', flat)  # needs no skill: may start
  for selection in (sweep.select(runs, 'arm=specialists_finetune-seed=0'), runs, None):
    with pytest.raises(ConfigError, match=re.escape(f'needs files not made yet: {missing} '
                                                    '(made by launch/sweeps/terrain_')):
      sweep.check_requirements(spec, 'mixed.py', selection)


def test_grid_expansion_and_configs():
  spec = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', 'table1.py'))
  runs = sweep.expand(spec)
  assert len(runs) == 2 * 2 * 5
  assert runs[0][0] == 'agent=dqn_meta-seed=0-layout=train'
  config = sweep.build_config(spec, runs[-1][1])
  assert (config.agent.name, config.task.layout, config.seed) == ('ddpg', 'random', 4)


def test_variant_sweeps_train_on_their_layout():
  fixed = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', 'interrupt.py'))
  rand = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', 'interrupt_random.py'))
  for spec, layout in ((fixed, 'train'), (rand, 'random')):
    name, assignment = sweep.expand(spec)[0]
    config = sweep.build_config(spec, assignment)
    assert (name, config.task.layout, config.agent.interrupt_every) == ('seed=0', layout, 5)


def test_library_sweeps_cover_both_training_layouts_and_other_layout_seeds():
  spec = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', 'rough_library_finetune.py'))
  configs = [sweep.build_config(spec, a) for _, a in sweep.expand(spec)]
  assert sorted({(c.task.layout, c.seed) for c in configs}) == [
      (layout, seed) for layout in ('random', 'train') for seed in range(5)]
  assert all(c.agent.finetune.enabled and c.total_steps == 200_000 for c in configs)
  assert sweep.evaluation_overrides('train@1') == {'layout': 'train', 'train_layout_seed': 1}
  assert sweep.evaluation_overrides('shifted') == {'layout': 'shifted'}


def _evaluated_settings(spec, sweep_dir, monkeypatch):
  """Runs the sweep's first run with training stubbed out; its name and the
  task settings of each final evaluation, in order."""
  name, assignment = sweep.expand(spec)[0]
  calls = []
  monkeypatch.setattr(sweep.loop, 'run_experiment', lambda *args, **kwargs: None)
  monkeypatch.setattr(sweep.rollouts, 'evaluate_checkpoint',
                      lambda path, episodes, seed, task_overrides: calls.append(task_overrides)
                      or {'returns': [0.0]})
  sweep.run_one(spec, name, assignment, str(sweep_dir))
  return name, calls


def test_evaluations_get_the_layout_and_the_sweeps_evaluation_overrides(tmp_path, monkeypatch):
  spec = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', 'rough_library_flip_aware.py'))
  name, calls = _evaluated_settings(spec, tmp_path, monkeypatch)
  assert calls == [dict(fall_ends_episode=False, fall_penalty=0.0, **layout) for layout in (
      {'layout': 'train'}, {'layout': 'shifted'}, {'layout': 'train', 'train_layout_seed': 1},
      {'layout': 'train', 'train_layout_seed': 2})]
  assert sorted(os.listdir(tmp_path / name)) == [
      'eval_shifted.json', 'eval_train.json', 'eval_train@1.json',
      'eval_train@2.json', 'run.json']
  assert run_folder.lock_holder(tmp_path / name) is None  # released when they end
  with open(tmp_path / name / 'run.json') as f:  # what aggregate needs to call it finished
    assert json.load(f)['evaluate_on'] == ['train', 'shifted', 'train@1', 'train@2']


def test_variant_evaluations_get_their_settings_and_their_own_files(tmp_path, monkeypatch):
  path = tmp_path / 'variants.py'
  path.write_text(open(SMOKE).read().replace("task='run'", "task='mixed'").replace(
      'evaluate_on=()', "evaluate_on=('train',), evaluate_overrides={'pit_penalty': 1.0}, "
      "evaluate_variants={'wide': {'layout': 'random', 'spacing': (6.0, 12.0)}, "
      "'no_pits': {'layout': 'random', 'segment_kinds': ('block', 'hurdle')}}"))
  spec = sweep.load_sweep(str(path))
  assert list(sweep.evaluations(spec)) == ['train', 'no_pits', 'wide']  # variants sorted
  name, calls = _evaluated_settings(spec, tmp_path / 'runs', monkeypatch)
  assert calls == [{'pit_penalty': 1.0, 'layout': 'train'},
                   {'pit_penalty': 1.0, 'layout': 'random', 'segment_kinds': ('block', 'hurdle')},
                   {'pit_penalty': 1.0, 'layout': 'random', 'spacing': (6.0, 12.0)}]
  run_dir = tmp_path / 'runs' / name
  assert {'eval_train.json', 'eval_wide.json', 'eval_no_pits.json'} <= set(os.listdir(run_dir))
  (run_dir / 'result.json').write_text('{}')
  assert sweep.is_finished(str(run_dir), spec)
  (run_dir / 'eval_wide.json').unlink()
  assert not sweep.is_finished(str(run_dir), spec)
  # Settings the task does not take, or a name that is a layout, fail at load.
  for variants, match in (("{'wide': {'spacing': 'far'}}", "evaluation 'wide': task.spacing"),
                          ("{'shifted': {'spacing': (1.0, 2.0)}}", "evaluate_variants name 'shifted'"),
                          ("{'a/b': {}}", "evaluate_variants name 'a/b'")):
    path.write_text(open(SMOKE).read().replace("task='run'", "task='mixed'").replace(
        'evaluate_on=()', f'evaluate_variants={variants}'))
    with pytest.raises(ConfigError, match=re.escape(match)):
      sweep.load_sweep(str(path))


def test_the_default_librarys_flip_aware_sweep_fine_tunes_with_falls_ending_training_only():
  spec = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps',
                                       'rough_library_long_run_flip_aware.py'))
  configs = [sweep.build_config(spec, a) for _, a in sweep.expand(spec)]
  assert [c.seed for c in configs] == [0, 1, 2, 3, 4]
  assert all(c.agent.finetune.enabled and c.task.fall_ends_episode and c.task.fall_penalty > 0
             and c.task.layout == 'train' and 'run_rough_600k' in c.agent.option_paths[0]
             for c in configs)
  assert dict(spec.evaluate_overrides) == {'fall_ends_episode': False, 'fall_penalty': 0.0}


def test_the_flip_cost_sweep_fine_tunes_with_the_cost_in_training_only():
  spec = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps',
                                       'rough_library_long_run_flip_cost.py'))
  configs = [sweep.build_config(spec, a) for _, a in sweep.expand(spec)]
  assert [c.seed for c in configs] == [0, 1, 2, 3, 4]
  assert all(c.agent.finetune.enabled and c.task.flip_penalty == 100.0
             and not c.task.fall_ends_episode and c.task.layout == 'train'
             and 'run_rough_600k' in c.agent.option_paths[0] for c in configs)
  assert dict(spec.evaluate_overrides) == {'flip_penalty': 0.0}


@pytest.mark.parametrize('entry', ['sideways', 'train@x', 'train@'])
def test_a_bad_evaluation_layout_is_named(entry):
  with pytest.raises(ValueError, match=f"evaluate_on entry '{entry}'"):
    sweep.evaluation_overrides(entry)


def test_a_bad_override_is_named(tmp_path):
  path = tmp_path / 'bad.py'
  path.write_text('import ml_collections\n'
                  'def get_sweep():\n'
                  '  return ml_collections.ConfigDict(dict(agent="ddpg", task="run",\n'
                  '      grid={"seed": [0]}, overrides={"agent": {"lrr": 1.0}}))\n')
  spec = sweep.load_sweep(str(path))
  with pytest.raises(ValueError, match='sweep override agent.lrr'):
    sweep.build_config(spec, sweep.expand(spec)[0][1])


def test_rerun_command_runs_that_run_alone():
  command = sweep.rerun_command('launch/sweeps/x y.py', 'runs/x', 'lr=0.001-seed=0')
  assert command == ("python launch/sweep.py --sweep='launch/sweeps/x y.py' --dir=runs/x "
                     "--only='^lr=0\\.001\\-seed=0$'")
  pattern = shlex.split(command)[-1][len('--only='):]
  assert re.search(pattern, 'lr=0.001-seed=0') and not re.search(pattern, 'lr=0x001-seed=0')


@pytest.mark.parametrize('terrain', ['hurdles', 'gaps', 'stairs', 'rough'])
def test_adaptation_sweeps_give_each_arm_its_agent_and_overrides(terrain, monkeypatch):
  spec = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', f'adapt_{terrain}.py'))
  transfer = sweep.expand(spec)[ADAPTATION_ARMS.index('td3_transfer') * 5][1]
  if not os.path.exists(paths.resolve_path(COURSE_BASELINE)):  # not exported yet
    with pytest.raises(ValueError, match=f'config.agent.warm_start={COURSE_BASELINE}: no such'):
      sweep.build_config(spec, transfer)
    monkeypatch.setattr(paths, 'resolve_path', lambda path: os.path.join(
        ROOT, 'checkpoints', 'rough', 'run_rough.pt') if path == COURSE_BASELINE else path)
  configs = {name: sweep.build_config(spec, a) for name, a in sweep.expand(spec)}
  # Hurdles: plain DDPG's runs (made before TD3's arms), and the frozen
  # meta-controller trained on random layouts.
  extra = 10 if terrain == 'hurdles' else 0
  random_arm = {n: c for n, c in configs.items() if n.startswith('arm=meta_rough_random-')}
  assert len(configs) == 30 + extra and len(random_arm) == extra // 2 and all(
      c.task.name == terrain and c.task.layout == ('random' if n in random_arm else 'train')
      and c.total_steps == 200_000 for n, c in configs.items())
  for c in random_arm.values():
    assert c.agent.name == 'dqn_meta' and not c.agent.finetune.enabled
    assert c.agent.option_paths == configs['arm=meta_rough-seed=0'].agent.option_paths
  finetune = configs['arm=meta_rough_finetune-seed=3']
  assert finetune.agent.name == 'dqn_meta' and finetune.agent.finetune.enabled
  assert finetune.agent.finetune.compile_update and finetune.seed == 3
  assert not configs['arm=meta_report-seed=0'].agent.finetune.enabled
  assert 'report' in configs['arm=meta_report-seed=0'].agent.option_paths[0]
  scratch, transfer = configs['arm=td3-seed=0'].agent, configs['arm=td3_transfer-seed=0'].agent
  assert scratch.warm_start == '' and scratch.observation_keys is None
  assert transfer.warm_start and 'obstacle_distance' in transfer.observation_keys
  assert 'terrain_ahead' not in transfer.observation_keys
  for agent in (scratch, transfer):
    assert agent.twin_critics and agent.target_noise == 0.2 and agent.policy_delay == 2
    assert agent.compile_update
  if extra:  # as its archived runs were made
    assert not (configs['arm=ddpg-seed=0'].agent.twin_critics
                or configs['arm=ddpg-seed=0'].agent.compile_update)


def test_a_grid_arm_the_sweep_lacks_is_named(tmp_path):
  path = tmp_path / 'bad.py'
  path.write_text('import ml_collections\n'
                  'def get_sweep():\n'
                  '  return ml_collections.ConfigDict(dict(agent="ddpg", task="run",\n'
                  '      grid={"arm": ["a", "b"]}, arms={"a": {"agent": "ddpg"}}))\n')
  with pytest.raises(ValueError, match="the grid names arm 'b': the sweep's arms are"):
    sweep.load_sweep(str(path))
  path.write_text(path.read_text().replace('"b"', '"a"], "agent": ["ddpg"'))
  with pytest.raises(ValueError, match="the grid names both 'arm' and 'agent'"):
    sweep.load_sweep(str(path))
  path.write_text(path.read_text().replace('{"agent": "ddpg"}', '"ddpg"'))
  with pytest.raises(ValueError, match="arm 'a': expected"):
    sweep.load_sweep(str(path))


def test_tiny_sweep_completes_survives_a_kill_and_skips_finished_runs(tmp_path):
  pytest.importorskip('ray')
  sweep_dir = tmp_path / 'smoke'
  process = _sweep(SMOKE, sweep_dir)
  deadline = time.time() + 240
  results = []
  while time.time() < deadline and process.poll() is None:
    results = list(sweep_dir.glob('*/result.json'))
    if results:
      break
    time.sleep(0.1)
  os.killpg(process.pid, signal.SIGKILL)  # the driver and its local Ray
  process.wait()
  finished_first = {p.parent.name: p.stat().st_mtime for p in sweep_dir.glob('*/result.json')}

  process = _sweep(SMOKE, sweep_dir)
  _, err = process.communicate(timeout=300)
  assert process.returncode == 0, err
  names = sorted(p.name for p in sweep_dir.iterdir())
  assert names == ['seed=0', 'seed=1']
  for name, mtime in finished_first.items():  # not redone
    assert (sweep_dir / name / 'result.json').stat().st_mtime == mtime
  for name in names:
    assert json.loads((sweep_dir / name / 'result.json').read_text())['steps'] == 300
    # Each run names the command that reruns it alone.
    assert sweep.rerun_command(SMOKE, str(sweep_dir), name) in (
        sweep_dir / name / 'command.txt').read_text()

  process = _sweep(SMOKE, sweep_dir)
  _, err = process.communicate(timeout=120)
  assert process.returncode == 0 and '2 finished, 0 to run' in err


def test_a_failing_run_is_reported_and_the_others_finish(tmp_path):
  pytest.importorskip('ray')
  path = tmp_path / 'failing.py'
  # A valid config whose run fails once built: the task offers no such
  # observation entry.
  path.write_text(open(SMOKE).read().replace(
      "grid={'seed': [0, 1]}",
      "grid={'seed': [0], 'agent': {'observation_keys': [None, ('walker/nope',)]}}"))
  sweep_dir = tmp_path / 'failing'
  process = _sweep(path, sweep_dir)
  _, err = process.communicate(timeout=300)
  assert process.returncode != 0
  assert "1 run(s) failed: ['observation_keys=walker_nope-seed=0']" in err, err
  assert (sweep_dir / 'observation_keys=None-seed=0' / 'result.json').exists()


def test_a_sweep_with_a_bad_config_fails_before_any_run_starts(tmp_path):
  path = tmp_path / 'bad.py'
  path.write_text(open(SMOKE).read().replace(
      "grid={'seed': [0, 1]}", "grid={'seed': [0], 'agent': {'exploration': ['param', 'boltzmann']}}"))
  process = _sweep(path, tmp_path / 'bad')
  _, err = process.communicate(timeout=120)
  assert process.returncode != 0
  assert err.strip().splitlines()[-1] == (
      "error: config.agent.exploration='boltzmann': expected one of ['param', 'gaussian', 'ou']")
  assert not (tmp_path / 'bad').exists()


@pytest.mark.parametrize('name', ['table1', 'finetune', 'finetune_long', 'interrupt',
                                  'interrupt_random'])
def test_the_shipped_sweeps_keep_the_budgets_of_their_archived_runs(name):
  # The archived runs' budgets (tests/data/archived_budgets.json, read from
  # their config.json files), in env steps.
  with open(os.path.join(ROOT, 'tests', 'data', 'archived_budgets.json')) as f:
    archived_runs = json.load(f)['runs'][name]
  spec = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', f'{name}.py'))
  runs = sweep.expand(spec)
  assert sorted(run_name for run_name, _ in runs) == sorted(archived_runs)
  for run_name, assignment in runs:
    config = sweep.build_config(spec, assignment)
    archived = archived_runs[run_name]
    for key in ('total_steps', 'eval_every', 'checkpoint_every'):
      assert config[key] == archived[key], (run_name, key)
    # The same options: the report's library, named by its old paths then.
    if 'option_paths' in archived:
      assert [paths.resolve_path(p) for p in config.agent.option_paths] == [
          paths.resolve_path(p) for p in archived['option_paths']], run_name


def test_status_reads_each_runs_progress_from_its_folder(tmp_path):
  path = tmp_path / 'status.py'
  path.write_text(open(SMOKE).read().replace(
      "grid={'seed': [0, 1]}", "grid={'seed': [0, 1, 2, 3, 4, 5]}").replace(
          'evaluate_on=()', "evaluate_on=('train', 'shifted')").replace("task='run'",
                                                                       "task='obstacles'"))
  sweep_dir = tmp_path / 'runs'
  episodes = 'step,episode,return\n100,1,-5.0\n200,2,-4.0\n'
  evaluations = 'step,episodes,return_mean\n150,1,-3.5\n'
  dead = subprocess.run([sys.executable, '-c', 'import os; print(os.getpid())'],
                        capture_output=True, text=True, check=True).stdout.strip()
  for name, files in {
      'seed=0': {'episodes.csv': episodes, 'eval.csv': evaluations, 'result.json': '{}',
                 'eval_train.json': '{}', 'eval_shifted.json': '{}'},
      'seed=1': {'episodes.csv': episodes, 'eval.csv': evaluations, 'result.json': '{}',
                 'eval_train.json': '{}'},
      'seed=2': {'episodes.csv': episodes, 'eval.csv': evaluations},
      # Killed outright: its holder text stays, naming a process that is gone.
      'seed=4': {'episodes.csv': episodes, run_folder.LOCK: f'process {dead} on {socket.gethostname()}\n'},
      # Held on another machine, which this one cannot see: taken as held.
      'seed=5': {'episodes.csv': episodes, run_folder.LOCK: 'process 1 on another-host\n'},
  }.items():
    (sweep_dir / name).mkdir(parents=True)
    for file_name, text in files.items():
      (sweep_dir / name / file_name).write_text(text)
  with run_folder.Lock(sweep_dir / 'seed=2'):  # a live process trains in seed=2
    statuses = sweep.sweep_status(str(path), str(sweep_dir))
  assert {n: s['state'] for n, s in statuses.items()} == {
      'seed=0': 'finished', 'seed=1': 'stopped', 'seed=2': 'training',
      'seed=3': 'not started', 'seed=4': 'stopped', 'seed=5': 'training'}
  assert sweep.sweep_status(str(path), str(sweep_dir), only='=2$')['seed=2']['state'] == 'stopped'
  with run_folder.Lock(sweep_dir / 'seed=1'):
    assert sweep.sweep_status(str(path), str(sweep_dir), only='=1$')['seed=1']['state'] == 'evaluating'
  assert statuses['seed=1']['evaluated'] == (1, 2) and statuses['seed=0']['evaluated'] == (2, 2)
  assert statuses['seed=2']['steps'] == 200 and statuses['seed=2']['total_steps'] == 300
  assert statuses['seed=2']['last_eval'] == (150, -3.5)
  assert statuses['seed=3']['steps'] == 0 and statuses['seed=3']['last_eval'] is None
  assert not (sweep_dir / 'seed=3').exists()  # reading made nothing
  lines = sweep.format_status(statuses).splitlines()
  assert lines[-1] == '6 runs: 1 finished, 0 evaluating, 2 training, 2 stopped, 1 not started'
  assert 'stopped (1 of 2 done)' in lines[1]
  assert 'last evaluation -3.5 at 150' in lines[2]
  assert list(sweep.sweep_status(str(path), str(sweep_dir), only='=1$')) == ['seed=1']
