"""Launchers: configs, the training loop, evaluation, plots and sweeps."""
