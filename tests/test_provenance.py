"""``wam.provenance.git_commit``: the commit that made a number, dirty only for code changes."""

from __future__ import annotations

import os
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


def test_pin_kernels_sets_unset_pins_and_keeps_a_users_choice(monkeypatch) -> None:
    """On an AVX2+FMA CPU every ``KERNEL_PINS`` entry is set where unset; a value already in the
    environment wins; ``cpu()`` records the pins in effect. MKL is not pinned (it would move
    this machine's training runs)."""
    import wam
    from wam import provenance

    monkeypatch.setattr(wam, "_has_avx2_fma", lambda: True)
    for key in wam.KERNEL_PINS:
        monkeypatch.delenv(key, raising=False)
    monkeypatch.setenv("ONEDNN_MAX_CPU_ISA", "AVX512_CORE")
    pins = wam.pin_kernels()
    assert pins["ONEDNN_MAX_CPU_ISA"] == "AVX512_CORE"
    assert pins["ATEN_CPU_CAPABILITY"] == "avx2"
    assert set(pins) == set(wam.KERNEL_PINS) and "MKL_CBWR" not in wam.KERNEL_PINS
    assert "ONEDNN_MAX_CPU_ISA=AVX512_CORE" in provenance.cpu()["kernel_pins"]


def test_pin_kernels_leaves_other_cpus_alone(monkeypatch) -> None:
    import wam
    from wam import provenance

    monkeypatch.setattr(wam, "_has_avx2_fma", lambda: False)
    for key in wam.KERNEL_PINS:
        monkeypatch.delenv(key, raising=False)
    assert wam.pin_kernels() == {}
    assert all(key not in os.environ for key in wam.KERNEL_PINS)
    assert provenance.cpu()["kernel_pins"] == "none"


def test_pins_are_in_effect_in_a_fresh_command() -> None:
    """A ``python -m wam...`` process sees the pins before torch picks its kernels (this CPU
    permitting): torch reports the pinned capability."""
    import subprocess
    import sys

    import wam

    code = ("import wam, os, torch; print(os.environ.get('ATEN_CPU_CAPABILITY'), "
            "torch.backends.cpu.get_cpu_capability())")
    env = {k: v for k, v in os.environ.items() if k not in wam.KERNEL_PINS}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, check=True).stdout.split()
    if wam._has_avx2_fma():
        assert out == ["avx2", "AVX2"]
    else:
        assert out[0] == "None"
