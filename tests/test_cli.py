"""Every bad override of ``wam.run``, ``wam.evaluate`` and ``wam.transport``: one line on stderr,
exit code 2, nothing written (issue 12 §3); and ``wam.cli``'s pieces in-process."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from wam.cli import CommandLineError, _variants, precheck
from wam.config import Config, EvalConf, TransportConf, register_configs, validate

if TYPE_CHECKING:
    from conftest import Cli

register_configs()
slow = pytest.mark.slow  # a fresh interpreter each (seconds): the default suite keeps one per path

# (override, words the one error line must contain)
RUN_CASES = [
    ("obs=foo", ["obs=foo", "allowed: pos, w, wl"]),
    pytest.param("motion=dance", ["motion=dance", "waves"], marks=slow),
    pytest.param("algo=turbo", ["algo=turbo", "fast, paper"], marks=slow),
    ("train.episodes=abc", ["train.episodes=abc", "an integer"]),
    ("+algo.lr=0", ["algo.lr=0", "not a known key", "learning_rate"]),
    pytest.param("algo.lr=0", ["algo.lr=0", "not a known key", "learning_rate"], marks=slow),
    pytest.param("train.torch_threads=0", ["train.torch_threads=0", ">= 1"], marks=slow),
    pytest.param("algo.lstm_hidden_size=0", ["algo.lstm_hidden_size=0", ">= 1"], marks=slow),
    ("algo.ent_coef=nan", ["algo.ent_coef=nan", "finite"]),
    pytest.param("env.beta1=nan", ["env.beta1=nan", "finite"], marks=slow),
    pytest.param("algo.gae_lambda=-5", ["algo.gae_lambda=-5", "0 <= lambda <= 1"], marks=slow),
    pytest.param("hydra/launcher=nope", ["hydra/launcher=nope", "joblib"], marks=slow),
]


def _assert_one_line(proc, words: list[str]) -> None:
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("error: ") and "allowed" in lines[0], lines[0]
    for word in words:
        assert word in lines[0], lines[0]
    assert proc.stdout.strip() == ""


@pytest.mark.parametrize(("override", "words"), RUN_CASES)
def test_run_bad_override_is_one_line(cli: Cli, tmp_path: Path, override: str,
                                      words: list[str]) -> None:
    runs_root = tmp_path / "runs"
    proc = cli("run", f"runs_root={runs_root}", "train=smoke", override, timeout=180)
    _assert_one_line(proc, words)
    assert not runs_root.exists()


@pytest.mark.slow
def test_run_bad_value_inside_a_sweep_stops_every_job(cli: Cli, tmp_path: Path) -> None:
    runs_root = tmp_path / "runs"
    proc = cli("run", "-m", f"runs_root={runs_root}", "train=smoke", "seed=0-1",
               "algo.ent_coef=0.01,nan", timeout=180)
    _assert_one_line(proc, ["algo.ent_coef=nan"])
    assert not runs_root.exists()


EVAL_CASES = [
    ("batches=abc", ["batches=abc", "an integer"]),
    ("+lr=0", ["lr=0", "not a known key", "protocols"]),
    pytest.param("lr=0", ["lr=0", "not a known key"], marks=slow),
    pytest.param("sigmas=[nan]", ["sigmas=nan"], marks=slow),
    pytest.param("n_envs=0", ["n_envs=0", ">= 1"], marks=slow),
    ("vec_env=threads", ["vec_env='threads'", "subproc, dummy"]),
    pytest.param("protocols=[dance]", ["protocols='dance'", "success"], marks=slow),
    pytest.param("hydra/launcher=nope", ["hydra/launcher=nope"], marks=slow),
]


TRANSPORT_CASES = [
    pytest.param("episodes=abc", ["episodes=abc", "an integer"], marks=slow),
    ("+speed=2", ["speed=2", "not a known key", "task"]),
    pytest.param("hold_keeping=maybe", ["hold_keeping=maybe", "true, false"], marks=slow),
    pytest.param("lift_squeeze=nan", ["lift_squeeze=nan"], marks=slow),
    pytest.param("task=fly", ["task='fly'", "drag, lift"], marks=slow),
]


def _with_module(module: str, cases: list) -> list:
    """``(override, words)`` cases (plain tuples or ``pytest.param``) with ``module`` first."""
    out = []
    for case in cases:
        values, marks = (case.values, case.marks) if hasattr(case, "values") else (case, ())
        out.append(pytest.param(module, *values, marks=marks, id=f"{module}-{values[0]}"))
    return out


@pytest.mark.parametrize(("module", "override", "words"),
                         _with_module("evaluate", EVAL_CASES)
                         + _with_module("transport", TRANSPORT_CASES))
def test_evaluate_and_transport_bad_override_is_one_line(cli: Cli, tmp_path: Path, module: str,
                                                         override: str,
                                                         words: list[str]) -> None:
    """One error line, exit 2, and nothing written into the run folder."""
    run = tmp_path / "run"
    run.mkdir()
    proc = cli(module, f"run_dir={run}", override, timeout=180)
    _assert_one_line(proc, words)
    assert list(run.iterdir()) == []


@pytest.mark.parametrize("argv", [
    ["obs=wl", "seed=3"], ["-m", "obs=wl,w,pos", "seed=0-4"],
    ["--config-dir", "sweeps", "--config-name", "ablation", "-m"],
    ["hydra/launcher=local", "algo=paper"], ["body.height=1.8"],
])
def test_good_command_lines_pass_the_precheck(argv: list[str], monkeypatch) -> None:
    monkeypatch.chdir(Path(__file__).resolve().parents[1])
    precheck(argv, "config", Config, validate)


def test_precheck_of_evaluate_and_transport_schemas() -> None:
    from wam.config import register_schemas

    register_schemas()
    precheck(["run_dir=x", "episodes=3", "sigmas=[0.0,0.1]"], "evaluate", EvalConf)
    precheck(["run_dir=x", "bodies=slim", "task=lift"], "transport", TransportConf)
    with pytest.raises(CommandLineError, match="episodes=x"):
        precheck(["episodes=x"], "transport", TransportConf)


def test_variants_try_each_sweep_value() -> None:
    assert _variants(["a=1", "b=2,3", "c=4,5"]) == [
        ["a=1", "b=2", "c=4"], ["a=1", "b=3", "c=4"], ["a=1", "b=2", "c=5"]]
    assert _variants(["seed=0-4"]) == [["seed=0-4"]]


@pytest.mark.parametrize(("override", "words"),
                         [(p.values[0], p.values[1]) if hasattr(p, "values") else p
                          for p in RUN_CASES])
def test_precheck_names_every_bad_run_override(override: str, words: list[str]) -> None:
    """The same cases as the subprocess tests, in-process (all of them in the default suite)."""
    with pytest.raises(CommandLineError) as info:
        precheck(["train=smoke", override], "config", Config, validate)
    message = str(info.value)
    assert "\n" not in message and "allowed" in message
    for word in words:
        assert word in message, message
