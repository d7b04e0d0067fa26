"""``wam.reproduce``: the chain's stages (without running them) and the table comparison."""

from __future__ import annotations

from pathlib import Path

import pytest

from wam import reproduce


def _stages(monkeypatch: pytest.MonkeyPatch, preset: str, tmp_path: Path) -> list[list[str]]:
    """The argument lists the chain would run, in order (nothing is run or published)."""
    calls: list[list[str]] = []
    monkeypatch.setattr(reproduce, "_run", lambda stage, args, timings: calls.append(args))
    monkeypatch.setattr(reproduce, "publish", lambda runs, dest: None)
    monkeypatch.setattr(reproduce, "atomic_write_json", lambda path, data: None)
    reproduce.chain(preset, tmp_path / "runs", tmp_path / "out")
    return calls


@pytest.mark.parametrize("preset", ["smoke", "full"])
def test_chain_lifts_at_the_default_and_at_full_weight(
    monkeypatch: pytest.MonkeyPatch, preset: str, tmp_path: Path
) -> None:
    transports = [a for a in _stages(monkeypatch, preset, tmp_path) if a[1] == "wam.transport"]
    run_dir = f"run_dir='{tmp_path / 'runs' / reproduce.EVAL_RUNS[0]}'"
    smoke = reproduce.SMOKE_TRANSPORT if preset == "smoke" else []
    assert transports == [
        ["-m", "wam.transport", run_dir, "task=drag", *smoke],
        ["-m", "wam.transport", run_dir, "task=lift", *smoke],
        ["-m", "wam.transport", run_dir, "task=lift", "lift_self_support=0", *smoke],
    ]


def test_chain_reports_after_the_transports(monkeypatch: pytest.MonkeyPatch,
                                            tmp_path: Path) -> None:
    modules = [a[1] for a in _stages(monkeypatch, "smoke", tmp_path)]
    assert modules.count("wam.transport") == 3
    assert modules.index("wam.report") > max(i for i, m in enumerate(modules)
                                             if m == "wam.transport")


def test_compare_ignores_transport_rows() -> None:
    # --check re-evaluates the policies only (its fresh tables have no transport); extra
    # transport rows such as a second lift must not make it fail.
    success = {"standard": {"mean": 99.0}}
    committed = {"success": success, "noise": {"0.0": [1.0, 1.5]},
                 "transport": {"lift (self-support 50 %)": {}, "lift (full weight)": {}}}
    fresh = {"success": success, "noise": {"0.0": [1.0, 1.5]}, "transport": {}}
    assert reproduce.compare(committed, fresh, reproduce.SUCCESS_TOLERANCE_PCT) == []
    fresh["success"] = {"standard": {"mean": 97.0}}
    assert reproduce.compare(committed, fresh, 0.5) == ["success[standard] 97.00 vs 99.00"]


def test_publish_copies_only_the_chains_experiments(tmp_path: Path) -> None:
    runs, dest = tmp_path / "runs", tmp_path / "published"
    for rel in ("ablation/upright-standard-wl-sigma0.0/seed=0",
                "horizontal/horizontal-standard-wl-sigma0.0/seed=0",
                "my_experiment/upright-standard-wl-sigma0.0/seed=0",
                ".sweeps/ablation/0"):
        (runs / rel).mkdir(parents=True)
        (runs / rel / "summary.json").write_text("{}")
        (runs / rel / "config.yaml").write_text("seed: 0\n")
    evaluated = runs / "ablation/upright-standard-wl-sigma0.0/seed=0"
    (evaluated / "eval").mkdir()
    (evaluated / "eval" / "success.csv").write_text("x\n")
    (evaluated / "final_model.zip").write_bytes(b"zip")
    (evaluated / "checkpoints").mkdir()
    (dest / "stale").mkdir(parents=True)
    reproduce.publish(runs, dest)
    published = sorted(str(p.parent.relative_to(dest)) for p in dest.rglob("summary.json"))
    assert published == ["ablation/upright-standard-wl-sigma0.0/seed=0",
                         "horizontal/horizontal-standard-wl-sigma0.0/seed=0"]
    copied = dest / "ablation/upright-standard-wl-sigma0.0/seed=0"
    assert (copied / "final_model.zip").is_file() and (copied / "eval" / "success.csv").is_file()
    assert not (copied / "checkpoints").exists() and not (dest / "stale").exists()
    assert not (dest / "horizontal/horizontal-standard-wl-sigma0.0/seed=0/final_model.zip").exists()


def test_publish_ships_policies_of_the_shipped_runs_only(tmp_path: Path) -> None:
    runs, dest = tmp_path / "runs", tmp_path / "published"
    for seed in (0, 1):
        rel = f"wide/upright-standard-wl-sigma0.0/seed={seed}"
        (runs / rel / "eval").mkdir(parents=True)
        (runs / rel / "summary.json").write_text("{}")
        (runs / rel / "final_model.zip").write_bytes(b"zip")
    reproduce.publish(runs, dest)
    assert (dest / "wide/upright-standard-wl-sigma0.0/seed=0/final_model.zip").is_file()
    assert not (dest / "wide/upright-standard-wl-sigma0.0/seed=1/final_model.zip").exists()
    assert (dest / "wide/upright-standard-wl-sigma0.0/seed=1/eval").is_dir()


def test_evaluation_args_per_run(tmp_path: Path) -> None:
    """Shipped runs every protocol (upright: with the grid); wide runs Table II, noise and the
    grid; paper runs Table II and the grid; controls only for seed 0; horizontal no grid."""
    args = reproduce.evaluation_args
    assert args("horizontal/horizontal-standard-wl-sigma0.0/seed=0") == []
    assert "pictures" in args("ablation/upright-standard-wl-sigma0.0/seed=0")[0]
    assert args("wide/upright-standard-pos-sigma0.0/seed=0") == [
        "protocols=[success,floating,noise,generalization]",
        f"generalization.control_episodes={reproduce.CONTROL_EPISODES}"]
    assert args("ablation/upright-standard-w-sigma0.0/seed=3") == [
        "protocols=[success,floating,generalization]", "generalization.control_episodes=0"]
    for rel in ("ablation/upright-standard-w-sigma0.0/seed=3", "wide/x/seed=1", ".sweeps/wide/0"):
        (tmp_path / rel).mkdir(parents=True)
        (tmp_path / rel / "summary.json").write_text("{}")
    order = reproduce.evaluated_runs(tmp_path)
    assert order[:3] == list(reproduce.EVAL_RUNS)
    assert order[3:] == ["ablation/upright-standard-w-sigma0.0/seed=3", "wide/x/seed=1"]


def test_chain_records_the_commit_it_started_from(monkeypatch: pytest.MonkeyPatch,
                                                  tmp_path: Path) -> None:
    commits = iter(["abc1234", "abc1234+dirty"])
    written: dict[str, dict] = {}
    monkeypatch.setattr(reproduce, "git_commit", lambda: next(commits))
    monkeypatch.setattr(reproduce, "_run", lambda stage, args, timings: None)
    monkeypatch.setattr(reproduce, "publish", lambda runs, dest: None)
    monkeypatch.setattr(reproduce, "atomic_write_json",
                        lambda path, data: written.setdefault(path.name, data))
    reproduce.chain("full", tmp_path / "runs", tmp_path / "out")
    assert "at abc1234 on" in written["reproduction.json"]["note"]
