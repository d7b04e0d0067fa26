"""Gauss linking integral of segment pairs, Writhe matrices and linking numbers of polylines.

For segments ``a0→a1`` and ``b0→b1`` the Gauss linking integral

    GLI = 1/(4π) ∫∫ (dγ1 × dγ2)·(γ1 − γ2) / |γ1 − γ2|³

has a constant numerator ``T = ((a1−a0) × (b1−b0))·(a0−b0)``, so its sign is ``sign(T)`` and its
magnitude is the solid angle ``Ω`` of the spherical quadrilateral spanned by the corner directions
``R1 = a0−b0, R2 = a1−b0, R3 = a1−b1, R4 = a0−b1`` divided by 4π (Klenin & Langowski 2000).
The quadrilateral is split into the triangles (R1, R2, R3) and (R1, R3, R4); both have the
triple product ``a·(b×c) = −T``, so by Van Oosterom & Strackee each has the signed half solid
angle ``atan2(−T, d)`` with ``d = |a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|`` (GLI has the
opposite orientation). All directions lie in the open half space ``sign(T)·n·x > 0``
(``n = da × db``), so both half angles have the sign of ``T``, ``|Ω| < 2π`` and

    GLI = (atan2(T, d1) + atan2(T, d2)) / (2π),     |GLI| < 1/2,

with no arcsin, no normalised face normals and no separate sign test. Pairs with
``|T| <= 1e-10 · |da|∞ |db|∞ (r1 + r2 + r3 + r4)`` (coplanar within a relative tolerance:
parallel, collinear, touching, sharing an endpoint, zero length; max norms of the segment
vectors, computed without squares, so tiny segments do not underflow) give exactly 0.

``writhe_matrix`` evaluates all segment pairs of two polylines at once. It shares the corner
distances between neighbouring pairs and uses the polarisation identities
``2(r r' + R·R') = (r + r')² − |R − R'|²`` instead of separate dot products. Inputs are first
scaled by a power of two into (-1, 1) (exact; GLI is scale invariant), so nothing overflows,
and only coordinate differences enter, so the result does not depend on the origin. A numba
kernel (``wam.topology._numba``) is used instead when numba is importable; the environment
variable ``WAM_TOPOLOGY_BACKEND=numpy|numba|auto`` (default ``auto``) forces one.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["gli", "writhe_matrix", "linking"]

COPLANAR_TOL = 1e-10
"""Relative tolerance on the triple product below which a segment pair counts as coplanar."""

BACKEND_ENV = "WAM_TOPOLOGY_BACKEND"
_INV_TWO_PI = 1.0 / (2.0 * math.pi)
_TINY = float(np.finfo(np.float64).tiny)  # added to the threshold: underflowed T counts as 0
_EPS = np.zeros((3, 3, 3))
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0
# (da @ _LEVI_CIVITA_X2).reshape(3, 3) @ db == 2 (da × db)
_LEVI_CIVITA_X2 = np.ascontiguousarray(2.0 * _EPS.transpose(1, 0, 2).reshape(3, 9))

Kernel = Callable[[NDArray[np.float64], int], NDArray[np.float64]]


def _as_vectors(x: ArrayLike, name: str) -> NDArray[np.float64]:
    """``x`` as a float64 array of shape ``(..., 3)``; ValueError otherwise or if not finite."""
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim < 1 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3), got {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must contain only finite values (no NaN or Inf)")
    return arr


def _as_polyline(x: ArrayLike, name: str, k: str) -> NDArray[np.float64]:
    """``x`` as a float64 array of shape ``(k+1, 3)`` with ``k >= 1`` (finiteness checked later)."""
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < 2:
        raise ValueError(f"{name} must have shape ({k}+1, 3) with {k} >= 1, got {arr.shape}")
    return arr


def gli(a0: ArrayLike, a1: ArrayLike, b0: ArrayLike, b1: ArrayLike) -> NDArray[np.float64]:
    """Gauss linking integral of the segments ``a0→a1`` and ``b0→b1``.

    Inputs have shape ``(..., 3)`` and broadcast against each other; the result has the broadcast
    leading shape (a 0-d array for single segments), float64, in ``(-1/2, 1/2)``. Exactly 0 for
    coplanar pairs. Not multiplied by 4π: a closed pair of polygons sums to its linking number.
    """
    arrays = [_as_vectors(v, n) for v, n in ((a0, "a0"), (a1, "a1"), (b0, "b0"), (b1, "b1"))]
    try:
        a0_, a1_, b0_, b1_ = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(str(a.shape) for a in arrays)
        raise ValueError(
            f"a0, a1, b0, b1 must broadcast to a common shape (..., 3), got {shapes}"
        ) from None
    if a0_.size == 0:
        return np.zeros(a0_.shape[:-1])
    amax = max((float(np.abs(a).max()) for a in arrays if a.size), default=0.0)
    if amax > 0.0:  # exact power-of-two scaling into (-1, 1): differences cannot overflow
        exponent = -math.frexp(amax)[1]
        a0_, a1_, b0_, b1_ = (np.ldexp(a, exponent) for a in (a0_, a1_, b0_, b1_))
    corners = np.stack((a0_ - b0_, a1_ - b0_, a1_ - b1_, a0_ - b1_))  # R1..R4, (4, ..., 3)
    scale = np.abs(corners).max(axis=(0, -1))  # per pair; 0 only if all four points coincide
    safe = np.where(scale > 0.0, scale, 1.0)
    u = corners / safe[..., None]  # largest component 1: no overflow or underflow
    r1, r2, r3, r4 = np.sqrt(np.einsum("k...a,k...a->k...", u, u))
    u1, u2, u3, u4 = u
    da = (a1_ - a0_) / safe[..., None]  # direct differences: exact to rounding even when tiny
    db = (b1_ - b0_) / safe[..., None]
    t = np.einsum("...a,...a->...", u1, np.cross(da, db))

    def dot(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.einsum("...a,...a->...", x, y)

    d13 = dot(u1, u3)
    d1 = r1 * r2 * r3 + dot(u1, u2) * r3 + d13 * r2 + dot(u2, u3) * r1
    d2 = r1 * r3 * r4 + d13 * r4 + dot(u1, u4) * r3 + dot(u3, u4) * r1
    la = np.abs(da).max(axis=-1)  # max norms: no squares, so no underflow for tiny segments
    lb = np.abs(db).max(axis=-1)
    coplanar = np.abs(t) <= COPLANAR_TOL * la * lb * (r1 + r2 + r3 + r4) + _TINY
    value = (np.arctan2(t, d1) + np.arctan2(t, d2)) * _INV_TWO_PI
    return np.where(coplanar, 0.0, value)


def _prepare(p: ArrayLike, q: ArrayLike) -> tuple[NDArray[np.float64], int] | None:
    """Stack ``p`` and ``q`` into one ``(n+m+2, 3)`` array scaled by a power of two into
    ``(-1, 1)`` (exact, so every coordinate difference keeps full precision). Returns ``(x, n)``,
    or None if all coordinates are zero."""
    p_ = _as_polyline(p, "p", "n")
    q_ = _as_polyline(q, "q", "m")
    x = np.concatenate((p_, q_))
    amax = float(np.abs(x).max())
    if not math.isfinite(amax):
        name = "p" if not np.isfinite(p_).all() else "q"
        raise ValueError(f"{name} must contain only finite values (no NaN or Inf)")
    if amax == 0.0:
        return None
    np.ldexp(x, -math.frexp(amax)[1], out=x)
    return x, p_.shape[0] - 1


def _writhe_numpy(x: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """Writhe matrix ``(n, m)`` of the prepared stack ``x`` (p = ``x[:n+1]``, q = ``x[n+1:]``).

    Only coordinate differences enter, so the result does not depend on the origin.
    """
    xt = np.ascontiguousarray(x.T)  # (3, N) component-major: contiguous (n+1, m+1) planes
    seg = xt[:, 1:] - xt[:, :-1]  # (3, N-1) segment vectors; column n (q[0] - p[n]) is unused
    len2 = np.einsum("ai,ai->i", seg, seg)
    # Corner vectors R = p_k - q_l on the grid, their squared lengths and distances.
    d = xt[:, : n + 1, None] - xt[:, None, n + 1 :]  # (3, n+1, m+1)
    s = np.einsum("aij,aij->ij", d, d)
    r = np.sqrt(s)
    # 2T = R1·(2 da × db): the (n, 3, m) cross products from one matrix product.
    cross2 = (seg[:, :n].T @ _LEVI_CIVITA_X2).reshape(3 * n, 3) @ seg[:, n + 1 :]
    cross2 = cross2.reshape(n, 3, -1)
    t2 = np.einsum("aij,iaj->ij", d[:, :-1, :-1], cross2)
    g = np.einsum("aij,aij->ij", d[:, :-1, :-1], d[:, 1:, 1:])  # R1·R3
    g += g
    rv = r[:-1] + r[1:]  # r1 + r2 (left column), r4 + r3 (right column)
    wv = rv * rv
    wv -= len2[:n, None]  # 2(r1 r2 + R1·R2) and 2(r4 r3 + R4·R3)
    wh = s[:, :-1] + s[:, 1:]
    wh -= len2[n + 1 :]  # 2 R2·R3 (row i+1) and 2 R1·R4 (row i)
    r1, r2, r3, r4 = r[:-1, :-1], r[1:, :-1], r[1:, 1:], r[:-1, 1:]
    d1 = r3 * wv[:, :-1]
    d1 += r2 * g
    d1 += r1 * wh[1:]
    d2 = r1 * wv[:, 1:]
    d2 += r4 * g
    d2 += r3 * wh[:-1]
    out = np.arctan2(t2, d1)
    out += np.arctan2(t2, d2)
    seg_max = np.abs(seg).max(axis=0)  # max norms, as in gli
    thr = (seg_max[:n, None] * (2.0 * COPLANAR_TOL)) * seg_max[n + 1 :]
    thr *= rv[:, :-1] + rv[:, 1:]
    thr += _TINY
    out[np.abs(t2) <= thr] = 0.0
    out *= _INV_TWO_PI
    return out


def _numba_kernel() -> Kernel:
    """The compiled numba kernel bound to the coplanarity tolerance (ImportError without numba)."""
    from wam.topology._numba import writhe_kernel

    def kernel(x: NDArray[np.float64], n: int) -> NDArray[np.float64]:
        return writhe_kernel(x, n, COPLANAR_TOL)

    kernel(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 1], [0, -1, 1]]), 1)  # compile or load cache
    return kernel


def _resolve_backend(requested: str | None) -> tuple[str, Kernel]:
    """Backend name and kernel for a ``WAM_TOPOLOGY_BACKEND`` value (None or '' means auto)."""
    choice = (requested or "auto").strip().lower()
    if choice not in ("auto", "numpy", "numba"):
        raise ValueError(f"{BACKEND_ENV} must be 'numpy', 'numba' or 'auto', got {requested!r}")
    if choice == "numpy":
        return "numpy", _writhe_numpy
    try:
        return "numba", _numba_kernel()
    except Exception as exc:
        if choice == "numba":
            raise RuntimeError(f"{BACKEND_ENV}=numba but the numba kernel is unavailable") from exc
        if not isinstance(exc, ImportError):
            warnings.warn(f"numba kernel failed ({exc!r}); using numpy", RuntimeWarning,
                          stacklevel=3)
        return "numpy", _writhe_numpy


_active: tuple[str, Kernel] | None = None


def _backend() -> tuple[str, Kernel]:
    """The backend chosen on first use from ``WAM_TOPOLOGY_BACKEND`` (numba needs compiling)."""
    global _active
    if _active is None:
        _active = _resolve_backend(os.environ.get(BACKEND_ENV))
    return _active


def writhe_matrix(p: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Writhe matrix ``W[i, j] = gli(p[i], p[i+1], q[j], q[j+1])`` of two polylines.

    ``p`` has shape ``(n+1, 3)`` and ``q`` ``(m+1, 3)`` (n, m >= 1); returns ``(n, m)`` float64
    (not multiplied by 4π). Vectorised over all segment pairs, no Python loop.
    """
    prepared = _prepare(p, q)
    if prepared is None:
        return np.zeros((np.shape(p)[0] - 1, np.shape(q)[0] - 1))
    x, n = prepared
    return _backend()[1](x, n)


def linking(p: ArrayLike, q: ArrayLike) -> float:
    """Sum of ``writhe_matrix(p, q)``: the Gauss linking number when both polylines are closed
    (``p[-1] == p[0]``, ``q[-1] == q[0]``), an integer up to rounding for polygons."""
    return float(writhe_matrix(p, q).sum())
