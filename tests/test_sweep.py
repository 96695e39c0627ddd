"""Sweeps on a local Ray: complete, survive a killed driver, report failures."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from launch import aggregate
from launch import sweep

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SMOKE = os.path.join(ROOT, 'launch', 'sweeps', 'smoke.py')


def _sweep(sweep_file, sweep_dir):
  return subprocess.Popen(
      [sys.executable, os.path.join(ROOT, 'launch', 'sweep.py'), f'--sweep={sweep_file}',
       f'--dir={sweep_dir}', '--num_cpus=2'],
      stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)


def test_grid_expansion_and_configs():
  spec = sweep.load_sweep(os.path.join(ROOT, 'launch', 'sweeps', 'table1.py'))
  runs = sweep.expand(spec)
  assert len(runs) == 2 * 2 * 5
  assert runs[0][0] == 'agent=dqn_meta-seed=0-layout=train'
  config = sweep.build_config(spec, runs[-1][1])
  assert (config.agent.name, config.task.layout, config.seed) == ('ddpg', 'random', 4)


def test_a_bad_override_is_named(tmp_path):
  path = tmp_path / 'bad.py'
  path.write_text('import ml_collections\n'
                  'def get_sweep():\n'
                  '  return ml_collections.ConfigDict(dict(agent="ddpg", task="run",\n'
                  '      grid={"seed": [0]}, overrides={"agent": {"lrr": 1.0}}))\n')
  spec = sweep.load_sweep(str(path))
  with pytest.raises(ValueError, match='sweep override agent.lrr'):
    sweep.build_config(spec, sweep.expand(spec)[0][1])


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

  process = _sweep(SMOKE, sweep_dir)
  _, err = process.communicate(timeout=120)
  assert process.returncode == 0 and '2 finished, 0 to run' in err


def test_a_failing_run_is_reported_and_the_others_finish(tmp_path):
  pytest.importorskip('ray')
  path = tmp_path / 'failing.py'
  path.write_text(open(SMOKE).read().replace(
      "grid={'seed': [0, 1]}", "grid={'seed': [0], 'agent': {'exploration': ['param', 'boltzmann']}}"))
  sweep_dir = tmp_path / 'failing'
  process = _sweep(path, sweep_dir)
  _, err = process.communicate(timeout=300)
  assert process.returncode != 0
  assert "1 run(s) failed: ['exploration=boltzmann-seed=0']" in err
  assert (sweep_dir / 'exploration=param-seed=0' / 'result.json').exists()


def _fake_run(sweep_dir, name, agent, layout, returns_by_layout, agent_config=None):
  run_dir = sweep_dir / name
  run_dir.mkdir(parents=True)
  (run_dir / 'run.json').write_text(json.dumps({'agent': agent, 'layout': layout}))
  if agent_config is not None:
    (run_dir / 'config.json').write_text(json.dumps({'agent': agent_config}))
  for eval_layout, returns in returns_by_layout.items():
    (run_dir / f'eval_{eval_layout}.json').write_text(json.dumps(
        {'returns': returns, 'distance_mean': 10.0, 'blocks_cleared_mean': 1.0,
         'stuck_on_block_mean': 0.0, 'upside_down_mean': 0.5}))


def test_aggregate_matches_the_runs(tmp_path):
  _fake_run(tmp_path, 'a0', 'dqn_meta', 'train', {'train': [10, 20], 'shifted': [1, 3]})
  _fake_run(tmp_path, 'a1', 'dqn_meta', 'train', {'train': [30, 40], 'shifted': [5, 7]})
  _fake_run(tmp_path, 'b0', 'ddpg', 'train', {'train': [0, 2], 'shifted': [0, 0]})
  groups = aggregate.collect(tmp_path)
  markdown, rows = aggregate.table(groups)
  meta = rows[('dqn_meta (trained on train)', 'train')]
  assert meta['return_mean'] == 25.0 and meta['episodes'] == 4 and meta['runs'] == 2
  assert meta['return_std'] == pytest.approx(11.1803, abs=1e-4)
  assert meta['per_run'] == [15.0, 35.0] and meta['iqm'] == 25.0
  assert rows[('ddpg (trained on train)', 'shifted')]['return_mean'] == 0.0
  assert '| shifted | 0.00 | ddpg (trained on train) | dqn_meta (trained on train) |' in markdown
  assert '25.0 +- 11.2' in markdown
  with pytest.raises(ValueError, match='no finished runs'):
    aggregate.collect(tmp_path / 'empty')


def test_archive_copies_the_small_files_only(tmp_path):
  _fake_run(tmp_path / 'sweep', 'a0', 'dqn_meta', 'train', {'train': [1, 2]})
  (tmp_path / 'sweep' / 'a0' / 'checkpoint.pt').write_bytes(b'x' * 100)
  aggregate.archive(tmp_path / 'sweep', tmp_path / 'docs')
  assert sorted(os.listdir(tmp_path / 'docs' / 'sweep' / 'a0')) == ['eval_train.json', 'run.json']


def test_aggregate_pools_sweeps_and_names_the_variants(tmp_path):
  meta = {'name': 'dqn_meta', 'steps_per_option': 10, 'interrupt_every': 0,
          'finetune': {'enabled': False}}
  _fake_run(tmp_path / 'frozen', 's0', 'dqn_meta', 'train', {'train': [1, 2]}, meta)
  _fake_run(tmp_path / 'tuned', 's0', 'dqn_meta', 'train', {'train': [3, 4]},
            dict(meta, finetune={'enabled': True}))
  _fake_run(tmp_path / 'cut', 's0', 'dqn_meta', 'train', {'train': [5, 6]},
            dict(meta, interrupt_every=5))
  groups = aggregate.collect([tmp_path / 'frozen', tmp_path / 'tuned', tmp_path / 'cut'])
  assert sorted(m for m, _ in groups) == ['dqn_meta (trained on train)',
                                          'dqn_meta+finetune (trained on train)',
                                          'dqn_meta+interrupt5 (trained on train)']
  assert aggregate.env_steps_per_agent_step(tmp_path / 'cut' / 's0') == 5
  assert aggregate.env_steps_per_agent_step(tmp_path / 'frozen' / 's0') == 10
