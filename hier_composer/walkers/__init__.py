"""Walkers: the bodies an agent controls."""

from hier_composer.walkers.cheetah import Cheetah
