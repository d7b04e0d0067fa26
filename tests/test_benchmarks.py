"""Every ``benchmarks/bench_*.py`` imports and runs one tiny iteration, so none can rot.

The figures are not checked (timings are never asserted); a benchmark passes when its ``run``
finishes and prints a table.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

BENCHMARKS = sorted((Path(__file__).resolve().parents[1] / "benchmarks").glob("bench_*.py"))


def load(path: Path) -> ModuleType:
    """Import a benchmark script as a module (it runs nothing on import)."""
    spec = importlib.util.spec_from_file_location(f"benchmarks_{path.stem}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_every_benchmark_is_found() -> None:
    assert {p.stem for p in BENCHMARKS} >= {"bench_env", "bench_policy", "bench_topology"}


SMALLER = {"bench_chain": {"runs": 1}}
"""More arguments of ``run`` for the check: the chain's benchmark trains one run per layout
(still through ``run_stages`` with one and two slots), not two, which halves its trainings."""


END_TO_END = {"bench_chain", "bench_deploy"}
"""Benchmarks whose one iteration trains runs or starts processes (tens of seconds): checked by
the ``repeats`` session (CI runs it), so the default suite stays short."""


@pytest.mark.parametrize("path", [pytest.param(p, marks=pytest.mark.repeat) if p.stem in END_TO_END
                                  else p for p in BENCHMARKS], ids=[p.stem for p in BENCHMARKS])
def test_benchmark_runs_one_iteration(path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    module = load(path)
    module.run(iterations=1, **SMALLER.get(path.stem, {}))
    out = capsys.readouterr().out
    assert len(out.splitlines()) >= 3, out
