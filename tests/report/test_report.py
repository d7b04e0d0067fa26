"""Tests of wam.report on a synthetic runs tree with known numbers."""

from __future__ import annotations

import dataclasses
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from wam.report import collect, missing_runs, parse_seeds, results_dict, write_report
from wam.report.__main__ import main
from wam.report.collect import TRANSPORT_COLUMNS
from wam.report.figures import (
    fig4_heatmaps,
    fig6a_reward,
    fig6b_online_eval,
    fig7_holds,
    fig8_noise,
)
from wam.report.page import load_holds, load_matrices
from wam.report.stats import load_paper_reference, reward_curves, smooth, success_table, t_interval
from wam.report.transport import transport_frames, transport_label, transport_table

REPO = Path(__file__).resolve().parents[2]
OBS = ("wl", "w", "pos")
SEEDS = (0, 1)
N_EPISODES = 300
EVAL_EVERY = 10
REWARD_BASE = {"wl": 1.0, "w": 0.6, "pos": 0.1}
ONLINE_PLATEAU = {"wl": 1.9, "w": 1.4, "pos": 0.3}
# Successful episodes (of 10) per batch, per condition: rates in % are 10x these.
SUCCESSES = {
    "standard": [10, 10, 9, 10, 10],  # 98 ± 4.0 (population s.d.)
    "slim": [9, 9, 9, 9, 9],  # 90 ± 0
    "stout": [8, 9, 10, 8, 10],  # 90 ± sqrt(80)
    "floating": [10, 10, 10, 10, 10],  # 100 ± 0
}
NOISE_SIGMAS = (0.0, 0.1)
NOISE_EPISODES = 4
HOLDS = {"standard": 1.93, "slim": 2.12, "stout": 1.61, "floating": 2.05}
# eval/transport.csv of wl seed 0: (task, self_support, body) -> (final_linking, gamma_success,
# held) per episode; the full-weight lift is written before the default one (50 %).
TRANSPORT = {
    ("drag", math.nan, "standard"): ([2.0, 1.9, 1.8, 1.7, 1.0], [1, 1, 1, 1, 0], [1, 1, 1, 0, 0]),
    ("drag", math.nan, "slim"): ([1.6, 1.7, 1.8, 1.9], [1, 1, 1, 1], [1, 1, 1, 1]),
    ("drag", math.nan, "stout"): ([0.9, 1.1], [0, 0], [0, 0]),  # second episode unstable (NaN)
    ("lift", 0.0, "standard"): ([1.6, 2.0, 1.2], [1, 1, 0], [0, 0, 0]),
    ("lift", 0.5, "standard"): ([1.6, 2.0, 1.2, 1.4], [1, 1, 0, 0], [0, 1, 0, 1]),
}
LIFT_HALF = "lift (self-support 50 %)"
LIFT_FULL = "lift (full weight)"


def reward(obs: str, seed: int, episode: np.ndarray) -> np.ndarray:
    """Known per-episode reward mean of the synthetic runs."""
    return (
        REWARD_BASE[obs] * (1 - np.exp(-episode / 80.0))
        + 0.1 * seed
        + 0.08 * np.sin(1.3 * episode + seed)
    )


def online(obs: str, seed: int, episode: np.ndarray) -> np.ndarray:
    """Known online-evaluation linking of the synthetic runs."""
    return ONLINE_PLATEAU[obs] * (1 - np.exp(-episode / 60.0)) + 0.1 * seed


def noise_mean(sigma: float, step: np.ndarray) -> np.ndarray:
    """Known mean over episodes of the synthetic noise evaluation."""
    return 2.0 * (1 - np.exp(-step / 2.0)) * (1 - 0.3 * sigma)


def _write_run(run: Path, obs: str, seed: int, complete: bool = True) -> None:
    run.mkdir(parents=True)
    (run / "config.yaml").write_text(
        f"experiment: {run.parent.parent.name}\n"
        "scenario:\n  name: upright\nbody:\n  name: standard\n"
        f"obs: {obs}\nnoise:\n  sigma: 0.0\nseed: {seed}\nmotion:\n  name: waves\n"
    )
    ep = np.arange(1, N_EPISODES + 1)
    r = reward(obs, seed, ep)
    pd.DataFrame(
        {
            "episode": ep,
            "timesteps": ep * 10,
            "reward_mean": r,
            "reward_sum": r * 10,
            "final_linking": 1.5 + 0.1 * np.sin(ep),
            "success": (np.sin(ep) > 0).astype(int),
            "wall_time": ep * 0.5,
        }
    ).to_csv(run / "episodes.csv", index=False)
    eps = np.arange(EVAL_EVERY, N_EPISODES + 1, EVAL_EVERY)
    pd.DataFrame(
        {"episode": eps, "linking": online(obs, seed, eps), "success_rate": 0.5, "n": 5}
    ).to_csv(run / "online_eval.csv", index=False)
    if complete:
        summary = {
            "scenario": "upright",
            "body": "standard",
            "obs": obs,
            "sigma": 0.0,
            "seed": seed,
            "motion": "waves",
            "episodes": N_EPISODES,
            "timesteps": N_EPISODES * 10,
            "success_rate": 0.9,
            "final_linking_mean": 1.9,
            "wall_time_s": 150.0 + seed,
            "git_commit": "abc123",
            "machine": "testbox",
            "versions": {"python": "3.11"},
        }
        (run / "summary.json").write_text(json.dumps(summary))


