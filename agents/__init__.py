"""PyTorch agents. They know `dm_env` specs, not Composer."""
