"""``python -m wam.reproduce --check``: re-evaluate the published policies and compare the tables
with the committed ``reports/results.json`` (CI's ``check_tables``)."""

from __future__ import annotations

import json
import shutil
import sys
import tempfile
import time
from pathlib import Path

from wam.agents.manifest import check_manifest
from wam.protocols import PROTOCOLS
from wam.reproduce import (
    IN_PROCESS_EVAL,
    MANIFEST,
    PUBLISHED,
    REPORTS,
    ROOT,
    _run,
    evaluation_args,
    protocols_arg,
    shipped_runs,
)
from wam.stages import Stage, run_stages

CHECK_RUNS = ({"experiment": "recipe", "obs.name": "wl", "seed": 0},)
"""Published runs beside ``EVAL_RUNS`` that ``--check`` re-evaluates (``CHECK_PROTOCOLS``): the
recipe's shipped policy (``upright-recipe-wl``, trained once from ``sweeps/recipe.yaml``, not by
the chain), so the recipe's Table II and noise rows are reproduced as the paper's are."""
CHECK_PROTOCOLS = ("success", "floating", "noise")
"""The protocols ``--check`` runs on ``CHECK_RUNS`` (its grid and controls, 20+ minutes, are
not re-run; their committed files stay in the copy)."""
SUCCESS_TOLERANCE_PCT = 0.5
LINKING_TOLERANCE = 1e-3


def check(tolerance_pct: float = SUCCESS_TOLERANCE_PCT, jobs: int = 1) -> int:
    """Re-evaluate the committed policies (``jobs`` at a time) and compare the tables with
    ``reports/results.json``."""
    committed = json.loads((REPORTS / "results.json").read_text())
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        runs = Path(tmp) / "runs"
        shutil.copytree(PUBLISHED, runs)
        try:
            problems = check_manifest(MANIFEST, ROOT, runs, PUBLISHED)
        except ValueError as err:
            problems = [str(err)]
        if problems:
            more = f" (+{len(problems) - 1} more)" if len(problems) > 1 else ""
            shown = MANIFEST.relative_to(ROOT) if MANIFEST.is_relative_to(ROOT) else MANIFEST
            print(f"error: shipped policy does not match {shown}: "
                  f"{problems[0]}{more}", file=sys.stderr)
            return 2
        stages = []
        checked = [(run, evaluation_args(run, True)) for run in shipped_runs(runs)]
        checked += [(run, [protocols_arg(CHECK_PROTOCOLS)])
                    for run in shipped_runs(runs, CHECK_RUNS)]
        for run, args in checked:
            if (run / "final_model.zip").exists():
                forget_outputs(run, args[0])
                stages.append(Stage("evaluate", ["-m", "wam.evaluate", f"run_dir='{run}'",
                                                 *args, *(IN_PROCESS_EVAL if jobs > 1 else [])],
                                    str(run)))
        run_stages(stages, jobs, timings, ROOT, Path(tmp) / "logs" if jobs > 1 else None)
        _run("report", ["-m", "wam.report", "--runs", str(runs), "--out", f"{tmp}/reports",
                        "--no-evaluate"], timings)
        fresh = json.loads((Path(tmp) / "reports" / "results.json").read_text())
    problems = compare(committed, fresh, tolerance_pct)
    for line in problems:
        print(f"[check] {line}")
    print(f"[check] {'FAILED' if problems else 'tables reproduced'} "
          f"(tolerance: success ±{tolerance_pct} pp, Γ ±{LINKING_TOLERANCE}); "
          f"{time.perf_counter() - t0:.0f} s wall, {jobs} at a time")
    return 1 if problems else 0


def forget_outputs(run: Path, protocols: str) -> None:
    """Delete the files the evaluation ``protocols=[...]`` writes in ``run``'s ``eval/``
    (``wam.protocols.PROTOCOLS``), so the check's report can only read fresh ones; the run's
    other evaluations stay."""
    for name in protocols.removeprefix("protocols=[").removesuffix("]").split(","):
        for pattern in PROTOCOLS[name].files:
            for path in (run / "eval").glob(pattern.rstrip("/")):
                if path.is_dir():
                    shutil.rmtree(path)
                else:
                    path.unlink()


def _seed_rows(results: dict) -> dict[str, float]:
    """Every per-seed value of the protocol tables (``protocols.<name>.table2`` and ``.noise``
    of results.json), keyed ``<protocol>.<table>.<row>[seed]``."""
    out = {}
    for protocol, tables in (results.get("protocols") or {}).items():
        for table in ("table2", "noise"):
            for row, cell in ((tables or {}).get(table) or {}).items():
                for seed, value in ((cell or {}).get("seeds") or {}).items():
                    out[f"{protocol}.{table}.{row}[{seed}]"] = value
    return out


def compare(committed: dict, fresh: dict, tolerance_pct: float) -> list[str]:
    """Differences between two results.json tables beyond the tolerances: the shipped
    policies' rows (``success``, the grid, ``noise``) and every seed of the protocol tables
    (success in points, Γ rows named ``final_linking_*`` at ``LINKING_TOLERANCE``)."""
    problems = []
    fresh_seeds = _seed_rows(fresh)
    for row, value in _seed_rows(committed).items():
        now = fresh_seeds.get(row)
        tol = LINKING_TOLERANCE if ".final_linking_" in row else tolerance_pct
        if now is None or abs(now - value) > tol:
            problems.append(f"{row} {now} vs {value}")
    for condition, ref in (committed.get("success") or {}).items():
        new = (fresh.get("success") or {}).get(condition)
        if ref is None:
            continue
        if new is None:
            problems.append(f"success[{condition}] missing in the fresh tables")
        elif abs(new["mean"] - ref["mean"]) > tolerance_pct:
            problems.append(f"success[{condition}] {new['mean']:.2f} vs {ref['mean']:.2f}")
    fresh_grid = {(r["condition"], r["domain"], r["obs"]): r
                  for r in (fresh.get("generalization") or {}).get("grid", [])}
    for ref in (committed.get("generalization") or {}).get("grid", []):
        key = (ref["condition"], ref["domain"], ref["obs"])
        new = fresh_grid.get(key)
        if new is None:
            problems.append(f"generalization{list(key)} missing in the fresh tables")
            continue
        for col in ("closed_mean", "open_mean", "shuffled_mean"):
            a, b = ref.get(col), new.get(col)
            if (a is None) != (b is None) or (a is not None and abs(a - b) > tolerance_pct):
                problems.append(f"generalization{list(key)}.{col} {b} vs {a}")
    for sigma, ref in (committed.get("noise") or {}).items():
        new = (fresh.get("noise") or {}).get(sigma)
        if ref is None:
            continue
        if new is None or len(new) != len(ref):
            problems.append(f"noise[{sigma}] missing or of another length")
            continue
        worst = max(abs(a - b) for a, b in zip(new, ref, strict=True))
        if worst > LINKING_TOLERANCE:
            problems.append(f"noise[{sigma}] differs by {worst:.4f}")
    return problems
