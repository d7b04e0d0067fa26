"""The Hydra config of ``wam.run``: composition, the typed schema, validation at start, run names
and the sweep over ``obs`` and ``seed`` (with skipping of complete runs)."""

from __future__ import annotations

import dataclasses
import itertools
import json
import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import pytest
from hydra import compose, initialize_config_dir
from hydra.errors import ConfigCompositionException
from omegaconf import DictConfig, OmegaConf

from wam.config import (
    Config,
    ConfigError,
    body_params,
    load_run_config,
    register_configs,
    validate,
)
from wam.runs.identity import config_hash, run_dir_of, run_name
from wam.sim.humanoid import PRESETS

if TYPE_CHECKING:
    from conftest import Cli

CONF_DIR = Path(__file__).resolve().parents[1] / "conf"
GROUPS = ("scenario", "body", "obs", "motion", "algo", "train")
OPTIONS = {g: tuple(sorted(p.stem for p in (CONF_DIR / g).glob("*.yaml"))) for g in GROUPS}
TRACEBACK = "Traceback (most recent call last)"


@pytest.fixture(scope="module")
def compose_cfg() -> Iterator[Callable[..., DictConfig]]:
    """``compose_cfg(*overrides)``: the composed ``conf/config.yaml``."""
    register_configs()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        yield lambda *overrides: compose(config_name="config", overrides=list(overrides))


def all_pairs(options: dict[str, tuple[str, ...]]) -> list[dict[str, str]]:
    """A small set of combinations covering every pair of options of two different groups
    (greedy, deterministic)."""
    groups = list(options)
    uncovered = {((g, a), (h, b)) for g, h in itertools.combinations(groups, 2)
                 for a in options[g] for b in options[h]}
    candidates = [dict(zip(groups, combo, strict=True))
                  for combo in itertools.product(*options.values())]

    def pairs(c: dict[str, str]) -> set:
        return {((g, c[g]), (h, c[h])) for g, h in itertools.combinations(groups, 2)}

    chosen = []
    while uncovered:
        best = max(candidates, key=lambda c: len(pairs(c) & uncovered))
        chosen.append(best)
        uncovered -= pairs(best)
    return chosen


def check_combination(compose_cfg: Callable[..., DictConfig], combo: dict[str, str]) -> None:
    """Compose one choice per group; it must validate and carry the chosen names."""
    cfg = validate(compose_cfg(*(f"{g}={o}" for g, o in combo.items())))
    for group, option in combo.items():
        if group != "train":
            assert cfg[group].name == option, (combo, group)
    assert isinstance(cfg.seed, int)


def test_every_group_has_its_options() -> None:
    assert OPTIONS == {
        "scenario": ("horizontal", "upright"), "body": ("slim", "standard", "stout"),
        "obs": ("pos", "w", "wl"), "motion": ("floating", "still", "waves"),
        "algo": ("fast", "paper", "perceive"), "train": ("default", "smoke"),
    }


def test_every_pair_of_group_options_composes_and_validates(compose_cfg) -> None:
    combos = all_pairs(OPTIONS)
    assert len(combos) < 20
    for combo in combos:
        check_combination(compose_cfg, combo)


@pytest.mark.slow
def test_every_combination_composes_and_validates(compose_cfg) -> None:
    for combo in itertools.product(*OPTIONS.values()):
        check_combination(compose_cfg, dict(zip(GROUPS, combo, strict=True)))


RECIPE = {"algo": {"name": "perceive", "obs_norm": "data", "critic": "separate"},
          "domain": {"square": 0.5}, "env": {"laplacian_graph": "kernel"}}
"""Where the defaults (the recipe, conf/config.yaml) differ from the schema's paper values."""


