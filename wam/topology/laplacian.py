"""Delaunay graph edges and Laplacian coordinates of a 3-D point set.

``laplacian_coordinates`` gives every point its offset from the inverse-distance weighted mean
of its graph neighbours, ``δ_i = p_i − Σ_j α_ij p_j`` with
``α_ij = (1/|p_j − p_i|) / Σ_k (1/|p_k − p_i|)``, computed as ``Σ_j α_ij (p_i − p_j)`` (only
differences, so translation invariant to rounding) with one ``np.bincount`` over the edges.

The graph is the 3-D Delaunay tetrahedralisation (qhull, default options, no joggle). Points
that qhull leaves out of every tetrahedron (duplicates and points within its precision of
another) are attached to their nearest triangulated point as copies of it: they get an edge to
it and all its edges (to every copy of the other end), so all copies have the same neighbours
and the same δ, and a neighbour of a duplicated point counts each copy. When qhull cannot
triangulate in 3-D (all points coplanar or collinear, fewer than five points in degenerate
position) the fallback is deterministic: merge exact duplicates, project the distinct points on
their principal affine subspace (SVD) and triangulate in 2-D, or chain them along the line in
1-D, then attach the duplicates as above. Zero-length edges
(shorter than ``1e-12`` times the longest edge) carry no weight; a point without any other
neighbour gets ``δ = 0``.

``kernel_laplacian_coordinates`` is the tie-free variant: every pair of points is an edge,
weighted by a Gaussian of its length, ``α_ij ∝ exp(−|p_i − p_j|² / (2h²))``. The weights are a
smooth function of the points, so the coordinates are too: a last-bit change of a point changes
them by a last bit, where it can flip an edge of a Delaunay graph on a tie (coplanar, evenly
spaced skeleton points put the graph on exact ties). ``h`` plays the part of the Delaunay
graph's locality: points much farther than ``h`` weigh nothing.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import Delaunay, QhullError, cKDTree

__all__ = ["delaunay_edges", "kernel_laplacian_coordinates", "laplacian_coordinates"]

RANK_TOL = 1e-9
"""Singular values below this fraction of the largest one count as zero (affine rank)."""

ZERO_EDGE_TOL = 1e-12
"""Edges shorter than this fraction of the longest edge count as zero length (no weight)."""

_PAIRS = {k: np.array(np.triu_indices(k, 1)) for k in (2, 3, 4)}  # vertex pairs of a simplex
_DENSE_MAX = 2048  # up to this many points edges are deduplicated in an n×n boolean table


def _as_points(points: ArrayLike) -> NDArray[np.float64]:
    """``points`` as a finite float64 array of shape ``(N, 3)``."""
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"points must have shape (N, 3), got {pts.shape}")
    if not np.isfinite(pts).all():
        raise ValueError("points must contain only finite values (no NaN or Inf)")
    return pts


def _as_edges(edges: ArrayLike, n_points: int) -> NDArray[np.int64]:
    """User edges as unique sorted ``(E, 2)`` int64 pairs ``i < j`` of valid point indices."""
    arr = np.asarray(edges)
    if arr.size == 0:
        return np.empty((0, 2), dtype=np.int64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"edges must have shape (E, 2), got {arr.shape}")
    if not np.issubdtype(arr.dtype, np.integer):
        raise ValueError(f"edges must hold integer point indices, got dtype {arr.dtype}")
    low, high = int(arr.min()), int(arr.max())
    if low < 0 or high >= n_points:
        raise ValueError(f"edges must index points in [0, {n_points}), got {low}..{high}")
    arr = arr.astype(np.int64)
    return _unique_edges(arr[:, 0], arr[:, 1], n_points)


def _unique_edges(a: NDArray[np.integer], b: NDArray[np.integer], n: int) -> NDArray[np.int64]:
    """Unique undirected edges ``(E, 2)``, ``i < j``, lexicographically sorted, no self loops."""
    if n > _DENSE_MAX:
        a, b = a.astype(np.int64), b.astype(np.int64)
    keys = np.minimum(a, b)
    keys *= n  # fits the input dtype: n² <= _DENSE_MAX² in the dense case, int64 otherwise
    keys += np.maximum(a, b)
    if n <= _DENSE_MAX:  # mark a flat n×n table: sorted and unique in one pass, no sort
        table = np.zeros(n * n, dtype=bool)
        table[keys] = True
        table[:: n + 1] = False  # self loops
        keys = np.flatnonzero(table)
    else:
        keys = np.unique(keys[a != b])
    out = np.empty((keys.size, 2), dtype=np.int64)
    np.divmod(keys, n, out=(out[:, 0], out[:, 1]))
    return out


def _attach(
    edges: NDArray[np.int64], extra: NDArray[np.int64], reps: NDArray[np.int64], n: int
) -> NDArray[np.int64]:
    """Add points ``extra`` as copies of ``reps``: each copy gets an edge to its representative
    and every edge of it, to all copies of the other end, so all copies of a point have the same
    neighbours (``edges`` join representatives only)."""
    group = np.arange(n)
    group[extra] = reps
    members = np.argsort(group, kind="stable")  # points ordered by representative
    size = np.bincount(group, minlength=n)
    first = np.cumsum(size) - size
    u, v = edges[:, 0], edges[:, 1]
    pairs = size[u] * size[v]  # copies of u × copies of v for every representative edge
    edge_of = np.repeat(np.arange(u.size), pairs)
    local = np.arange(edge_of.size) - np.repeat(np.cumsum(pairs) - pairs, pairs)
    width = size[v][edge_of]
    a = members[first[u][edge_of] + local // width]
    b = members[first[v][edge_of] + local % width]
    return _unique_edges(np.concatenate((a, extra)), np.concatenate((b, reps)), n)


def _triangulate(coords: NDArray[np.float64]) -> NDArray[np.int64] | None:
    """Delaunay edges of ``coords`` ``(M, d)``, d = 2 or 3, or None if qhull cannot do it.

    Points qhull leaves out of every simplex are attached to their nearest vertex.
    """
    try:
        simplices = Delaunay(coords).simplices
    except QhullError:
        return None
    if simplices.shape[0] == 0:
        return None
    m = coords.shape[0]
    ends = simplices.T[_PAIRS[simplices.shape[1]]]  # (2, pairs per simplex, simplices)
    edges = _unique_edges(ends[0].ravel(), ends[1].ravel(), m)
    used = np.bincount(simplices.ravel(), minlength=m) > 0
    if used.all():
        return edges
    vertices = np.flatnonzero(used)
    extra = np.flatnonzero(~used)
    _, nearest = cKDTree(coords[vertices]).query(coords[extra])
    return _attach(edges, extra, vertices[nearest], m)


def _chain(coords: NDArray[np.float64], direction: NDArray[np.float64]) -> NDArray[np.int64]:
    """Edges between consecutive points along ``direction`` (the 1-D Delaunay graph)."""
    order = np.argsort(coords @ direction, kind="stable").astype(np.int64)
    return _unique_edges(order[:-1], order[1:], coords.shape[0])


def _fallback_edges(pts: NDArray[np.float64]) -> NDArray[np.int64]:
    """Graph of a set qhull cannot triangulate in 3-D: dedupe, triangulate in the principal
    affine subspace (3-D, 2-D, then 1-D as each fails), attach duplicates to their first copy."""
    n = pts.shape[0]
    _, first, inverse = np.unique(pts, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    order = np.argsort(first)  # distinct points in order of first appearance
    reps = first[order]
    group = np.empty_like(order)
    group[order] = np.arange(order.size)
    rep_of = reps[group[inverse]]  # first copy of every point
    uniq = pts[reps]
    local: NDArray[np.int64] = np.empty((0, 2), dtype=np.int64)
    if uniq.shape[0] >= 2:
        centred = uniq - uniq.mean(axis=0)
        _, sing, vt = np.linalg.svd(centred, full_matrices=False)
        rank = int(np.count_nonzero(sing > RANK_TOL * sing[0]))
        found = None
        for dim in range(min(rank, 3), 1, -1):
            found = _triangulate(centred @ vt[:dim].T)
            if found is not None:
                break
        local = found if found is not None else _chain(centred, vt[0])
    edges = reps[local] if local.size else local
    dups = np.flatnonzero(rep_of != np.arange(n))
    if dups.size:
        return _attach(edges, dups, rep_of[dups], n)
    return _unique_edges(edges[:, 0], edges[:, 1], n)


def _edges(pts: NDArray[np.float64]) -> NDArray[np.int64]:
    """Delaunay edges of validated points (fast qhull path, deterministic fallback)."""
    if pts.shape[0] < 2:
        return np.empty((0, 2), dtype=np.int64)
    edges = _triangulate(pts)
    return edges if edges is not None else _fallback_edges(pts)


def delaunay_edges(points: ArrayLike) -> NDArray[np.int64]:
    """Unique undirected edges of the 3-D Delaunay tetrahedralisation of ``points`` ``(N, 3)``.

    Returns ``(E, 2)`` int64 with ``i < j``, sorted lexicographically. Degenerate sets
    (coplanar, collinear, duplicates, fewer than five points) fall back to a lower-dimensional
    triangulation; see the module docstring. Never raises a qhull error.
    """
    return _edges(_as_points(points))


def laplacian_coordinates(
    points: ArrayLike, edges: ArrayLike | None = None
) -> NDArray[np.float64]:
    """Laplacian coordinates ``δ`` ``(N, 3)`` of ``points`` ``(N, 3)`` on a graph.

    ``δ_i = p_i − Σ_j α_ij p_j`` over the neighbours j of i with inverse-distance weights
    ``α_ij ∝ 1/|p_j − p_i|`` summing to 1. ``edges`` ``(E, 2)`` (undirected point index pairs)
    defaults to ``delaunay_edges(points)``. Zero-length edges are ignored; points with no
    neighbour at nonzero distance get ``δ = 0``.
    """
    pts = _as_points(points)
    n = pts.shape[0]
    graph = _edges(pts) if edges is None else _as_edges(edges, n)
    delta = np.zeros((n, 3))
    n_edges = graph.shape[0]
    if n_edges == 0:
        return delta
    ends = graph.T.ravel()  # all i, then all j
    coords = pts.T.take(ends, axis=1)  # (3, 2E) component-major
    diff = coords[:, :n_edges] - coords[:, n_edges:]  # p_i - p_j
    length = np.sqrt(np.einsum("ae,ae->e", diff, diff))
    longest = length.max()
    if longest == 0.0:
        return delta
    # Rows (Σ w (p_i - p_j) per component, Σ w) for both ends of every edge, one bincount.
    values = np.zeros((4, 2 * n_edges))
    weight = values[3, :n_edges]
    np.divide(1.0, length, out=weight, where=length > ZERO_EDGE_TOL * longest)
    np.multiply(diff, weight, out=values[:3, :n_edges])
    np.negative(values[:3, :n_edges], out=values[:3, n_edges:])
    values[3, n_edges:] = weight
    keys = np.add.outer(np.arange(0, 4 * n, n), ends).ravel()
    acc = np.bincount(keys, weights=values.ravel(), minlength=4 * n).reshape(4, n)
    total = acc[3][:, None]
    np.divide(acc[:3].T, total, out=delta, where=total > 0.0)
    return delta


def kernel_laplacian_coordinates(points: ArrayLike, bandwidth: float) -> NDArray[np.float64]:
    """Laplacian coordinates ``δ`` ``(N, 3)`` on the complete graph with Gaussian weights.

    ``δ_i = Σ_j α_ij (p_i − p_j)`` with ``α_ij = exp(−|p_i − p_j|²/(2h²)) / Σ_k exp(...)``
    over ``j, k ≠ i`` (``h`` = ``bandwidth``, metres): smooth in the points, so free of the
    Delaunay graph's ties (module docstring). Translation invariant (only differences), rotates
    with the points; a single point gets ``δ = 0``.

    Raises:
        ValueError: bad points, or ``bandwidth`` not a finite number > 0.
    """
    pts = _as_points(points)
    if not (np.isfinite(bandwidth) and bandwidth > 0.0):
        raise ValueError(f"bandwidth={bandwidth!r} must be a finite number > 0 (metres)")
    n = pts.shape[0]
    if n < 2:
        return np.zeros((n, 3))
    diff = pts[:, None, :] - pts[None, :, :]  # p_i - p_j
    dist2 = np.einsum("ijk,ijk->ij", diff, diff)
    # Shift by each row's nearest other point so the largest weight is 1 (no underflow of a
    # whole row when every other point is far beyond h); the shift cancels in α.
    np.fill_diagonal(dist2, np.inf)
    scaled = (dist2 - dist2.min(axis=1, keepdims=True)) / (-2.0 * bandwidth * bandwidth)
    weight = np.exp(scaled)  # the diagonal: exp(-inf) = 0
    total = weight.sum(axis=1, keepdims=True)
    return np.einsum("ij,ijk->ik", weight, diff) / total
