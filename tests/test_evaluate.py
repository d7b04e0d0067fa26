"""``python -m wam.evaluate`` on a tiny trained run: the files of every protocol, determinism,
bad arguments, and evaluating a folder of runs."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

if TYPE_CHECKING:
    from conftest import Cli, TinyRun

RUN_REL = Path("upright-standard-wl-sigma0.0") / "seed=0"
FULL_ARGS = ("batches=2", "episodes=4", "sigmas=[0.0,0.3]", "n_envs=2")
CONDITIONS = ["standard", "slim", "stout", "floating"]
LINKING_REF = 1.5
STEPS = 10


def quoted(path: Path) -> str:
    """A path as a quoted Hydra value: run directories contain ``=`` (``seed=0``)."""
    return f"'{path}'"


def copy_run(run_dir: Path, dest: Path, *, complete: bool = True) -> Path:
    """Copy a trained run (without ``eval/``; without ``summary.json`` unless ``complete``)."""
    ignored = ["eval"] + ([] if complete else ["summary.json"])
    shutil.copytree(run_dir, dest, ignore=shutil.ignore_patterns(*ignored))
    return dest


def evaluate(cli: Cli, run_dir: Path, *args: str) -> subprocess.CompletedProcess:
    """``python -m wam.evaluate run_dir=<run_dir> args...``; it must succeed."""
    proc = cli("evaluate", f"run_dir={quoted(run_dir)}", *args, timeout=900)
    assert proc.returncode == 0, proc.stderr
    return proc


@pytest.fixture(scope="module")
def evaluated(cli: Cli, tiny_run: TinyRun, tmp_path_factory: pytest.TempPathFactory,
              ) -> tuple[Path, subprocess.CompletedProcess]:
    """A copy of the tiny run evaluated with every protocol; its ``eval/`` folder and output."""
    run_dir = copy_run(tiny_run.run_dir, tmp_path_factory.mktemp("evaluated") / RUN_REL)
    proc = evaluate(cli, run_dir, *FULL_ARGS)
    return run_dir / "eval", proc


def test_success_csv(evaluated: tuple[Path, subprocess.CompletedProcess]) -> None:
    frame = pd.read_csv(evaluated[0] / "success.csv")
    assert list(frame.columns) == ["condition", "batch", "episode", "final_linking", "success"]
    assert frame["condition"].drop_duplicates().tolist() == CONDITIONS
    for _, rows in frame.groupby("condition"):
        pairs = sorted(zip(rows["batch"], rows["episode"], strict=True))
        assert pairs == [(b, k) for b in range(2) for k in range(4)]
    assert set(frame["success"]) <= {0, 1}
    assert (frame["success"] == (frame["final_linking"] > LINKING_REF).astype(int)).all()
    assert np.isfinite(frame["final_linking"]).all()


def test_noise_csv(evaluated: tuple[Path, subprocess.CompletedProcess]) -> None:
    frame = pd.read_csv(evaluated[0] / "noise.csv")
    assert list(frame.columns) == ["sigma", "episode", "step", "linking"]
    assert sorted(frame["sigma"].unique()) == [0.0, 0.3]
    for _, rows in frame.groupby(["sigma", "episode"]):
        assert rows["step"].tolist() == list(range(STEPS + 1))
    assert sorted(frame["episode"].unique()) == [0, 1, 2, 3]
    assert len(frame) == 2 * 4 * (STEPS + 1)
    clean = frame[frame["sigma"] == 0.0]
    noisy = frame[frame["sigma"] == 0.3]
    assert clean[clean["step"] == 0]["linking"].tolist() == noisy[noisy["step"] == 0][
        "linking"].tolist(), "Γ at the reset uses the true geometry, whatever the noise"


def test_holds_json_and_pictures(evaluated: tuple[Path, subprocess.CompletedProcess]) -> None:
    """Examples by the rule: per condition the first drawn episode (a random placement), the
    worst held and the first failed of the drawn ones, each with its reason and image."""
    out, proc = evaluated
    holds = json.loads((out / "holds.json").read_text())
    assert "20 deterministic episodes (seeds 4000000–4000019)" in holds["rule"]
    assert list(holds["conditions"]) == CONDITIONS
    assert holds["matrices"]["condition"] == "standard"
    for condition, entry in holds["conditions"].items():
        assert entry["drawn"] == 20 and entry["held"] + entry["failed"] == 20
        examples = entry["examples"]
        assert examples[0]["kind"] == "random" and examples[0]["seed"] == 4_000_000
        assert examples[0]["why"].startswith("random placement, seed 4000000: Γ ")
        assert ("failed" in {e["kind"] for e in examples}
                or any("also the failed" in e["why"] for e in examples)) == (entry["failed"] > 0)
        for example in examples:
            assert np.isfinite(example["linking"]) and len(example["offset"]) == 2
            if "image" not in example and "could not render" in proc.stderr:
                continue
            assert example["image"] == (f"holds/{condition}.png" if example["kind"] == "random"
                                        else f"holds/{condition}-{example['kind']}.png")
            png = (out / example["image"]).read_bytes()
            assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 1000


def test_matrices_npz(evaluated: tuple[Path, subprocess.CompletedProcess]) -> None:
    with np.load(evaluated[0] / "matrices.npz") as data:
        assert data["writhe_first"].shape == (20, 14)
        assert data["writhe_final"].shape == (20, 14)
        assert data["laplacian_first"].shape == (38, 3)
        assert data["laplacian_final"].shape == (38, 3)
        assert data["linking_first"].shape == data["linking_final"].shape == ()
        assert all(np.isfinite(data[k]).all() for k in data.files)


def test_meta_json(evaluated: tuple[Path, subprocess.CompletedProcess]) -> None:
    out, proc = evaluated
    meta = json.loads((out / "meta.json").read_text())
    assert meta["protocols"] == ["success", "floating", "noise", "pictures"]
    assert (meta["batches"], meta["episodes"]) == (2, 4)
    assert meta["command"].startswith("python -m wam.evaluate run_dir=")
    assert meta["git_commit"] and meta["machine"] and meta["wall_time_s"] > 0
    assert meta["cpu"]["model"] and "kernel_pins" in meta["cpu"]
    assert meta["calls"] == [{k: v for k, v in meta.items() if k != "calls"}]
    assert f"evaluated {out.parent}" in proc.stdout
    assert [p.name for p in out.iterdir() if p.name.startswith(".")] == []


@pytest.mark.slow
def test_evaluation_is_deterministic(cli: Cli, evaluated: tuple[Path, subprocess.CompletedProcess],
                                     tmp_path: Path) -> None:
    out = evaluated[0]
    before = {name: (out / name).read_bytes() for name in ("success.csv", "noise.csv")}
    again = copy_run(out.parent, tmp_path / RUN_REL)
    evaluate(cli, again, *FULL_ARGS)
    for name, content in before.items():
        assert (again / "eval" / name).read_bytes() == content, name
    with np.load(out / "matrices.npz") as a, np.load(again / "eval" / "matrices.npz") as b:
        for key in a.files:
            np.testing.assert_array_equal(a[key], b[key])


@pytest.mark.repeat
def test_folder_of_runs_evaluates_every_complete_run(
        cli: Cli, tiny_run: TinyRun, evaluated: tuple[Path, subprocess.CompletedProcess],
        tmp_path: Path) -> None:
    """Two copies of the run, an incomplete one and sweep bookkeeping below an experiment: the
    two complete runs are evaluated, identically, and agree with the full evaluation (the same
    seeds give the same episodes, so this is also a determinism check across invocations)."""
    experiment = tmp_path / "experiment"
    runs = [copy_run(tiny_run.run_dir, experiment / "upright-standard-wl-sigma0.0" / f"seed={s}")
            for s in (0, 1)]
    incomplete = copy_run(tiny_run.run_dir, experiment / "upright-standard-w-sigma0.0" / "seed=0",
                          complete=False)
    bookkeeping = copy_run(tiny_run.run_dir, experiment / ".sweeps" / "0")
    proc = evaluate(cli, experiment, "protocols=[noise]", "episodes=2", "sigmas=[0.3]",
                    "n_envs=2")
    assert proc.stdout.count("evaluated ") == 2
    assert not (incomplete / "eval").exists() and not (bookkeeping / "eval").exists()
    for run in runs:
        assert f"evaluated {run}" in proc.stdout
        assert sorted(p.name for p in (run / "eval").iterdir()) == ["meta.json", "noise.csv"]
        assert json.loads((run / "eval" / "meta.json").read_text())["protocols"] == ["noise"]
    noise = [(run / "eval" / "noise.csv").read_bytes() for run in runs]
    assert noise[0] == noise[1]

    frame = pd.read_csv(runs[0] / "eval" / "noise.csv")
    full = pd.read_csv(evaluated[0] / "noise.csv")
    subset = full[(full["sigma"] == 0.3) & (full["episode"] < 2)].reset_index(drop=True)
    pd.testing.assert_frame_equal(frame, subset, check_exact=True)
    evaluate(cli, runs[0], "protocols=[noise]", "episodes=1", "sigmas=[0.0]", "n_envs=2")
    meta = json.loads((runs[0] / "eval" / "meta.json").read_text())
    assert [c["command"].split("sigmas=")[1].split()[0] for c in meta["calls"]] == [
        "[0.3]", "[0.0]"]  # every call that wrote into eval/, oldest first


# --- bad arguments -----------------------------------------------------------------------------


def check_one_line_error(proc: subprocess.CompletedProcess, *words: str) -> None:
    """Exit code 2 and a single stderr line naming ``words``."""
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    for word in words:
        assert word in lines[0], lines[0]


def test_missing_run_dir_fails_with_one_line(cli: Cli, tmp_path: Path) -> None:
    missing = tmp_path / "no_such_run"
    check_one_line_error(cli("evaluate", f"run_dir={quoted(missing)}"), "run_dir=",
                         str(missing), "does not exist")
    assert not missing.exists()


def test_unknown_protocol_fails_with_one_line(cli: Cli, tmp_path: Path) -> None:
    check_one_line_error(cli("evaluate", f"run_dir={quoted(tmp_path)}", "protocols=[foo]"),
                         "protocols='foo'", "success, floating, noise, controls, pictures")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_folder_without_complete_runs_fails_with_one_line(cli: Cli, tiny_run: TinyRun,
                                                          tmp_path: Path) -> None:
    incomplete = copy_run(tiny_run.run_dir, tmp_path / RUN_REL, complete=False)
    check_one_line_error(cli("evaluate", f"run_dir={quoted(tmp_path)}"), "no complete run",
                         str(tmp_path))
    assert not (incomplete / "eval").exists()


@pytest.mark.slow
def test_no_run_dir_fails_with_one_line(cli: Cli) -> None:
    check_one_line_error(cli("evaluate"), "run_dir=None")


def test_quoted_run_dir_as_documented(evaluated: tuple[Path, subprocess.CompletedProcess],
                                      ) -> None:
    """A path containing '=' (``seed=0``) is passed quoted, as README and conf document (the
    module's full evaluation is such a call)."""
    out, proc = evaluated
    run_dir = out.parent
    assert run_dir.name == "seed=0" and f"run_dir='{run_dir}'" in proc.args
    assert proc.returncode == 0, proc.stderr
    assert (run_dir / "eval" / "success.csv").exists()


def test_a_horizontal_run_is_scored_on_the_three_bodies(monkeypatch: pytest.MonkeyPatch,
                                                         tmp_path: Path) -> None:
    """The horizontal conditions: the standard body keeps its name and seeds (``horizontal``,
    the first condition), slim and stout come beside it."""
    import pandas as pd

    import wam.evaluate as ev
    from wam.protocols import evaluation

    seen: dict[str, dict] = {}

    def fake(cfg, model, conditions, batches, episodes, n_envs, vec_env):  # noqa: ANN001
        seen.update(conditions)
        return pd.DataFrame(columns=["condition", "batch", "episode", "final_linking",
                                     "success"])

    monkeypatch.setattr(evaluation, "success_protocol", fake)
    run = tmp_path / "run"
    shutil.copytree(ev.resolve_policy("horizontal-paper-wl-seed2"), run)
    shutil.rmtree(run / "eval", ignore_errors=True)
    ev.evaluate_run(run, OmegaConf.create({"protocols": ["success"], "batches": 1,
                                           "episodes": 1, "n_envs": 1,
                                           "vec_env": "dummy"}))
    assert list(seen) == ["horizontal", "horizontal-slim", "horizontal-stout"]
    assert seen["horizontal"] == {} and seen["horizontal-stout"] == {"body": "stout"}


def test_success_draws_replay_the_protocol_episodes(monkeypatch: pytest.MonkeyPatch) -> None:
    """``success_draws`` replays the seeds and envs ``success_protocol`` runs, condition by
    condition and batch by batch, its rows in ``success.csv``'s order; the upright conditions
    are Table II's bodies in waves and floating is a separate call."""
    import wam.evaluate as ev
    from wam.agents.factory import fresh_draws
    from wam.agents.rollout import EpisodeRecord
    from wam.config import Config, validate

    calls: list[tuple[dict, int, int]] = []

    def fake(model, kwargs, n_envs, first_seed, n, **_):  # noqa: ANN001, ANN003
        calls.append((kwargs, first_seed, n))
        return [EpisodeRecord(seed=first_seed + k, linking=[0.0], success=False, final_info={},
                              first_obs={}, final_obs={}, observations=[]) for k in range(n)]

    from wam.protocols import success

    monkeypatch.setattr(success, "fresh_episodes", fake)
    cfg = validate(OmegaConf.structured(Config))
    conditions = ev.table_conditions("upright")
    assert list(conditions) == ["standard", "slim", "stout"]
    assert list(ev.floating_conditions()) == ["floating"]
    rows = ev.success_protocol(cfg, None, conditions, 2, 3, 2)
    draws = ev.success_draws(cfg, conditions, 2, 3)
    assert draws[["condition", "batch", "episode"]].equals(rows[["condition", "batch", "episode"]])
    assert [seed for _, seed, _ in calls] == [ev.success_seed(c, b) for c in range(3)
                                              for b in range(2)]
    replayed = [d["offset_x"] for kwargs, seed, n in calls for d in fresh_draws(kwargs, seed, n)]
    assert list(draws["offset_x"]) == replayed
    assert draws["offset_x"].nunique() == 18 and draws["offset_x"].abs().max() <= 0.2


def test_the_protocol_table_covers_every_protocol() -> None:
    """``wam.protocols.PROTOCOLS`` has a row per name of the schema (``EVAL_PROTOCOLS``, in its
    order) and the transport; each row's module exists and the scenarios are known ones."""
    import importlib

    from wam.config import EVAL_PROTOCOLS
    from wam.protocols import PROTOCOLS, runs_on
    from wam.sim.scene import SCENARIOS

    assert tuple(PROTOCOLS) == (*EVAL_PROTOCOLS, "transport")
    for p in PROTOCOLS.values():
        assert importlib.import_module(p.module) and set(p.scenarios) <= set(SCENARIOS)
        assert p.command == ("wam.transport" if p.name == "transport" else "wam.evaluate")
    assert runs_on("success", "horizontal") and not runs_on("floating", "horizontal")
    assert [n for n in EVAL_PROTOCOLS if not runs_on(n, "horizontal")] == [
        "floating", "noise", "generalization"]


def test_the_old_module_names_are_gone() -> None:
    """The protocols live in ``wam.protocols`` only (issue 27: no forwarding copies at the
    top of ``wam/``)."""
    import importlib.util

    for name in ("generalization", "reach", "video", "transport_protocol",
                 "transport_pictures"):
        assert importlib.util.find_spec(f"wam.{name}") is None
        assert importlib.util.find_spec(f"wam.protocols.{name}") is not None
