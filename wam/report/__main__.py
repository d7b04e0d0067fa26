"""CLI: ``python -m wam.report --runs runs/<experiment>`` (the user's flow after a sweep).

Runs the evaluations the paper's figures need where a run lacks them (``evaluate_missing``;
``--budget quick`` for a quick look, ``--no-evaluate`` to report only what is there), then
writes figures, tables, results.json and the pages to ``<runs>/report/``; only the committed
runs (``reports/runs``) default to the committed ``reports/``, and a default inside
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

from . import evaluate_missing as em
from .collect import Collection, collect
from .results import parse_seeds
from .stats import OBS_ORDER
from .write import write_report

RUN_FIRST = "python -m wam.run -m obs=wl,w,pos seed=0-4"
REPORTS = Path(__file__).resolve().parents[2] / "reports"
"""The committed report (made from ``reports/runs`` only, unless ``--out`` says otherwise)."""
OPTIONS = [
    ("--runs", "runs", "a folder of runs at any depth: runs, runs/<experiment>, ... (runs)"),
    ("--out", None, "output directory (default: <runs>/report; reports for reports/runs)"),
    ("--budget", "paper", "evaluation budget: paper (5x100, the paper's protocol), quick (1x20) "
     "or BxE batches x episodes (default: paper)"),
    ("--jobs", 2, "evaluations at once (default: 2)"),
    ("--n-envs", 8, "environments per evaluation (default: 8)"),
    ("--expected-obs", ",".join(OBS_ORDER),
     "comma list of observation types expected (default: wl,w,pos)"),
    ("--expected-seeds", "0-4", "seeds expected per obs: N, A-B or a comma list (default: 0-4)"),
    ("--experiment", None, "only this experiment (default: all)"),
    ("--scenario", "upright", "training scenario compared (upright)"),
    ("--body", "standard", "training body compared (standard)"),
    ("--sigma", "0.0", "training noise sigma compared (0.0)")]


def _parser() -> ArgumentParser:
    p = ArgumentParser(prog="python -m wam.report", description="Build the reproduction report.")
    for flag, default, text in OPTIONS:
        kind: Any = int if isinstance(default, int) else str
        p.add_argument(flag, default=default, help=text, type=kind)
    p.add_argument("--no-evaluate", action="store_true",
                   help="run no evaluation: report only what the runs' eval/ hold")
    p.add_argument("--dry-run", action="store_true",
                   help="list the evaluations that would run, and stop")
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


def _check(args: Any) -> tuple[list[str], list[int], float, em.Budget, Path] | str:
    """The checked arguments, or the error line."""
    obs = [o.strip() for o in args.expected_obs.split(",")]
    bad = [o for o in obs if o not in OBS_ORDER]
    if bad or not obs:
        return (f"error: --expected-obs {args.expected_obs!r}: unknown {bad[0]!r}; allowed: a "
                f"comma list of {', '.join(OBS_ORDER)}")
    try:
        seeds = parse_seeds(args.expected_seeds)
    except ValueError as exc:
        return (f"error: --expected-seeds {args.expected_seeds!r}: {exc}; allowed: N, A-B with "
                "A <= B, or a comma list such as 0,2,4")
    try:
        sigma = float(args.sigma)
        if not sigma >= 0:
            raise ValueError
    except ValueError:
        return f"error: --sigma {args.sigma!r}: allowed: a number >= 0 such as 0.0"
    if not Path(args.runs).is_dir():
        return (f"error: --runs {args.runs!r} is not a directory; allowed: an existing runs "
                "folder of runs at any depth (runs, runs/<experiment>, one config or one run)")
    if args.jobs < 1 or args.n_envs < 1:
        return f"error: --jobs {args.jobs} / --n-envs {args.n_envs}: allowed: integers >= 1"
    try:
        budget = em.parse_budget(args.budget)
    except ValueError:
        return (f"error: --budget {args.budget!r}: allowed: paper (5x100), quick (1x20) or BxE "
                "such as 2x50")
    out = Path(args.out) if args.out is not None else default_out(Path(args.runs))
    if args.out is None and out == Path(args.runs) / "report" and any(
            _inside(out, reports) for reports in (REPORTS, Path("reports"))):
        return (f"error: the default --out {str(out)!r} is inside the committed reports/ (made "
                "from reports/runs only); give --out reports to write there, or another --out")
    if out.exists() and not out.is_dir():
        return f"error: --out {args.out!r} is a file; allowed: a directory (created if absent)"
    return obs, seeds, sigma, budget, out


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    start = time.perf_counter()
    argv = list(sys.argv[1:] if argv is None else argv)
    args = _parser().parse_args(argv)
    checked = _check(args)
    if isinstance(checked, str):
        return _fail(checked)
    obs, seeds, sigma, budget, out = checked
    runs_root, condition = Path(args.runs), (args.scenario, args.body, sigma)
    everything, collection = _collect(runs_root, args.experiment)
    if not everything.runs["complete"].any():
        where = f"{args.runs!r}" + (f" (experiment {args.experiment!r})" if args.experiment else "")
        return _fail(
            f"no complete runs under {where}: run `{RUN_FIRST}` (or `nox -s reproduce`) first")
    ran = 0
    if not args.no_evaluate:
        todo, without_model = em.plan(runs_root, collection.complete_runs, budget, *condition)
        print(f"[report] {len(todo)} evaluation(s) missing at budget {budget.text()}"
              + (f"; {len(without_model)} run(s) lack one but have no model (reported as they "
                 "are)" if without_model else ""), flush=True)
        if args.dry_run:
            for item in todo:
                print(" ".join(f'"{a}"' if "'" in a else shlex.quote(a) for a in [
                    "python", *em.command(runs_root / item.run, item, budget, args.n_envs)]))
            return 0
        em.run(runs_root, todo, budget, args.n_envs, args.jobs)
        ran = len(todo)
        if todo:
            everything, collection = _collect(runs_root, args.experiment)
    elif args.dry_run:
        return 0
    meta: dict[str, Any] = {
        "command": shlex.join(["python", "-m", "wam.report", *argv]), "git_commit": git_commit(),
        "machine": f"{platform.node()} ({platform.platform()}, {os.cpu_count()} CPUs)",
        "generated_at": dt.datetime.now(dt.UTC).isoformat(timespec="seconds")}
    for name in ("calibration", "reproduction"):
        if (out / f"{name}.json").exists():
            meta[name] = json.loads((out / f"{name}.json").read_text())
    meta["evaluations"] = em.budget_line(runs_root, collection.complete_runs,
                                         None if args.no_evaluate else budget, ran, *condition)
    meta["wall_time_s"] = time.perf_counter() - start
    written = write_report(collection, out, meta, everything=everything, expected_obs=obs,
                           expected_seeds=seeds, scenario=args.scenario, body=args.body,
                           sigma=sigma)
    complete = int(everything.runs["complete"].sum())
    print(f"wrote {len(written)} files to {out} ({complete} complete runs, "
          f"{len(everything.runs) - complete} incomplete)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
