"""Reproduction report: collect runs, compute every number once, write one page per topic.

Typical use is the CLI ``python -m wam.report --runs runs --out reports``; the functions below
are re-exported for notebooks and tests.
"""

from .collect import Collection, collect, failed_runs, missing_runs
from .results import parse_seeds, protocol_results, results_dict
from .stats import distribution, paired_difference
from .write import write_report

__all__ = ["Collection", "collect", "distribution", "failed_runs", "missing_runs",
           "paired_difference", "parse_seeds", "protocol_results", "results_dict",
           "write_report"]
