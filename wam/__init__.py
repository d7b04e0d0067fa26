"""wam: whole-arm manipulation learning in topology coordinates.

Importing the package pins the CPU code paths of the numeric libraries (``KERNEL_PINS``) before
any of them loads, so that a run's numbers do not depend on which SIMD kernels a CPU offers.
"""

from __future__ import annotations

import os

KERNEL_PINS = {
    "ATEN_CPU_CAPABILITY": "avx2",
    "ONEDNN_MAX_CPU_ISA": "AVX2",
    "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR",
}
"""Environment settings that make torch's own kernels, oneDNN and numpy run their AVX2 code on
every x86-64 CPU that has AVX2 and FMA, rather than AVX-512 code where the CPU has it. Measured
on an AVX2-only AMD EPYC (issue #25): each is bit for bit a no-op there, in training and in
evaluation, so no published number moves. MKL (torch's BLAS) is not pinned: ``MKL_CBWR=AVX2``
is a no-op in an evaluation here but changes a training run's episodes in the last bits from
its first episode (and ``MKL_CBWR=COMPATIBLE`` an evaluation's), so pinning it would change
every published run; MKL's kernel choice still differs between CPU kinds
(docs/reproducibility.md). A value already in the environment wins (``os.environ.setdefault``),
so a user can still ask for other kernels, e.g. ``MKL_CBWR=AVX2`` to reproduce runs made with
it (their ``summary.json`` records ``cpu.kernel_pins``)."""


def _has_avx2_fma() -> bool:
    """Whether this is an x86-64 Linux CPU with AVX2 and FMA (the pins' common ground)."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("flags"):
                    flags = set(line.partition(":")[2].split())
                    return {"avx2", "fma"} <= flags
    except OSError:
        pass
    return False


def pin_kernels() -> dict[str, str]:
    """Set ``KERNEL_PINS`` in the environment (where unset) on a CPU that has AVX2 and FMA.

    Returns:
        The pins now in effect (empty on other CPUs, where the libraries choose).
    """
    if not _has_avx2_fma():
        return {}
    for key, value in KERNEL_PINS.items():
        os.environ.setdefault(key, value)
    return {key: os.environ[key] for key in KERNEL_PINS}


pin_kernels()
