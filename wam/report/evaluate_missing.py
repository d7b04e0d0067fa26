"""The evaluations the report's figures need, run where a run lacks them (``python -m
wam.report``, unless ``--no-evaluate``).

Over the runs of the compared training condition (``stats.select_runs``: upright, standard
body, σ = 0 by default): ``success`` and ``floating`` on every run (Table II, floating, the
summary's ordering; both write ``success.csv``, so they always run together), ``noise`` on every
W+L run (Fig. 8, the summary's noise rows), ``pictures`` on the W+L run the page shows (Fig. 4,
Fig. 7; ``page.primary_eval_dir``: the lowest seed).

An evaluation is there when its files are in the run's ``eval/`` and the last call of
``eval/meta.json`` (``wam.provenance.eval_calls``) that wrote them ran it with at least the
budget asked (a 5 × 100 evaluation serves a quick look; a quick one does not serve the paper's
budget and is redone). The missing ones run as ``python -m wam.evaluate`` processes, one per
run, ``jobs`` at a time (``wam.stages``), with a progress line as each ends.
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from wam.protocols import PROTOCOLS, runs_on
from wam.provenance import eval_calls
from wam.stages import Stage, run_stages

from .stats import select_runs


@dataclass(frozen=True)
class Budget:
    """How many episodes an evaluation runs: ``batches`` of the success protocols, ``episodes``
    per batch (per σ for ``noise``), as ``wam.evaluate``'s keys."""

    batches: int
    episodes: int

    def text(self) -> str:
        """``5 × 100``."""
        return f"{self.batches} × {self.episodes}"


BUDGETS = {"paper": Budget(5, 100), "quick": Budget(1, 20)}
"""Named budgets of ``--budget``: the paper's protocol (the default) and a quick look."""
SUCCESS = ("success", "floating")
"""The protocols that write ``success.csv`` (a call of one of them rewrites the file)."""
MODEL = "final_model.zip"
"""What ``wam.evaluate`` loads: a run without it is reported as it is."""


def parse_budget(text: str) -> Budget:
    """A budget by name (``paper``, ``quick``) or as ``BxE`` (e.g. ``2x50``); ValueError for
    anything else or a count below 1."""
    if text in BUDGETS:
        return BUDGETS[text]
    match = re.fullmatch(r"(\d+)[x×](\d+)", text.strip())
    if not match or min(int(match[1]), int(match[2])) < 1:
        raise ValueError(f"{text!r} is not a budget")
    return Budget(int(match[1]), int(match[2]))


@dataclass(frozen=True)
class Evaluation:
    """One ``wam.evaluate`` call the report needs: the ``run`` folder (relative to the runs
    root) and the ``protocols`` it runs, in ``PROTOCOLS``' order."""

    run: str
    protocols: tuple[str, ...]


def last_call(calls: Sequence[Mapping[str, Any]], names: Iterable[str]) -> Mapping[str, Any]:
    """The latest call that ran any of ``names`` (``{}`` if none)."""
    names = set(names)
    return next((c for c in reversed(calls) if names & set(c.get("protocols") or ())), {})


def _covers(call: Mapping[str, Any], budget: Budget, batches: bool = True) -> bool:
    try:
        return (int(call["episodes"]) >= budget.episodes
                and (not batches or int(call["batches"]) >= budget.batches))
    except (KeyError, TypeError, ValueError):
        return False


def missing(eval_dir: Path, wanted: Iterable[str], budget: Budget,
            scenario: str = "upright") -> tuple[str, ...]:
    """Which of ``wanted`` (protocol names) a run's ``eval/`` (which need not exist) lacks at
    ``budget``, in ``PROTOCOLS``' order (module docstring); never one that does not run on the
    run's ``scenario``; ``success`` and ``floating`` both when either is missing."""
    wanted = [n for n in PROTOCOLS if n in set(wanted) and runs_on(n, scenario)]
    calls = eval_calls(eval_dir)
    out: set[str] = set()
    for name in wanted:
        if name in SUCCESS:
            call = last_call(calls, SUCCESS)
            ok = name in (call.get("protocols") or ()) and _covers(call, budget)
        else:
            call = last_call(calls, [name])
            ok = bool(call) and (name != "noise" or _covers(call, budget, batches=False))
        if not (ok and all(any(eval_dir.glob(f.rstrip("/"))) for f in PROTOCOLS[name].files)):
            out |= {n for n in wanted if n in SUCCESS} if name in SUCCESS else {name}
    return tuple(n for n in PROTOCOLS if n in out)


