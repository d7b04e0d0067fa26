"""``python -m wam.deploy --policy RUN_DIR_OR_ZIP_OR_ONNX [--config CONFIG]``: a JSON-lines
controller; ``python -m wam.deploy export --policy RUN_DIR --out policy.onnx`` exports the policy
for onnxruntime (``wam.deploy.export``).

Each stdin line is ``{"joint_angles": {...} or [...14], "skeleton": {"neck": [x, y, z], ...}}``
(keypoints in Baxter's base frame, metres), optionally with ``"reset": true`` to start a new
episode with that step. Each good line gives one stdout line ``{"joint_targets": {...}}``
(flushed); a bad line gives ``error: line N: <reason>`` on stderr and the stream goes on —
whatever the line holds (invalid UTF-8, a 400-digit number, an implausible skeleton: see
``wam.deploy.plausibility``). Stdin is read as bytes and decoded line by line, so one bad line
never costs the others. Blank lines are skipped. Exit code at EOF: 0 if some line succeeded (or
there was none), 1 if every line failed; 2 for bad arguments or a policy that cannot be loaded;
141 when the reader of stdout goes away (``| head -1``), silently. Torch runs on one thread (a
single small LSTM step: more threads only add overhead).
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Iterable, Sequence
from typing import IO, Any

import torch

from wam.commands import ArgumentParser
from wam.deploy.controller import HoldingController, check_names

FIELDS = ("joint_angles", "skeleton", "reset")
EXIT_BROKEN_PIPE = 141
"""128 + SIGPIPE, what a shell reports for a writer whose reader has gone."""


def _one_line(text: object) -> str:
    return " ".join(str(text).split())


def _reason(error: Exception) -> str:
    """One line for a failed request: the message, typed when it is not our ``ValueError``."""
    if isinstance(error, UnicodeDecodeError):
        return f"not UTF-8 ({_one_line(error)})"
    if type(error) in (ValueError, RuntimeError) or error.__class__.__module__.startswith("wam"):
        return _one_line(error)
    return _one_line(f"{type(error).__name__}: {error}")[:500]


def handle_line(controller: HoldingController, line: str) -> dict[str, Any]:
    """The reply to one request line; ``ValueError`` with the reason if the line is bad."""
    try:
        request = json.loads(line)
    except json.JSONDecodeError as err:
        raise ValueError(f"invalid JSON: {err}") from None
    if not isinstance(request, dict):
        raise ValueError(f"expected a JSON object with {', '.join(FIELDS[:2])}, "
                         f"got {type(request).__name__}")
    check_names(request, FIELDS, FIELDS[:2], "", "field")
    reset = request.get("reset", False)
    if not isinstance(reset, bool):
        raise ValueError(f"reset={reset!r} is not allowed; allowed: true, false")
    targets = controller.step(request["joint_angles"], request["skeleton"], reset=reset)
    return {"joint_targets": targets}


def serve(controller: HoldingController, lines: Iterable[str | bytes], out: IO[str],
          err: IO[str]) -> int:
    """Answer every line of ``lines`` (text, or bytes decoded as UTF-8 line by line); any
    failure of a line is one error line and the stream goes on. Returns the exit code (see the
    module docstring)."""
    ok = failed = 0
    for number, raw in enumerate(lines, start=1):
        try:
            line = raw.decode("utf-8") if isinstance(raw, bytes) else raw
            if not line.strip():
                continue
            reply = handle_line(controller, line)
        except Exception as error:  # noqa: BLE001 - one line per bad input, never a crash
            failed += 1
            print(f"error: line {number}: {_reason(error)}", file=err, flush=True)
            continue
        ok += 1
        print(json.dumps(reply), file=out, flush=True)
    return 1 if failed and not ok else 0


def main(argv: Sequence[str] | None = None) -> int:
    """Parse the arguments, load the policy, serve stdin (or ``export ...``: export it)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["export"]:
        from wam.deploy.export import main as export_main

        return export_main(argv[1:])
    parser = ArgumentParser(
        prog="python -m wam.deploy",
        description="Joint targets for Baxter from a trained holding policy: JSON lines on "
                    "stdin (joint_angles, skeleton in the base frame), JSON lines on stdout.")
    parser.add_argument("--policy", required=True,
                        help="a run directory (final_model.zip + config.yaml), a .zip, or an "
                             ".onnx export (python -m wam.deploy export)")
    parser.add_argument("--config", default=None,
                        help="the run's config.yaml (default: the one beside the policy)")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    try:
        controller = HoldingController.load(args.policy, args.config)
    except Exception as error:  # any load failure is one line at the CLI boundary
        print(f"error: cannot load the policy: {_one_line(error)}", file=sys.stderr)
        return 2
    try:
        return serve(controller, sys.stdin.buffer, sys.stdout, sys.stderr)
    except BrokenPipeError:  # the reader left (``| head -1``): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE


if __name__ == "__main__":
    sys.exit(main())