def test_defaults_are_the_schema_plus_the_recipe(compose_cfg) -> None:
    """The schema holds the paper's values (what every group file fills in from, so published
    runs keep their identity); the default config differs from it in the recipe's keys only."""
    cfg = OmegaConf.to_container(compose_cfg())
    schema = OmegaConf.to_container(OmegaConf.structured(Config))
    for group, values in RECIPE.items():
        for key, value in values.items():
            assert cfg[group][key] == value, f"{group}.{key}"
            schema[group][key] = value
    assert cfg == schema


def test_the_paper_preset_is_the_schema(compose_cfg) -> None:
    from hydra import compose

    cfg = compose(config_name="paper")
    assert OmegaConf.to_container(cfg) == OmegaConf.to_container(OmegaConf.structured(Config))
    assert OmegaConf.get_type(cfg.algo).__name__ == "AlgoConf"


@pytest.mark.parametrize(
    "override",
    ["algo.n_envs=abc", "body.height=abc", "train.episodes=1.5", "train.progress=maybe",
     "noise.sigma=high", "algo.unknown_key=1"],
)
def test_schema_types_fail_composition(compose_cfg, override: str) -> None:
    with pytest.raises(ConfigCompositionException, match=re.escape(override.split("=")[0])):
        compose_cfg(override)


def test_schema_converts_cli_values(compose_cfg) -> None:
    cfg = compose_cfg("algo.n_envs=3", "noise.sigma=0", "body.height=2")
    assert cfg.algo.n_envs == 3 and isinstance(cfg.algo.n_envs, int)
    assert cfg.noise.sigma == 0.0 and isinstance(cfg.noise.sigma, float)
    assert cfg.body.height == 2.0 and isinstance(cfg.body.height, float)


@pytest.mark.parametrize("name", ["standard", "slim", "stout"])
def test_body_presets_equal_the_humanoid_presets(compose_cfg, name: str) -> None:
    assert body_params(compose_cfg(f"body={name}")) == PRESETS[name]


@pytest.mark.parametrize(("name", "height"), [("standard", 1.9), ("slim", 1.7)])
def test_body_override_changes_only_that_parameter(compose_cfg, name: str, height: float) -> None:
    params = body_params(compose_cfg(f"body={name}", f"body.height={height}"))
    assert params == dataclasses.replace(PRESETS[name], height=height)


def test_validate_returns_an_int_seed_and_leaves_the_input(compose_cfg) -> None:
    cfg = compose_cfg("seed=7")
    checked = validate(cfg)
    assert checked.seed == 7 and isinstance(checked.seed, int)
    assert checked is not cfg


@pytest.mark.parametrize(
    ("overrides", "key"),
    [(["seed=abc"], "seed"), (["seed=-1"], "seed"), (["seed=1.5"], "seed"),
     (["seed=0-4"], "seed"), (["noise.sigma=-1"], "noise.sigma"), (["body.height=0"],
     "body.height"), (["train.episodes=-5"], "train.episodes"),
     (["algo.batch_size=100000"], "algo.batch_size"), (["algo.vec_env=threads"], "algo.vec_env"),
     (["scenario.name=sideways"], "scenario"),
     (["env.laplacian_graph=never"], "env.laplacian_graph"),
     (["env.water=sea"], "env.water"), (["env.action=relative"], "env.action"),
     (["algo.lr_schedule=cosine"], "algo.lr_schedule"),
     (["algo.obs_norm=running"], "algo.obs_norm"), (["algo.critic=twin"], "algo.critic"),
     (["domain=wide", "scenario=horizontal"], "domain"),
     (["domain.dz=[0.1,-0.1]"], "domain.dz"), (["domain.drift_prob=2"], "domain.drift_prob"),
     (["domain=wide", "domain.body.height=[2.0,1.0]"], "domain.body.height"),
     (["algo=paper", "algo.batch_size=11"], "algo.batch_size")],
)
def test_validate_rejects_with_one_line(compose_cfg, overrides: list[str], key: str) -> None:
    with pytest.raises(ConfigError) as info:
        validate(compose_cfg(*overrides))
    message = str(info.value)
    assert message.startswith(f"{key}=")
    assert "\n" not in message
    assert "allowed" in message


