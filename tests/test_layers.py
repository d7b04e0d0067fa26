"""The house's floors as a contract: ``lint-imports`` with ``[tool.importlinter]`` of
``pyproject.toml`` (layers downwards only, exhaustive over the top of ``wam/``; no circle between
sibling modules at any depth). The second half shows the contract is not vacuous: the circle
``wam.cli`` ↔ ``wam.evaluate`` of issue 27, an arrow back up and a module without a layer each
break it."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import grimp
import importlinter.configuration
import pytest
from importlinter.contracts.acyclic_siblings import AcyclicSiblingsContract
from importlinter.contracts.layers import LayersContract

REPO = Path(__file__).resolve().parents[1]
CONTRACTS = {"layers": LayersContract, "acyclic_siblings": AcyclicSiblingsContract}


def _contracts() -> list[dict]:
    with (REPO / "pyproject.toml").open("rb") as f:
        return tomllib.load(f)["tool"]["importlinter"]["contracts"]


def broken(graph: grimp.ImportGraph) -> list[str]:
    """The ids of the contracts of ``pyproject.toml`` that ``graph`` breaks."""
    importlinter.configuration.configure()
    out = []
    for spec in _contracts():
        options = {k: v for k, v in spec.items() if k not in ("id", "name", "type")}
        contract = CONTRACTS[spec["type"]](name=spec["name"],
                                           session_options={"root_packages": ["wam"]},
                                           contract_options=options)
        if not contract.check(graph, verbose=False).kept:
            out.append(spec["id"])
    return out


@pytest.fixture(scope="module")
def graph_builder():
    """A fresh import graph of ``wam`` per call (no cache folder written into the repository)."""
    return lambda: grimp.build_graph("wam", include_external_packages=False, cache_dir=None)


def test_lint_imports_keeps_every_contract() -> None:
    """What CI runs: the ``lint-imports`` command on the repository's own configuration."""
    exe = Path(sys.executable).with_name("lint-imports")
    command = [str(exe)] if exe.exists() else [sys.executable, "-m", "importlinter.cli"]
    proc = subprocess.run([*command, "--no-cache"], cwd=REPO, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    assert "0 broken" in proc.stdout
    assert {c["id"] for c in _contracts()} == {"layers", "acyclic"}


def test_the_graph_keeps_both_contracts(graph_builder) -> None:
    assert broken(graph_builder()) == []


def test_the_old_circle_breaks_both_contracts(graph_builder) -> None:
    """``wam.cli`` imported ``PROTOCOLS`` from ``wam.evaluate``, which imports ``wam.cli``."""
    graph = graph_builder()
    assert graph.direct_import_exists(importer="wam.evaluate", imported="wam.cli")
    graph.add_import(importer="wam.cli", imported="wam.evaluate")
    assert broken(graph) == ["layers", "acyclic"]


@pytest.mark.parametrize(("importer", "imported"), [
    ("wam.sim.scene", "wam.envs.holding"),          # the sim asks the env
    ("wam.config.run", "wam.agents.factory"),       # the schema asks the agents
    ("wam.agents.storage", "wam.evaluate"),         # a library asks a command
    ("wam.protocols.transport_protocol", "wam.transport"),  # a protocol asks its command
    ("wam.evaluate", "wam.report.collect"),         # a command asks the report
])
def test_an_arrow_back_up_breaks_the_layers(graph_builder, importer: str, imported: str) -> None:
    graph = graph_builder()
    graph.add_import(importer=importer, imported=imported)
    assert "layers" in broken(graph)


def test_commands_do_not_import_each_other(graph_builder) -> None:
    graph = graph_builder()
    graph.add_import(importer="wam.evaluate", imported="wam.transport")
    assert "layers" in broken(graph)


def test_a_module_without_a_layer_breaks_the_contract(graph_builder) -> None:
    graph = graph_builder()
    graph.add_module("wam.newcomer")
    assert broken(graph) == ["layers"]


def test_config_is_a_package_only() -> None:
    """A ``wam/config.py`` beside the package would be shadowed by it without a word."""
    assert (REPO / "wam" / "config" / "__init__.py").is_file()
    assert not (REPO / "wam" / "config.py").exists()
