"""Delaunay edges and Laplacian coordinates: hand-computed values, invariances, degenerate point
sets (coplanar, collinear, duplicates, tiny sets), the 38-point robot/humanoid case, bad input."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial import Delaunay
from scipy.spatial.transform import Rotation

from wam.topology import delaunay_edges, laplacian_coordinates
from wam.topology import laplacian as lap_mod

PROPS = settings(max_examples=25, deadline=None)


def reference_laplacian(points: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Point-by-point loop over neighbours with inverse-distance weights (the definition)."""
    out = np.zeros_like(points)
    for i, p in enumerate(points):
        nbrs = {int(b) for a, b in edges if a == i} | {int(a) for a, b in edges if b == i}
        nbrs = [j for j in sorted(nbrs) if np.linalg.norm(points[j] - p) > 0]
        if not nbrs:
            continue
        w = np.array([1.0 / np.linalg.norm(points[j] - p) for j in nbrs])
        out[i] = p - (w / w.sum()) @ points[nbrs]
    return out


def scipy_edges(points: np.ndarray) -> set[tuple[int, int]]:
    """Edge set straight from scipy's simplices (for non-degenerate inputs)."""
    edges = set()
    for simplex in Delaunay(points).simplices:
        for a, b in itertools.combinations(sorted(int(v) for v in simplex), 2):
            edges.add((a, b))
    return edges


def robot_and_humanoid(seed: int = 0) -> np.ndarray:
    """38 points: 16 generic robot points and 22 humanoid points in one vertical plane y = 0.3."""
    rng = np.random.default_rng(seed)
    robot = rng.normal(size=(16, 3)) * [0.4, 0.3, 0.4] + [0.0, 0.6, 1.0]
    human = np.c_[rng.uniform(-0.5, 0.5, 22), np.full(22, 0.3), rng.uniform(0.0, 1.8, 22)]
    return np.concatenate((robot, human))


def assert_valid_edges(edges: np.ndarray, n: int) -> None:
    assert edges.dtype == np.int64 and edges.ndim == 2 and edges.shape[1] == 2
    assert np.all(edges[:, 0] < edges[:, 1]) and edges.min(initial=0) >= 0
    assert edges.max(initial=0) < max(n, 1)
    keys = edges[:, 0] * n + edges[:, 1]
    assert np.all(np.diff(keys) > 0)  # unique and lexicographically sorted


# --- delaunay_edges ------------------------------------------------------------------------


def test_tetrahedron_has_six_edges():
    tet = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    edges = delaunay_edges(tet)
    assert edges.tolist() == [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]
    assert edges.dtype == np.int64


def test_cube_contains_all_twelve_cube_edges():
    cube = np.array(list(itertools.product([0.0, 1.0], repeat=3)))
    edges = {tuple(e) for e in delaunay_edges(cube).tolist()}
    cube_edges = {(i, j) for i, j in itertools.combinations(range(8), 2)
                  if np.abs(cube[i] - cube[j]).sum() == 1.0}
    assert len(cube_edges) == 12 and cube_edges <= edges
    assert len(edges) <= 12 + 6 + 1  # plus face diagonals and at most one body diagonal
    np.testing.assert_array_equal(delaunay_edges(cube), delaunay_edges(cube.copy()))


def test_edges_match_scipy_and_are_deterministic():
    pts = np.random.default_rng(1).normal(size=(30, 3))
    edges = delaunay_edges(pts)
    assert_valid_edges(edges, 30)
    assert {tuple(e) for e in edges.tolist()} == scipy_edges(pts)
    for _ in range(3):
        np.testing.assert_array_equal(delaunay_edges(pts.copy()), edges)


def test_dense_and_sorting_deduplication_agree(monkeypatch):
    pts = np.random.default_rng(2).normal(size=(40, 3))
    dense = delaunay_edges(pts)
    monkeypatch.setattr(lap_mod, "_DENSE_MAX", 0)
    np.testing.assert_array_equal(delaunay_edges(pts), dense)
    assert laplacian_coordinates(pts) == pytest.approx(
        reference_laplacian(pts, dense), abs=1e-12)


@pytest.mark.parametrize("dense_max", [0, 2048])
def test_edge_canonicalisation_drops_self_loops_and_repeats(monkeypatch, dense_max):
    monkeypatch.setattr(lap_mod, "_DENSE_MAX", dense_max)
    a = np.array([2, 0, 1, 3, 3, 1], dtype=np.int64)
    b = np.array([2, 1, 0, 1, 3, 3], dtype=np.int64)
    assert lap_mod._unique_edges(a, b, 4).tolist() == [[0, 1], [1, 3]]