def test_load_run_config_fills_keys_added_since_the_run(compose_cfg, tmp_path: Path) -> None:
    saved = OmegaConf.to_container(compose_cfg("seed=3", "env.laplacian_graph=episode"))
    assert saved["algo"]["lr_schedule"] == "linear"
    del saved["algo"]["lr_schedule"]  # a run made before the key existed used a constant rate
    path = tmp_path / "config.yaml"
    path.write_text(OmegaConf.to_yaml(saved))
    cfg = load_run_config(path)
    assert cfg.algo.lr_schedule == "constant" and cfg.env.laplacian_graph == "episode"
    assert cfg.seed == 3
    del saved["env"]["laplacian_graph"]
    path.write_text(OmegaConf.to_yaml(saved))
    assert load_run_config(path).env.laplacian_graph == "step"
    saved["env"]["laplacian_graph"] = "never"
    path.write_text(OmegaConf.to_yaml(saved))
    with pytest.raises(ConfigError, match=r"^env\.laplacian_graph='never'"):
        load_run_config(path)


def test_runs_saved_before_env_action_load_as_delta(compose_cfg, tmp_path: Path) -> None:
    """``env.action`` (added after the first runs): a saved config without it is a delta run,
    with the identity of today's delta config; ``absolute`` is another identity."""
    assert compose_cfg().env.action == "delta"
    saved = OmegaConf.to_container(compose_cfg("seed=1"))
    assert saved["env"].pop("action") == "delta"
    path = tmp_path / "config.yaml"
    path.write_text(OmegaConf.to_yaml(saved))
    cfg = load_run_config(path)
    assert cfg.env.action == "delta"
    assert config_hash(saved) == config_hash(compose_cfg("seed=1"))
    assert config_hash(compose_cfg("env.action=absolute")) != config_hash(compose_cfg())
    assert validate(compose_cfg("env.action=absolute")).env.action == "absolute"


def test_linear_lr_schedule_anneals_to_zero(compose_cfg) -> None:
    from wam.agents.factory import build_model, env_kwargs, make_vec_env

    for schedule, half in (("linear", 1.5e-4), ("constant", 3e-4)):
        cfg = validate(compose_cfg(f"algo.lr_schedule={schedule}", "algo.n_envs=1",
                                   "algo.batch_size=20"))
        venv = make_vec_env(env_kwargs(cfg), 1, 0, "dummy")
        model = build_model(cfg, venv, None)
        assert model.lr_schedule(1.0) == pytest.approx(3e-4)
        assert model.lr_schedule(0.5) == pytest.approx(half)
        venv.close()


def test_validate_rejects_a_torso_wider_than_the_shoulders(compose_cfg) -> None:
    with pytest.raises(ConfigError, match=r"^body\.torso_width=0\.69 exceeds body\.shoulder_width"):
        validate(compose_cfg("body.torso_width=0.69"))


@pytest.mark.parametrize(
    ("overrides", "expected"),
    [
        ([], "upright-standard-wl-sigma0.0/seed=0"),
        (["noise.sigma=0.1"], "upright-standard-wl-sigma0.1/seed=0"),
        (["noise.sigma=0"], "upright-standard-wl-sigma0.0/seed=0"),
        (["scenario=horizontal", "body=stout", "obs=pos", "seed=3"],
         "horizontal-stout-pos-sigma0.0/seed=3"),
        (["obs=w", "noise.sigma=0.25", "seed=12", "body.height=1.9"],
         "upright-standard-w-sigma0.25/seed=12"),
    ],
)
def test_run_name_and_run_dir(compose_cfg, overrides: list[str], expected: str) -> None:
    cfg = validate(compose_cfg("runs_root=/somewhere", "experiment=exp", *overrides))
    prefix, seed = expected.split("/")
    assert run_name(cfg) == f"{prefix}-{config_hash(cfg)}"
    assert run_dir_of(cfg) == Path("/somewhere/exp") / run_name(cfg) / seed


