"""Analyses of evaluated runs, each a command that prints a Markdown table (``python -m wam``
lists them):

- ``python -m wam.analysis.placement_edges``: success by where the person ends up, from a run's
  grid or Table II episodes, and whether any hold exists at an offset (``docs/extrapolation.md``).
- ``python -m wam.analysis.diagnosis``: the diagnosis runs' switches and perception gaps
  (``docs/diagnosis.md``).
- ``python -m wam.analysis.compare_runs``: whether two runs roots hold the same runs, episode by
  episode (``docs/reproducibility.md``).

They read runs (``config.yaml``, ``summary.json``, ``eval/*.csv``) and write nothing.
"""
