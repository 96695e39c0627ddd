"""hier-composer: hierarchical RL for MuJoCo locomotion on dm_control Composer.

The metadata and the layout are in pyproject.toml; this file stays so that
`pip install -e .` and `python setup.py ...` work as they did.
"""

import setuptools

setuptools.setup()