# --- bad values at the command line ------------------------------------------------------------

# Every bad value runs a fresh interpreter (a few seconds each); the default suite keeps one per
# code path (a range check, a body-parameter check, an unknown group option, a schema type) and
# the slow suite runs them all.
slow = pytest.mark.slow

# (override, key and bad value as they appear in the message, a piece of the allowed values)
VALIDATION_ERRORS = [
    ("seed=abc", "seed='abc'", "non-negative integer"),
    pytest.param("seed=-1", "seed=-1", "non-negative integer", marks=slow),
    pytest.param("noise.sigma=-1", "noise.sigma=-1", "0 <= sigma <= 1", marks=slow),
    ("body.height=0", "body.height=0", "[1.0, 2.5]"),
    pytest.param("train.episodes=-5", "train.episodes=-5", ">= 1", marks=slow),
    pytest.param("algo.batch_size=100000", "algo.batch_size=100000", "n_envs*n_steps = 160",
                 marks=slow),
]
# (override, what Hydra's own message must name)
HYDRA_ERRORS = [
    ("obs=foo", ["obs=foo", "wl", "pos"]),
    pytest.param("motion=dance", ["motion=dance", "waves", "floating"], marks=slow),
    pytest.param("scenario=sideways", ["scenario=sideways", "upright", "horizontal"], marks=slow),
    ("algo.n_envs=abc", ["algo.n_envs", "abc"]),
]


@pytest.mark.parametrize(("override", "shown", "allowed"), VALIDATION_ERRORS)
def test_bad_value_fails_at_start_with_one_line(cli: Cli, tmp_path: Path, override: str,
                                                 shown: str, allowed: str) -> None:
    runs_root = tmp_path / "runs"
    proc = cli("run", f"runs_root={runs_root}", override, timeout=180)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert shown in lines[0] and "allowed" in lines[0] and allowed in lines[0], lines[0]
    assert not runs_root.exists()
    assert proc.stdout.strip() == ""


@pytest.mark.parametrize(("override", "named"), HYDRA_ERRORS)
def test_unknown_option_fails_in_hydra_without_traceback(cli: Cli, tmp_path: Path, override: str,
                                                        named: list[str]) -> None:
    runs_root = tmp_path / "runs"
    proc = cli("run", f"runs_root={runs_root}", override, timeout=180)
    assert proc.returncode == 2
    assert TRACEBACK not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    for word in named:
        assert word in proc.stderr, proc.stderr
    assert not runs_root.exists()


# --- the sweep ---------------------------------------------------------------------------------


@pytest.mark.repeat
def test_sweep_runs_all_and_rerun_skips_all(cli: Cli, tiny_args: tuple[str, ...],
                                            tmp_path: Path, compose_cfg) -> None:
    # 4 episodes a run (2 PPO updates): what is checked is the sweep's bookkeeping, not training
    args = ("-m", "obs=wl,w", "seed=0-1", f"runs_root={tmp_path}", *tiny_args,
            "train.episodes=4", "train.final_eval_episodes=1")
    first = cli("run", *args, timeout=600)
    assert first.returncode == 0, first.stderr
    runs = {(obs, seed): run_dir_of(validate(compose_cfg(*args[3:], f"obs={obs}", f"seed={seed}")))
            for obs in ("wl", "w") for seed in (0, 1)}
    assert len({run.parent for run in runs.values()}) == 2  # one config folder per obs
    summaries = sorted(p.parent for p in tmp_path.rglob("summary.json"))
    assert summaries == sorted(runs.values())
    stamps = {}
    for (obs, seed), run in runs.items():
        config = OmegaConf.load(run / "config.yaml")
        assert config.obs.name == obs and config.seed == seed and type(config.seed) is int
        overrides = (run / "config.yaml").read_text().splitlines()[1]
        assert overrides.startswith("# overrides: ") and f"obs={obs}" in overrides.split()
        summary_path = run / "summary.json"
        summary = json.loads(summary_path.read_text())
        assert (summary["obs"], summary["seed"], summary["episodes"]) == (obs, seed, 4)
        stamps[run] = (summary_path.stat().st_mtime_ns, (run / "episodes.csv").read_bytes())
    assert first.stdout.count("done: ") == 4

    second = cli("run", *args, timeout=600)
    assert second.returncode == 0, second.stderr
    assert second.stdout.count("skipped") == 4, second.stdout
    for run in runs.values():
        assert f"skipped: {run}" in second.stdout
        assert stamps[run] == ((run / "summary.json").stat().st_mtime_ns,
                               (run / "episodes.csv").read_bytes())


