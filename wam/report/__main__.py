"""CLI: ``python -m wam.report --runs runs --out reports``.

Collects the run directories, writes figures, tables, results.json and README.md. Exit codes:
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

from .collect import collect
from .results import parse_seeds
from .tables import OBS_ORDER
from .write import write_report

RUN_FIRST = "python -m wam.run -m obs=wl,w,pos seed=0-4"


def _parser() -> ArgumentParser:
    p = ArgumentParser(prog="python -m wam.report", description="Build the reproduction report.")
    p.add_argument("--runs", default="runs",
                   help="a folder of runs at any depth: runs, runs/<experiment>, ... (runs)")
    p.add_argument("--out", default="reports", help="output directory (default: reports)")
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
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        return _fail(
            f"error: --out {args.out!r} is a file; allowed: a directory (created if absent)"
        )

    everything = collect(runs_root, experiment=args.experiment, domain=None)
    paper_domain = everything.runs["domain"] == "paper"
    collection = collect(runs_root, experiment=args.experiment) if not paper_domain.all() \
        else everything
    if not everything.runs["complete"].any():
        where = f"{args.runs!r}" + (f" (experiment {args.experiment!r})" if args.experiment else "")
        return _fail(
            f"no complete runs under {where}: run `{RUN_FIRST}` (or `nox -s reproduce`) first"
        )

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
