"""ml_collections configs: one file per agent, one for the tasks."""
