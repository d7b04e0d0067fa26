"""Numba kernel of the Writhe matrix (optional; imported only when numba is available).

Same closed form and coplanarity test as ``wam.topology.writhe`` (see there), written as a
loop over segment pairs with the dot products taken directly from the corner vectors. The two
half angles are added as one complex product, ``atan2(T (d1 + d2), d1 d2 − T²)``, which is exact
because the total half angle lies in ``(−π, π)``; ``T, d1, d2`` are first divided by the largest
of them, so the products neither overflow nor underflow.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_INV_TWO_PI = 1.0 / (2.0 * math.pi)
_TINY = float(np.finfo(np.float64).tiny)


@njit(cache=True, nogil=True)
def writhe_kernel(x: np.ndarray, n: int, tol: float) -> np.ndarray:
    """Writhe matrix ``(n, m)`` of the prepared stack ``x`` (p = ``x[:n+1]``, q = ``x[n+1:]``)."""
    m = x.shape[0] - n - 2
    r = np.empty((n + 1, m + 1))
    for k in range(n + 1):
        for c in range(m + 1):
            dx = x[k, 0] - x[n + 1 + c, 0]
            dy = x[k, 1] - x[n + 1 + c, 1]
            dz = x[k, 2] - x[n + 1 + c, 2]
            r[k, c] = math.sqrt(dx * dx + dy * dy + dz * dz)
    lb = np.empty(m)
    for j in range(m):
        c = n + 1 + j
        dx = x[c + 1, 0] - x[c, 0]
        dy = x[c + 1, 1] - x[c, 1]
        dz = x[c + 1, 2] - x[c, 2]
        lb[j] = max(abs(dx), abs(dy), abs(dz))
    out = np.empty((n, m))
    for i in range(n):
        a0x, a0y, a0z = x[i, 0], x[i, 1], x[i, 2]
        a1x, a1y, a1z = x[i + 1, 0], x[i + 1, 1], x[i + 1, 2]
        dax, day, daz = a1x - a0x, a1y - a0y, a1z - a0z
        la = max(abs(dax), abs(day), abs(daz))
        for j in range(m):
            c = n + 1 + j
            b0x, b0y, b0z = x[c, 0], x[c, 1], x[c, 2]
            b1x, b1y, b1z = x[c + 1, 0], x[c + 1, 1], x[c + 1, 2]
            dbx, dby, dbz = b1x - b0x, b1y - b0y, b1z - b0z
            u1x, u1y, u1z = a0x - b0x, a0y - b0y, a0z - b0z
            t = (
                u1x * (day * dbz - daz * dby)
                + u1y * (daz * dbx - dax * dbz)
                + u1z * (dax * dby - day * dbx)
            )
            r1, r2, r3, r4 = r[i, j], r[i + 1, j], r[i + 1, j + 1], r[i, j + 1]
            if abs(t) <= tol * la * lb[j] * (r1 + r2 + r3 + r4) + _TINY:
                out[i, j] = 0.0
                continue
            u2x, u2y, u2z = a1x - b0x, a1y - b0y, a1z - b0z
            u3x, u3y, u3z = a1x - b1x, a1y - b1y, a1z - b1z
            u4x, u4y, u4z = a0x - b1x, a0y - b1y, a0z - b1z
            d12 = u1x * u2x + u1y * u2y + u1z * u2z
            d13 = u1x * u3x + u1y * u3y + u1z * u3z
            d23 = u2x * u3x + u2y * u3y + u2z * u3z
            d14 = u1x * u4x + u1y * u4y + u1z * u4z
            d34 = u3x * u4x + u3y * u4y + u3z * u4z
            e1 = r1 * r2 * r3 + d12 * r3 + d13 * r2 + d23 * r1
            e2 = r1 * r3 * r4 + d13 * r4 + d14 * r3 + d34 * r1
            h = max(abs(e1), abs(e2), abs(t))  # > 0: t passed the test; no underflow below
            t, e1, e2 = t / h, e1 / h, e2 / h
            out[i, j] = math.atan2(t * (e1 + e2), e1 * e2 - t * t) * _INV_TWO_PI
    return out
