"""Shared test settings: one torch thread, like the CI machine's budget."""

import os

os.environ.setdefault('OMP_NUM_THREADS', '1')