def _write_eval(ev: Path) -> None:
    ev.mkdir()
    rows = []
    for cond, per_batch in SUCCESSES.items():
        for b, k in enumerate(per_batch):
            for e in range(10):
                rows.append((cond, b, b * 10 + e, 1.8 if e < k else 1.2, int(e < k)))
    pd.DataFrame(
        rows, columns=["condition", "batch", "episode", "final_linking", "success"]
    ).to_csv(ev / "success.csv", index=False)
    rows = []
    steps = np.arange(11)
    for s in NOISE_SIGMAS:
        for e in range(NOISE_EPISODES):
            offset = 0.1 * (e - (NOISE_EPISODES - 1) / 2)  # sums to zero over episodes
            for st, v in zip(steps, noise_mean(s, steps) + offset, strict=True):
                rows.append((s, e, int(st), v))
    pd.DataFrame(rows, columns=["sigma", "episode", "step", "linking"]).to_csv(
        ev / "noise.csv", index=False
    )
    rng = np.random.default_rng(0)
    np.savez(
        ev / "matrices.npz",
        writhe_first=rng.normal(0, 0.01, (20, 14)),
        writhe_final=rng.normal(0, 0.05, (20, 14)),
        laplacian_first=rng.normal(0, 0.1, (38, 3)),
        laplacian_final=rng.normal(0, 0.1, (38, 3)),
        linking_first=np.float64(0.21),
        linking_final=np.float64(1.93),
    )
    (ev / "holds").mkdir()
    holds = {}
    for i, (cond, link) in enumerate(HOLDS.items()):
        img = np.zeros((120, 90, 3))
        img[..., 0] = np.linspace(0, 1, 90)[None, :]
        img[..., 2] = i / len(HOLDS)
        mpimg.imsave(ev / "holds" / f"{cond}.png", img)
        holds[cond] = {"linking": link, "image": f"holds/{cond}.png"}
    (ev / "holds.json").write_text(json.dumps(holds))
    (ev / "meta.json").write_text(
        json.dumps(
            {
                "command": "python -m wam.evaluate run=x",
                "git_commit": "abc123",
                "machine": "testbox",
                "wall_time_s": 42.0,
            }
        )
    )


def _transport_rows(columns: list[str] = TRANSPORT_COLUMNS) -> pd.DataFrame:
    """The rows of TRANSPORT as in eval/transport.csv, restricted to ``columns``."""
    rows = []
    for (task, support, body), (links, gammas, helds) in TRANSPORT.items():
        for k, (link, gamma, held) in enumerate(zip(links, gammas, helds, strict=True)):
            unstable = body == "stout" and k == 1
            robot = math.nan if unstable else 1.0
            human = math.nan if unstable else (0.9 if held else 0.3)
            rows.append((task, body, k, link, gamma, robot, human, human / robot, held, support,
                         math.nan, math.nan, "anchor"))
    return pd.DataFrame(rows, columns=TRANSPORT_COLUMNS)[columns]


def _write_transport(ev: Path) -> None:
    _transport_rows().to_csv(ev / "transport.csv", index=False)
    img = np.zeros((40, 120, 3))
    img[..., 1] = np.linspace(0, 1, 120)[None, :]
    mpimg.imsave(ev / "transport_drag_frames.png", img)  # default lift: rendering "failed"
    mpimg.imsave(ev / "transport_lift-full_frames.png", img)  # full weight: not shown
    mpimg.imsave(ev / "transport_drag.png", img[::-1])  # displacement plot: not copied


def build_runs(root: Path) -> Path:
    """Synthetic runs root: 3 obs × 2 complete seeds, 1 incomplete run, eval/ for wl seed 0."""
    exp = root / "ablation"
    for obs in OBS:
        for seed in SEEDS:
            _write_run(exp / f"upright-standard-{obs}-sigma0.0" / f"seed={seed}", obs, seed)
    _write_run(exp / "upright-standard-wl-sigma0.0" / "seed=2", "wl", 2, complete=False)
    _write_eval(exp / "upright-standard-wl-sigma0.0" / "seed=0" / "eval")
    _write_transport(exp / "upright-standard-wl-sigma0.0" / "seed=0" / "eval")
    return root


@pytest.fixture(scope="module")
def runs_root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_runs(tmp_path_factory.mktemp("runs"))


