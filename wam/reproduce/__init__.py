"""``python -m wam.reproduce``: the whole chain — train, evaluate, publish, report — timed.

Presets:
- ``full``: the observation ablation (3 obs × 5 seeds, 2000 episodes), the horizontal policy
  (``horizontal_buoyant_perceive_envs16``: buoyant water, ``algo=perceive`` with 16 envs,
  15 000 episodes, seed 2; ``horizontal``: the 3000-episode one with the anchor weld, the
  earlier budget), every evaluation protocol on the W+L seed-0 policy and the horizontal
  policy (``SHIPPED_PROTOCOLS``; every other upright run Table II, floating, noise and the grid,
  ``RUN_PROTOCOLS``), transport (drag in the run's water and in buoyant water; lift at the
  default self-support and at full weight) with the W+L seed-0 policy, the scene calibration,
  then the compact results are published into ``reports/runs`` and the report is written to
  ``reports/``.
  The generalisation experiments (issue #13): the ``wide`` ablation (``sweeps/wide.yaml``:
  3 obs × 5 seeds trained on the wide domain), every ``wide`` and paper-protocol upright run
  evaluated on the grid (closed loop; the open-loop and shuffled controls for each
  representation's seed 0), on the Table II conditions and with the noise protocol; the ``wide``
  W+L seed-0 policy is shipped beside the paper one.
  The water experiments (issue #14): the horizontal policy trained in buoyant water and with
  ``algo=perceive`` for 3000 episodes, and with ``algo=fast`` for the shipped budget in either
  water (``WATER_EXPERIMENTS``), the shipped policies' Table II conditions in the other
  water model (``protocols=[water]``), the cradle lift of the horizontal policy out of buoyant
  water (``task=cradle``), and the calibration's scripted holds and lifts in both waters.
- ``smoke``: the same chain on a tiny budget into a scratch folder (a few minutes).
``--check`` regenerates the tables from the committed policies in ``reports/runs`` and fails
when they differ from the committed ``reports/results.json`` beyond the stated tolerance
(``wam.reproduce.check``).

Every training run, evaluation and transport is its own process; ``--jobs N`` (default 2)
runs N at a time (``wam.stages``: an experiment's evaluations start once its runs are trained,
the stages of one run folder one after another). Each process is deterministic, so the jobs
change wall times only; each training process is one job of its sweep (``wam.runs.sweeps``), the
same run as the ``-m`` sweep gives.
"""

from __future__ import annotations

import functools
import shutil
import subprocess
import sys
import time
from pathlib import Path

from wam.agents.manifest import write_manifest
from wam.files import atomic_write_json
from wam.protocols import PROTOCOLS, runs_on
from wam.provenance import git_commit, machine
from wam.runs.folders import find_run, matching_runs, read_config
from wam.runs.sweeps import sweep_file_jobs
from wam.stages import Stage, join, run_stages

ROOT = Path(__file__).resolve().parents[2]
REPORTS = ROOT / "reports"
PUBLISHED = REPORTS / "runs"
MANIFEST = REPORTS / "policies.json"
"""SHA-256 of every shipped policy (``wam.agents.manifest.check_manifest``)."""
EVAL_RUNS = ({"experiment": "ablation", "obs.name": "wl", "seed": 0},
             {"experiment": "horizontal_buoyant_perceive_envs16", "obs.name": "wl", "seed": 2},
             {"experiment": "wide", "obs.name": "wl", "seed": 0})
"""The shipped policies, found by their configs (``wam.runs.folders.find_run``; never by folder
names, which hold the config's hash): every protocol, and their ``final_model.zip`` is
published."""
WATER_EXPERIMENTS = ("horizontal_buoyant", "horizontal_buoyant_perceive", "horizontal_perceive",
                     "horizontal_long", "horizontal_buoyant_long")
"""The other horizontal runs of the water section (``sweeps/<name>.yaml`` each): 3000 episodes
in each water and algorithm, and the shipped budget (15 000) with ``algo=fast`` in each water."""
EXPERIMENTS = ("ablation", "horizontal_buoyant_perceive_envs16", "horizontal", "wide",
               *WATER_EXPERIMENTS)
