"""The report's water section: read from run folders by their configs, never by their names."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import yaml

from wam.report import water
from wam.report.collect import collect
from wam.report.figures import horizontal_online


def make_run(root: Path, name: str, scenario: str = "upright", trained: str | None = None,
             success: float = 0.9, buoyant: float | None = 0.5,
             cradle: list[tuple[str, int, float, float]] | None = None) -> Path:
    run = root / name
    (run / "eval").mkdir(parents=True)
    env = {"max_steps": 10} if trained is None else {"max_steps": 10, "water": trained}
    cfg = {"experiment": "exp", "scenario": {"name": scenario}, "obs": {"name": "wl"},
           "seed": 3, "env": env, "algo": {"name": "fast"}}
    (run / "config.yaml").write_text(yaml.safe_dump(cfg))
    (run / "summary.json").write_text(json.dumps({
        "episodes": 3000, "success_rate": success, "final_linking_mean": 1.5,
        "final_eval_episodes": 100}))
    n = 10
    own = pd.DataFrame({"condition": "standard", "batch": 0, "episode": range(n),
                        "final_linking": 2.0, "success": [1] * int(n * success)
                        + [0] * (n - int(n * success))})
    own.to_csv(run / "eval" / "success.csv", index=False)
    if buoyant is not None:
        other = "buoyant" if (trained or "anchor") == "anchor" else "anchor"
        rows = own.assign(water=other, success=[1] * int(n * buoyant)
                          + [0] * (n - int(n * buoyant)))
        rows.to_csv(run / "eval" / "water.csv", index=False)
        (run / "eval" / "meta.json").write_text(json.dumps({"calls": [
            {"protocols": ["success"], "batches": 5, "episodes": 100},
            {"protocols": ["water"], "batches": 1, "episodes": n}]}))
    if cradle is not None:
        pd.DataFrame([{"task": "cradle", "body": b, "episode": k, "final_linking": 1.6,
                       "gamma_success": 1, "robot_displacement": 0.15,
                       "humanoid_displacement": rise, "ratio": rise / 0.15,
                       "held": int(rise >= 0.1), "self_support": float("nan"),
                       "arm_share": share, "torque_share": 1.0}
                      for b, k, rise, share in cradle]).to_csv(run / "eval" / "transport.csv",
                                                              index=False)
    return run


def test_policies_in_both_waters_side_by_side(tmp_path: Path) -> None:
    make_run(tmp_path / "a" / "deep", "x1", success=0.9, buoyant=0.5)     # any depth
    make_run(tmp_path, "named-as-horizontal", trained="buoyant", success=0.8, buoyant=0.3)
    table = water.policy_table(collect(tmp_path, domain=None))
    got = {(r.trained_water, r.water): r.success for r in table.itertuples()}
    assert got == {("anchor", "anchor"): 90.0, ("anchor", "buoyant"): 50.0,
                   ("buoyant", "buoyant"): 80.0, ("buoyant", "anchor"): 30.0}
    lines = "\n".join(water.markdown_lines(water.results(collect(tmp_path, domain=None), None)))
    assert "90.0 %" in lines and "50.0 %" in lines and "| buoyant | standard |" in lines
    assert "(Table II conditions, 1 × 10 episodes," in lines  # the budget the water call ran


def test_horizontal_training_and_cradle(tmp_path: Path) -> None:
    make_run(tmp_path, "h1", scenario="horizontal", success=0.26, buoyant=None)
    make_run(tmp_path, "h2", scenario="horizontal", trained="buoyant", success=0.0,
             buoyant=None, cradle=[("slim", 0, 0.12, 0.7), ("slim", 1, 0.08, 0.5)])
    training = water.training_table(collect(tmp_path, domain=None))
    assert sorted(zip(training["trained_water"], training["success"], strict=True)) == [
        ("anchor", 26.0), ("buoyant", 0.0)]
    cradle = water.cradle_table(collect(tmp_path, domain=None))
    assert len(cradle) == 1
    row = cradle.iloc[0]
    assert row["body"] == "slim" and row["held"] == 50.0 and row["n"] == 2
    assert abs(row["arm_share"] - 60.0) < 1e-9 and row["saturated"] == 100.0
    res = water.results(collect(tmp_path, domain=None), None)
    assert res["cradle"] and len(res["training"]) == 2


def test_calibration_tables(tmp_path: Path) -> None:
    table = {"standard/still/scripted": {"linking_mean": 1.6, "linking_min": 1.6},
             "standard/waves/scripted": {"linking_mean": 1.2, "linking_min": 0.9},
             "standard/waves/zero": {"linking_mean": 0.1, "linking_min": 0.1}}
    calibration = {"results": table, "horizontal": table,
                   "water": {"buoyant": {"horizontal": table}},
                   "horizontal_height": {"anchor": {"standard": {"+0.00": 1.61, "+0.12": 0.96}}},
                   "cradle_lift": {"slim": {"arm_share_before": 0.03, "0.15": {
                       "rise": 0.109, "held": True, "arm_share": 0.72, "torque_share": 1.0}}}}
    res = water.results(collect(tmp_path, domain=None), calibration)
    assert set(res["scripted"]) == {f"{s}/standard/{m}/{w}" for s, w in (
        ("upright", "anchor"), ("horizontal", "anchor"), ("horizontal", "buoyant"))
        for m in ("still", "waves")}
    lines = "\n".join(water.markdown_lines(res))
    assert "| horizontal | standard | 1.60 | 1.20 [0.90] | 1.60 | 1.20 [0.90] |" in lines
    assert "| anchor | standard | 1.61 | 0.96 |" in lines
    assert "| slim | 0.11* m, arms 72 % of the weight (3 %), effort 100 % |" in lines


def test_nothing_to_show(tmp_path: Path) -> None:
    make_run(tmp_path, "plain", buoyant=None)
    assert water.results(collect(tmp_path, domain=None), None) == {}
    assert "No water-model results" in water.markdown_lines({})[0]


def test_horizontal_online_curves_and_holds(tmp_path: Path) -> None:
    run = make_run(tmp_path, "h1", scenario="horizontal", buoyant=None)
    pd.DataFrame({"episode": [0, 10, 20], "linking": [0.2, 0.4, 1.0], "success_rate": 0.0,
                  "n": 1}).to_csv(run / "online_eval.csv", index=False)
    make_run(tmp_path, "u1", buoyant=None)     # upright: not a horizontal curve
    table = water.online_table(collect(tmp_path, domain=None))
    assert table["run"].unique().tolist() == ["exp (anchor, fast, seed 3)"]
    assert table["linking"].round(6).tolist() == [0.2, 0.3, round(1.6 / 3, 6)]  # running mean
    fig = horizontal_online(table, water.SMOOTH)
    assert len(fig.axes[0].lines) == 2            # the run and the threshold
    assert water.horizontal_holds(collect(tmp_path, domain=None)) is None
    floating = make_run(tmp_path, "h2", scenario="horizontal", buoyant=None, trained="buoyant")
    (floating / "eval" / "holds.json").write_text(json.dumps({"horizontal": {"linking": 1.6}}))
    # the shipped one's, whichever water it trained in
    holds = water.horizontal_holds(collect(tmp_path, domain=None))
    assert holds is not None and holds[1] == floating / "eval"
    assert holds[0]["rule"] is None  # a file from before the rule: read as centre-placed
    assert holds[0]["conditions"]["horizontal"]["examples"] == [
        {"linking": 1.6, "why": "centre-placed: Γ 1.60"}]
    lines = "\n".join(water.markdown_lines({"cradle": [{}]}))
    assert "fig_horizontal" not in lines  # the horizontal figures are the horizontal page's


def _drag_rows(body: str, held: list[int], water: str | None) -> list[dict]:
    return [{"task": "drag", "body": body, "episode": k, "final_linking": 1.9,
             "gamma_success": 1, "robot_displacement": 1.0, "humanoid_displacement": 0.9 * h,
             "ratio": 0.9 * h, "held": h, "self_support": float("nan"), "arm_share": float("nan"),
             "torque_share": float("nan"), **({} if water is None else {"water": water})}
            for k, h in enumerate(held)]


def test_drag_in_both_waters(tmp_path: Path) -> None:
    """Rows of a file from before the ``water`` column are the run's own water; a run dragged
    in one water only is not in the table."""
    both = make_run(tmp_path, "both", buoyant=None)
    old = pd.DataFrame(_drag_rows("standard", [1, 0, 0, 0], None))
    new = pd.DataFrame(_drag_rows("standard", [1, 1, 1, 0], "buoyant"))
    pd.concat([old, new]).to_csv(both / "eval" / "transport.csv", index=False)
    one = make_run(tmp_path, "one", buoyant=None)
    pd.DataFrame(_drag_rows("slim", [1, 1], "anchor")).to_csv(one / "eval" / "transport.csv",
                                                            index=False)
    table = water.drag_table(collect(tmp_path, domain=None))
    assert {(r.body, r.water): r.held for r in table.itertuples()} == {
        ("standard", "anchor"): 25.0, ("standard", "buoyant"): 75.0}
    res = water.results(collect(tmp_path, domain=None), None)
    lines = "\n".join(water.markdown_lines(res))
    assert ("| exp upright wl seed 3 | standard | 25.0 % held (100.0 % Γ-success) of 4 | "
            "75.0 % held (100.0 % Γ-success) of 4 |") in lines