def wanted_protocols(runs: pd.DataFrame, scenario: str = "upright", body: str = "standard",
                     sigma: float = 0.0) -> dict[str, tuple[str, ...]]:
    """What the paper's figures read from each of the complete ``runs`` of the compared
    training condition: ``{path: protocols}`` (module docstring)."""
    runs = select_runs(runs, scenario, body, sigma)
    out: dict[str, tuple[str, ...]] = {str(p): SUCCESS for p in sorted(runs["path"])}
    wl = runs[runs["obs"] == "wl"]
    for path in wl["path"]:
        out[str(path)] = (*SUCCESS, "noise")
    if len(wl):
        first = wl.sort_values(["seed", "path"]).iloc[0]
        out[str(first["path"])] = (*SUCCESS, "noise", "pictures")
    return out


def plan(root: Path, runs: pd.DataFrame, budget: Budget, scenario: str = "upright",
         body: str = "standard", sigma: float = 0.0) -> tuple[list[Evaluation], list[str]]:
    """The evaluations missing under ``root`` for the report, one per run that lacks any, and
    the runs that lack one but cannot be evaluated (no ``final_model.zip``: e.g. the compact
    runs published in ``reports/runs``)."""
    by_path = runs.set_index("path")
    out, without_model = [], []
    for path, wanted in wanted_protocols(runs, scenario, body, sigma).items():
        todo = missing(root / path / "eval", wanted, budget, str(by_path.loc[path, "scenario"]))
        if todo and (root / path / MODEL).is_file():
            out.append(Evaluation(path, todo))
        elif todo:
            without_model.append(path)
    return out, without_model


def command(run_dir: Path, evaluation: Evaluation, budget: Budget, n_envs: int) -> list[str]:
    """The arguments after ``python`` of one evaluation (``vec_env=dummy``: side by side)."""
    return ["-m", "wam.evaluate", f"run_dir='{run_dir}'",
            f"protocols=[{','.join(evaluation.protocols)}]", f"batches={budget.batches}",
            f"episodes={budget.episodes}", f"n_envs={n_envs}", "vec_env=dummy"]


def run(root: Path, evaluations: Sequence[Evaluation], budget: Budget, n_envs: int = 8,
        jobs: int = 2) -> dict[str, float]:
    """Run ``evaluations`` (``plan``'s) ``jobs`` at a time, a progress line as each ends;
    returns the wall time per stage name (s). SystemExit when one fails (its log's tail is
    printed)."""
    timings: dict[str, float] = {}
    if not evaluations:
        return timings
    done = [0]

    def progress(evaluation: Evaluation) -> Callable[[], list[Stage]]:
        def then() -> list[Stage]:
            done[0] += 1
            print(f"[report] evaluation {done[0]}/{len(evaluations)} done: {evaluation.run} "
                  f"({', '.join(evaluation.protocols)})", flush=True)
            return []
        return then

    longest = sorted(evaluations, key=lambda e: -len(e.protocols))  # stable: paths in order
    stages = [Stage("evaluate", command((root / e.run).resolve(), e, budget, n_envs),
                    folder=e.run, then=progress(e)) for e in longest]
    with tempfile.TemporaryDirectory(prefix="wam-report-logs-") as logs:
        run_stages(stages, jobs, timings, Path.cwd(), Path(logs) if jobs > 1 else None)
    return timings


def budget_line(root: Path, runs: pd.DataFrame, budget: Budget | None, ran: int,
                scenario: str = "upright", body: str = "standard", sigma: float = 0.0) -> str:
    """The page's sentence on the evaluations: the ``budget`` asked (None: ``--no-evaluate``),
    what the complete ``runs``' ``eval/meta.json`` record per protocol, and how many were
    ``ran`` by this report."""
    found: dict[str, dict[str, int]] = {}
    for path, wanted in wanted_protocols(runs, scenario, body, sigma).items():
        calls = eval_calls(root / path / "eval")
        for name in wanted:
            call = last_call(calls, SUCCESS if name in SUCCESS else [name])
            if call and name in (call.get("protocols") or ()):
                e = call.get("episodes")
                key = ("" if name == "pictures" else f" at {e} episodes" if name == "noise"
                       else f" at {call.get('batches')} × {e}")
                found.setdefault(name, {}).setdefault(key, 0)
                found[name][key] += 1
    parts = [f"{name} " + ", ".join(f"{n} run{'s' if n > 1 else ''}{k}"
                                    for k, n in found[name].items())
             for name in PROTOCOLS if name in found]
    asked = ("none run (`--no-evaluate`)" if budget is None else
             f"budget {budget.text()} (batches × episodes; the paper's protocol: "
             f"{BUDGETS['paper'].text()}), {ran} evaluation{'s' if ran != 1 else ''} run by "
             "this report, the others found in the runs' `eval/`")
    return (f"Evaluations of this report: {asked}; recorded: "
            f"{'; '.join(parts) if parts else 'none'}.")
