"""CLI: ``python -m wam.report --runs runs/<experiment>`` (the user's flow after a sweep).

Runs the evaluations the paper's figures need where a run lacks them (``evaluate_missing``:
success and floating on every run, noise on the W+L runs, pictures on one W+L run; cached in
each run's ``eval/``, two processes at a time; ``--budget quick`` for a quick look,
``--no-evaluate`` to report only what is there), then writes figures, tables, results.json and
the pages. The report goes to ``<runs>/report/``; only the committed runs (``reports/runs``)
default to the committed report ``reports/``, and a default that would fall inside
``reports/`` for other runs is refused (``--out reports`` writes there on purpose). Exit codes:
0 report written; 2 bad arguments or no complete runs (nothing written).
"""

from __future__ import annotations

import datetime as dt
import json
import os
import platform
import shlex
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from wam.commands import ArgumentParser
from wam.provenance import git_commit

from . import evaluate_missing
from .collect import Collection, collect
from .results import parse_seeds
from .stats import OBS_ORDER
from .write import write_report

RUN_FIRST = "python -m wam.run -m obs=wl,w,pos seed=0-4"
REPORTS = Path(__file__).resolve().parents[2] / "reports"
"""The committed report (made from ``reports/runs`` only, unless ``--out`` says otherwise)."""


def _parser() -> ArgumentParser:
    p = ArgumentParser(prog="python -m wam.report", description="Build the reproduction report.")
    p.add_argument("--runs", default="runs",
                   help="a folder of runs at any depth: runs, runs/<experiment>, ... (runs)")
    p.add_argument("--out", default=None,
                   help="output directory (default: <runs>/report; reports for reports/runs)")
    p.add_argument("--budget", default="paper",
                   help="evaluation budget: paper (5x100, the paper's protocol), quick (1x20) "
                   "or BxE batches x episodes (default: paper)")
    p.add_argument("--no-evaluate", action="store_true",
                   help="run no evaluation: report only what the runs' eval/ hold")
    p.add_argument("--jobs", type=int, default=2, help="evaluations at once (default: 2)")
    p.add_argument("--n-envs", type=int, default=8,
                   help="environments per evaluation (default: 8)")
    p.add_argument("--dry-run", action="store_true",
                   help="list the evaluations that would run, and stop")
    p.add_argument(
        "--expected-obs",
        default=",".join(OBS_ORDER),
        help="comma list of observation types expected (default: wl,w,pos)",
    )
    p.add_argument(
        "--expected-seeds",
        default="0-4",
        help="seeds expected per obs: N, A-B or a comma list (default: 0-4)",
    )
    p.add_argument("--experiment", default=None, help="only this experiment (default: all)")
    p.add_argument("--scenario", default="upright", help="training scenario compared (upright)")
    p.add_argument("--body", default="standard", help="training body compared (standard)")
    p.add_argument("--sigma", default="0.0", help="training noise sigma compared (0.0)")
    return p


def _fail(message: str) -> int:
    print(f"python -m wam.report: {message}", file=sys.stderr)
    return 2


def _inside(path: Path, folder: Path) -> bool:
    return path.resolve() == folder.resolve() or folder.resolve() in path.resolve().parents


def _collect(runs_root: Path, experiment: str | None) -> tuple[Collection, Collection]:
    """Every run of every domain, and those of the paper's domain."""
    everything = collect(runs_root, experiment=experiment, domain=None)
    if (everything.runs["domain"] == "paper").all():
        return everything, everything
    return everything, collect(runs_root, experiment=experiment)


