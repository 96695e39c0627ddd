"""Sweep files for launch/sweep.py."""
