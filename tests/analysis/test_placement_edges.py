"""``python -m wam.analysis.placement_edges``: success by the final placement of episodes."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from omegaconf import OmegaConf

from wam.analysis import placement_edges as tool
from wam.config import Config


def test_banded_pools_by_offset_plus_drift() -> None:
    frame = pd.DataFrame({"offset_x": [0.0, 0.2, 0.2, -0.3], "drift_dx": [0.0, 0.1, -0.15, 0.0],
                          "success": [1, 0, 1, 0]})
    out = tool.banded(frame)
    assert out.loc[pd.Interval(-0.1, 0.1), "episodes"] == 2   # 0.0 and 0.2 - 0.15
    assert out.loc[pd.Interval(-0.1, 0.1), "success"] == 100.0
    assert out.loc[pd.Interval(0.25, 1.0), "episodes"] == 1   # 0.2 + 0.1: carried away
    assert out.loc[pd.Interval(0.25, 1.0), "success"] == 0.0
    assert out.loc[pd.Interval(-1.0, -0.25), "episodes"] == 1
    assert out["episodes"].sum() == 4


def _run(folder: Path, obs: str, draws: bool = True) -> Path:
    cfg = OmegaConf.structured(Config)
    cfg.obs.name = obs
    folder.mkdir(parents=True)
    (folder / "config.yaml").write_text(OmegaConf.to_yaml(cfg))
    (folder / "summary.json").write_text("{}")
    episodes = pd.DataFrame({"episode": [1, 2, 3], "offset_x": [0.3, 0.0, 0.3],
                             "drift_dx": [0.0] * 3, "success": [1, 1, 0]})
    episodes[[*(["offset_x", "drift_dx"] if draws else []), "episode", "success"]].to_csv(
        folder / "episodes.csv", index=False)
    (folder / "eval").mkdir()
    pd.DataFrame({"condition": "e_drift", "kind": "extrapolation", "feed": "closed",
                  "episode": range(4), "final_linking": 2.0, "success": [1, 0, 1, 1]}).to_csv(
        folder / "eval" / "generalization.csv", index=False)
    return folder


def test_main_joins_the_replayed_draws(tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    _run(tmp_path / "a" / "seed=0", "wl")
    _run(tmp_path / "b" / "seed=0", "pos")  # another mode: not counted
    assert tool.main([str(tmp_path), "--conditions", "e_drift"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("1 runs (wl)")
    rows = [line for line in out.splitlines() if line.startswith("| (")]
    assert len(rows) == len(tool.BANDS) - 1
    counts = [int(cell.split("(")[-1].rstrip(") ")) for row in rows
              for cell in [row.split("|")[2]] if "(" in cell]
    assert sum(counts) == 4                         # the four e_drift episodes
    training = {row.split("|")[1].strip(): row.split("|")[3].strip() for row in rows}
    assert training["(0.25, 1.0]"] == "0 (1)"      # the last third: episode 3 only, at 0.3 m
    assert training["(-0.1, 0.1]"] == "–"


def test_main_without_recorded_training_draws_shows_the_grid_only(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _run(tmp_path / "a" / "seed=0", "wl", draws=False)  # e.g. a run of the paper's domain
    assert tool.main([str(tmp_path), "--conditions", "e_drift"]) == 0
    out = capsys.readouterr().out
    assert "| final x (m) | e_drift |\n" in out and "training" not in out


def test_main_refuses_unknown_conditions_and_empty_roots(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert tool.main([str(tmp_path), "--conditions", "e_nowhere"]) == 2
    assert "error: --conditions e_nowhere: not in default.yaml; allowed: i_body" in \
        capsys.readouterr().err
    assert tool.main([str(tmp_path)]) == 2
    assert f"error: {tmp_path} holds no complete wl run with eval/generalization.csv" in \
        capsys.readouterr().err


def test_reach_along_x_searches_from_the_scripted_hold() -> None:
    out = tool.reach_along_x([0.0, 0.45], maxiter=2)
    assert list(out["x"]) == [0.0, 0.45]
    centre, far = out.iloc[0], out.iloc[1]
    assert centre["scripted"] > 1.5 and centre["searched"] > 1.5   # the paper's hold passes
    assert far["searched"] < 1.5          # 45 cm farther: out of reach
    assert (out["penetration_mm"] >= 0).all()


def test_table2_joins_each_episode_with_its_placement(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """``--table2``: success.csv's episodes (held exactly when placed more than 10 cm away from
    the robot here) land in their own placement bands, one column per condition, and the σ = 0
    noise episodes come beside them with their mean final Γ."""
    from wam.agents.factory import fresh_draws
    from wam.protocols.common import NOISE_SEED, env_kwargs
    from wam.protocols.success import floating_conditions, success_draws, table_conditions

    run = _run(tmp_path / "a" / "seed=0", "wl", draws=False)
    cfg = OmegaConf.structured(Config)
    draws = pd.concat([success_draws(cfg, table_conditions("upright"), 2, 3),
                       success_draws(cfg, floating_conditions(), 2, 3)], ignore_index=True)
    rows = draws[["condition", "batch", "episode"]].assign(
        final_linking=2.0, success=(draws["offset_x"] > 0.1).astype(int))
    rows.sample(frac=1.0, random_state=0).to_csv(run / "eval" / "success.csv", index=False)
    noise_x = [d["offset_x"] for d in fresh_draws(env_kwargs(cfg, noise_sigma=0.0), NOISE_SEED,
                                                  4)]
    pd.DataFrame({"sigma": 0.0, "episode": range(4), "step": 10,
                  "linking": [1.8 if x > 0.1 else 1.0 for x in noise_x]}).to_csv(
        run / "eval" / "noise.csv", index=False)
    assert tool.main([str(tmp_path), "--table2"]) == 0
    out = capsys.readouterr().out
    assert "| final x (m) | standard | slim | stout | floating | noise σ = 0 |" in out
    rows_out = [line.split("|")[2:-1] for line in out.splitlines() if line.startswith("| (")]
    counts = [0] * 5
    for band, cells in zip(tool.BANDS, rows_out, strict=False):
        for i, cell in enumerate(cells):
            if "(" in cell:
                counts[i] += int(cell.split("(")[1].rstrip(") "))
                assert cell.split("(")[0].strip() == ("100" if band >= 0.1 else "0")
    assert counts == [6, 6, 6, 6, 4]
    held = sum(x > 0.1 for x in noise_x)
    assert 0 < held < 4                               # both kinds among the four
    assert f"held 1.80 ({held}), failed 1.00 ({4 - held})" in out
    assert tool.main([str(tmp_path / "a" / "seed=0" / "eval"), "--table2"]) == 2
    assert "holds no complete wl run with eval/success.csv" in capsys.readouterr().err
