"""``wam.reproduce``: the chain's stages (without running them) and the table comparison."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from wam import reproduce
from wam.reproduce import check as check_module
from wam.reproduce.check import compare
from wam.runs.folders import find_run
from wam.runs.identity import run_name
from wam.stages import Stage

PUBLISHED = Path(__file__).resolve().parents[1] / "reports" / "runs"


def _runs(runs: Path) -> Path:
    """The committed runs' configs and summaries (no models, logs or evaluations) in ``runs``:
    what the chain finds after training, named by the configs' hashes."""
    shutil.copytree(PUBLISHED, runs, ignore=shutil.ignore_patterns(
        "eval", "*.zip", "*.csv"))
    return runs


def _serial(calls: list[list[str]]) -> Callable[..., None]:
    """A ``run_stages`` that runs nothing: records each stage's arguments in the order one slot
    would start them, adding the stages their ``then`` returns."""
    def fake(stages: list[Stage], jobs: int, timings: dict, cwd: Path, logs: Path | None) -> None:
        pending = list(stages)
        while pending:
            stage = pending.pop(0)
            calls.append(stage.args)
            pending += stage.then() if stage.then else []
    return fake


def _stages(monkeypatch: pytest.MonkeyPatch, preset: str, tmp_path: Path,
            jobs: int = 1) -> list[list[str]]:
    """The argument lists the chain would run, in order (nothing is run or published)."""
    _runs(tmp_path / "runs")
    calls: list[list[str]] = []
    monkeypatch.setattr(reproduce, "_run", lambda stage, args, timings: calls.append(args))
    monkeypatch.setattr(reproduce, "run_stages", _serial(calls))
    monkeypatch.setattr(reproduce, "publish", lambda runs, dest: None)
    monkeypatch.setattr(reproduce, "atomic_write_json", lambda path, data: None)
    reproduce.chain(preset, tmp_path / "runs", tmp_path / "out", jobs)
    return calls


@pytest.mark.parametrize("jobs", [1, 2])
def test_side_by_side_processes_keep_their_envs_in_process(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path, jobs: int) -> None:
    """With two or more jobs every training and evaluation runs its envs in its own process
    (the same numbers, less CPU); one job leaves each its subprocess envs."""
    stages = _stages(monkeypatch, "full", tmp_path, jobs)
    trains = [a for a in stages if a[1] == "wam.run"]
    evaluations = [a for a in stages if a[1] == "wam.evaluate"]
    assert len(trains) > 30 and len(evaluations) > 30
    side_by_side = jobs > 1
    assert all(("algo.vec_env=dummy" in a) == side_by_side for a in trains)
    assert all(("vec_env=dummy" in a) == side_by_side for a in evaluations)


@pytest.mark.parametrize("preset", ["smoke", "full"])
def test_chain_drags_in_both_waters_and_lifts_at_the_default_and_at_full_weight(
    monkeypatch: pytest.MonkeyPatch, preset: str, tmp_path: Path
) -> None:
    transports = [a for a in _stages(monkeypatch, preset, tmp_path) if a[1] == "wam.transport"]
    run_dir = f"run_dir='{find_run(tmp_path / 'runs', reproduce.EVAL_RUNS[0])}'"
    horizontal = f"run_dir='{find_run(tmp_path / 'runs', reproduce.EVAL_RUNS[1])}'"
    smoke = reproduce.SMOKE_TRANSPORT if preset == "smoke" else []
    assert transports == [
        ["-m", "wam.transport", run_dir, "task=drag", *smoke],
        ["-m", "wam.transport", run_dir, "task=drag", "water=buoyant", *smoke],
        ["-m", "wam.transport", run_dir, "task=lift", *smoke],
        ["-m", "wam.transport", run_dir, "task=lift", "lift_self_support=0", *smoke],
        ["-m", "wam.transport", horizontal, "task=cradle", "water=buoyant", *smoke],
    ]