def default_out(runs_root: Path) -> Path:
    """``reports`` for the committed runs (``reports/runs``), else ``<runs>/report``."""
    for reports in (REPORTS, Path("reports")):
        if runs_root.resolve() == (reports / "runs").resolve():
            return reports
    return runs_root / "report"


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    start = time.perf_counter()
    argv = list(sys.argv[1:] if argv is None else argv)
    args = _parser().parse_args(argv)

    obs = [o.strip() for o in args.expected_obs.split(",")]
    bad = [o for o in obs if o not in OBS_ORDER]
    if bad or not obs:
        return _fail(
            f"error: --expected-obs {args.expected_obs!r}: unknown {bad[0]!r}; "
            f"allowed: a comma list of {', '.join(OBS_ORDER)}"
        )
    try:
        seeds = parse_seeds(args.expected_seeds)
    except ValueError as exc:
        return _fail(
            f"error: --expected-seeds {args.expected_seeds!r}: {exc}; allowed: N, A-B "
            "with A <= B, or a comma list such as 0,2,4"
        )
    try:
        sigma = float(args.sigma)
        if not sigma >= 0:
            raise ValueError
    except ValueError:
        return _fail(f"error: --sigma {args.sigma!r}: allowed: a number >= 0 such as 0.0")
    runs_root = Path(args.runs)
    if not runs_root.is_dir():
        return _fail(
            f"error: --runs {args.runs!r} is not a directory; allowed: an existing runs "
            "folder of runs at any depth (runs, runs/<experiment>, one config or one run)"
        )
    if args.jobs < 1 or args.n_envs < 1:
        return _fail(f"error: --jobs {args.jobs} / --n-envs {args.n_envs}: allowed: integers "
                     ">= 1")
    try:
        budget = evaluate_missing.parse_budget(args.budget)
    except ValueError:
        return _fail(f"error: --budget {args.budget!r}: allowed: paper (5x100), quick (1x20) "
                     "or BxE such as 2x50")
    out = Path(args.out) if args.out is not None else default_out(runs_root)
    if args.out is None and out == runs_root / "report" and any(
            _inside(out, reports) for reports in (REPORTS, Path("reports"))):
        return _fail(f"error: the default --out {str(out)!r} is inside the committed reports/ "
                     "(made from reports/runs only); give --out reports to write there, or "
                     "another --out")
    if out.exists() and not out.is_dir():
        return _fail(
            f"error: --out {args.out!r} is a file; allowed: a directory (created if absent)"
        )

    everything, collection = _collect(runs_root, args.experiment)
    if not everything.runs["complete"].any():
        where = f"{args.runs!r}" + (f" (experiment {args.experiment!r})" if args.experiment else "")
        return _fail(
            f"no complete runs under {where}: run `{RUN_FIRST}` (or `nox -s reproduce`) first"
        )

    ran = 0
    if not args.no_evaluate:
        todo, without_model = evaluate_missing.plan(runs_root, collection.complete_runs, budget,
                                                    args.scenario, args.body, sigma)
        print(f"[report] {len(todo)} evaluation(s) missing at budget {budget.text()}"
              + (f"; {len(without_model)} run(s) lack one but have no model (reported as they "
                 "are)" if without_model else ""), flush=True)
        if args.dry_run:
            for item in todo:
                print(" ".join(f'"{a}"' if "'" in a else shlex.quote(a) for a in [
                    "python", *evaluate_missing.command(runs_root / item.run, item, budget,
                                                        args.n_envs)]))
            return 0
        evaluate_missing.run(runs_root, todo, budget, args.n_envs, args.jobs)
        ran = len(todo)
        if todo:
            everything, collection = _collect(runs_root, args.experiment)
    elif args.dry_run:
        return 0

    meta: dict[str, Any] = {
        "command": shlex.join(["python", "-m", "wam.report", *argv]),
        "git_commit": git_commit(),
        "machine": f"{platform.node()} ({platform.platform()}, {os.cpu_count()} CPUs)",
        "generated_at": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
    }
    for name in ("calibration", "reproduction"):
        path = out / f"{name}.json"
        if path.exists():
            meta[name] = json.loads(path.read_text())
    meta["evaluations"] = evaluate_missing.budget_line(
        runs_root, collection.complete_runs, None if args.no_evaluate else budget, ran,
        args.scenario, args.body, sigma)
    meta["wall_time_s"] = time.perf_counter() - start
    written = write_report(
        collection,
        out,
        meta,
        everything=everything,
        expected_obs=obs,
        expected_seeds=seeds,
        scenario=args.scenario,
        body=args.body,
        sigma=sigma,
    )
    n_missing = len(everything.runs) - int(everything.runs["complete"].sum())
    print(f"wrote {len(written)} files to {out} ({int(everything.runs['complete'].sum())} "
          f"complete runs, {n_missing} incomplete)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
