"""Topology coordinates: Writhe matrices (Gauss linking integrals) and Laplacian coordinates.

Public API:
    ``gli(a0, a1, b0, b1)``
        Gauss linking integral ``1/(4π) ∫∫ (dγ1 × dγ2)·(γ1 − γ2)/|γ1 − γ2|³`` of the segments
        ``a0→a1`` and ``b0→b1`` (closed form), broadcasting over ``(..., 3)`` inputs.
    ``writhe_matrix(p, q)``
        ``(n, m)`` matrix ``W[i, j] = gli(p[i], p[i+1], q[j], q[j+1])`` of polylines
        ``p`` ``(n+1, 3)`` and ``q`` ``(m+1, 3)``; not multiplied by 4π.
    ``linking(p, q)``
        ``writhe_matrix(p, q).sum()``: the Gauss linking number for two closed polylines.
    ``delaunay_edges(points)``
        Unique sorted edges ``(E, 2)`` (``i < j``) of the 3-D Delaunay tetrahedralisation.
    ``laplacian_coordinates(points, edges=None)``
        ``δ_i = p_i − Σ_j α_ij p_j`` with inverse-distance weights over graph neighbours (Delaunay
        edges by default), shape ``(N, 3)``.
    ``kernel_laplacian_coordinates(points, bandwidth)``
        The same offsets on the complete graph with Gaussian weights of bandwidth ``h``: smooth
        in the points (no graph ties), shape ``(N, 3)``.

Conventions:
    * Sign: a right-handed Hopf link has ``linking = +1``: ring A counter-clockwise in the xy-plane
      seen from +z, ring B passing through A's disk in the +z direction. Reversing either ring gives
      −1. The sign of ``gli`` is the sign of ``((a1 − a0) × (b1 − b0))·(a0 − b0)``. The (2,4) torus
      link with components ``θ = t``, ``φ = 2t + kπ`` (k = 0, 1; point
      ``((2 + cos φ) cos θ, (2 + cos φ) sin θ, sin φ)``, both with increasing t) has linking −2.
    * ``gli(A, B) == gli(B, A)`` (swapping the two segments); reversing one segment flips the sign;
      ``|gli| < 1/2``; so ``writhe_matrix(q, p) == writhe_matrix(p, q).T``.
    * Coplanar pairs give exactly 0.0: parallel, collinear, touching, sharing an endpoint or of zero
      length, and nearly coplanar ones (``|T| <= 1e-10 · |da|∞ |db|∞ Σ_k |R_k|`` with the triple
      product ``T``, the segment vectors ``da``, ``db`` and the four corner vectors ``R_k``).
    * Invariant under rotations, translations and uniform scaling; a mirror flips the sign.
      Laplacian coordinates are translation invariant, rotate with the points and scale linearly.
    * Bad input: wrong shapes and NaN/Inf raise ``ValueError`` naming the argument and the expected
      shape; outputs are always finite. Degenerate point sets (coplanar, collinear, duplicates,
      fewer than five points) never raise qhull errors and give a deterministic graph.
    * Backend: ``writhe_matrix`` uses a numba kernel when numba is importable, numpy otherwise;
      ``WAM_TOPOLOGY_BACKEND=numpy|numba|auto`` (read on first use) forces one. Both agree to 1e-12.
"""

from wam.topology.laplacian import (
    delaunay_edges,
    kernel_laplacian_coordinates,
    laplacian_coordinates,
)
from wam.topology.writhe import gli, linking, writhe_matrix

__all__ = ["gli", "writhe_matrix", "linking", "delaunay_edges", "laplacian_coordinates",
           "kernel_laplacian_coordinates"]