@pytest.mark.parametrize("launcher,target", [
    ("local", "hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher"),
    ("slurm", "hydra_plugins.hydra_submitit_launcher.submitit_launcher.SlurmLauncher"),
])
def test_launcher_configs_compose(compose_cfg: Callable[..., DictConfig], launcher: str,
                                  target: str) -> None:
    """``hydra/launcher=local`` (joblib, n_jobs 2) and ``=slurm`` (submitit) compose."""
    if launcher == "slurm":
        pytest.importorskip("hydra_plugins.hydra_submitit_launcher",
                            reason="the optional 'slurm' extra is not installed")
    cfg = compose(config_name="config", overrides=[f"hydra/launcher={launcher}"],
                  return_hydra_config=True)
    assert cfg.hydra.launcher._target_ == target
    if launcher == "local":
        assert cfg.hydra.launcher.n_jobs == 2
    else:
        assert cfg.hydra.launcher.cpus_per_task == 8


@pytest.mark.parametrize("name", sorted(p.stem for p in (CONF_DIR / "domain").glob("*.yaml")))
def test_every_domain_composes_validates_and_builds(compose_cfg, name: str) -> None:
    """Each ``conf/domain`` option composes, validates and gives a ``Domain`` with its name;
    ``paper`` and ``recipe`` (its square only wider) randomise nothing beyond the paper's
    protocol."""
    from wam.config import domain_of

    domain = domain_of(validate(compose_cfg(f"domain={name}")))
    assert domain.name == ("paper" if name == "recipe" else name)  # the recipe: a wider square
    assert domain.is_paper == (name in ("paper", "recipe"))


def test_a_curriculum_needs_a_randomised_domain(compose_cfg) -> None:
    """``domain.curriculum`` validates on ``wide`` and ``drift`` (not the paper's protocol)
    and is refused, in one line, on ``paper`` and outside [0, 1]."""
    from wam.config import domain_of

    for name in ("wide", "drift"):
        domain = domain_of(validate(compose_cfg(f"domain={name}", "domain.curriculum=0.5")))
        assert domain.curriculum == 0.5 and not domain.is_paper
    for overrides in (["domain=paper", "domain.curriculum=0.5"],
                      ["domain=wide", "domain.curriculum=1.5"]):
        with pytest.raises(ConfigError) as info:
            validate(compose_cfg(*overrides))
        assert str(info.value).startswith("domain.curriculum=") and "\n" not in str(info.value)
        assert "allowed" in str(info.value)


def test_curriculum_zero_keeps_the_identity(compose_cfg) -> None:
    """A config with ``domain.curriculum=0`` hashes as one made before the key existed; a
    curriculum is another run."""
    from wam.runs.identity import config_hash

    for base in ([], ["domain=wide"]):
        new = validate(compose_cfg(*base))
        old = OmegaConf.to_container(new, resolve=True)
        assert isinstance(old, dict)
        del old["domain"]["curriculum"]
        assert config_hash(old) == config_hash(new)
        assert config_hash(validate(compose_cfg(*base, "domain.curriculum=0.0"))) == \
            config_hash(new)
    assert config_hash(validate(compose_cfg("domain=wide", "domain.curriculum=0.5"))) != \
        config_hash(validate(compose_cfg("domain=wide")))
