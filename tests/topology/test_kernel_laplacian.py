"""The tie-free Laplacian coordinates (complete graph, Gaussian weights): the definition, the
invariances, continuity under a last-bit change where the Delaunay graph flips, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from wam.topology import delaunay_edges, kernel_laplacian_coordinates, laplacian_coordinates

PROPS = settings(max_examples=25, deadline=None)
POINTS = arrays(np.float64, st.tuples(st.integers(2, 40), st.just(3)),
                elements=st.floats(-2.0, 2.0, allow_nan=False, width=64))


def reference(points: np.ndarray, h: float) -> np.ndarray:
    """Point-by-point loop: δ_i = Σ_j w_ij (p_i − p_j) / Σ_j w_ij, w_ij = exp(−d²/(2h²)),
    each row's weights scaled by exp(d_min²/(2h²)) (it cancels; without it a row of far points
    underflows to 0/0)."""
    out = np.zeros_like(points)
    for i, p in enumerate(points):
        d2 = [float(np.sum((p - q) ** 2)) for q in points]
        low = min(d for j, d in enumerate(d2) if j != i)
        w = np.array([np.exp(-(d - low) / (2 * h * h)) if j != i else 0.0
                      for j, d in enumerate(d2)])
        out[i] = (w[:, None] * (p - points)).sum(0) / w.sum()
    return out


def test_hand_computed_pair_and_triangle():
    pair = np.array([[0.0, 0, 0], [1.0, 0, 0]])
    np.testing.assert_allclose(kernel_laplacian_coordinates(pair, 0.3), [[-1, 0, 0], [1, 0, 0]])
    # equilateral triangle: each point's offset points away from the centroid of the other two
    tri = np.array([[0.0, 0, 0], [1.0, 0, 0], [0.5, np.sqrt(3) / 2, 0]])
    delta = kernel_laplacian_coordinates(tri, 0.5)
    np.testing.assert_allclose(delta[0], tri[0] - (tri[1] + tri[2]) / 2, atol=1e-12)


@PROPS
@given(POINTS, st.floats(0.05, 3.0))
def test_matches_the_definition(points, h):
    np.testing.assert_allclose(kernel_laplacian_coordinates(points, h), reference(points, h),
                               atol=1e-9)


@PROPS
@given(POINTS, st.floats(0.1, 2.0))
def test_translation_invariant_and_rotation_equivariant(points, h):
    delta = kernel_laplacian_coordinates(points, h)
    shifted = kernel_laplacian_coordinates(points + np.array([0.7, -1.3, 2.1]), h)
    np.testing.assert_allclose(shifted, delta, atol=1e-9)
    rot = Rotation.from_euler("xyz", [0.3, -1.1, 2.0]).as_matrix()
    np.testing.assert_allclose(kernel_laplacian_coordinates(points @ rot.T, h), delta @ rot.T,
                               atol=1e-9)


def test_far_points_do_not_underflow():
    # every other point is ~1000 bandwidths away: a plain exp would give 0/0
    pts = np.array([[0.0, 0, 0], [100.0, 0, 0], [0.0, 150, 0]])
    delta = kernel_laplacian_coordinates(pts, 0.1)
    assert np.isfinite(delta).all()
    np.testing.assert_allclose(delta[0], [-100.0, 0, 0])


def test_a_last_bit_change_is_a_last_bit_change_where_delaunay_flips():
    # evenly spaced coplanar grid plus two off-plane points: Delaunay ties everywhere
    grid = np.array([[x, y, 0.0] for x in range(4) for y in range(4)], float) * 0.1
    pts = np.vstack([grid, [[0.15, 0.15, 0.2], [0.15, 0.15, -0.2]]])
    rng = np.random.default_rng(0)
    flipped = 0
    for _ in range(50):
        bumped = pts + rng.choice([-1, 0, 1], pts.shape) * np.spacing(pts)
        if not np.array_equal(delaunay_edges(bumped), delaunay_edges(pts)):
            flipped += 1
        step = np.abs(kernel_laplacian_coordinates(bumped, 0.3)
                      - kernel_laplacian_coordinates(pts, 0.3)).max()
        assert step < 1e-14
    assert flipped > 0, "the fixture must sit on Delaunay ties (else the test shows nothing)"
    assert np.abs(laplacian_coordinates(pts)).max() > 0


@pytest.mark.parametrize("h", [0.0, -1.0, np.inf, np.nan])
def test_bad_bandwidth_is_refused(h):
    with pytest.raises(ValueError, match="bandwidth"):
        kernel_laplacian_coordinates(np.zeros((3, 3)) + np.arange(3)[:, None], h)


def test_single_point_and_bad_shape():
    assert kernel_laplacian_coordinates(np.ones((1, 3)), 0.3).tolist() == [[0.0, 0.0, 0.0]]
    with pytest.raises(ValueError, match="shape"):
        kernel_laplacian_coordinates(np.ones((4, 2)), 0.3)
