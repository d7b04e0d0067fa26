"""Run a chain's stages as subprocesses on a few slots at once (``wam.reproduce --jobs``).

Each stage is one ``python`` process (a training run, an evaluation, a transport …). A process
is deterministic on its own, so running two at once changes only wall times, never a number:
on the 2-core machine one training process keeps the cores ~1.4 of 2 busy (its PPO update,
online evaluation and start-up are serial), and a second process fills the gaps (measured:
two wide trainings at once finish in 0.79 of their serial time, three in 0.77). Side by side,
the chain has each process keep its envs in-process (``wam.reproduce.IN_PROCESS_TRAIN``), one
core each: two such trainings at once take 0.86 of two with subprocess envs, three no less
than two.

Two rules keep concurrent stages from racing:

- stages that name the same ``folder`` (a run folder: its ``eval/`` files, ``transport.csv``
  and ``eval/meta.json`` are read, updated and written by each) run one at a time, in the
  order they were added;
- a stage's ``then`` runs when it has finished and returns the stages that can start only
  then (``join``: when all of a group have finished, e.g. the evaluations of an experiment
  whose runs are found on disk once all of them are trained).

With one slot the stages run in order with their output on the console, as a plain chain; with
more, each writes its output to a log file and the console gets one line per start and end.
"""

from __future__ import annotations

import re
import subprocess
import sys
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

POLL_S = 0.2
"""How often the running stages are polled, s (negligible beside stages of seconds to minutes)."""
LOG_TAIL = 20
"""Lines of a failed stage's log shown on the console."""


@dataclass
class Stage:
    """One process of a chain.

    Attributes:
        name: the timing key (stages of one name add up, e.g. ``evaluate grid``).
        args: the arguments after ``python``.
        folder: stages of the same folder run one at a time, in order (None: no constraint).
        then: called when the stage has finished; returns the stages to add.
    """

    name: str
    args: list[str]
    folder: str | None = None
    then: Callable[[], list[Stage]] | None = field(default=None, repr=False)


def join(stages: list[Stage], then: Callable[[], list[Stage]]) -> list[Stage]:
    """``stages``, with ``then`` called once all of them have finished (its stages added then).

    Args:
        stages: the group (their own ``then`` is replaced).
        then: returns the stages that need the whole group.

    Returns:
        ``stages``; with no stage, ``then``'s stages at once.
    """
    if not stages:
        return then()
    left = [len(stages)]

    def done() -> list[Stage]:
        left[0] -= 1
        return then() if left[0] == 0 else []

    for stage in stages:
        stage.then = done
    return stages


@dataclass
class _Running:
    stage: Stage
    process: subprocess.Popen
    start: float
    log: Path | None
    handle: IO[bytes] | None


def run_stages(stages: list[Stage], jobs: int, timings: dict[str, float], cwd: Path,
               logs: Path | None = None) -> None:
    """Run ``stages`` (and those their ``then`` add) on ``jobs`` slots; add each stage's wall
    time to ``timings[name]``.

    Args:
        stages: in the order to start them (first come, first started, folders permitting).
        jobs: how many run at once (1: in order, output on the console).
        timings: stage name → summed wall time, s (updated in place, also on failure).
        cwd: the working directory of every stage.
        logs: the folder of the stages' log files when ``jobs > 1`` (required then).

    Raises:
        ValueError: ``jobs < 1``, or ``jobs > 1`` without ``logs``.
        SystemExit: a stage failed (the others are stopped); the message names it and its log.
    """
    if jobs < 1:
        raise ValueError(f"jobs={jobs} is not allowed; allowed: an integer >= 1")
    if jobs > 1 and logs is None:
        raise ValueError("jobs > 1 needs a folder for the stages' logs")
    pending: deque[Stage] = deque(stages)
    running: list[_Running] = []
    started = 0
    try:
        while pending or running:
            while len(running) < jobs:
                stage = _next(pending, {r.stage.folder for r in running} - {None})
                if stage is None:
                    break
                started += 1
                running.append(_start(stage, started, jobs, cwd, logs))
            time.sleep(POLL_S)
            for item in [r for r in running if r.process.poll() is not None]:
                running.remove(item)
                pending.extend(_finish(item, timings, jobs))
    finally:
        for item in running:  # only after a failure or an interrupt
            item.process.terminate()
            item.process.wait()
            if item.handle:
                item.handle.close()


def _next(pending: deque[Stage], busy: set[str | None]) -> Stage | None:
    """Remove and return the first pending stage whose folder is free (None if none is)."""
    for stage in pending:
        if stage.folder is None or stage.folder not in busy:
            pending.remove(stage)
            return stage
        busy = busy | {stage.folder}  # a later stage of this folder waits for this one
    return None


def _start(stage: Stage, number: int, jobs: int, cwd: Path, logs: Path | None) -> _Running:
    print(f"[reproduce] {stage.name}: {' '.join(stage.args)}", flush=True)
    log = handle = None
    if jobs > 1:
        assert logs is not None
        logs.mkdir(parents=True, exist_ok=True)
        slug = re.sub(r"[^A-Za-z0-9]+", "-", stage.name).strip("-")
        log = logs / f"{number:03d}-{slug}.log"
        handle = log.open("wb")
        print(f"[reproduce]   log: {log}", flush=True)
    process = subprocess.Popen([sys.executable, *stage.args], cwd=cwd, stdout=handle,
                               stderr=subprocess.STDOUT if handle else None)
    return _Running(stage, process, time.perf_counter(), log, handle)


def _finish(item: _Running, timings: dict[str, float], jobs: int) -> list[Stage]:
    """Account for a finished stage; its ``then`` stages, or SystemExit if it failed."""
    seconds = time.perf_counter() - item.start
    timings[item.stage.name] = timings.get(item.stage.name, 0.0) + seconds
    if item.handle:
        item.handle.close()
    code = item.process.returncode
    if code != 0:
        if item.log is not None:
            tail = item.log.read_text(errors="replace").splitlines()[-LOG_TAIL:]
            print("\n".join(tail), file=sys.stderr)
        where = f" (log: {item.log})" if item.log else ""
        raise SystemExit(f"[reproduce] stage {item.stage.name!r} failed with exit code "
                         f"{code}{where}")
    if jobs > 1:
        print(f"[reproduce] done {item.stage.name} in {seconds:.1f} s", flush=True)
    return item.stage.then() if item.stage.then else []