def test_38_points_with_22_coplanar_use_3d_delaunay(monkeypatch):
    pts = robot_and_humanoid()

    def no_fallback(_):
        raise AssertionError("qhull should triangulate this set in 3-D")

    monkeypatch.setattr(lap_mod, "_fallback_edges", no_fallback)
    edges = delaunay_edges(pts)
    assert_valid_edges(edges, 38)
    assert np.array_equal(np.unique(edges), np.arange(38))  # every point is connected
    delta = laplacian_coordinates(pts)
    assert delta.shape == (38, 3) and np.isfinite(delta).all()
    np.testing.assert_allclose(delta, reference_laplacian(pts, edges), atol=1e-12)
    np.testing.assert_array_equal(laplacian_coordinates(pts), delta)  # deterministic


def test_all_coplanar_points_fall_back_to_2d_delaunay():
    rng = np.random.default_rng(3)
    flat = rng.normal(size=(20, 2))
    with pytest.raises(Exception):  # noqa: B017 - qhull itself cannot do this set
        Delaunay(np.c_[flat, np.zeros(20)])
    rot = Rotation.random(random_state=4).as_matrix()
    pts = np.c_[flat, np.zeros(20)] @ rot.T + [1.0, -2.0, 0.5]
    edges = delaunay_edges(pts)
    assert_valid_edges(edges, 20)
    assert {tuple(e) for e in edges.tolist()} == scipy_edges(flat)
    delta = laplacian_coordinates(pts)
    assert np.isfinite(delta).all()
    assert np.abs(delta @ rot[:, 2]).max() < 1e-12  # in-plane points: δ stays in the plane
    np.testing.assert_array_equal(delaunay_edges(pts), edges)


def test_collinear_points_chain_in_order_along_the_line():
    t = np.array([0.0, 3.0, 1.0, 2.5, -1.0])
    pts = np.outer(t, [1.0, 2.0, -0.5]) + [0.2, 0.1, 0.0]
    # sorted along the line: 4 (-1), 0 (0), 2 (1), 3 (2.5), 1 (3)
    assert delaunay_edges(pts).tolist() == [[0, 2], [0, 4], [1, 3], [2, 3]]
    delta = laplacian_coordinates(pts)
    assert np.isfinite(delta).all()
    np.testing.assert_allclose(delta, reference_laplacian(pts, delaunay_edges(pts)), atol=1e-12)


def test_equally_spaced_line_has_zero_interior_delta():
    pts = np.outer(np.arange(6.0), [0.0, 0.0, 1.0])
    delta = laplacian_coordinates(pts)
    np.testing.assert_allclose(delta[1:-1], 0.0, atol=1e-15)
    np.testing.assert_allclose(delta[0], [0, 0, -1.0])
    np.testing.assert_allclose(delta[-1], [0, 0, 1.0])


@pytest.mark.parametrize("n", [0, 1, 2, 3, 4])
def test_tiny_point_sets(n):
    pts = np.random.default_rng(5).normal(size=(n, 3))
    edges = delaunay_edges(pts)
    assert_valid_edges(edges, n)
    expected = {0: 0, 1: 0, 2: 1, 3: 3, 4: 6}[n]
    assert len(edges) == expected
    delta = laplacian_coordinates(pts)
    assert delta.shape == (n, 3) and np.isfinite(delta).all()
    if n == 2:
        np.testing.assert_allclose(delta, [pts[0] - pts[1], pts[1] - pts[0]])
    if n == 1:
        assert np.all(delta == 0.0)


def test_four_coplanar_points():
    square = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    edges = delaunay_edges(square)
    assert_valid_edges(edges, 4)
    assert {(0, 1), (1, 2), (2, 3), (0, 3)} <= {tuple(e) for e in edges.tolist()}
    assert len(edges) == 5  # the four sides and one diagonal
    assert np.isfinite(laplacian_coordinates(square)).all()