def test_chain_evaluates_the_shipped_policies_in_the_other_water(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    stages = _stages(monkeypatch, "full", tmp_path)
    water = [a for a in stages if "protocols=[water]" in a]
    shipped = reproduce.shipped_runs(tmp_path / "runs")
    assert [a[2] for a in water] == [f"run_dir='{run}'" for run in shipped]
    trains = [a[a.index("--config-name") + 1] for a in stages if "--config-name" in a]
    assert set(reproduce.WATER_EXPERIMENTS) <= set(trains)


def test_chain_reports_after_the_transports(monkeypatch: pytest.MonkeyPatch,
                                            tmp_path: Path) -> None:
    modules = [a[1] for a in _stages(monkeypatch, "smoke", tmp_path)]
    assert modules.count("wam.transport") == 5
    assert modules.index("wam.report") > max(i for i, m in enumerate(modules)
                                             if m == "wam.transport")


def test_compare_ignores_transport_rows() -> None:
    # --check re-evaluates the policies only (its fresh tables have no transport); extra
    # transport rows such as a second lift must not make it fail.
    success = {"standard": {"mean": 99.0}}
    committed = {"success": success, "noise": {"0.0": [1.0, 1.5]},
                 "transport": {"lift (self-support 50 %)": {}, "lift (full weight)": {}}}
    fresh = {"success": success, "noise": {"0.0": [1.0, 1.5]}, "transport": {}}
    assert compare(committed, fresh, check_module.SUCCESS_TOLERANCE_PCT) == []
    fresh["success"] = {"standard": {"mean": 97.0}}
    assert compare(committed, fresh, 0.5) == ["success[standard] 97.00 vs 99.00"]


def test_publish_copies_only_the_chains_experiments(tmp_path: Path) -> None:
    runs, dest = _runs(tmp_path / "runs"), tmp_path / "published"
    shipped = find_run(runs, reproduce.EVAL_RUNS[0])
    other = runs / "my_experiment" / "x" / "seed=0"
    shutil.copytree(shipped, other)
    (other / "config.yaml").write_text((other / "config.yaml").read_text().replace(
        "experiment: ablation", "experiment: my_experiment"))
    shutil.copytree(shipped, runs / ".sweeps" / "ablation" / "0")
    (shipped / "eval").mkdir()
    (shipped / "eval" / "success.csv").write_text("x\n")
    (shipped / "final_model.zip").write_bytes(b"zip")
    (shipped / "checkpoints").mkdir()
    (dest / "ablation" / "stale").mkdir(parents=True)  # a chain experiment's old run: replaced
    (dest / "recipe" / "kept" / "seed=0").mkdir(parents=True)  # not the chain's: kept
    (dest / "recipe" / "kept" / "seed=0" / "summary.json").write_text("{}")
    reproduce.publish(runs, dest)
    published = sorted(p.parent.relative_to(dest) for p in dest.rglob("summary.json")
                       if p.parts[len(dest.parts)] in reproduce.EXPERIMENTS)
    assert published == sorted(p.parent.relative_to(PUBLISHED)
                               for p in PUBLISHED.rglob("summary.json")
                               if p.parts[len(PUBLISHED.parts)] in reproduce.EXPERIMENTS)
    assert (dest / "recipe" / "kept" / "seed=0" / "summary.json").is_file()
    copied = dest / shipped.relative_to(runs)
    assert (copied / "final_model.zip").is_file() and (copied / "eval" / "success.csv").is_file()
    assert not (copied / "checkpoints").exists() and not (dest / "ablation" / "stale").exists()
    assert sorted(p.parent for p in dest.rglob("final_model.zip")) == [copied]


def test_shipped_runs_are_found_by_config_whatever_their_hash(tmp_path: Path) -> None:
    """Smoke overrides change every folder's hash; the chain still finds its shipped runs."""
    runs = _runs(tmp_path / "runs")
    for config in runs.rglob("config.yaml"):
        config.write_text(config.read_text().replace("episodes: 2000", "episodes: 32"))
    found = reproduce.shipped_runs(runs)
    assert [p.relative_to(runs).parts[0] for p in found] == [
        "ablation", "horizontal_buoyant_perceive_envs16", "wide"]
    shutil.rmtree(found[2].parent)
    with pytest.raises(SystemExit, match=r"a shipped run: 0 complete runs with experiment=wide"):
        reproduce.shipped_runs(runs)


def test_evaluation_args_per_run(tmp_path: Path) -> None:
    """Shipped runs every protocol (upright: with the grid); every other run Table II, floating,
    noise and the grid (the noise row a distribution over seeds); controls only for seed 0;
    horizontal only the protocols the table runs on it, no grid."""
    runs = _runs(tmp_path / "runs")
    args = reproduce.evaluation_args
    run = {(e, o, s): find_run(runs, {"experiment": e, "obs.name": o, "seed": s})
           for e, o, s in (("horizontal_buoyant_perceive_envs16", "wl", 2), ("ablation", "wl", 0),
                           ("wide", "pos", 0),
                           ("ablation", "w", 3))}
    assert args(run["horizontal_buoyant_perceive_envs16", "wl", 2], True) == [
        "protocols=[success,pictures]"]
    assert args(run["ablation", "wl", 0], True) == [
        "protocols=[success,floating,noise,pictures,generalization]",
        f"generalization.control_episodes={reproduce.CONTROL_EPISODES}"]
    assert args(run["wide", "pos", 0], False) == [
        "protocols=[success,floating,noise,generalization]",
        f"generalization.control_episodes={reproduce.CONTROL_EPISODES}"]
    assert args(run["ablation", "w", 3], False) == [
        "protocols=[success,floating,noise,generalization]", "generalization.control_episodes=0"]


def test_the_chain_asks_for_protocols_of_the_table() -> None:
    """Every protocol the chain asks ``wam.evaluate`` for is a row of ``wam.protocols``'s table
    run by ``wam.evaluate``; a name outside it is refused."""
    from wam.protocols import PROTOCOLS

    for names in (reproduce.SHIPPED_PROTOCOLS, reproduce.RUN_PROTOCOLS, ("water",)):
        assert all(PROTOCOLS[name].command == "wam.evaluate" for name in names)
    assert reproduce.protocols_arg(("success", "noise"), "horizontal") == "protocols=[success]"
    with pytest.raises(KeyError):
        reproduce.protocols_arg(("transport",))
    with pytest.raises(KeyError):
        reproduce.protocols_arg(("table2",))


@pytest.mark.parametrize("experiment", ["ablation", "wide", "horizontal_buoyant_perceive_envs16"])
def test_experiment_stages_evaluate_the_shipped_run_first_then_every_grid_run(
        tmp_path: Path, experiment: str) -> None:
    runs = _runs(tmp_path / "runs")
    stages = reproduce.experiment_stages("full", runs, experiment)
    evaluations = [s for s in stages if s.name in ("evaluate", "evaluate grid")]
    shipped = [r for r in reproduce.shipped_runs(runs) if r.parts[-3] == experiment]
    assert len(shipped) == 1 and evaluations[0].folder == str(shipped[0])
    assert sorted(s.folder for s in evaluations) == sorted(
        str(r) for r in reproduce.experiment_runs(runs, (experiment,)))
    assert len(evaluations) == (1 if experiment.startswith("horizontal") else 15)
    assert all(s.folder == str(shipped[0]) for s in stages if s.name != "evaluate grid")
    names = [s.name for s in stages]
    assert names.count("evaluate water") == 1
    assert names.count("transport cradle") == experiment.startswith("horizontal")
    assert sum(n.startswith("transport drag") for n in names) == 2 * (experiment == "ablation")


@pytest.mark.parametrize(("preset", "n"), [("full", 15), ("smoke", 3)])
def test_train_stages_are_the_sweeps_jobs(preset: str, n: int) -> None:
    extra = ["runs_root=/x", *(reproduce.SMOKE_TRAIN if preset == "smoke" else [])]
    stages = reproduce.train_stages("ablation", extra)
    assert len(stages) == n and {s.name for s in stages} == {"train ablation"}
    assert stages[0].args[:5] == ["-m", "wam.run", "--config-dir", "sweeps", "--config-name"]
    jobs = [s.args[6:] for s in stages]
    assert jobs[0][:2] == ["obs=wl", "seed=0"] and "runs_root=/x" in jobs[0]
    assert len({tuple(j) for j in jobs}) == n
    assert "-m" not in stages[0].args[2:]
    horizontal = reproduce.train_stages("horizontal", [])
    assert [s.args[6:] for s in horizontal] == [["seed=0", "train.episodes=3000"]]


def test_smoke_trains_the_shipped_seed_of_each_experiment() -> None:
    """The smoke chain trains one seed per sweep: the one its evaluations look for."""
    assert "seed=2" in reproduce.smoke_train("horizontal_buoyant_perceive_envs16")
    assert "seed=0" in reproduce.smoke_train("ablation")
    assert "seed=0" in reproduce.smoke_train("horizontal_long")
    for name in reproduce.EXPERIMENTS:
        args = reproduce.smoke_train(name)
        assert sum(a.startswith("seed=") for a in args) == 1
        assert [a for a in args if not a.startswith("seed=")] == [
            a for a in reproduce.SMOKE_TRAIN if not a.startswith("seed=")]


def test_chain_records_the_commit_it_started_from(monkeypatch: pytest.MonkeyPatch,
                                                  tmp_path: Path) -> None:
    _runs(tmp_path / "runs")
    commits = iter(["abc1234", "abc1234+dirty"])
    written: dict[str, dict] = {}
    monkeypatch.setattr(reproduce, "git_commit", lambda: next(commits))
    monkeypatch.setattr(reproduce, "_run", lambda stage, args, timings: None)
    monkeypatch.setattr(reproduce, "run_stages", _serial([]))
    monkeypatch.setattr(reproduce, "publish", lambda runs, dest: None)
    monkeypatch.setattr(reproduce, "atomic_write_json",
                        lambda path, data: written.setdefault(path.name, data))
    reproduce.chain("full", tmp_path / "runs", tmp_path / "out")
    assert "at abc1234 on" in written["reproduction.json"]["note"]
    assert written["reproduction.json"]["jobs"] == 1 and written["reproduction.json"]["wall_s"] > 0


@pytest.mark.parametrize(("experiment", "job"), [("ablation", 0), ("horizontal_buoyant_long", 0),
                                                ("horizontal_buoyant_perceive_envs16", 0),
                                                ("wide", 14)])
def test_a_train_stage_makes_the_run_the_sweep_made(experiment: str, job: int) -> None:
    """One process per sweep job must give the config (so the folder) of the published run
    that the ``-m`` sweep trained: its name, hash included."""
    stage = reproduce.train_stages(experiment, ["runs_root=/x", "train.progress=false"])[job]
    out = subprocess.run([sys.executable, *stage.args, "--cfg", "job"], cwd=reproduce.ROOT,
                         capture_output=True, text=True, check=True).stdout
    config = yaml.safe_load(out)
    name = run_name(config)
    folder = PUBLISHED / experiment / name / f"seed={config['seed']}"
    assert (folder / "summary.json").is_file(), f"{name} is not a published {experiment} run"


@pytest.mark.parametrize("drift", [0.0, 5.0])
def test_check_reevaluates_every_shipped_policy_and_compares(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], drift: float) -> None:
    """``--check`` evaluates each shipped policy (one stage per run folder, its protocols) and
    the recipe's (``CHECK_RUNS``: Table II, floating, noise), and fails when the fresh tables
    move beyond the tolerance."""
    seen: list[Stage] = []
    monkeypatch.setattr(check_module, "run_stages",
                        lambda stages, jobs, timings, cwd, logs: seen.extend(stages))

    def report(stage: str, args: list[str], timings: dict) -> None:
        results = json.loads((reproduce.REPORTS / "results.json").read_text())
        for row in results["success"].values():
            if row is not None:
                row["mean"] += drift
        out = Path(args[args.index("--out") + 1])
        out.mkdir(parents=True)
        (out / "results.json").write_text(json.dumps(results))

    monkeypatch.setattr(check_module, "_run", report)
    assert check_module.check(jobs=2) == (1 if drift else 0)
    experiments = [w["experiment"] for w in (*reproduce.EVAL_RUNS, *check_module.CHECK_RUNS)]
    assert [Path(str(s.folder)).parts[-3] for s in seen] == experiments
    assert all(s.name == "evaluate" and s.args[:2] == ["-m", "wam.evaluate"] for s in seen)
    assert all(s.args[-1] == "vec_env=dummy" for s in seen)
    assert seen[-1].args[3] == "protocols=[success,floating,noise]"
    out = capsys.readouterr().out
    assert ("FAILED" in out) == bool(drift) and "2 at a time" in out


