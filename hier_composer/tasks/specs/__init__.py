"""One spec per task (`TaskSpec`, hier_composer/tasks/spec.py): its
settings, their rules, its arena and task. hier_composer/registry.py
collects them."""