def test_duplicates_share_their_representatives_edges():
    pts = np.random.default_rng(6).normal(size=(40, 3))
    with_dups = np.concatenate((pts, pts[[3, 7, 3]]))  # 40 and 42 copy 3, 41 copies 7
    edges = delaunay_edges(with_dups)
    assert_valid_edges(edges, 43)
    pairs = {tuple(e) for e in edges.tolist()}
    nbrs = {k: {b for a, b in pairs if a == k} | {a for a, b in pairs if b == k}
            for k in range(43)}
    base = {tuple(e) for e in delaunay_edges(pts).tolist()}
    copies = {3: {3, 40, 42}, 7: {7, 41}}
    for rep, group in copies.items():
        outside = {k: nbrs[k] - group for k in group}
        assert all(v == outside[rep] for v in outside.values())  # every copy: the same edges
        base_nbrs = {b for a, b in base if a == rep} | {a for a, b in base if b == rep}
        assert outside[rep] == set().union(*(copies.get(x, {x}) for x in base_nbrs))
        inside = {(a, b) for a, b in pairs if a in group and b in group}
        assert len(inside) >= len(group) - 1  # copies are joined to each other
    delta = laplacian_coordinates(with_dups)
    assert np.isfinite(delta).all()
    np.testing.assert_allclose(delta[[40, 42]], delta[[3, 3]], atol=1e-12)
    np.testing.assert_allclose(delta[41], delta[7], atol=1e-12)
    np.testing.assert_allclose(delta, reference_laplacian(with_dups, edges), atol=1e-12)
    untouched = [k for k in range(40) if not nbrs[k] & {3, 7, 40, 41, 42}]
    assert untouched
    np.testing.assert_allclose(delta[untouched], laplacian_coordinates(pts)[untouched],
                               atol=1e-12)


def test_duplicates_in_degenerate_sets():
    rng = np.random.default_rng(7)
    plane = np.c_[rng.normal(size=(8, 2)), np.zeros(8)]
    line = np.outer(rng.normal(size=5), [1.0, 1.0, 1.0])
    cases = {
        "plane": np.concatenate((plane, plane[:3])),
        "line": np.concatenate((line, line[[0, 0, 4]])),
        "one_point": np.tile([[1.0, 2.0, 3.0]], (5, 1)),
        "two_points": np.array([[0.0, 0, 0], [1, 1, 1], [0, 0, 0], [1, 1, 1]]),
    }
    for name, pts in cases.items():
        edges = delaunay_edges(pts)
        assert_valid_edges(edges, len(pts))
        delta = laplacian_coordinates(pts)
        assert np.isfinite(delta).all(), name
        np.testing.assert_allclose(delta, reference_laplacian(pts, edges), atol=1e-12)
        np.testing.assert_array_equal(delaunay_edges(pts), edges)
    assert np.all(laplacian_coordinates(cases["one_point"]) == 0.0)
    np.testing.assert_allclose(laplacian_coordinates(cases["two_points"]),
                               [[-1, -1, -1], [1, 1, 1], [-1, -1, -1], [1, 1, 1.0]])


def test_38_points_all_in_one_plane_and_with_duplicates():
    pts = robot_and_humanoid()
    pts[:, 1] = 0.3  # every point in the vertical plane
    pts[5] = pts[20]
    for points in (pts, robot_and_humanoid()[[0, 1, 2] * 4]):
        delta = laplacian_coordinates(points)
        assert np.isfinite(delta).all()
        np.testing.assert_allclose(delta, reference_laplacian(points, delaunay_edges(points)),
                                   atol=1e-12)


@PROPS
@given(
    st.integers(0, 40).flatmap(
        lambda n: arrays(np.float64, (n, 3), elements=st.sampled_from([0.0, 1.0, 2.0, 0.5]))
    )
)
def test_degenerate_point_sets_never_fail(points):
    # Small grids of a few values: duplicates, coplanar and collinear subsets, flat sets.
    edges = delaunay_edges(points)
    assert_valid_edges(edges, len(points))
    delta = laplacian_coordinates(points)
    assert delta.shape == points.shape and np.isfinite(delta).all()
    np.testing.assert_allclose(delta, reference_laplacian(points, edges), atol=1e-12)
    np.testing.assert_array_equal(delaunay_edges(points.copy()), edges)
    if len(np.unique(points, axis=0)) >= 2:
        assert len(edges) >= len(points) - 1  # connected enough: every point has a neighbour
        assert np.array_equal(np.unique(edges), np.arange(len(points)))


# --- laplacian_coordinates -----------------------------------------------------------------


def test_hand_computed_graph():
    pts = np.array([[0.0, 0, 0], [1, 0, 0], [0, 2, 0]])
    delta = laplacian_coordinates(pts, edges=[[0, 1], [2, 0]])
    # p0: neighbours at distance 1 and 2 -> weights 2/3, 1/3 -> δ0 = -(2/3 p1 + 1/3 p2)
    np.testing.assert_allclose(delta, [[-2 / 3, -2 / 3, 0], [1, 0, 0], [0, 2, 0]], atol=1e-15)


def test_symmetric_star_centre_is_zero():
    arms = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])
    pts = np.concatenate(([[0.3, -0.2, 0.7]], arms * 2.5 + [0.3, -0.2, 0.7]))
    star = [[0, k] for k in range(1, 7)]
    assert np.abs(laplacian_coordinates(pts, star)[0]).max() < 1e-15
    assert np.abs(laplacian_coordinates(pts)[0]).max() < 1e-14  # Delaunay: octahedron + centre
    lopsided = pts.copy()
    lopsided[1] = pts[0] + [2.0, 2.0, 0]  # δ_centre = mean of the unit vectors to neighbours
    assert np.abs(laplacian_coordinates(lopsided, star)[0]).max() > 0.1


