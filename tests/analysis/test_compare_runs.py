"""``python -m wam.analysis.compare_runs``: the same runs under two roots, episode by episode."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from wam.analysis import compare_runs as tool


def _run(root: Path, rel: str, rewards: list[float], success: float, mujoco: str) -> None:
    run = root / rel
    run.mkdir(parents=True)
    pd.DataFrame({"episode": range(1, len(rewards) + 1), "reward_sum": rewards,
                  "wall_time": [float(i) for i in range(len(rewards))]}).to_csv(
        run / "episodes.csv", index=False)
    (run / "summary.json").write_text(json.dumps({
        "success_rate": success, "final_linking_mean": 1.5, "versions": {"mujoco": mujoco}}))


def test_first_difference_ignores_the_wall_time() -> None:
    a = pd.DataFrame({"episode": [1, 2, 3], "r": [0.5, 0.25, 1.0], "wall_time": [1, 2, 3]})
    assert tool.first_difference(a, a.assign(wall_time=[9, 9, 9])) is None
    assert tool.first_difference(a, a.assign(r=[0.5, 0.25, 1.0 + 1e-15])) == 3
    assert tool.first_difference(a, a.iloc[:2]) is None  # common episodes only


def test_main_tables_the_runs_of_both_roots(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    left, right = tmp_path / "published", tmp_path / "retrained"
    _run(left, "e/a/seed=0", [1.0, 2.0], 0.9, "4.0.1")
    _run(right, "e/a/seed=0", [1.0, 2.5], 0.8, "4.2.0")
    _run(left, "e/b/seed=0", [1.0, 2.0], 0.9, "4.2.0")
    _run(right, "e/b/seed=0", [1.0, 2.0], 0.9, "4.2.0")
    _run(left, "e/only_left/seed=0", [1.0], 0.5, "4.2.0")
    assert tool.main([str(left), str(right)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 4  # header, rule, two runs in both roots
    assert out[2] == ("| `e/a/seed=0` | 90 / 80 | 1.500 / 1.500 | 4.0.1 / 4.2.0 | differs from "
                      "episode 2 |")
    assert out[3].endswith("| 4.2.0 / 4.2.0 | identical |")
    assert tool.main([str(left), str(tmp_path / "empty")]) == 2
    assert "error: no complete run below both" in capsys.readouterr().err
