"""Experiment configs: a task's settings (tasks.py) and an agent's (its
config module beside the agent, agents/<agent>_config.py) composed with the
loop's own settings (experiment.py)."""