@pytest.fixture(scope="module")
def collection(runs_root: Path):
    return collect(runs_root)


@pytest.fixture(scope="module")
def paper():
    return load_paper_reference()


def _exit_code(argv: list[str]) -> int:
    """Exit code of the CLI, whether it returns or raises SystemExit (argparse errors)."""
    try:
        return main(argv)
    except SystemExit as exc:
        return int(exc.code)


def _pairs(entries: list[str]) -> set[tuple[str, int]]:
    out = set()
    for e in entries:
        m = re.match(r"upright-standard-(\w+)-sigma0\.0/seed=(\d+)", e)
        assert m, e
        out.add((m.group(1), int(m.group(2))))
    return out


def test_collect_finds_runs_and_flags_incomplete(collection) -> None:
    runs = collection.runs
    assert len(runs) == 7
    assert runs["complete"].sum() == 6
    bad = runs[~runs["complete"]]
    assert bad.iloc[0]["obs"] == "wl" and bad.iloc[0]["seed"] == 2
    assert "summary.json" in bad.iloc[0]["status"]
    assert set(runs["experiment"]) == {"ablation"}
    assert len(collection.episodes) == 6 * N_EPISODES  # incomplete run contributes nothing
    assert len(collection.online_eval) == 6 * (N_EPISODES // EVAL_EVERY)
    assert len(collection.success) == 4 * 5 * 10
    assert len(collection.noise) == len(NOISE_SIGMAS) * NOISE_EPISODES * 11
    assert set(collection.noise["sigma"]) == set(NOISE_SIGMAS)
    assert (collection.noise["train_sigma"] == 0.0).all()
    row = runs[(runs["obs"] == "wl") & (runs["seed"] == 0)].iloc[0]
    assert row["has_eval"] and row["eval_command"] == "python -m wam.evaluate run=x"
    assert row["wall_time_s"] == 150.0


def test_collect_transport(collection, runs_root: Path) -> None:
    tr = collection.transport
    assert len(tr) == sum(len(v[0]) for v in TRANSPORT.values())  # 18 episodes
    assert set(tr["path"]) == {"ablation/upright-standard-wl-sigma0.0/seed=0"}
    assert (tr["train_body"] == "standard").all() and (tr["obs"] == "wl").all()
    assert set(tr["body"]) == {"standard", "slim", "stout"}  # the transported body
    assert set(tr["task"]) == {"drag", "lift"}
    assert tr["robot_displacement"].isna().sum() == 1
    assert tr.loc[tr["task"] == "drag", "self_support"].isna().all()
    assert sorted(set(tr.loc[tr["task"] == "lift", "self_support"])) == [0.0, 0.5]
    empty = collect(runs_root, experiment="other").transport
    cols = {"task", "body", "held", "self_support", "train_body", "path"}
    assert empty.empty and cols <= set(empty.columns)
    frames = transport_frames(collection)
    assert set(frames) == {"drag"} and frames["drag"].name == "transport_drag_frames.png"


def test_collect_experiment_filter(runs_root: Path) -> None:
    assert collect(runs_root, experiment="other").runs.empty
    assert len(collect(runs_root, experiment="ablation").runs) == 7


def test_missing_runs(collection) -> None:
    missing = missing_runs(collection, OBS, [0, 1, 2])
    assert len(missing) == 3
    assert _pairs(missing) == {("wl", 2), ("w", 2), ("pos", 2)}
    wl = next(m for m in missing if "-wl-" in m)
    assert "incomplete" in wl
    assert missing_runs(collection, OBS, [0, 1]) == []
    assert _pairs(missing_runs(collection, ["pos"], [1, 4])) == {("pos", 4)}


def test_parse_seeds() -> None:
    assert parse_seeds("0-4") == [0, 1, 2, 3, 4]
    assert parse_seeds("3") == [3]
    assert parse_seeds("0,2-3") == [0, 2, 3]
    for bad in ("4-0", "a", "", "1,,2", "-1"):
        with pytest.raises(ValueError):
            parse_seeds(bad)


def test_success_table_hand_computed(collection, paper) -> None:
    table = success_table(collection.success, paper).set_index("condition")
    assert list(table.index) == ["standard", "slim", "stout", "floating"]
    assert table.loc["standard", "mean"] == pytest.approx(98.0)
    assert table.loc["standard", "std"] == pytest.approx(4.0)
    assert table.loc["slim", "mean"] == pytest.approx(90.0)
    assert table.loc["slim", "std"] == pytest.approx(0.0)
    assert table.loc["stout", "mean"] == pytest.approx(90.0)
    assert table.loc["stout", "std"] == pytest.approx(math.sqrt(80.0))
    assert table.loc["floating", "std"] == pytest.approx(0.0)
    assert (table["n_batches"] == 5).all() and (table["n_episodes"] == 50).all()
    assert table.loc["standard", "paper_mean"] == 99.0
    assert table.loc["standard", "paper_std"] == pytest.approx(1.10)
    assert math.isnan(table.loc["floating", "paper_std"])


def test_results_dict_schema_and_numbers(collection, paper) -> None:
    res = results_dict(collection, paper, OBS, [0, 1, 2])
    assert set(res["success"]) >= {"standard", "slim", "stout", "floating", "horizontal"}
    assert res["success"]["horizontal"] is None
    assert res["success"]["standard"]["mean"] == pytest.approx(98.0)
    assert res["success"]["standard"]["std"] == pytest.approx(4.0)
    assert res["success"]["stout"]["std"] == pytest.approx(math.sqrt(80.0))
    assert set(res["noise"]) >= {"0.0", "0.1", "0.2", "0.3"}
    assert res["noise"]["0.2"] is None and res["noise"]["0.3"] is None
    steps = np.arange(11)
    for s in NOISE_SIGMAS:
        got = res["noise"][str(s)]
        assert len(got) == 11
        np.testing.assert_allclose(got, noise_mean(s, steps), atol=1e-12)
    ci = res["noise_ci95"]["0.0"]
    sd = np.std(0.1 * (np.arange(NOISE_EPISODES) - 1.5), ddof=1)
    lo, hi = t_interval(noise_mean(0.0, np.array([10.0])) + 0.1 * (np.arange(4) - 1.5))
    assert ci["lower"][10] == pytest.approx(lo) and ci["upper"][10] == pytest.approx(hi)
    assert hi - lo == pytest.approx(2 * 3.182446305284263 * sd / 2)  # t(0.975, 3) * sd / sqrt(4)
    eps = np.arange(EVAL_EVERY, N_EPISODES + 1, EVAL_EVERY)
    for obs in OBS:
        oe = res["online_eval"][obs]
        assert oe["episodes"] == list(eps)
        np.testing.assert_allclose(oe["linking"], online(obs, 0, eps) + 0.05, atol=1e-12)
        assert oe["n_seeds"] == 2
    ep = np.arange(1, N_EPISODES + 1)
    for obs in OBS:  # complete runs: seeds 0 and 1; the area is each run's mean reward
        areas = [reward(obs, seed, ep).mean() for seed in (0, 1)]
        training = res["training"][obs]
        assert training["reward_curve_mean"] == pytest.approx(np.mean(areas))
        assert training["reward_curve_std"] == pytest.approx(np.std(areas, ddof=1))
    assert res["runs"]["expected"] == 9
    assert res["runs"]["found"] == 6
    assert _pairs(res["runs"]["missing"]) == {("wl", 2), ("w", 2), ("pos", 2)}
    json.dumps(res, allow_nan=False)


# Hand-computed Pearson correlations of final Γ_U with held (sums of centred products):
# drag/standard: x̄ = 1.68, ȳ = 0.6, Σdxdy = 0.66, Σdx² = 0.628, Σdy² = 1.2;
# lift (50 %)/standard: x̄ = 1.55, ȳ = 0.5, Σdxdy = 0.30, Σdx² = 0.35, Σdy² = 1.0.
CORR_DRAG_STANDARD = 0.66 / math.sqrt(0.628 * 1.2)  # 0.7603
CORR_LIFT_STANDARD = 0.30 / math.sqrt(0.35 * 1.0)  # 0.5071


def test_transport_table_hand_computed(collection) -> None:
    table = transport_table(collection.transport)
    assert list(zip(table["label"], table["body"], strict=True)) == [
        ("drag", "standard"),
        ("drag", "slim"),
        ("drag", "stout"),
        (LIFT_HALF, "standard"),  # falling self-support: the default lift before full weight
        (LIFT_FULL, "standard"),
    ]
    assert list(table["task"]) == ["drag"] * 3 + ["lift"] * 2
    np.testing.assert_array_equal(table["self_support_pct"], [np.nan] * 3 + [50.0, 0.0])
    t = table.set_index(["label", "body"])
    assert list(t["n"]) == [5, 4, 2, 4, 3]
    assert (t["n_runs"] == 1).all()
    np.testing.assert_allclose(t["gamma_success_pct"], [80.0, 100.0, 0.0, 50.0, 200 / 3])
    np.testing.assert_allclose(t["held_pct"], [60.0, 100.0, 0.0, 50.0, 0.0])
    assert t.loc[("drag", "standard"), "held_given_gamma_pct"] == pytest.approx(75.0)  # 3 of 4
    assert t.loc[("drag", "slim"), "held_given_gamma_pct"] == pytest.approx(100.0)
    assert math.isnan(t.loc[("drag", "stout"), "held_given_gamma_pct"])  # no Γ-success
    assert t.loc[(LIFT_HALF, "standard"), "held_given_gamma_pct"] == pytest.approx(50.0)
    assert t.loc[(LIFT_FULL, "standard"), "held_given_gamma_pct"] == pytest.approx(0.0)
    assert t.loc[("drag", "standard"), "corr_linking_held"] == pytest.approx(CORR_DRAG_STANDARD)
    assert t.loc[(LIFT_HALF, "standard"), "corr_linking_held"] == pytest.approx(CORR_LIFT_STANDARD)
    assert math.isnan(t.loc[("drag", "slim"), "corr_linking_held"])  # held constant (all 1)
    assert math.isnan(t.loc[("drag", "stout"), "corr_linking_held"])  # held constant (all 0)
    assert math.isnan(t.loc[(LIFT_FULL, "standard"), "corr_linking_held"])  # never held
    assert transport_table(collection.transport.iloc[0:0]).empty


@pytest.mark.parametrize(
    ("task", "support", "label"),
    [
        ("drag", math.nan, "drag"),
        ("lift", 0.5, LIFT_HALF),
        ("lift", 0.0, LIFT_FULL),
        ("lift", 0.35, "lift (self-support 35 %)"),
        ("lift", math.nan, "lift (self-support not recorded)"),
    ],
)
def test_transport_label(task: str, support: float, label: str) -> None:
    assert transport_label(task, support) == label
    assert transport_label(task, support, "anchor") == label
    assert transport_label(task, support, "buoyant") == f"{label}, buoyant water"


def test_transport_label_cradle_is_always_buoyant() -> None:
    assert transport_label("cradle", math.nan, "buoyant") == "cradle"


def test_collect_transport_in_both_waters(tmp_path: Path, paper) -> None:
    """A drag rerun in buoyant water is its own row of the table, never pooled with the
    anchor's; rows of a file from before the water column get the run's own water."""
    run = tmp_path / "runs" / "ablation" / "upright-standard-wl-sigma0.0" / "seed=0"
    _write_run(run, "wl", 0)
    (run / "eval").mkdir()
    anchor = _transport_rows()
    buoyant = anchor[anchor["task"] == "drag"].assign(water="buoyant", held=1)
    pd.concat([anchor.drop(columns="water"), buoyant.drop(columns="water")]).assign(
        water=[math.nan] * len(anchor) + ["buoyant"] * len(buoyant)).to_csv(
        run / "eval" / "transport.csv", index=False)
    table = transport_table(collect(tmp_path / "runs").transport)
    drags = table[table["task"] == "drag"]
    assert list(dict.fromkeys(zip(drags["label"], drags["water"], strict=True))) == [
        ("drag", "anchor"), ("drag, buoyant water", "buoyant")]
    by = drags.set_index(["water", "body"])
    assert by.loc[("anchor", "standard"), "held_pct"] == pytest.approx(60.0)
    assert by.loc[("buoyant", "standard"), "held_pct"] == pytest.approx(100.0)
    assert by.loc[("buoyant", "standard"), "n"] == 5


def test_collect_transport_csv_without_self_support(tmp_path: Path, paper) -> None:
    run = tmp_path / "runs" / "ablation" / "upright-standard-wl-sigma0.0" / "seed=0"
    _write_run(run, "wl", 0)
    (run / "eval").mkdir()
    legacy = [c for c in TRANSPORT_COLUMNS if c != "self_support"]
    _transport_rows(legacy).to_csv(run / "eval" / "transport.csv", index=False)
    collection = collect(tmp_path / "runs")
    assert not collection.warnings
    tr = collection.transport
    assert len(tr) == sum(len(v[0]) for v in TRANSPORT.values())
    assert tr["self_support"].isna().all()
    table = transport_table(tr)
    old_lift = "lift (self-support not recorded)"
    assert list(dict.fromkeys(table["label"])) == ["drag", old_lift]
    assert table.loc[table["label"] == old_lift, "n"].tolist() == [7]  # both loads together
    res = results_dict(collection, paper, ["wl"], [0])
    assert res["transport"][old_lift]["standard"]["self_support_pct"] is None


def test_results_dict_transport(collection, paper) -> None:
    res = results_dict(collection, paper, OBS, [0, 1])
    tr = res["transport"]
    assert list(tr) == ["drag", LIFT_HALF, LIFT_FULL]
    assert set(tr["drag"]) == {"standard", "slim", "stout"} and set(tr[LIFT_HALF]) == {"standard"}
    keys = {
        "n",
        "self_support_pct",
        "gamma_success_pct",
        "held_pct",
        "held_given_gamma_pct",
        "corr_linking_held",
    }
    assert all(set(v) == keys for bodies in tr.values() for v in bodies.values())
    assert tr["drag"]["standard"]["n"] == 5
    assert tr["drag"]["standard"]["self_support_pct"] is None
    assert tr["drag"]["standard"]["gamma_success_pct"] == pytest.approx(80.0)
    assert tr["drag"]["standard"]["held_pct"] == pytest.approx(60.0)
    assert tr["drag"]["standard"]["held_given_gamma_pct"] == pytest.approx(75.0)
    assert tr["drag"]["standard"]["corr_linking_held"] == pytest.approx(CORR_DRAG_STANDARD)
    assert tr["drag"]["slim"]["corr_linking_held"] is None
    assert tr["drag"]["stout"]["held_given_gamma_pct"] is None
    assert tr["drag"]["stout"]["corr_linking_held"] is None
    assert tr[LIFT_HALF]["standard"]["self_support_pct"] == 50.0
    assert tr[LIFT_HALF]["standard"]["corr_linking_held"] == pytest.approx(CORR_LIFT_STANDARD)
    assert tr[LIFT_FULL]["standard"]["self_support_pct"] == 0.0
    assert tr[LIFT_FULL]["standard"]["n"] == 3
    assert tr[LIFT_FULL]["standard"]["held_pct"] == 0.0
    json.dumps(res, allow_nan=False)
    only_drag = dataclasses.replace(
        collection, transport=collection.transport[collection.transport["task"] == "drag"]
    )
    assert set(results_dict(only_drag, paper, OBS, [0, 1])["transport"]) == {"drag"}
    none = dataclasses.replace(collection, transport=collection.transport.iloc[0:0])
    assert results_dict(none, paper, OBS, [0, 1])["transport"] == {}


def test_smoothing_is_centred_10_point_rolling_mean() -> None:
    x = np.arange(20.0)
    got = smooth(x)
    # Window of 10: 5 points before, the point, 4 after; truncated at the ends.
    expected = [x[max(0, i - 5) : i + 5].mean() for i in range(20)]
    np.testing.assert_allclose(got, expected)
    assert got[0] == pytest.approx(2.0)  # mean(0..4)
    assert got[6] == pytest.approx(5.5)  # mean(1..10)
    assert got[-1] == pytest.approx(16.5)  # mean(14..19)
    np.testing.assert_allclose(smooth(np.full(15, 3.0)), 3.0)


def test_reward_curves_mean_over_seeds(collection) -> None:
    curves = reward_curves(collection.episodes)
    ep = np.arange(1, N_EPISODES + 1)
    for obs in OBS:
        c = curves[curves["obs"] == obs].sort_values("episode")
        per_seed = np.array([smooth(reward(obs, s, ep)) for s in SEEDS])
        np.testing.assert_allclose(c["mean"], per_seed.mean(axis=0), atol=1e-12)
        np.testing.assert_allclose(c["std"], per_seed.std(axis=0, ddof=1), atol=1e-12)
        assert (c["n_seeds"] == 2).all()


def test_paper_reference_values(paper) -> None:
    assert "Yuan et al., ICRA 2019" in paper["source"]
    assert paper["noise"]["0.0"]["linking"][10] == 1.77629952036956
    assert paper["noise"]["0.3"]["linking"][10] == pytest.approx(1.70464795833779)
    assert paper["noise"]["0.0"]["steps"] == list(range(11))
    assert set(paper["noise"]) == {"0.0", "0.1", "0.2", "0.3"}
    assert paper["success"]["standard"] == {"mean": 99.0, "std": 1.10}
    assert paper["success"]["slim"] == {"mean": 98.0, "std": 0.89}
    assert paper["success"]["stout"] == {"mean": 92.6, "std": 1.96}
    assert paper["success"]["floating"]["mean"] == 100.0
    assert paper["success"]["floating"]["std"] is None
    oe = paper["online_eval"]
    assert len(oe["episodes"]) == len(oe["linking"])
    assert len(oe["band_episodes"]) == len(oe["band_lower"]) == len(oe["band_upper"])
    assert oe["episodes"][0] == 10 and oe["episodes"][-1] == 2000
    assert oe["band_lower"][-1] < oe["linking"][-1] < oe["band_upper"][-1]
    for v in paper["noise"].values():
        assert all(
            lo <= m <= hi for lo, m, hi in zip(v["lower"], v["linking"], v["upper"], strict=True)
        )


def _check_axes(fig: Figure, legend: bool = True) -> None:
    assert isinstance(fig, Figure)
    main_axes = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    assert main_axes
    for ax in main_axes:
        assert ax.get_xlabel(), ax.get_title()
    if legend:
        assert fig.legends or any(ax.get_legend() is not None for ax in main_axes)


def _legend_texts(fig: Figure) -> list[str]:
    legends = [*fig.legends, *(ax.get_legend() for ax in fig.axes if ax.get_legend())]
    return [t.get_text() for leg in legends for t in leg.get_texts()]


def test_figures(collection, paper) -> None:
    fig = fig6a_reward(collection.episodes)
    _check_axes(fig)
    ax = fig.axes[0]
    assert ax.get_ylabel()
    labels = _legend_texts(fig)
    assert any(lbl.startswith("W+L") for lbl in labels) and any("s.d." in lbl for lbl in labels)
    assert any(lbl.startswith("P ") for lbl in labels)

    fig = fig6b_online_eval(collection.online_eval, paper)
    _check_axes(fig)
    assert fig.axes[0].get_xscale() == "log"
    labels = _legend_texts(fig)
    assert "paper W+L" in labels and any("t-CI" in lbl for lbl in labels)

    fig = fig8_noise(collection.noise, paper)
    _check_axes(fig)
    assert len(fig.axes) == 2 and all(ax.get_xlabel() == "Step" for ax in fig.axes)
    assert {"σ = 0 m", "σ = 0.1 m", "σ = 0.2 m", "σ = 0.3 m"} <= set(_legend_texts(fig))

    ev = collection.root / "ablation/upright-standard-wl-sigma0.0/seed=0/eval"
    fig = fig4_heatmaps(load_matrices(ev))
    _check_axes(fig, legend=False)
    titles = " ".join(ax.get_title() for ax in fig.axes)
    assert "1.93" in titles and "0.21" in titles
    assert len(fig.axes) == 6  # 4 heatmaps + 2 colourbars

    fig = fig7_holds(load_holds(ev), ev)
    _check_axes(fig, legend=False)
    assert [ax.get_xlabel().split("\n")[0] for ax in fig.axes] == list(HOLDS)
    assert "1.93" in fig.axes[0].get_xlabel()


def test_write_report(collection, paper, tmp_path: Path) -> None:
    out = tmp_path / "report"
    meta = {"command": "python -m wam.report --runs x", "git_commit": "deadbeef", "machine": "m"}
    written = write_report(collection, out, meta, expected_obs=OBS, expected_seeds=[0, 1, 2])
    names = {p.name for p in written}
    expected = {
        "fig6a_reward.png",
        "fig6b_online_eval.png",
        "fig8_noise.png",
        "fig4_heatmaps.png",
        "fig7_holds.png",
        "table_success.md",
        "table_success.csv",
        "table_transport.md",
        "table_transport.csv",
        "transport_drag_frames.png",
        "results.json",
        "README.md",
        "generalization.md",
        "water.md",
        "transport.md",
        "horizontal.md",
        "provenance.md",
    }
    assert names == expected
    assert {p.name for p in out.iterdir()} == expected  # no temp files left behind
    res = json.loads((out / "results.json").read_text())
    assert res["success"]["standard"]["mean"] == pytest.approx(98.0)
    assert res["runs"]["found"] == 6
    csv = pd.read_csv(out / "table_success.csv")
    assert list(csv["condition"]) == ["standard", "slim", "stout", "floating"]
    readme = (out / "README.md").read_text()
    provenance = (out / "provenance.md").read_text()
    section = provenance.split("## Missing or failed runs")[1].split("##")[0]
    assert "upright-standard-wl-sigma0.0/seed=2" in section
    assert "upright-standard-pos-sigma0.0/seed=2" in section
    assert "| standard | 98.0 ± 4.00 | 50 | 99.0 ± 1.10 |" in readme
    assert "python -m wam.report --runs x" in provenance and "deadbeef" in provenance
    assert "python -m wam.evaluate run=x" in provenance and "150.0" in provenance
    pages = {n: (out / n).read_text() for n in expected if n.endswith(".md")}
    for png in (n for n in expected if n.endswith(".png")):
        assert any(f"]({png})" in text for text in pages.values())
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    # Transport (beyond the paper).
    src = collection.root / "ablation/upright-standard-wl-sigma0.0/seed=0/eval"
    assert (out / "transport_drag_frames.png").read_bytes() == (
        src / "transport_drag_frames.png"
    ).read_bytes()
    assert res["transport"]["drag"]["standard"]["held_given_gamma_pct"] == pytest.approx(75.0)
    assert res["transport"][LIFT_HALF]["standard"]["gamma_success_pct"] == pytest.approx(50.0)
    assert res["transport"][LIFT_FULL]["standard"]["held_pct"] == 0.0
    assert res["transport"]["drag"]["slim"]["corr_linking_held"] is None
    tcsv = pd.read_csv(out / "table_transport.csv")
    assert list(tcsv["body"]) == ["standard", "slim", "stout", "standard", "standard"]
    assert list(tcsv["label"]) == ["drag"] * 3 + [LIFT_HALF, LIFT_FULL]
    assert list(tcsv["held_pct"]) == pytest.approx([60.0, 100.0, 0.0, 50.0, 0.0])
    section = (out / "transport.md").read_text()
    assert "only as pictures" in section
    assert "| drag | standard | 5 | 80.0 | 60.0 | 75.0 | +0.76 |" in section
    assert "| drag | slim | 4 | 100.0 | 100.0 | 100.0 | n/a |" in section
    assert "| drag | stout | 2 | 0.0 | 0.0 | n/a | n/a |" in section
    assert "| lift (self-support 50 %) | standard | 4 | 50.0 | 50.0 | 50.0 | +0.51 |" in section
    assert "| lift (full weight) | standard | 3 | 66.7 | 0.0 | 0.0 | n/a |" in section
    assert "- drag: held given Γ-success standard 75.0 %, slim 100.0 %, stout n/a %" in section
    assert "drag: frames of the first episode (standard body, episode 0: " in section
    assert "transport_lift" not in section  # the default lift has no frames; full weight's hidden
    assert "ablation" in section
    assert "No transport data" not in section


def test_write_report_without_transport(collection, tmp_path: Path) -> None:
    out = tmp_path / "report"
    out.mkdir()
    for stale in ("table_transport.md", "table_transport.csv", "transport_drag_frames.png"):
        (out / stale).write_bytes(b"old")  # from an earlier report with transport data
    none = dataclasses.replace(collection, transport=collection.transport.iloc[0:0])
    names = {p.name for p in write_report(none, out, {}, expected_obs=OBS, expected_seeds=[0, 1])}
    assert not any(n.startswith(("table_transport", "transport_")) for n in names)
    assert not any(p.name.startswith(("table_transport", "transport_"))
                   for p in out.iterdir())  # stale copies removed
    assert json.loads((out / "results.json").read_text())["transport"] == {}
    body = [line for line in (out / "transport.md").read_text().splitlines()[1:] if line.strip()]
    assert len(body) == 1
    assert body[0].startswith("No transport data: `python -m wam.transport run_dir=RUN task=drag`")


def test_cli_empty_runs_dir_exits_2_and_writes_nothing(tmp_path: Path, capsys) -> None:
    runs = tmp_path / "runs"
    runs.mkdir()
    out = tmp_path / "out"
    assert main(["--runs", str(runs), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert "python -m wam.run -m obs=wl,w,pos seed=0-4" in err and "nox -s reproduce" in err
    assert not out.exists()


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--expected-seeds", "4-0"], "4-0"),
        (["--expected-obs", "wl,xyz"], "xyz"),
        (["--sigma", "-1"], "-1"),
        (["--bogus"], "--bogus"),
    ],
)
def test_cli_bad_arguments(runs_root: Path, tmp_path: Path, capsys, args, needle) -> None:
    out = tmp_path / "out"
    assert _exit_code(["--runs", str(runs_root), "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and needle in err
    assert not out.exists()


def test_cli_missing_runs_path(tmp_path: Path, capsys) -> None:
    assert main(["--runs", str(tmp_path / "nope"), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "nope" in err
    assert not (tmp_path / "o").exists()


def test_cli_module_end_to_end(runs_root: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "wam.report",
            "--runs",
            str(runs_root),
            "--out",
            str(out),
            "--expected-seeds",
            "0-2",
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert (out / "README.md").exists() and (out / "results.json").exists()
    assert "--expected-seeds 0-2" in (out / "provenance.md").read_text()


def test_episode_videos_are_copied_and_embedded(tmp_path: Path, paper) -> None:
    """GIFs in a run's eval/videos/ become video_<name>.gif beside README.md, embedded in the
    videos section; a report without them has no videos section and leaves no stale GIF."""
    from wam.report.page import episode_videos

    root = build_runs(tmp_path / "runs")
    videos = root / "ablation" / "upright-standard-wl-sigma0.0" / "seed=0" / "eval" / "videos"
    videos.mkdir()
    (videos / "standard.gif").write_bytes(b"GIF89a-standard")
    (videos / "transport_drag.gif").write_bytes(b"GIF89a-drag")
    found = episode_videos(collect(root))
    assert set(found) == {"standard", "transport_drag"}
    out = tmp_path / "report"
    write_report(collect(root), out, {}, expected_obs=OBS, expected_seeds=[0, 1], paper=paper)
    assert (out / "video_standard.gif").read_bytes() == b"GIF89a-standard"
    readme = (out / "README.md").read_text()
    assert "![standard](video_standard.gif)" in readme
    assert "![transport_drag](video_transport_drag.gif)" in readme
    for gif in videos.glob("*.gif"):
        gif.unlink()
    write_report(collect(root), out, {}, expected_obs=OBS, expected_seeds=[0, 1], paper=paper)
    assert not list(out.glob("video_*.gif"))
    assert "## Videos" not in (out / "README.md").read_text()


def test_episode_videos_inside_the_report_are_linked_not_copied(tmp_path: Path, paper) -> None:
    out = tmp_path / "reports"
    root = build_runs(out / "runs")
    videos = root / "ablation" / "upright-standard-wl-sigma0.0" / "seed=0" / "eval" / "videos"
    videos.mkdir()
    (videos / "stout.gif").write_bytes(b"GIF89a")
    write_report(collect(root), out, {}, expected_obs=OBS, expected_seeds=[0, 1], paper=paper)
    assert not list(out.glob("video_*.gif"))
    link = "runs/ablation/upright-standard-wl-sigma0.0/seed=0/eval/videos/stout.gif"
    assert f"![stout]({link})" in (out / "README.md").read_text()
