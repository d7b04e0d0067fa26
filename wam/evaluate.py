"""The paper's evaluation protocols for a trained run.

``python -m wam.evaluate "run_dir='runs/.../seed=0'"`` (quote a path that contains ``=``).

Protocols (all with the deterministic policy, 10 steps, random placement in the square):
- ``success`` (Table II): bodies standard / slim / stout, ``batches`` × ``episodes``, waves;
  success = final Γ > Γ_ref. A horizontal run is scored on its own scenario with the same
  bodies (``horizontal`` — the standard body —, ``horizontal-slim``, ``horizontal-stout``).
- ``floating``: the fixed, tilted humanoid, same protocol.
- ``noise`` (Fig. 8): σ ∈ ``sigmas`` on the standard body, Γ after every step.
- ``pictures``: Fig. 4 matrices of one episode and rendered final holds (Fig. 7).
- ``generalization``: the grid of ``conf/generalization/`` with the open-loop and shuffled
  controls (``wam.protocols.generalization``), and the scripted hold's Γ per condition.
- ``video``: the pictures' episodes as MP4 + looping GIF, ``eval/videos/``
  (``wam.protocols.video``); not in the default list: ``"protocols=[video]"``.
- ``water``: the success (and floating) conditions in every other water model than the run's
  (``wam.sim.water``), same seeds, ``eval/water.csv``; not in the default list.
Every protocol but ``generalization`` runs the paper's test domain whatever the run was trained
on (placement in the square and wave phase only). The protocols are ``wam.protocols`` (one
module each, the table ``PROTOCOLS``; ``evaluate_run``); this module is the command line.
Results go to ``<run_dir>/eval/`` (written atomically); ``run_dir`` may also be a folder of runs
(every complete run below it is evaluated). Seeds are fixed, so results are deterministic.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import hydra
from omegaconf import DictConfig

from wam.agents.manifest import resolve_policy
from wam.agents.storage import PolicyFileError
from wam.cli import run_checked
from wam.config import EVAL_PROTOCOLS, EvalConf, register_schemas, validate_eval
from wam.protocols.common import (  # noqa: F401  (re-exported: the analyses, benchmarks)
    NOISE_SEED,
    PICTURE_SEED,
    SUCCESS_SEED,
    env_kwargs,
    load_run,
)
from wam.protocols.evaluation import evaluate_run
from wam.protocols.success import (  # noqa: F401  (re-exported: the analyses)
    floating_conditions,
    success_draws,
    success_protocol,
    success_seed,
    table_conditions,
)

PROTOCOLS = EVAL_PROTOCOLS

register_schemas()


def find_runs(path: Path) -> list[Path]:
    """Complete run directories at or below ``path`` (those with ``summary.json``)."""
    if (path / "summary.json").exists():
        return [path]
    return sorted(p.parent for p in path.rglob("summary.json") if ".sweeps" not in p.parts)


@hydra.main(config_path="../conf", config_name="evaluate", version_base="1.3")
def main(ecfg: DictConfig) -> None:
    """Hydra entry point: evaluate every complete run at or below ``run_dir``."""
    bad = [p for p in ecfg.protocols if p not in PROTOCOLS]
    if bad:
        print(f"error: protocols={bad[0]!r} is not known; allowed: {', '.join(PROTOCOLS)}",
              file=sys.stderr)
        sys.exit(2)
    try:
        run_dir = resolve_policy(ecfg.run_dir) if ecfg.run_dir is not None else None
    except ValueError:
        run_dir = None
    if run_dir is None or not run_dir.exists():
        print(f"error: run_dir={ecfg.run_dir!r} does not exist; give a run directory, a "
              f"folder of runs (e.g. run_dir=runs/ablation) or a shipped policy's name "
              f"(reports/policies.json)", file=sys.stderr)
        sys.exit(2)
    runs = find_runs(run_dir)
    if not runs:
        print(f"error: no complete run (with summary.json) under {ecfg.run_dir}; train first: "
              f"python -m wam.run", file=sys.stderr)
        sys.exit(2)
    for run in runs:
        t = time.perf_counter()
        try:
            out = evaluate_run(run, ecfg)
        except PolicyFileError as err:
            print(f"error: cannot load the policy: {err}", file=sys.stderr)
            sys.exit(2)
        print(f"evaluated {run} in {time.perf_counter() - t:.0f} s -> {out}")


if __name__ == "__main__":
    run_checked(main, "evaluate", EvalConf, validate_eval)