"""The experiments the chain trains (``sweeps/<name>.yaml`` each)."""
GRID_EXPERIMENTS = ("ablation", "wide")
"""Upright experiments whose every run is evaluated on the generalisation grid."""
SHIPPED_PROTOCOLS = ("success", "floating", "noise", "pictures", "generalization")
"""The protocols of a shipped policy (``EVAL_RUNS``), names of ``wam.protocols.PROTOCOLS``,
each asked for where the table says it runs (the horizontal policy: Table II and pictures)."""
RUN_PROTOCOLS = ("success", "floating", "noise", "generalization")
"""The protocols of every other run the chain evaluates (each seed of ``GRID_EXPERIMENTS``):
Table II, floating, noise and the grid, so each is a distribution over seeds."""
CONTROL_EPISODES = 50  # episodes of the open-loop and shuffled controls, each obs's seed 0
DEFAULT_JOBS = 2
"""Stage processes at a time: the 2-core machine's cores (one process keeps ~1.4 busy; two
trainings at once take 0.79 of their serial time, three 0.77; ``wam.stages``)."""
IN_PROCESS_TRAIN = ["algo.vec_env=dummy"]
IN_PROCESS_EVAL = ["vec_env=dummy"]
"""With ``--jobs`` > 1 every training and evaluation keeps its envs in its own process
(``wam.config.VEC_ENVS``: the same runs and numbers, ``tests/test_run.py``): the processes side
by side keep the cores busy anyway, and in-process envs save the pipes and pickling. Measured
quiet: two 400-episode wide trainings at once 32.8 s against 38.3 s with subprocess envs; 200
evaluation episodes 7.9 CPU-s against 9.4."""
RUN_FILES = ("config.yaml", "summary.json", "episodes.csv", "online_eval.csv")

SMOKE_TRAIN = ["train=smoke", "train.episodes=32", "seed=0", "algo.n_envs=2", "algo.n_steps=10",
               "algo.batch_size=20", "algo.n_epochs=2", "train.final_eval_episodes=4"]
SMOKE_EVAL = ["batches=1", "episodes=4", "n_envs=2"]
SMOKE_TRANSPORT, SMOKE_GRID = (["episodes=2", "bodies=[standard]"],
                               ["generalization.episodes=2", "generalization.control_episodes=2"])
TRANSPORTS = (("transport drag", ["task=drag"]),
              ("transport drag buoyant", ["task=drag", "water=buoyant"]),
              ("transport lift", ["task=lift"]),
              ("transport lift full weight", ["task=lift", "lift_self_support=0"]))
"""Transport stages: the drag in the run's water and in buoyant water (issue #14: the upright
scenario measured in both), the lift at the default self-support and at full weight (the
report shows them side by side; ``wam.transport`` keeps all in one transport.csv)."""


def _run(stage: str, args: list[str], timings: dict[str, float]) -> None:
    """Run one stage as a subprocess from the repo root; stop the chain if it fails."""
    t0 = time.perf_counter()
    print(f"[reproduce] {stage}: {' '.join(args)}", flush=True)
    result = subprocess.run([sys.executable, *args], cwd=ROOT)
    timings[stage] = timings.get(stage, 0.0) + time.perf_counter() - t0
    if result.returncode != 0:
        raise SystemExit(f"[reproduce] stage {stage!r} failed with exit code {result.returncode}")


def shipped_runs(runs: Path, wheres: tuple[dict[str, object], ...] = EVAL_RUNS) -> list[Path]:
    """The run folders of ``wheres`` (default ``EVAL_RUNS``) below ``runs`` (``SystemExit``
    with one line if one is missing or ambiguous)."""
    try:
        return [find_run(runs, where) for where in wheres]
    except LookupError as err:
        raise SystemExit(f"[reproduce] error: a shipped run: {err}") from None


