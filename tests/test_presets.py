"""Every preset and every documented command composes, and names runs that exist.

Each ``sweeps/*.yaml`` is composed job by job (the range sweeper's own expansion) and validated;
every ``python -m wam.run|evaluate|transport`` example — in the comments of ``conf/`` and
``sweeps/``, in the README and in ``docs/`` — is composed with its overrides, and the run folder
or shipped policy name an evaluation or transport names is resolved. Nothing is trained or
evaluated.
"""

from __future__ import annotations

import functools
import re
import shlex
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, open_dict

from wam.agents.manifest import read_manifest, resolve_policy
from wam.config import register_configs, validate
from wam.runs.sweeps import sweep_file_jobs

REPO = Path(__file__).resolve().parents[1]
CONF = REPO / "conf"
SWEEPS = REPO / "sweeps"
PUBLISHED = REPO / "reports" / "runs"
DOCUMENTS = (REPO / "README.md", SWEEPS / "README.md", *sorted((REPO / "docs").glob("*.md")))
"""The pages whose commands are checked."""
COMMAND = re.compile(r"python -m wam\.(run|evaluate|transport)\b")
PLACEHOLDER = re.compile(r"<|\.\.\.|…|\b[A-Z][A-Z_]{2,}\b|=[A-Z]\b")
"""A command with a placeholder (``<run>``, ``...``, ``seed=S``) is a pattern, not an example."""
SCHEMAS = {"run": "config", "evaluate": "evaluate", "transport": "transport"}
"""The primary config of each command (``@hydra.main(config_name=...)``)."""


def _register() -> None:
    register_configs()
    try:  # the evaluate and transport schemas: wam.config, or wam.cli before it held them
        from wam.config import register_schemas  # type: ignore[attr-defined]
    except ImportError:
        from wam.cli import register_schemas  # type: ignore[attr-defined,no-redef]
    register_schemas()


def _compose(config_dir: Path, name: str, jobs: list[list[str]]) -> list[DictConfig]:
    """``name`` composed from ``config_dir`` (with ``conf/`` on the search path, as
    ``--config-dir`` gives it) with the overrides of each job."""
    _register()
    extra = [] if config_dir == CONF else [f"hydra.searchpath=[file://{CONF}]"]
    out = []
    with initialize_config_dir(config_dir=str(config_dir), version_base="1.3"):
        for job in jobs:
            cfg = compose(config_name=name, overrides=[*extra, *job],
                          return_hydra_config=any(o.startswith("hydra") for o in job))
            with open_dict(cfg):
                cfg.pop("hydra", None)   # composed (a launcher override must exist), unchecked
            out.append(cfg)
    return out


@functools.cache
def _validated_runs(config_dir: Path, name: str, arguments: tuple[str, ...]) -> list[DictConfig]:
    """The jobs of a ``wam.run`` sweep (``-m``: the preset's params and ``arguments``), composed
    and validated; of the jobs, those that bring a swept value not seen before (every value of
    every swept key is checked, not every combination)."""
    seen: set[str] = set()
    jobs = []
    for job in sweep_file_jobs(name, list(arguments), config_dir):
        if not jobs or set(job) - seen:
            jobs.append(job)
            seen |= set(job)
    return [validate(cfg) for cfg in _compose(config_dir, name, jobs)]


def _kind(preset: Path) -> str:
    """``run`` for a training preset, else the command whose config it builds on."""
    defaults = yaml.safe_load(preset.read_text()).get("defaults", [])
    return next((k for k, v in SCHEMAS.items() if v in defaults and k != "run"), "run")


def experiments() -> set[str]:
    """The experiments a training command of this repository makes (``runs/<experiment>``): a
    preset's, or the ``experiment=`` of a documented ``python -m wam.run`` command."""
    made = {"default"}
    for preset in SWEEPS.glob("*.yaml"):
        experiment = yaml.safe_load(preset.read_text()).get("experiment")
        if experiment:
            made.add(str(experiment))
    for example in EXAMPLES:
        if example.words[2:3] == ("wam.run",):
            made |= {w.split("=", 1)[1] for w in example.words[3:] if w.startswith("experiment=")}
    return made


def check_run_dir(value: str, origin: str, trained: bool) -> None:
    """``value`` names a shipped policy or an existing run folder, or ``runs/...`` a folder that
    a preset's training makes (a published run's path below ``runs/``, or its experiment).

    Args:
        value: the ``run_dir`` as the command gives it.
        origin: where the command is, for the message.
        trained: the command needs one trained run (``final_model.zip``), not a folder of runs.
    """
    parts = Path(value).parts
    if parts and parts[0] == "runs":   # the user's own runs, made by a command before it
        rest = Path(*parts[1:])
        assert (PUBLISHED / rest).is_dir() or (len(parts) == 2 and parts[1] in experiments()), (
            f"{origin}: run_dir={value} is made by no preset (nor published below reports/runs)")
        return
    path = resolve_policy(value)
    if not path.is_absolute():
        path = REPO / path
    assert path.exists(), f"{origin}: run_dir={value} does not exist"
    if trained:
        assert (path / "final_model.zip").is_file(), f"{origin}: run_dir={value} is no policy"
    else:
        assert any(path.rglob("summary.json")), f"{origin}: run_dir={value} holds no run"


@dataclass(frozen=True)
class Example:
    """One documented command: where it is and its words."""

    origin: str
    command: str
    words: tuple[str, ...]


