"""Reproduction report: collect runs, draw the paper's figures, tables and README.

Typical use is the CLI ``python -m wam.report --runs runs --out reports``; the functions below are
re-exported for notebooks and tests.
"""

from .collect import Collection, collect, failed_runs, missing_runs
from .evalfiles import load_holds, load_matrices, primary_eval_dir, transport_frames
from .figures import fig4_heatmaps, fig6a_reward, fig6b_online_eval, fig7_holds, fig8_noise
from .paper import load_paper_reference
from .results import parse_seeds, results_dict
from .tables import (
    noise_curves,
    online_curves,
    reward_curves,
    smooth,
    success_table,
    t_interval,
)
from .transport_stats import transport_label, transport_results, transport_table
from .write import write_report

__all__ = [
    "Collection",
    "collect",
    "failed_runs",
    "fig4_heatmaps",
    "fig6a_reward",
    "fig6b_online_eval",
    "fig7_holds",
    "fig8_noise",
    "load_holds",
    "load_matrices",
    "load_paper_reference",
    "missing_runs",
    "noise_curves",
    "online_curves",
    "parse_seeds",
    "primary_eval_dir",
    "results_dict",
    "reward_curves",
    "smooth",
    "success_table",
    "t_interval",
    "transport_frames",
    "transport_label",
    "transport_results",
    "transport_table",
    "write_report",
]
