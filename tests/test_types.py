"""The typed public API passes mypy (the files and settings are in
pyproject.toml's [tool.mypy])."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_the_public_api_type_checks():
  done = subprocess.run([sys.executable, '-m', 'mypy', '--no-incremental'], cwd=ROOT,
                        capture_output=True, text=True, timeout=300)
  assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-1000:]
  assert done.stdout.startswith('Success: no issues found in 10 source files'), done.stdout
