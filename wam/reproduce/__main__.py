"""``python -m wam.reproduce``: the command line of the chain (``wam.reproduce``) and of
``--check`` (``wam.reproduce.check``)."""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from wam.commands import ArgumentParser
from wam.reproduce import DEFAULT_JOBS, REPORTS, ROOT, chain
from wam.reproduce import __doc__ as DOC


def _jobs(text: str) -> int:
    """``--jobs``: an integer >= 1 (argparse reports the ValueError as one line)."""
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; allowed: an integer >= 1")
    return int(text)


def legacy_preset(argv: list[str]) -> list[str]:
    """``argv`` with Hydra's spelling ``preset=NAME`` as argparse's ``--preset=NAME``.

    This is an argparse tool (``python -m wam`` lists the conventions); ``preset=smoke`` is what
    ``nox -s reproduce -- preset=smoke`` was documented with, so it keeps working, with a note
    on stderr naming the spelling to use.

    Args:
        argv: the command-line arguments.

    Returns:
        The arguments for ``argparse``.
    """
    out = []
    for arg in argv:
        if arg.startswith("preset="):
            print(f"note: {arg} is spelled --{arg} (argparse); accepted", file=sys.stderr)
            arg = f"--{arg}"
        out.append(arg)
    return out


def main(argv: list[str] | None = None) -> int:
    """CLI: ``--preset full|smoke`` or ``--check`` (``--runs DIR``: another runs root)."""
    parser = ArgumentParser(prog="python -m wam.reproduce", description=DOC)
    parser.add_argument("--preset", choices=("full", "smoke"), default="full")
    parser.add_argument("--runs", type=Path, default=None, help="runs root (default: runs/)")
    parser.add_argument("--check", action="store_true", help="reproduce the committed tables")
    parser.add_argument("--jobs", type=_jobs, default=DEFAULT_JOBS,
                        help=f"processes at a time (default {DEFAULT_JOBS}; 1: one after "
                        "another, output on the console)")
    args = parser.parse_args(legacy_preset(sys.argv[1:] if argv is None else argv))
    if args.check:
        from wam.reproduce.check import check

        return check(jobs=args.jobs)
    if args.preset == "smoke":
        scratch = Path(tempfile.mkdtemp(prefix="wam-smoke-"))
        runs, out = args.runs or scratch / "runs", scratch / "reports"
    else:
        runs, out = args.runs or ROOT / "runs", REPORTS
    t0 = time.perf_counter()
    timings = chain(args.preset, runs, out, args.jobs)
    width = max(map(len, [*timings, "total"]))
    for stage, seconds in timings.items():
        print(f"[reproduce] {stage:{width}s} {seconds:8.1f} s")
    print(f"[reproduce] {'total':{width}s} {time.perf_counter() - t0:8.1f} s -> {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
