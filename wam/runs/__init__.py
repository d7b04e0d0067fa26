"""Run folders: their identity (the whole config), their lock and the migration of old layouts.

``python -m wam.runs migrate PATH`` moves every run below ``PATH`` into the folder its config
names (see ``wam.runs.identity``; idempotent).
"""
