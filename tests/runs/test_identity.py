"""The identity of a run: the hash of its whole config (``wam.runs.identity``)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import yaml
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, OmegaConf

from wam.config import (
    ADDED_KEYS,
    Config,
    ConfigError,
    load_run_config,
    register_configs,
    validate,
)
from wam.runs.folders import load_yaml, read_config, run_folders
from wam.runs.identity import (
    EXCLUDED,
    LAYOUT,
    config_hash,
    config_text,
    differences,
    group_name,
    header,
    identity,
    portable_command,
    run_dir_of,
    run_name,
)

REPO = Path(__file__).resolve().parents[2]
CONF_DIR = REPO / "conf"
PUBLISHED = REPO / "reports" / "runs"


@pytest.fixture(scope="module")
def cfg_of() -> Iterator[Callable[..., DictConfig]]:
    """``cfg_of(*overrides)``: the composed and validated ``conf/paper.yaml`` (the schema's
    values: the identity's rules do not depend on the recipe's defaults)."""
    register_configs()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        yield lambda *o: validate(compose(config_name="paper", overrides=list(o)))


@pytest.mark.parametrize("override", [
    "train.episodes=16", "motion=still", "motion.amplitude=0.1", "body.height=1.9",
    "body=slim", "algo.learning_rate=1e-4", "algo=perceive", "domain=wide", "obs=w",
    "noise.sigma=0.1", "env.max_steps=12", "domain.offset=[0.1,0.0]", "train.torch_threads=2",
    "train.checkpoint_every=100", "scenario=horizontal"])
def test_a_different_config_is_a_different_folder(cfg_of, override: str) -> None:
    base, other = cfg_of(), cfg_of(override)
    assert config_hash(other) != config_hash(base)
    assert run_dir_of(other).parent != run_dir_of(base).parent


@pytest.mark.parametrize("override", ["seed=3", "runs_root=/elsewhere", "train.progress=false",
                                      "experiment=other", "algo.vec_env=dummy"])
def test_excluded_and_layout_keys_keep_the_identity(cfg_of, override: str) -> None:
    assert config_hash(cfg_of(override)) == config_hash(cfg_of())


def test_layout_keys_count_at_the_value_every_earlier_run_has(cfg_of) -> None:
    """``LAYOUT``: ``algo.vec_env`` counts as ``subproc`` (the default and the value of every
    published run), so ``algo=paper`` (in-process envs) is one run either way."""
    assert LAYOUT == {"algo.vec_env": "subproc"} and cfg_of().algo.vec_env == "subproc"
    paper = cfg_of("algo=paper")
    assert paper.algo.vec_env == "dummy"
    assert config_hash(paper) == config_hash(cfg_of("algo=paper", "algo.vec_env=subproc"))
    with pytest.raises(ConfigError, match=r"^algo\.vec_env='threads'.*allowed: subproc, dummy"):
        cfg_of("algo.vec_env=threads")


def test_seeds_of_one_config_are_siblings(cfg_of) -> None:
    a, b = run_dir_of(cfg_of("seed=0")), run_dir_of(cfg_of("seed=4"))
    assert a.parent == b.parent and (a.name, b.name) == ("seed=0", "seed=4")


@pytest.mark.parametrize(("a", "b"), [("noise.sigma=0", "noise.sigma=0.0"),
                                      ("body.height=2", "body.height=2.0"),
                                      ("algo=fast", "algo.name=fast")])
def test_spellings_of_one_value_are_one_identity(cfg_of, a: str, b: str) -> None:
    assert config_hash(cfg_of(a)) == config_hash(cfg_of(b))


def test_every_excluded_key_is_a_schema_key() -> None:
    schema = OmegaConf.structured(Config)
    for key in EXCLUDED:
        assert OmegaConf.select(schema, key, throw_on_missing=False) is not None or key == "seed"
        assert EXCLUDED[key]
    for key in LAYOUT:
        assert OmegaConf.select(schema, key, throw_on_missing=False) is not None


def test_an_old_config_without_added_keys_has_the_identity_of_its_legacy_values(cfg_of) -> None:
    """An old run (no ``algo.obs_norm``, ``domain``, ... in its config.yaml) is the same run as a
    new one with the values the old one used; adding a key never renames it."""
    legacy = [f"{k}={'null' if v is None else v}" for k, v in ADDED_KEYS.items()
              if k != "domain.name"]
    new = cfg_of(*legacy)
    old = OmegaConf.to_container(new, resolve=True)
    assert isinstance(old, dict)
    for key in ADDED_KEYS:
        head, leaf = key.split(".")
        old[head].pop(leaf)
    old.pop("domain")
    assert config_hash(old) == config_hash(new)
    assert config_hash(old) != config_hash(cfg_of())  # today's lr_schedule default: linear
    assert "algo.lr_schedule" not in str(identity(old))


def test_group_name_and_differences(cfg_of) -> None:
    cfg = cfg_of("experiment=abl", "train.episodes=16", "obs=w")
    assert group_name(cfg) == f"abl/upright-standard-w-sigma0.0-{config_hash(cfg)}"
    assert differences(cfg) == ["obs.name=w", "train.episodes=16"]
    assert differences(OmegaConf.structured(Config)) == []


def test_config_text_parses_back_to_the_same_identity(cfg_of) -> None:
    cfg = cfg_of("train.episodes=16", "domain=wide")
    text = config_text(cfg, ["train.episodes=16", "domain=wide"])
    assert text.startswith(header(cfg, ["train.episodes=16", "domain=wide"]))
    assert "# overrides: train.episodes=16 domain=wide\n" in text
    assert all(len(line) <= 100 for line in text.splitlines() if line.startswith("#   "))
    assert config_hash(OmegaConf.create(text)) == config_hash(cfg)


def test_committed_runs_are_in_their_configs_folders_and_load() -> None:
    """Every run of ``reports/runs`` (migrated once) sits in the folder its config names."""
    runs = run_folders(PUBLISHED)
    assert len(runs) >= 16
    for run in runs:
        config = read_config(run)
        assert run.parent.name == run_name(config), run
        assert (run / "config.yaml").read_text().startswith(f"# run {run.parent.name}:")
        assert load_run_config(run / "config.yaml").obs.name == config["obs"]["name"]



def test_portable_command_drops_where_and_how_but_keeps_what() -> None:
    """The manifest's training command: no machine path, progress bar or env layout; every key
    of the identity, the seed and the preset stay."""
    made = ("python -m wam.run --config-dir sweeps --config-name wide seed=0 obs=wl "
            "runs_root=/work/wt9/runs train.progress=False algo.vec_env=dummy "
            "train.episodes=15000 +experiment=x")
    assert portable_command(made) == ("python -m wam.run --config-dir sweeps --config-name "
                                      "wide seed=0 obs=wl train.episodes=15000 +experiment=x")
    assert portable_command("python -m wam.run seed=3") == "python -m wam.run seed=3"
    assert {"runs_root", "train.progress"} <= set(EXCLUDED) and "algo.vec_env" in LAYOUT


def test_load_yaml_gives_what_safe_load_gives_and_builds_no_object() -> None:
    """The fast loader reads every committed config as ``yaml.safe_load`` does, and refuses a
    Python tag as the safe loader does."""
    texts = [p.read_text() for p in sorted(PUBLISHED.rglob("config.yaml"))]
    assert len(texts) > 30
    assert [load_yaml(t) for t in texts] == [yaml.safe_load(t) for t in texts]
    with pytest.raises(yaml.YAMLError):
        load_yaml("!!python/object/apply:os.system ['true']")
