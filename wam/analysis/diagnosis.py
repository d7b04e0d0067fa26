"""Table of the diagnosis runs (docs/diagnosis.md): what each switch does to the use of perception.

    python -m wam.analysis.diagnosis runs     # every run below runs/ whose experiment starts diag_

For every complete run with ``eval/generalization.csv`` (``python -m wam.evaluate
"run_dir='RUN'" protocols=[generalization] generalization=drift``): its switches (the config
keys that differ from the defaults), the training episodes, the closed-loop, open-loop and
shuffled success on the grid's conditions, and the critic's explained variance at the end of
training (mean of the last 10 % of updates, from the run's TensorBoard log).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pandas as pd
from omegaconf import OmegaConf

from wam.commands import ArgumentParser
from wam.config import Config, load_run_config
from wam.protocols.generalization import summarise

SHOWN = ("obs.name", "domain.name", "domain.square", "domain.curriculum", "algo.obs_norm",
         "algo.critic", "algo.memory", "algo.n_steps", "algo.batch_size", "algo.n_epochs",
         "algo.ent_coef", "algo.initial_std", "algo.learning_rate", "algo.lr_schedule",
         "env.action_scale", "env.action")


def explained_variance(run: Path) -> float:
    """Mean ``train/explained_variance`` over the last 10 % of the run's updates (NaN if none)."""
    from tensorboard.backend.event_processing.event_accumulator import (  # type: ignore[import-untyped]
        EventAccumulator,
    )

    values: list[float] = []
    for d in sorted((run / "tb").glob("*")):
        acc = EventAccumulator(str(d))
        acc.Reload()
        if "train/explained_variance" in acc.Tags()["scalars"]:
            values += [e.value for e in acc.Scalars("train/explained_variance")]
    if not values:
        return float("nan")
    tail = values[-max(1, len(values) // 10):]
    return float(sum(tail) / len(tail))


def switches(cfg: dict[Any, Any]) -> str:
    """The shown keys whose value differs from the schema's default, as ``key=value``."""
    default = OmegaConf.to_container(OmegaConf.structured(Config))
    out = []
    for key in SHOWN:
        value: Any = cfg
        ref: Any = default
        for part in key.split("."):
            value = (value or {}).get(part) if isinstance(value, dict) else None
            ref = (ref or {}).get(part) if isinstance(ref, dict) else None
        if value != ref or key in ("obs.name", "domain.name"):
            name = key.split(".")[0] if key.endswith(".name") else key.split(".")[-1]
            out.append(f"{name}={value}")
    return " ".join(out)


def table(root: Path) -> pd.DataFrame:
    """One row per diagnosis run and condition."""
    rows = []
    for csv in sorted(root.rglob("eval/generalization.csv")):
        run = csv.parent.parent
        loaded = OmegaConf.to_container(load_run_config(run / "config.yaml"))
        assert isinstance(loaded, dict)
        cfg = loaded
        if not str(cfg.get("experiment", "")).startswith("diag_"):
            continue
        for _, s in summarise(pd.read_csv(csv)).iterrows():
            rows.append({
                "experiment": cfg["experiment"], "switches": switches(cfg),
                "episodes": cfg["train"]["episodes"], "condition": s["condition"],
                "closed %": s["success_closed"], "open %": s.get("success_open"),
                "shuffled %": s.get("success_shuffled"), "closed − open": s.get("gap_open"),
                "closed − shuffled": s.get("gap_shuffled"),
                "Γ closed": s["linking_closed"], "EV": explained_variance(run)})
    return pd.DataFrame(rows)


def markdown(frame: pd.DataFrame) -> str:
    """A pipe table; floats with two decimals, missing values as ``–``."""
    def cell(v: object) -> str:
        if v is None or (isinstance(v, float) and v != v):   # no controls run: no value
            return "–"
        return f"{v:.2f}" if isinstance(v, float) else str(v)
    lines = ["| " + " | ".join(frame.columns) + " |", "|" + "---|" * len(frame.columns)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |"
              for row in frame.itertuples(index=False)]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Print the markdown table of the diagnosis runs below ``runs``.

    Args:
        argv: the arguments (default ``sys.argv[1:]``).

    Returns:
        The exit code: 0, or 2 for a bad argument or a folder without diagnosis runs.
    """
    parser = ArgumentParser(prog="python -m wam.analysis.diagnosis",
                            description=__doc__.split("\n")[0])
    parser.add_argument("runs", type=Path)
    args = parser.parse_args(argv)
    frame = table(args.runs)
    if frame.empty:
        print(f"error: runs={args.runs} holds no evaluated diag_* run; give a folder of runs "
              "whose experiment starts with diag_, evaluated with protocols=[generalization]",
              file=sys.stderr)
        return 2
    print(markdown(frame))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
