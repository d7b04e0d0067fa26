"""Every command of the project in one place (``python -m wam`` prints them), and the
argument parser of the ``argparse`` kind.

Each command keeps its own module and its ``python -m wam.<name>`` spelling (the README's
commands); this table is where they are listed, with the one convention each kind follows:

- ``hydra``: experiments, whose every setting is a key of a typed config tree (``conf/``,
  schemas in ``wam/config/``): ``key=value`` overrides, ``-m`` sweeps,
  ``--config-dir sweeps --config-name <preset>``; a bad override is one line and exit code 2
  (``wam.cli.run_checked``).
- ``argparse``: tools with a few options and no config tree (Hydra would add nothing):
  ``--flag value``, parsed by ``ArgumentParser`` below: a bad argument is one line and exit
  code 2, as for the Hydra commands.

``tests/test_commands.py`` fails when a module runnable with ``python -m`` is missing here or
a command does not follow its kind's convention.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import NoReturn


@dataclass(frozen=True)
class Command:
    """One command line of the project.

    Attributes:
        usage: how it is typed, e.g. ``python -m wam.run``.
        module: the module that implements it (its ``main``).
        kind: ``hydra`` or ``argparse`` (see the module docstring).
        summary: what it does, one line.
    """

    usage: str
    module: str
    kind: str
    summary: str


KINDS = ("hydra", "argparse")
COMMANDS = (
    Command("python -m wam.run", "wam.run", "hydra",
            "train one policy (or a sweep with -m); resumable, skips finished runs"),
    Command("python -m wam.evaluate", "wam.evaluate", "hydra",
            "the evaluation protocols of trained runs -> <run>/eval/*.csv"),
    Command("python -m wam.transport", "wam.transport", "hydra",
            "hold, release and drag, lift or cradle-lift the person -> <run>/eval/transport.csv"),
    Command("python -m wam.report", "wam.report.__main__", "argparse",
            "collect runs into figures, tables, results.json and the report README"),
    Command("python -m wam.reproduce", "wam.reproduce.__main__", "argparse",
            "the whole chain (train, evaluate, publish, report), timed; --check, --preset"),
    Command("python -m wam.calibrate", "wam.calibrate", "argparse",
            "the scene's calibration: scripted holds, zero and random policies, both waters"),
    Command("python -m wam.runs", "wam.runs.__main__", "argparse",
            "migrate PATH: move old-layout run folders into their config's folders"),
    Command("python -m wam.deploy", "wam.deploy.__main__", "argparse",
            "a trained policy as a JSON-lines controller (joint angles + skeleton in)"),
    Command("python -m wam.deploy export", "wam.deploy.export", "argparse",
            "a trained policy's actor as one ONNX file for onnxruntime"),
    Command("python -m wam.analysis.placement_edges", "wam.analysis.placement_edges",
            "argparse", "success by the person's final placement (grid, --table2); --reach X"),
    Command("python -m wam.analysis.diagnosis", "wam.analysis.diagnosis", "argparse",
            "the diagnosis runs' switches and perception gaps (docs/diagnosis.md)"),
    Command("python -m wam.analysis.compare_runs", "wam.analysis.compare_runs", "argparse",
            "two runs roots side by side: success, Γ, MuJoCo, first differing episode"),
    Command("python -m wam.analysis.seeds", "wam.analysis.seeds", "argparse",
            "every seed of a runs folder: Table II, noise cost, open-loop gap, means"),
)
"""Every command, experiments first, the analyses last."""


class ArgumentParser(argparse.ArgumentParser):
    """``argparse.ArgumentParser`` whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> NoReturn:
        """Print ``<prog>: error: <message> (see --help)`` and exit with code 2."""
        print(f"{self.prog}: error: {message} (see --help)", file=sys.stderr)
        sys.exit(2)


def runs_folder(text: str) -> Path:
    """An ``argparse`` type: ``text`` as the path of an existing folder of runs.

    Raises:
        argparse.ArgumentTypeError: not a folder (``ArgumentParser.error`` prints it as one
            line and exits with code 2).
    """
    path = Path(text)
    if not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} is not a folder; allowed: a folder of runs")
    return path


def listing() -> str:
    """The commands as an aligned text table, one per line, with their kind."""
    width = max(len(c.usage) for c in COMMANDS)
    lines = ["wam commands (each takes --help):", ""]
    lines += [f"  {c.usage:{width}s}  {'[' + c.kind + ']':10s}  {c.summary}" for c in COMMANDS]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Print the commands; any argument is refused (there is no ``python -m wam <command>``).

    Args:
        argv: the arguments (default ``sys.argv[1:]``).

    Returns:
        The exit code: 0, or 2 for an argument other than ``--help``/``-h``.
    """
    args = list(sys.argv[1:] if argv is None else argv)
    if args and args not in (["--help"], ["-h"]):
        print(f"error: python -m wam takes no arguments (got {args[0]!r}); it lists the commands, "
              f"run one itself", file=sys.stderr)
        return 2
    print(listing())
    return 0