def test_compare_checks_every_seed_of_the_protocol_tables() -> None:
    """A seed's Table II value moving by more than the tolerance fails, a Γ row is held to
    ``LINKING_TOLERANCE``, and a seed missing from the fresh tables fails."""
    def tables(success: float, linking: float, seeds: tuple[str, ...] = ("0", "1")) -> dict:
        return {"protocols": {"recipe": {
            "table2": {"standard": {"mean": success, "seeds": {s: success for s in seeds}}},
            "noise": {"final_linking_0.3": {"seeds": {s: linking for s in seeds}}}}}}

    committed = tables(99.0, 1.80)
    assert compare(committed, tables(99.4, 1.8009), 0.5) == []
    assert compare(committed, tables(98.0, 1.80), 0.5) == [
        "recipe.table2.standard[0] 98.0 vs 99.0", "recipe.table2.standard[1] 98.0 vs 99.0"]
    assert compare(committed, tables(99.0, 1.79), 0.5) == [
        "recipe.noise.final_linking_0.3[0] 1.79 vs 1.8",
        "recipe.noise.final_linking_0.3[1] 1.79 vs 1.8"]
    assert compare(committed, tables(99.0, 1.80, ("0",)), 0.5) == [
        "recipe.table2.standard[1] None vs 99.0", "recipe.noise.final_linking_0.3[1] None vs 1.8"]


def test_forget_outputs_deletes_only_the_protocols_files(tmp_path: Path) -> None:
    """Before the check re-evaluates a run, the files of the protocols it runs go (so only
    fresh ones are read); the run's other evaluations (grid, controls) stay."""
    ev = tmp_path / "eval"
    (ev / "holds").mkdir(parents=True)
    for name in ("success.csv", "noise.csv", "controls.csv", "generalization.csv",
                 "holds/a.png", "holds.json"):
        (ev / name).write_text("x")
    check_module.forget_outputs(tmp_path, "protocols=[success,floating,noise,pictures]")
    assert sorted(p.name for p in ev.iterdir()) == ["controls.csv", "generalization.csv"]