def _commands_in(path: Path) -> list[tuple[int, str]]:
    """The command lines of a page or config (line number, text): YAML comments, fenced code
    (continuation lines joined) and inline code spans."""
    found: list[tuple[int, str]] = []
    lines = path.read_text(encoding="utf-8").splitlines()
    fenced = False
    i = 0
    while i < len(lines):
        line, number = lines[i], i + 1
        if path.suffix == ".yaml":
            text = line.lstrip("# ").strip() if line.lstrip().startswith("#") else ""
        elif line.startswith("```"):
            fenced, text = not fenced, ""
        elif fenced:
            text = line.strip()
            while text.endswith("\\") and i + 1 < len(lines):
                i += 1
                text = text[:-1] + " " + lines[i].strip()
        else:
            found += [(number, m) for m in re.findall(r"`(python -m wam\.\w+[^`]*)`", line)]
            text = ""
        if COMMAND.match(text):
            found.append((number, text))
        i += 1
    return found


def examples() -> list[Example]:
    """Every documented ``python -m wam.run|evaluate|transport`` example without placeholders."""
    out = []
    sources = [*sorted(CONF.rglob("*.yaml")), *sorted(SWEEPS.glob("*.yaml")),
               *(p for p in DOCUMENTS if p.exists())]
    for path in sources:
        for number, text in _commands_in(path):
            words = tuple(shlex.split(text, comments=True))
            if len(words) == 3 and not words[2].endswith(".run"):
                continue   # ``python -m wam.evaluate`` alone names the command, no example
            if COMMAND.match(text) and not PLACEHOLDER.search(" ".join(words)):
                out.append(Example(f"{path.relative_to(REPO)}:{number}", text, words))
    return out


EXAMPLES = examples()


@pytest.mark.parametrize("preset", sorted(SWEEPS.glob("*.yaml")), ids=lambda p: p.stem)
def test_every_preset_composes(preset: Path) -> None:
    """Each job of a training preset composes and validates; an evaluation preset's run folder
    or policy exists."""
    if _kind(preset) == "run":
        configs = _validated_runs(SWEEPS, preset.stem, ())
        assert configs
        for cfg in configs:
            assert cfg.experiment == yaml.safe_load(preset.read_text())["experiment"]
    else:
        cfg = _compose(SWEEPS, preset.stem, [[]])[0]
        check_run_dir(str(cfg.run_dir), preset.name, trained=_kind(preset) == "transport")


def test_every_preset_is_in_the_table() -> None:
    """``sweeps/README.md`` describes every preset in one row, and no preset that is gone."""
    table = (SWEEPS / "README.md").read_text(encoding="utf-8")
    named = set(re.findall(r"^\| `(\w+)` \|", table, re.M))
    assert named == {p.stem for p in SWEEPS.glob("*.yaml")}


def test_examples_are_found() -> None:
    """The collector sees the commands of the presets, the README and the config comments."""
    origins = {e.origin.split(":")[0] for e in EXAMPLES}
    assert {"README.md", "conf/evaluate.yaml", "conf/transport.yaml", "sweeps/bodies.yaml",
            "sweeps/recipe.yaml"} <= origins


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda e: e.origin)
def test_every_documented_command_composes(example: Example) -> None:
    """The command's config composes with its overrides (each job of a ``-m`` sweep validates);
    the run folder or policy name of an evaluation or transport resolves."""
    command = COMMAND.match(example.command)
    assert command is not None
    name = command.group(1)
    words = list(example.words[3:])
    config_dir, config_name = CONF, SCHEMAS[name]
    overrides = []
    while words:
        word = words.pop(0)
        if word == "--config-dir":
            config_dir = REPO / words.pop(0)
        elif word == "--config-name":
            config_name = words.pop(0)
        elif word != "-m":
            assert not word.startswith("-"), f"{example.origin}: unknown flag {word}"
            overrides.append(word)
    if name == "run":
        assert _validated_runs(config_dir, config_name, tuple(overrides))
        return
    cfg = _compose(config_dir, config_name, [overrides])[0]
    assert cfg.run_dir is not None, f"{example.origin}: no run_dir"
    check_run_dir(str(cfg.run_dir), example.origin, trained=name == "transport")


def test_shipped_names_resolve() -> None:
    """Every shipped policy's name resolves to its published run (what the presets use)."""
    for record in read_manifest(REPO / "reports" / "policies.json"):
        assert (REPO / resolve_policy(record["name"]) / "final_model.zip").is_file()


@pytest.mark.parametrize("page", sorted((REPO / "docs").glob("*.md")), ids=lambda p: p.stem)
def test_every_docs_page_names_its_commit(page: Path) -> None:
    """The note under a page's title says the commit its measurements were made at (or that it
    quotes none)."""
    lines = page.read_text(encoding="utf-8").splitlines()
    assert lines[0].startswith("# ") and not lines[1].strip() and lines[2].startswith("*")
    note = " ".join(lines[2:lines.index("", 2)])
    assert re.search(r"\b[0-9a-f]{7}\b", note) or re.search(r"\b[Nn]o measurement", note), (
        f"{page.name}: the note under the title names no commit")


def test_the_readme_lists_every_command() -> None:
    """The README's command table has one row per command of ``wam/commands.py``."""
    from wam.commands import COMMANDS

    readme = (REPO / "README.md").read_text(encoding="utf-8")
    rows = set(re.findall(r"^\| `(python -m wam[^`]*)` \|", readme, re.M))
    assert rows == {c.usage for c in COMMANDS}
