"""The wheel as a user installs it: only `hier_composer` at the top, the
default library inside, console commands that run the main job from a
folder outside the checkout."""

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile

import pytest

from hier_composer import paths

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COMMANDS = ('train', 'evaluate', 'sweep', 'plot', 'aggregate')


def _source_copy(destination):
  """What the wheel is built from, without the checkout's build leftovers."""
  for name in ('pyproject.toml', 'setup.py', 'README.md', 'LICENSE'):
    shutil.copy(os.path.join(ROOT, name), destination)
  ignore = shutil.ignore_patterns('__pycache__', '*.pyc')
  for folder in ('hier_composer', 'agents', 'launch'):
    shutil.copytree(os.path.join(ROOT, folder), os.path.join(destination, folder), ignore=ignore)
  for path in paths.PACKAGED_CHECKPOINTS:
    os.makedirs(os.path.join(destination, os.path.dirname(path)), exist_ok=True)
    shutil.copy(os.path.join(ROOT, path), os.path.join(destination, path))


@pytest.fixture(scope='module')
def installed(tmp_path_factory):
  """A fresh venv holding the wheel (its dependencies seen through a .pth
  file pointing at this interpreter's site-packages): its bin folder."""
  tmp = tmp_path_factory.mktemp('packaging')
  source, wheels, venv = tmp / 'source', tmp / 'wheels', tmp / 'venv'
  source.mkdir()
  _source_copy(source)
  subprocess.run([sys.executable, '-m', 'pip', 'wheel', '-q', '--no-deps',
                  '--no-build-isolation', '-w', str(wheels), str(source)], check=True)
  subprocess.run([sys.executable, '-m', 'venv', '--without-pip', str(venv)], check=True)
  python = venv / 'bin' / 'python'
  purelib = subprocess.run([str(python), '-c', 'import sysconfig; '
                            "print(sysconfig.get_paths()['purelib'])"],
                           check=True, capture_output=True, text=True).stdout.strip()
  with open(os.path.join(purelib, 'test_dependencies.pth'), 'w') as f:
    f.write(sysconfig.get_paths()['purelib'] + '\n')
  (wheel,) = wheels.iterdir()
  subprocess.run([str(python), '-m', 'pip', 'install', '-q', '--no-deps', str(wheel)], check=True)
  return wheel, venv / 'bin'


def test_the_wheel_installs_only_hier_composer_and_the_default_library(installed):
  wheel, _ = installed
  with zipfile.ZipFile(wheel) as z:
    names = z.namelist()
    top_level = next(n for n in names if n.endswith('top_level.txt'))
    assert z.read(top_level).decode().split() == ['hier_composer']
  assert {n.split('/')[0] for n in names} == {'hier_composer', 'hier_composer-0.2.0.dist-info'}
  shipped = {n[len('hier_composer/'):] for n in names if n.startswith('hier_composer/checkpoints/')}
  assert shipped == set(paths.PACKAGED_CHECKPOINTS)
  assert 'hier_composer/py.typed' in names
  # Every package of the checkout is in the wheel (pyproject.toml lists them).
  for folder, installed_as in (('hier_composer', 'hier_composer'),
                               ('agents', 'hier_composer/agents'),
                               ('launch', 'hier_composer/launch')):
    for here, _, files in os.walk(os.path.join(ROOT, folder)):
      if '__init__.py' in files:
        inside = os.path.relpath(here, os.path.join(ROOT, folder)).replace(os.sep, '/')
        package = installed_as if inside == '.' else f'{installed_as}/{inside}'
        assert f'{package}/__init__.py' in names, package


def test_the_console_command_runs_the_main_job_outside_the_checkout(installed, tmp_path):
  _, bin_folder = installed
  for command in COMMANDS:
    assert (bin_folder / f'hier-composer-{command}').is_file(), command
  env = dict(os.environ, OMP_NUM_THREADS='1', PYTHONPATH='')
  outside = tmp_path / 'elsewhere'
  outside.mkdir()
  probe = subprocess.run(
      [str(bin_folder / 'python'), '-c', 'import hier_composer.agents as a, importlib.util as u; '
       "print(a.__file__); print(u.find_spec('agents') is None, u.find_spec('launch') is None)"],
      cwd=outside, env=env, check=True, capture_output=True, text=True).stdout.split()
  assert not probe[0].startswith(ROOT) and probe[1:] == ['True', 'True'], probe
  workdir = outside / 'run'
  done = subprocess.run(
      [str(bin_folder / 'hier-composer-train'), '--task=obstacles', '--agent=dqn_meta',
       '--config.total_steps=200', '--config.eval_every=200', '--config.checkpoint_every=200',
       '--config.eval_episodes=1', '--config.task.time_limit=2.0', f'--workdir={workdir}'],
      cwd=outside, env=env, capture_output=True, text=True)
  assert done.returncode == 0, done.stderr[-2000:]
  result = json.loads((workdir / 'result.json').read_text())
  options = {k.split('/')[1].rsplit('_', 1)[0] for k in result if k.startswith('usage/')}
  assert options == {'run_rough_600k', 'jump_far_rough', 'run_td3'}
  assert (workdir / 'checkpoint.pt').is_file()


def test_a_checkpoint_outside_the_package_names_where_it_was_expected(installed, tmp_path):
  _, bin_folder = installed
  done = subprocess.run(
      [str(bin_folder / 'hier-composer-train'), '--task=obstacles', '--agent=dqn_meta',
       "--config.agent.option_paths=('checkpoints/report/run.pt',)",
       f'--workdir={tmp_path / "run"}'],
      cwd=tmp_path, env=dict(os.environ, PYTHONPATH=''), capture_output=True, text=True)
  assert done.returncode != 0
  last = done.stderr.strip().splitlines()[-1]
  assert last.startswith('error: ') and 'checkpoints/report/run.pt' in last, last
  assert 'only the default library ships with the installed package' in last, last
  assert not (tmp_path / 'run').exists()
