"""``wam.provenance.git_commit``: the commit that made a number, dirty only for code changes."""

from __future__ import annotations

import subprocess
from pathlib import Path

from wam.provenance import OUTPUT_DIRS, git_commit


def _git(root: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=root, check=True, capture_output=True,
                          text=True).stdout.strip()


def test_changed_outputs_keep_the_commit_clean_changed_code_does_not(tmp_path: Path) -> None:
    _git(tmp_path, "init", "-q")
    (tmp_path / "code.py").write_text("x = 1\n")
    (tmp_path / OUTPUT_DIRS[0]).mkdir()
    (tmp_path / OUTPUT_DIRS[0] / "table.csv").write_text("a\n1\n")
    _git(tmp_path, "add", ".")
    _git(tmp_path, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "one")
    head = _git(tmp_path, "rev-parse", "--short", "HEAD")
    assert git_commit(tmp_path) == head
    (tmp_path / OUTPUT_DIRS[0] / "table.csv").write_text("a\n2\n")   # a result rewritten
    (tmp_path / "untracked.txt").write_text("scratch\n")
    assert git_commit(tmp_path) == head
    (tmp_path / "code.py").write_text("x = 2\n")                      # the code changed
    assert git_commit(tmp_path) == head + "+dirty"


def test_outside_a_checkout_the_commit_is_unknown(tmp_path: Path) -> None:
    assert git_commit(tmp_path) == "unknown"


def test_cpu_names_the_model_and_instruction_set(monkeypatch, tmp_path) -> None:
    """``cpu()`` reads the model and the SIMD extensions from /proc/cpuinfo, keeping only
    ``SIMD_FLAGS`` in their order."""
    from wam import provenance

    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nmodel name\t: Test CPU 9000\n"
                    "flags\t\t: fpu avx2 sse2 avx512f ht fma\n\nprocessor\t: 1\n"
                    "model name\t: other\nflags\t\t: sse2\n")
    real_path = provenance.Path
    monkeypatch.setattr(provenance, "Path",
                        lambda p: info if p == "/proc/cpuinfo" else real_path(p))
    out = provenance.cpu()
    assert out["model"] == "Test CPU 9000"
    assert out["simd"] == "sse2 avx2 fma avx512f"
    assert out["arch"]


def test_cpu_without_cpuinfo_says_unknown(monkeypatch, tmp_path) -> None:
    from wam import provenance

    missing = tmp_path / "absent"
    real_path = provenance.Path
    monkeypatch.setattr(provenance, "Path",
                        lambda p: missing if p == "/proc/cpuinfo" else real_path(p))
    monkeypatch.setattr(provenance.platform, "processor", lambda: "")
    out = provenance.cpu()
    assert out["model"] == "unknown" and out["simd"] == "unknown"
