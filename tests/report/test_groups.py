"""The report groups runs by their config (all but the seed): never two configs in one curve or
table, every heading names its groups, and a runs folder of any depth works (issue #12 §2)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from wam.config import Config
from wam.report import collect, protocol_results, results_dict
from wam.report.__main__ import main
from wam.report.groups import curve_keys, names, one_policy, preference, shown
from wam.runs.identity import group_name, run_dir_of


def write_run(root: Path, experiment: str, obs: str, seed: int, episodes: int) -> Path:
    """A complete synthetic run with a real config, filed where ``wam.run`` files it."""
    cfg = OmegaConf.structured(Config)
    cfg.runs_root, cfg.experiment, cfg.seed = str(root), experiment, seed
    cfg.obs.name, cfg.train.episodes = obs, episodes
    run = run_dir_of(cfg)
    run.mkdir(parents=True)
    (run / "config.yaml").write_text(OmegaConf.to_yaml(cfg))
    ep = np.arange(1, episodes + 1)
    level = {"wl": 0.6, "w": 0.4, "pos": 0.1}[obs] + (0.2 if episodes > 100 else 0.0)
    pd.DataFrame({"episode": ep, "timesteps": ep * 10, "reward_mean": level + 0 * ep,
                  "reward_sum": 10 * level + 0 * ep, "final_linking": 1.6 + 0 * ep,
                  "success": 1, "wall_time": ep * 0.1}).to_csv(run / "episodes.csv", index=False)
    pd.DataFrame({"episode": [0, episodes], "linking": [0.1, level], "success_rate": 0.5,
                  "n": 1}).to_csv(run / "online_eval.csv", index=False)
    (run / "summary.json").write_text(json.dumps({
        "scenario": "upright", "body": "standard", "obs": obs, "sigma": 0.0, "seed": seed,
        "episodes": episodes, "timesteps": 10 * episodes, "success_rate": level,
        "final_linking_mean": 1.6, "wall_time_s": 1.0, "git_commit": "x", "machine": "m"}))
    return run


@pytest.fixture
def mixed(tmp_path: Path) -> Path:
    """The issue's case: a 24-episode ``-m obs=wl,w,pos seed=0-4`` sweep beside a 2000-episode
    W+L run of another experiment (seed 0 in both)."""
    root = tmp_path / "runs"
    for obs in ("wl", "w", "pos"):
        for seed in range(5):
            write_run(root, "default", obs, seed, 24)
    for seed in (0, 1):
        write_run(root, "ablation", "wl", seed, 200)
    return root


def test_two_configs_of_one_obs_are_two_groups_never_pooled(mixed: Path) -> None:
    res = results_dict(collect(mixed))
    long = group_name(OmegaConf.load(next(mixed.glob("ablation/*/seed=0/config.yaml"))))
    short = group_name(OmegaConf.load(next(mixed.glob("default/*wl*/seed=0/config.yaml"))))
    training = {k: v for k, v in res["training"].items() if v is not None}
    assert training[f"wl ({long})"]["seeds"] == [0, 1]
    assert training[f"wl ({short})"]["seeds"] == [0, 1, 2, 3, 4]
    assert training["w"]["n_seeds"] == training["pos"]["n_seeds"] == 5
    assert res["training"]["wl"] is None and res["online_eval"]["wl"] is None
    assert res["online_eval"][f"wl ({long})"]["n_seeds"] == 2
    assert res["training"][f"wl ({long})"]["success_rate_mean"] == pytest.approx(0.8)
    assert res["groups"]["comparable"] is False
    assert set(res["groups"]["training"].values()) == {long, short, *(
        group_name(OmegaConf.load(next(mixed.glob(f"default/*-{o}-*/seed=0/config.yaml"))))
        for o in ("w", "pos"))}


def test_headings_name_the_groups_and_no_false_ordering(mixed: Path, tmp_path: Path) -> None:
    out = tmp_path / "report"
    assert main(["--runs", str(mixed), "--out", str(out)]) == 0
    readme = (out / "README.md").read_text()
    heading = next(line for line in readme.splitlines() if line.startswith("## Fig. 6"))
    for run in mixed.glob("*/*/seed=0"):
        assert run.parent.name in heading
    res = json.loads((out / "results.json").read_text())
    (protocol,) = res["protocols"].values()  # one group per obs, the one with most seeds
    assert all(g.startswith("default/") for g in protocol["groups"].values())


def test_one_comparison_keeps_obs_keys_and_orders(tmp_path: Path) -> None:
    """Seeds that differ in nothing but the obs are paired; W+L > W > P by 0.2 on every seed is
    an ordering reproduced (each pair's interval excludes zero); configs that differ in more
    than the obs are never ordered."""
    root = tmp_path / "runs"
    for obs in ("wl", "w", "pos"):
        for seed in (0, 1):
            write_run(root, "ablation", obs, seed, 200)
    res = results_dict(collect(root))
    assert {k for k, v in res["training"].items() if v is not None} == {"wl", "w", "pos"}
    assert res["groups"]["comparable"] is True
    (protocol,) = protocol_results(collect(root)).values()
    assert protocol["ordering"]["reward"]["verdict"] == "reproduced"
    assert protocol["ordering"]["reward"]["pairs"]["wl-w"]["mean"] == pytest.approx(0.2)
    for seed in (0, 1, 2):  # a W config with more seeds and another budget: picked, not paired
        write_run(root, "other", "w", seed, 24)
    (protocol,) = protocol_results(collect(root)).values()
    assert protocol["ordering"]["reward"]["verdict"].startswith("configs differ")


@pytest.mark.parametrize("depth", ["", "ablation", "ablation/*", "ablation/*/seed=0"])
def test_a_runs_folder_of_any_depth(mixed: Path, tmp_path: Path, depth: str,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    folder = next(mixed.glob(depth)) if depth else mixed
    out = tmp_path / "report"
    assert main(["--runs", str(folder), "--out", str(out)]) == 0, capsys.readouterr().err
    expected = 17 if not depth else (2 if depth != "ablation/*/seed=0" else 1)
    assert f"({expected} complete runs, 0 incomplete)" in capsys.readouterr().out
    assert len(collect(folder).complete_runs) == expected


def test_table_rows_come_from_one_group(mixed: Path) -> None:
    """Success rows of two configs for one condition: only the preferred config's are shown."""
    for run in (next(mixed.glob("ablation/*/seed=0")), next(mixed.glob("default/*wl*/seed=0"))):
        (run / "eval").mkdir()
        pd.DataFrame({"condition": "standard", "batch": 0, "episode": range(4),
                      "final_linking": 2.0, "success": [1, 1, 1, 0] if "ablation" in str(run)
                      else [0, 0, 0, 0]}).to_csv(run / "eval" / "success.csv", index=False)
    collection = collect(mixed)
    order = preference(collection.runs)
    assert order[0].startswith("default/")  # five runs beat two
    res = results_dict(collection)
    assert res["success"]["standard"]["n_episodes"] == 4
    assert res["success"]["standard"]["mean"] == 0.0
    assert res["groups"]["success"] == {"standard": order[0]}
    assert shown(shown(collection)).shown_groups == shown(collection).shown_groups


def test_table_ii_is_one_policy_of_the_group(mixed: Path) -> None:
    """Every seed of the preferred config has Table II rows: the table is the lowest seed's
    (the paper's protocol: one policy's 5 × 100 episodes), never the seeds pooled."""
    runs = sorted(mixed.glob("default/*wl*/seed=*"))
    assert len(runs) > 2
    for k, run in enumerate(runs):
        (run / "eval").mkdir()
        pd.DataFrame({"condition": "standard", "batch": 0, "episode": range(4),
                      "final_linking": 2.0, "success": [1, 1, 1, 1] if k == 0
                      else [0, 0, 0, 0]}).to_csv(run / "eval" / "success.csv", index=False)
    res = results_dict(collect(mixed))
    assert res["success"]["standard"]["mean"] == 100.0
    assert res["success"]["standard"]["n_episodes"] == 4


def test_one_policy_picks_the_lowest_seed_per_value() -> None:
    frame = pd.DataFrame({"path": ["s2", "s2", "s0", "s1", "s1"], "seed": [2, 2, 0, 1, 1],
                          "condition": ["slim", "stout", "stout", "slim", "slim"],
                          "x": range(5)})
    assert one_policy(frame)["x"].tolist() == [2]
    assert one_policy(frame, by="condition")["x"].tolist() == [2, 3, 4]
    assert one_policy(frame.iloc[0:0]).empty


def test_curve_keys_and_names() -> None:
    runs = pd.DataFrame({"group": ["a/x", "b/y", "a/z"], "obs": ["wl", "wl", "w"]})
    assert curve_keys(runs) == {"a/x": "wl (a/x)", "b/y": "wl (b/y)", "a/z": "w"}
    assert names(["a/x", "a/z"]) == "a: x, z"
    assert names(["a/x", "b/y"]) == "a/x, b/y"
    assert names([]) == "no runs"
