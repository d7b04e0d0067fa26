"""CLI: ``python -m wam.runs migrate PATH [--dry-run]`` (see ``wam.runs.migrate``).

Prints one line per run moved and a summary; exit 0, 1 when a run could not be moved, 2 for a
bad argument (nothing moved).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from wam.commands import ArgumentParser, runs_folder

from .migrate import migrate


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    parser = ArgumentParser(prog="python -m wam.runs", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=ArgumentParser)
    m = sub.add_parser("migrate", help="move old-layout runs into their config's folders")
    m.add_argument("path", type=runs_folder, help="a folder of runs (any depth)")
    m.add_argument("--dry-run", action="store_true", help="only print what would move")
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    result = migrate(args.path, dry_run=args.dry_run)
    verb = "would move" if args.dry_run else "moved"
    for old, new in result.moved:
        print(f"{verb} {old} -> {new}")
    for problem in result.problems:
        print(f"error: {problem}", file=sys.stderr)
    print(f"{len(result.moved)} {verb}, {len(result.in_place)} in place already, "
          f"{len(result.problems)} not moved")
    return 1 if result.problems else 0


if __name__ == "__main__":
    raise SystemExit(main())
