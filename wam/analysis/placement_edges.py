"""Where episodes fail: success by where the person ends up (docs/extrapolation.md).

    python -m wam.analysis.placement_edges reports/runs/wide --obs wl     # the drift conditions
    python -m wam.analysis.placement_edges reports/runs/wide --obs wl --conditions e_drift e_far
    python -m wam.analysis.placement_edges reports/runs/ablation --obs wl --table2   # Table II
    python -m wam.analysis.placement_edges --reach -0.3 0.25 0.3   # a hold at x = ... m?

For every complete run below the folder that has ``eval/generalization.csv`` and the given
observation mode: the closed-loop episodes of each condition joined with what the domain drew
for them (``wam.protocols.generalization.episode_draws``, replayed from the episodes' reset
seeds), binned by the person's final placement along x (the placement offset plus the drift; +
is away from the robot), success pooled over the runs' episodes. Beside them the same bins over
the runs' own training episodes (``episodes.csv``, the last third: the stochastic policy late in
training, every draw of the training domain; runs whose ``episodes.csv`` records no draws, as
those of the paper's domain, have no such column). The runs must have been evaluated on
``conf/generalization/default.yaml`` (its order fixes the seeds).

``--table2``: the same bins for the success and floating protocols' episodes
(``eval/success.csv``, Table II's conditions, placement in the paper's square, no drift), the
draws replayed by ``wam.protocols.success.success_draws``; one column per condition.

``--reach X ...``: at placement offsets ``(X, 0)`` of the paper's test body, still, the
scripted hold's physical Γ and the best mirrored pose a search finds (``wam.protocols.reach``, as
``wam.calibrate`` runs it on the grid): whether *any* hold exists where a drift leaves the
person. About 20 s per offset.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd
from omegaconf import DictConfig, OmegaConf

from wam.commands import ArgumentParser
from wam.config import load_run_config
from wam.envs.domain import Domain
from wam.protocols.generalization import GRID_SEED, episode_draws, load_grid

ROOT = Path(__file__).resolve().parents[2]
GRID = ROOT / "conf" / "generalization" / "default.yaml"
BANDS = (-1.0, -0.25, -0.20, -0.15, -0.10, 0.10, 0.15, 0.20, 0.25, 1.0)
"""Edges of the final-x bands, m (the paper's square is ±0.20 m, `wide`'s ±0.25 m)."""


def final_x(frame: pd.DataFrame) -> pd.Series:
    """The person's placement along x after the drift (m): offset plus the drift's x part."""
    return frame["offset_x"] + frame["drift_dx"]


def banded(frame: pd.DataFrame) -> pd.DataFrame:
    """Success (%) and episodes per final-x band of ``frame`` (columns ``offset_x``,
    ``drift_dx``, ``success``)."""
    bands = pd.cut(final_x(frame), list(BANDS))
    out = frame.groupby(bands, observed=False)["success"].agg(["mean", "count"])
    return out.assign(mean=100.0 * out["mean"]).rename(columns={"mean": "success",
                                                                "count": "episodes"})


def runs_with(root: Path, obs: str, csv_name: str = "generalization.csv") -> list[Path]:
    """Complete runs below ``root`` of observation mode ``obs`` with ``eval/<csv_name>``."""
    out = []
    for csv in sorted(root.rglob(f"eval/{csv_name}")):
        run = csv.parent.parent
        if (run / "summary.json").exists() and load_run_config(run / "config.yaml").obs.name == obs:
            out.append(run)
    return out


def table2_draws(cfg: DictConfig, rows: pd.DataFrame) -> pd.DataFrame:
    """The replayed draws of a run's ``success.csv`` rows: each protocol call's conditions in
    its order (the order fixes the seeds), batches and episodes as the rows have them."""
    from wam.protocols.success import floating_conditions, success_draws, table_conditions

    groups = [table_conditions(str(cfg.scenario.name))]
    if cfg.scenario.name == "upright":
        groups.append(floating_conditions())
    frames = []
    for group in groups:
        mine = rows[rows["condition"].isin(list(group))]
        if len(mine):
            frames.append(success_draws(cfg, group, int(mine["batch"].max()) + 1,
                                        int(mine["episode"].max()) + 1))
    return pd.concat(frames, ignore_index=True)


def noise_episodes(cfg: DictConfig, noise: pd.DataFrame) -> pd.DataFrame:
    """The σ = 0 episodes of a run's ``noise.csv`` (the Fig. 8 protocol) with their final Γ,
    success (final Γ above the run's ``env.linking_ref``) and replayed draws."""
    from wam.agents.factory import fresh_draws
    from wam.protocols.common import NOISE_SEED, env_kwargs

    final = noise[noise["sigma"] == 0.0].groupby("episode")["linking"].last()
    draws = fresh_draws(env_kwargs(cfg, noise_sigma=0.0, body="standard"), NOISE_SEED,
                        int(final.index.max()) + 1)
    return pd.DataFrame({"episode": final.index, "final_linking": final.to_numpy(),
                         "success": (final.to_numpy() > cfg.env.linking_ref).astype(int),
                         "offset_x": [draws[k]["offset_x"] for k in final.index],
                         "drift_dx": [draws[k]["drift_dx"] for k in final.index]})


NOISE_COLUMN = "noise σ = 0"


def table2_episodes(runs: list[Path]) -> dict[str, pd.DataFrame]:
    """Per Table II condition, the runs' ``success.csv`` episodes joined with their draws,
    pooled, and the noise protocol's σ = 0 episodes (``NOISE_COLUMN``) where runs have them."""
    pooled: dict[str, list[pd.DataFrame]] = {}
    for run in runs:
        cfg = load_run_config(run / "config.yaml")
        rows = pd.read_csv(run / "eval" / "success.csv")
        draws = table2_draws(cfg, rows)
        joined = draws.merge(rows, on=["condition", "batch", "episode"], validate="one_to_one")
        for name, frame in joined.groupby("condition", sort=False):
            pooled.setdefault(str(name), []).append(frame)
        if (run / "eval" / "noise.csv").exists():
            noise = pd.read_csv(run / "eval" / "noise.csv")
            pooled.setdefault(NOISE_COLUMN, []).append(noise_episodes(cfg, noise))
    return {name: pd.concat(frames, ignore_index=True) for name, frames in pooled.items()}


def final_linking_summary(episodes: pd.DataFrame, inner: float = 0.15) -> str:
    """Mean final Γ of the held and the failed ``episodes``, and of those placed within
    ``±inner`` m along x: what moves a protocol's mean final Γ."""
    held = episodes[episodes["success"] == 1]["final_linking"]
    failed = episodes[episodes["success"] == 0]["final_linking"]
    near = episodes[final_x(episodes).abs() <= inner]["final_linking"]
    return (f"mean final Γ: held {held.mean():.2f} ({len(held)}), failed {failed.mean():.2f} "
            f"({len(failed)}), within ±{inner:.2f} m {near.mean():.2f} ({len(near)}), "
            f"all {episodes['final_linking'].mean():.2f} ({len(episodes)})")


def print_bands(columns: dict[str, pd.DataFrame]) -> None:
    """The bands of every column as one markdown table: success % (episodes)."""
    print("| final x (m) | " + " | ".join(columns) + " |")
    print("|---|" + "---|" * len(columns))
    for band in next(iter(columns.values())).index:
        cells = [f"{t.loc[band, 'success']:.0f} ({t.loc[band, 'episodes']})"
                 if t.loc[band, "episodes"] else "–" for t in columns.values()]
        print(f"| {band} | " + " | ".join(cells) + " |")


def reach_along_x(offsets: list[float], maxiter: int | None = None) -> pd.DataFrame:
    """Per offset ``(x, 0)`` (m): the scripted hold's physical Γ and the searched pose's
    kinematic Γ and penetration on the paper's still test body (``wam.protocols.reach``;
    ``maxiter``: its generations, default ``wam.protocols.reach.MAXITER`` as the calibration)."""
    from wam.protocols.reach import MAXITER, best_hold, condition_env, scripted_linking

    rows = []
    for x in offsets:
        env = condition_env(Domain(offset=(x, 0.0)))
        scripted = scripted_linking(env, [x, 0.0], GRID_SEED)
        env.reset(seed=GRID_SEED, options={"offset": [x, 0.0]})
        found = best_hold(env, maxiter=maxiter or MAXITER)
        env.close()
        rows.append({"x": x, "scripted": scripted, "searched": found.linking,
                     "penetration_mm": 1000.0 * found.penetration})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    """Print the table the arguments ask for (see the module docstring).

    Args:
        argv: the arguments (default ``sys.argv[1:]``).

    Returns:
        The exit code: 0, or 2 for a bad argument or a folder without such runs.
    """
    parser = ArgumentParser(prog="python -m wam.analysis.placement_edges",
                            description=__doc__.split("\n")[0])
    parser.add_argument("root", type=Path, nargs="?")
    parser.add_argument("--obs", default="wl")
    parser.add_argument("--conditions", nargs="*", default=None,
                        help="grid conditions (default: those with a drift)")
    parser.add_argument("--table2", action="store_true",
                        help="Table II's episodes (eval/success.csv) instead of the grid's")
    parser.add_argument("--reach", nargs="+", type=float, default=None, metavar="X",
                        help="search for a hold at these offsets along x (m) instead")
    args = parser.parse_args(argv)
    if args.reach is not None:
        print("| x (m) | scripted Γ | searched Γ | penetration (mm) |\n|---|---|---|---|")
        for r in reach_along_x(args.reach).itertuples():
            print(f"| {r.x:+.2f} | {r.scripted:.2f} | {r.searched:.2f} | "
                  f"{r.penetration_mm:.1f} |")
        return 0
    if args.root is None:
        parser.error("give a runs folder, or --reach X ...")
    if args.table2:
        runs = runs_with(args.root, args.obs, "success.csv")
        if not runs:
            print(f"error: {args.root} holds no complete {args.obs} run with eval/success.csv; "
                  "give a folder of runs evaluated with protocols=[success]", file=sys.stderr)
            return 2
        print(f"{len(runs)} runs ({args.obs}) below {args.root}; Table II: success % (episodes) "
              "by the placement along x, m (+: away from the robot)\n")
        episodes = table2_episodes(runs)
        print_bands({name: banded(frame) for name, frame in episodes.items()})
        if NOISE_COLUMN in episodes:
            print(f"\n{NOISE_COLUMN}, {final_linking_summary(episodes[NOISE_COLUMN])}")
        return 0
    grid = load_grid(OmegaConf.load(GRID).conditions)
    names = args.conditions or [n for n, c in grid.items() if c.domain.drift_prob > 0.0]
    unknown = [n for n in names if n not in grid]
    if unknown:
        print(f"error: --conditions {' '.join(unknown)}: not in {GRID.name}; allowed: "
              f"{', '.join(grid)}", file=sys.stderr)
        return 2
    runs = runs_with(args.root, args.obs)
    if not runs:
        print(f"error: {args.root} holds no complete {args.obs} run with "
              "eval/generalization.csv; give a folder of runs evaluated with "
              "protocols=[generalization]", file=sys.stderr)
        return 2
    columns: dict[str, pd.DataFrame] = {}
    for name in names:
        frames = []
        for run in runs:
            rows = pd.read_csv(run / "eval" / "generalization.csv")
            closed = rows[(rows["condition"] == name) & (rows["feed"] == "closed")]
            draws = episode_draws(load_run_config(run / "config.yaml"), grid, name, len(closed))
            frames.append(closed.merge(draws, on="episode", validate="one_to_one"))
        columns[name] = banded(pd.concat(frames))
    training = []
    for run in runs:
        episodes = pd.read_csv(run / "episodes.csv")
        if {"offset_x", "drift_dx"} <= set(episodes.columns):  # runs of a recording domain
            training.append(episodes[episodes["episode"] > 2 * episodes["episode"].max() / 3])
    if training:
        columns["training (last third)"] = banded(pd.concat(training))
    print(f"{len(runs)} runs ({args.obs}) below {args.root}; success % (episodes) by the final "
          "placement along x, m (+: away from the robot)\n")
    print_bands(columns)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