def experiment_runs(runs: Path, experiments: tuple[str, ...]) -> list[Path]:
    """The complete runs below ``runs`` whose config's experiment is one of ``experiments``."""
    return [run for run in matching_runs(runs, {})
            if read_config(run).get("experiment") in experiments]


def publish(runs: Path, dest: Path) -> None:
    """Copy the compact results of every complete run of the chain's experiments
    (``EXPERIMENTS``, not other runs that share ``runs``) into ``dest`` (policies only for
    ``EVAL_RUNS``, which ``--check`` re-evaluates), replacing those experiments' folders; the
    others (e.g. ``recipe``, run once from its preset) are kept."""
    tmp = dest.with_name(dest.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    shipped = set(shipped_runs(runs))
    for run in experiment_runs(runs, EXPERIMENTS):
        out = tmp / run.relative_to(runs)
        out.mkdir(parents=True)
        for name in RUN_FILES:
            if (run / name).exists():
                shutil.copy2(run / name, out / name)
        if (run / "eval").exists():
            shutil.copytree(run / "eval", out / "eval")
        if run in shipped and (run / "final_model.zip").exists():
            shutil.copy2(run / "final_model.zip", out / "final_model.zip")
    tmp.mkdir(parents=True, exist_ok=True)
    for kept in (p for p in (dest.iterdir() if dest.is_dir() else ()) if p.is_dir()):
        if kept.name not in EXPERIMENTS and not (tmp / kept.name).exists():
            shutil.copytree(kept, tmp / kept.name)
    shutil.rmtree(dest, ignore_errors=True)
    tmp.rename(dest)


def chain(preset: str, runs: Path, out: Path, jobs: int = 1) -> dict[str, float]:
    """Train, evaluate, (publish,) report, ``jobs`` processes at a time (``wam.stages``);
    return the summed wall time of each stage."""
    commit = git_commit()  # the code the chain starts from (its outputs never make it dirty)
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    extra = [f"runs_root={runs}", "train.progress=false", *(IN_PROCESS_TRAIN if jobs > 1 else [])]
    stages = [Stage("calibrate", ["-m", "wam.calibrate", "--out", str(out)])]
    for name in EXPERIMENTS:
        trains = train_stages(name, extra + (smoke_train(name) if preset == "smoke" else []))
        stages += join(trains, functools.partial(experiment_stages, preset, runs, name, jobs))
    run_stages(stages, jobs, timings, ROOT,
               runs / ".reproduce" / time.strftime("%Y%m%d-%H%M%S") if jobs > 1 else None)
    if preset == "full":
        publish(runs, PUBLISHED)
        write_manifest(MANIFEST, PUBLISHED, ROOT)
        atomic_write_json(out / "reproduction.json", {
            "stages": timings, "wall_s": time.perf_counter() - t0, "jobs": jobs,
            "note": f"`python -m wam.reproduce --jobs {jobs}` at {commit} on {machine()}; "
            "stage wall times (summed over a stage's processes, which ran up to "
            f"{jobs} at a time) and the chain's wall time, before the report stage."})
    _run("report", ["-m", "wam.report", "--no-evaluate", "--runs",  # the chain evaluated
                    str(PUBLISHED if preset == "full" else runs), "--out", str(out)], timings)
    return timings


def smoke_train(experiment: str) -> list[str]:
    """``SMOKE_TRAIN`` for ``sweeps/<experiment>.yaml``: one seed, the shipped run's where the
    experiment ships one (``EVAL_RUNS``; so the chain's evaluations find it), else 0."""
    seed = next((w["seed"] for w in EVAL_RUNS if w["experiment"] == experiment), 0)
    return [f"seed={seed}" if arg.startswith("seed=") else arg for arg in SMOKE_TRAIN]


def train_stages(name: str, extra: list[str]) -> list[Stage]:
    """One ``wam.run`` process per job of ``sweeps/<name>.yaml`` (the sweep's own expansion,
    ``wam.runs.sweeps``: the same runs as ``python -m wam.run --config-dir sweeps --config-name
    <name> -m <extra>``)."""
    return [Stage(f"train {name}", ["-m", "wam.run", "--config-dir", "sweeps", "--config-name",
                                    name, *job]) for job in sweep_file_jobs(name, extra)]


def experiment_stages(preset: str, runs: Path, experiment: str, jobs: int = 1) -> list[Stage]:
    """What the chain does with an experiment's runs once all are trained: evaluate its shipped
    run (``EVAL_RUNS``) with every protocol and in the other water, every run of a
    ``GRID_EXPERIMENTS`` experiment on the grid, the transports of the shipped upright policy
    and the cradle of the horizontal one. Stages of one run folder run one at a time; with
    ``jobs`` > 1 the evaluations keep their envs in-process (``IN_PROCESS_EVAL``)."""
    eval_extra = [*(SMOKE_EVAL + SMOKE_GRID if preset == "smoke" else []),
                  *(IN_PROCESS_EVAL if jobs > 1 else [])]
    wheres = tuple(where for where in EVAL_RUNS if where["experiment"] == experiment)
    shipped = shipped_runs(runs, wheres)
    grid = experiment_runs(runs, (experiment,)) if experiment in GRID_EXPERIMENTS else []
    stages = [Stage("evaluate" if run in shipped else "evaluate grid",
                    ["-m", "wam.evaluate", f"run_dir='{run}'",
                     *evaluation_args(run, run in shipped), *eval_extra], str(run))
              for run in [*shipped, *(run for run in grid if run not in shipped)]]
    for where, run in zip(wheres, shipped, strict=True):
        # the Table II conditions in the other water model (not in --check)
        stages.append(Stage("evaluate water", ["-m", "wam.evaluate", f"run_dir='{run}'",
                                               protocols_arg(("water",)), *eval_extra],
                            str(run)))
        if where is EVAL_RUNS[0]:
            stages += [Stage(stage, args, str(run))
                       for stage, args in transport_stages(preset, run)]
        if where is EVAL_RUNS[1]:  # the horizontal policy, lifted out of buoyant water
            stages.append(Stage("transport cradle", [
                "-m", "wam.transport", f"run_dir='{run}'", "task=cradle", "water=buoyant",
                *(SMOKE_TRANSPORT if preset == "smoke" else [])], str(run)))
    return stages


def protocols_arg(names: tuple[str, ...], scenario: str | None = None) -> str:
    """``protocols=[...]`` of ``wam.evaluate`` for ``names`` (``wam.protocols.PROTOCOLS``;
    with ``scenario``, only those the table runs on it).

    Raises:
        KeyError: a name that is not an evaluation protocol of the table.
    """
    for name in names:
        if PROTOCOLS[name].command != "wam.evaluate":
            raise KeyError(f"{name!r} is not a protocol of wam.evaluate")
    kept = [name for name in names if scenario is None or runs_on(name, scenario)]
    return f"protocols=[{','.join(kept)}]"


def evaluation_args(run_dir: Path, shipped: bool) -> list[str]:
    """The protocols of a run of the chain (its scenario and seed read from its config):
    ``SHIPPED_PROTOCOLS`` for a shipped policy, ``RUN_PROTOCOLS`` for every other run, each
    where ``wam.protocols.PROTOCOLS`` runs it; with the grid, its controls for seed 0."""
    config = read_config(run_dir)
    scenario = str((config.get("scenario") or {}).get("name", "upright"))
    names = SHIPPED_PROTOCOLS if shipped else RUN_PROTOCOLS
    args = [protocols_arg(names, scenario)]
    if "generalization" in names and runs_on("generalization", scenario):
        seed = int(config.get("seed", 0))
        args.append(f"generalization.control_episodes={CONTROL_EPISODES if seed == 0 else 0}")
    return args


def transport_stages(preset: str, run_dir: Path) -> list[tuple[str, list[str]]]:
    """(stage, arguments) of each transport of the chain with the policy in ``run_dir``."""
    extra = SMOKE_TRANSPORT if preset == "smoke" else []
    return [(stage, ["-m", "wam.transport", f"run_dir='{run_dir}'", *task, *extra])
            for stage, task in TRANSPORTS]