def test_given_edges_are_deduplicated_and_unordered():
    pts = np.random.default_rng(8).normal(size=(6, 3))
    edges = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0]])
    messy = np.concatenate((edges[:, ::-1], edges, [[2, 2]]))
    np.testing.assert_allclose(laplacian_coordinates(pts, messy),
                               laplacian_coordinates(pts, edges), atol=1e-15)
    np.testing.assert_allclose(laplacian_coordinates(pts, edges),
                               reference_laplacian(pts, edges), atol=1e-12)
    assert np.all(laplacian_coordinates(pts, np.empty((0, 2), dtype=int)) == 0.0)


def test_zero_length_edges_carry_no_weight():
    pts = np.array([[0.0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 2, 0]])
    delta = laplacian_coordinates(pts, [[0, 1], [0, 2], [0, 3], [1, 2]])
    assert np.isfinite(delta).all()
    np.testing.assert_allclose(delta[0], [-2 / 3, -2 / 3, 0], atol=1e-15)
    np.testing.assert_allclose(delta[1], [-1, 0, 0], atol=1e-15)  # only p2 at nonzero distance
    only_zero = laplacian_coordinates(pts, [[0, 1]])
    assert np.all(only_zero == 0.0)


@PROPS
@given(st.integers(0, 2**32 - 1), st.floats(-100, 100), st.floats(1e-2, 1e2))
def test_translation_scale_rotation(seed, shift, factor):
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(25, 3))
    delta = laplacian_coordinates(pts)
    edges = delaunay_edges(pts)
    rot = Rotation.random(random_state=seed).as_matrix()
    moved = pts + shift * np.array([1.0, -0.5, 0.25])
    np.testing.assert_allclose(laplacian_coordinates(moved, edges), delta, atol=1e-10)
    np.testing.assert_allclose(laplacian_coordinates(pts * factor, edges), delta * factor,
                               rtol=1e-12, atol=1e-12 * factor)
    np.testing.assert_allclose(laplacian_coordinates(pts @ rot.T, edges), delta @ rot.T,
                               atol=1e-12)
    # The Delaunay graph itself moves with the points, so the default path agrees as well.
    np.testing.assert_array_equal(delaunay_edges(pts @ rot.T * factor), edges)
    np.testing.assert_allclose(laplacian_coordinates(pts @ rot.T * factor),
                               delta @ rot.T * factor, atol=1e-10 * factor)


@PROPS
@given(st.integers(0, 2**32 - 1))
def test_38_point_case_invariances(seed):
    pts = robot_and_humanoid(seed % 1000)
    edges = delaunay_edges(pts)
    delta = laplacian_coordinates(pts, edges)
    rot = Rotation.random(random_state=seed).as_matrix()
    np.testing.assert_allclose(laplacian_coordinates(pts @ rot.T + 2.0, edges), delta @ rot.T,
                               atol=1e-10)
    assert np.isfinite(laplacian_coordinates(pts @ rot.T)).all()


# --- bad input -----------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(5, 2), (3,), (2, 3, 3), (4, 4)])
def test_bad_point_shapes_raise(shape):
    with pytest.raises(ValueError, match=r"points must have shape \(N, 3\), got"):
        laplacian_coordinates(np.zeros(shape))
    with pytest.raises(ValueError, match=r"points must have shape \(N, 3\)"):
        delaunay_edges(np.zeros(shape))


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_points_raise(bad):
    pts = np.random.default_rng(9).normal(size=(6, 3))
    pts[2, 1] = bad
    with pytest.raises(ValueError, match="points must contain only finite"):
        laplacian_coordinates(pts)
    with pytest.raises(ValueError, match="points must contain only finite"):
        delaunay_edges(pts)


@pytest.mark.parametrize(
    ("edges", "message"),
    [
        (np.zeros((3, 3), dtype=int), r"edges must have shape \(E, 2\), got \(3, 3\)"),
        (np.array([0, 1]), r"edges must have shape \(E, 2\)"),
        (np.array([[0.0, 1.0]]), "integer point indices"),
        (np.array([[0, 4]]), r"edges must index points in \[0, 4\)"),
        (np.array([[-1, 2]]), r"edges must index points in \[0, 4\)"),
    ],
)
def test_bad_edges_raise(edges, message):
    with pytest.raises(ValueError, match=message):
        laplacian_coordinates(np.eye(4, 3), edges)
