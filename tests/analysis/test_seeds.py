"""``python -m wam.analysis.seeds``: one row per evaluated run, the means, bad input."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pytest

from wam.analysis.seeds import main, markdown, seed_table

REPO = Path(__file__).resolve().parents[2]
PAPER_WL = REPO / "reports" / "runs" / "ablation" / "upright-standard-wl-sigma0.0-b8f3df94"


def test_rows_are_recomputed_from_the_eval_files(tmp_path: Path) -> None:
    run = tmp_path / "g" / "seed=0"
    shutil.copytree(PAPER_WL / "seed=0", run, ignore=shutil.ignore_patterns("*.zip", "videos"))
    pd.DataFrame({"condition": ["standard"] * 4, "feed": ["closed", "closed", "open", "open"],
                  "episode": [0, 1, 0, 1], "final_linking": [1.8, 1.8, 0.2, 1.8],
                  "success": [1, 1, 0, 1]}).to_csv(run / "eval" / "controls.csv", index=False)
    frame = seed_table(tmp_path)
    success = pd.read_csv(run / "eval" / "success.csv")
    row = frame.iloc[0]
    assert (row["obs"], row["seed"]) == ("wl", 0)
    slim = success[success["condition"] == "slim"]["success"].mean() * 100
    assert row["slim"] == pytest.approx(slim)
    assert row["open-loop gap"] == pytest.approx(50.0)
    noise = pd.read_csv(run / "eval" / "noise.csv")
    last = noise[noise["step"] == noise["step"].max()]
    drop = last.groupby("sigma")["linking"].mean()
    assert row["noise −Γ"] == pytest.approx(drop[0.0] - drop[0.3])
    table = markdown(frame)
    assert table.count("\n") == 4 and "| wl | mean of 1 |" in table


def test_bad_folder_and_empty_folder_exit_2(tmp_path: Path, capsys) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main([str(tmp_path / "absent")])
    assert exit_info.value.code == 2
    assert main([str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "is not a folder" in err[0] and err[1].startswith("error: ")
