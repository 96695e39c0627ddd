"""Where the project's files are: the repository root of a checkout, the
checkpoints packaged with an installed copy, and checkpoints that moved.

A relative checkpoint path (as configs and cards write them, e.g.
`checkpoints/rough/run_rough_600k.pt`) is looked up, in this order: from the
working directory; at its new place if it moved; from the repository root of
a checkout; in the installed package (the default library ships as package
data). Nothing here imports the rest of the project.
"""

from __future__ import annotations

import importlib.resources
import os

# The checkout this package sits in, if any (a wheel installed into
# site-packages has no repository root).
_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
_CANDIDATE_ROOT = os.path.dirname(_PACKAGE_DIR)
REPOSITORY_ROOT: str | None = (
    _CANDIDATE_ROOT if os.path.isdir(os.path.join(_CANDIDATE_ROOT, 'checkpoints')) else None)

# The checkpoints that ship inside the package (`hier_composer/checkpoints/`
# in a wheel): the default library, what the main job needs.
PACKAGED_CHECKPOINTS = tuple(
    f'checkpoints/rough/{name}.{ext}'
    for name in ('run_rough_600k', 'jump_far_rough', 'run_td3') for ext in ('pt', 'json'))

# The report's flat-ground library moved from checkpoints/ to
# checkpoints/report/; configs saved before (the archived runs in docs/runs/)
# name the old paths.
MOVED_CHECKPOINTS = {
    os.path.join('checkpoints', name): os.path.join('checkpoints', 'report', name)
    for primitive in ('run', 'jump_high', 'jump_far') for name in (f'{primitive}.pt',
                                                                   f'{primitive}.json')}


def _packaged(path: str) -> str | None:
  relative = os.path.normpath(path).replace(os.sep, '/')
  if relative not in PACKAGED_CHECKPOINTS:
    return None
  resource = importlib.resources.files('hier_composer').joinpath(relative)
  return str(resource) if resource.is_file() else None


def resolve_path(path: str) -> str:
  """The file `path` names: as given if it exists, else at its new place if
  it moved, else relative to the repository root, else from the installed
  package. A path found nowhere comes back as the first candidate, for the
  caller's error (see `where_expected`)."""
  path = os.fspath(path)
  if os.path.exists(path) or os.path.isabs(path):
    return path
  path = MOVED_CHECKPOINTS.get(os.path.normpath(path), path)
  if os.path.exists(path):
    return path
  if REPOSITORY_ROOT is not None and os.path.exists(os.path.join(REPOSITORY_ROOT, path)):
    return os.path.join(REPOSITORY_ROOT, path)
  return _packaged(path) or (os.path.join(REPOSITORY_ROOT, path) if REPOSITORY_ROOT else path)


def where_expected(path: str) -> str:
  """A sentence for an error: where a relative `path` was looked for and
  how to point at it."""
  places = [os.path.abspath(path)]
  if REPOSITORY_ROOT is not None:
    places.append(os.path.join(REPOSITORY_ROOT, path))
  where = ', '.join(places)
  return (f'looked in {where}; only the default library ships with the installed package, '
          'the other checkpoints come with a checkout of the repository: pass their path '
          'from the checkout (absolute, or relative to the working directory)')
