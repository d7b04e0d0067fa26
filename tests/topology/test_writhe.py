"""Gauss linking integral, Writhe matrix and linking number: closed form against quadrature,
link invariants, symmetries, degenerate pairs, bad input and the numpy/numba backends."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from wam.topology import gli, linking, writhe_matrix
from wam.topology import writhe as writhe_mod

try:
    import numba  # noqa: F401

    HAS_NUMBA = True
except ImportError:
    HAS_NUMBA = False
PROPS = settings(max_examples=60, deadline=None)

coords = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)
segment_pairs = arrays(np.float64, (4, 3), elements=coords)


def quadrature_gli(a0, a1, b0, b1, nodes: int = 96) -> float:
    """Gauss–Legendre quadrature of 1/(4π) ∫∫ (dγ1 × dγ2)·(γ1 − γ2)/|γ1 − γ2|³ ds dt."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    x, w = (x + 1.0) / 2.0, w / 2.0
    da, db = a1 - a0, b1 - b0
    diff = (a0 + x[:, None] * da)[:, None, :] - (b0 + x[:, None] * db)[None, :, :]
    integrand = (diff @ np.cross(da, db)) / np.linalg.norm(diff, axis=-1) ** 3
    return float(w @ integrand @ w / (4.0 * np.pi))


def triple(pair: np.ndarray) -> float:
    a0, a1, b0, b1 = pair
    return float(np.cross(a1 - a0, b1 - b0) @ (a0 - b0))


def segment_distance(a0, a1, b0, b1) -> float:
    """Exact distance between two segments (minimum over the clamped closest-point candidates)."""

    def point_segment(x, p0, p1):
        d = p1 - p0
        t = 0.0 if not d.any() else np.clip((x - p0) @ d / (d @ d), 0.0, 1.0)
        return float(np.linalg.norm(x - (p0 + t * d)))

    best = min(point_segment(a0, b0, b1), point_segment(a1, b0, b1),
               point_segment(b0, a0, a1), point_segment(b1, a0, a1))
    da, db, r = a1 - a0, b1 - b0, a0 - b0
    a, b, c, d, e = da @ da, da @ db, db @ db, da @ r, db @ r
    den = a * c - b * b
    if den > 1e-12 * a * c:  # interior-interior closest points of non-parallel lines
        s, t = (b * e - c * d) / den, (a * e - b * d) / den
        if 0.0 <= s <= 1.0 and 0.0 <= t <= 1.0:
            best = min(best, float(np.linalg.norm(r + s * da - t * db)))
    return best


def generic(pair: np.ndarray) -> bool:
    """Well-conditioned pair: clearly non-coplanar (far from the exact-zero tolerance) and not
    nearly touching (the GLI jumps where segments touch, so rounding matters near there)."""
    a0, a1, b0, b1 = pair
    la, lb = np.linalg.norm(a1 - a0), np.linalg.norm(b1 - b0)
    scale = sum(np.linalg.norm(c) for c in (a0 - b0, a1 - b0, a1 - b1, a0 - b1))
    return (
        la > 1e-3
        and lb > 1e-3
        and abs(triple(pair)) > 1e-4 * la * lb * scale
        and segment_distance(a0, a1, b0, b1) > 1e-2 * max(la, lb)
    )


def ring(center, u, v, n: int = 64, phase: float = np.pi / 64) -> np.ndarray:
    """Closed regular n-gon ``center + cos t u + sin t v`` (last point == first point)."""
    t = phase + 2.0 * np.pi * np.arange(n + 1) / n
    t[-1] = t[0]
    return np.asarray(center) + np.cos(t)[:, None] * np.asarray(u) + np.sin(t)[:, None] * v


def hopf() -> tuple[np.ndarray, np.ndarray]:
    """Ring A counter-clockwise in the xy-plane (seen from +z); ring B in the xz-plane through
    A's centre, going in +z direction where it passes A's disk."""
    a = ring([0, 0, 0], [1, 0, 0], [0, 1, 0])
    b = ring([1, 0, 0], [1, 0, 0], [0, 0, -1])
    return a, b


def torus_component(k: int, n: int = 240, big: float = 2.0, small: float = 1.0) -> np.ndarray:
    """Component k of the (2,4) torus link: θ = t once around the z axis, φ = 2t + kπ."""
    t = 2.0 * np.pi * np.arange(n + 1) / n
    t[-1] = 0.0
    phi = 2.0 * t + k * np.pi
    rad = big + small * np.cos(phi)
    return np.c_[rad * np.cos(t), rad * np.sin(t), small * np.sin(phi)]


@pytest.fixture(params=["numpy", "numba"])
def backend(request, monkeypatch):
    """Run a test with each writhe_matrix backend (numba skipped when not installed)."""
    if request.param == "numba" and not HAS_NUMBA:
        pytest.skip("numba not installed")
    monkeypatch.setattr(writhe_mod, "_active", writhe_mod._resolve_backend(request.param))
    return request.param


# --- closed form ---------------------------------------------------------------------------


def test_closed_form_matches_quadrature():
    rng = np.random.default_rng(0)
    checked = 0
    for _ in range(60):
        a0, a1 = rng.normal(size=(2, 3))
        direction = rng.normal(size=3)
        offset = direction / np.linalg.norm(direction) * rng.uniform(3.5, 6.0)
        b0, b1 = rng.normal(size=(2, 3)) * 0.8 + offset
        ref = quadrature_gli(a0, a1, b0, b1)
        assert abs(float(gli(a0, a1, b0, b1)) - ref) <= 1e-7
        checked += abs(ref) > 1e-4
    assert checked > 30  # the comparison was not trivially between zeros


unit_box = arrays(np.float64, (4, 3), elements=st.floats(-1.0, 1.0))
directions = arrays(np.float64, 3, elements=st.floats(-1.0, 1.0)).filter(
    lambda v: np.linalg.norm(v) > 0.1
)


@PROPS
@given(unit_box, directions, st.floats(0.1, 10.0))
def test_closed_form_matches_quadrature_property(box, direction, size):
    # b's box is moved 5 units away: the segments are at least ~1.5 apart, the integrand smooth.
    pair = box.copy()
    pair[2:] += 5.0 * direction / np.linalg.norm(direction)
    pair *= size
    assume(generic(pair))
    assert abs(float(gli(*pair)) - quadrature_gli(*pair, nodes=160)) <= 1e-7


def test_sign_is_sign_of_triple_product():
    # a along +x, b along +y one unit above: ((a1-a0) x (b1-b0))·(a0-b0) = (0,0,4)·(-1,1,-1) < 0
    a0, a1 = np.array([-1.0, 0, 0]), np.array([1.0, 0, 0])
    b0, b1 = np.array([0.0, -1, 1]), np.array([0.0, 1, 1])
    value = float(gli(a0, a1, b0, b1))
    assert value < 0
    assert value == pytest.approx(quadrature_gli(a0, a1, b0, b1), abs=1e-10)
    assert float(gli(a0, a1, b1, b0)) == pytest.approx(-value, abs=1e-15)


@PROPS
@given(segment_pairs)
def test_sign_follows_triple_product(pair):
    assume(generic(pair))
    assert np.sign(float(gli(*pair))) == np.sign(triple(pair))


def test_gli_broadcasts_and_returns_float64():
    rng = np.random.default_rng(1)
    a0, a1 = rng.normal(size=(2, 5, 1, 3))
    b0, b1 = rng.normal(size=(2, 1, 4, 3)) + [0, 0, 3]
    out = gli(a0, a1, b0, b1)
    assert out.shape == (5, 4) and out.dtype == np.float64
    assert out[2, 3] == pytest.approx(float(gli(a0[2, 0], a1[2, 0], b0[0, 3], b1[0, 3])), abs=1e-15)
    assert gli(a0[0, 0], a1[0, 0], b0[0, 0], b1[0, 0]).shape == ()
    assert gli(np.zeros((0, 3)), np.ones(3), b0[0, 0], b1[0, 0]).shape == (0,)


# --- links ---------------------------------------------------------------------------------


def test_hopf_link_is_plus_one(backend):
    a, b = hopf()
    assert abs(linking(a, b) - 1.0) < 1e-9
    assert abs(linking(b, a) - 1.0) < 1e-9


def test_hopf_reversal_flips_sign(backend):
    a, b = hopf()
    assert abs(linking(a[::-1], b) + 1.0) < 1e-9
    assert abs(linking(a, b[::-1]) + 1.0) < 1e-9
    assert abs(linking(a[::-1], b[::-1]) - 1.0) < 1e-9


def test_hopf_mirror_image_is_minus_one(backend):
    a, b = hopf()
    mirror = np.diag([1.0, 1.0, -1.0])
    assert abs(linking(a @ mirror, b @ mirror) + 1.0) < 1e-9


def test_unlinked_rings_give_zero(backend):
    a, _ = hopf()
    far = ring([3.0, 0, 0], [1, 0, 0], [0, 0, 1])
    assert abs(linking(a, far)) < 1e-9
    # Interlocking-looking but unlinked: B passes outside A's disk twice.
    beside = ring([2.5, 0, 0], [1.2, 0, 0], [0, 0, 1])
    assert abs(linking(a, beside)) < 1e-9
    assert np.abs(writhe_matrix(a, far)).max() > 1e-6  # the individual terms are not all zero


def test_torus_link_2_4(backend):
    # Both components with increasing t (θ = t, φ = 2t + kπ) link with -2; reversing one gives
    # +2 and the mirror image (z -> -z) gives +2.
    a, b = torus_component(0), torus_component(1)
    assert abs(linking(a, b) + 2.0) < 1e-9
    assert abs(linking(a, b[::-1]) - 2.0) < 1e-9
    mirror = np.diag([1.0, 1.0, -1.0])
    assert abs(linking(a @ mirror, b @ mirror) - 2.0) < 1e-9


def test_linking_returns_float():
    a, b = hopf()
    assert type(linking(a, b)) is float


# --- invariants (hypothesis) ---------------------------------------------------------------


@PROPS
@given(segment_pairs, st.integers(0, 2**32 - 1))
def test_rotation_invariance(pair, seed):
    assume(generic(pair))
    rot = Rotation.random(random_state=seed).as_matrix()
    assert float(gli(*(pair @ rot.T))) == pytest.approx(float(gli(*pair)), abs=1e-10)


@PROPS
@given(segment_pairs, arrays(np.float64, 3, elements=st.floats(-100, 100)))
def test_translation_invariance(pair, shift):
    assume(generic(pair))
    assert float(gli(*(pair + shift))) == pytest.approx(float(gli(*pair)), abs=1e-9)


@PROPS
@given(segment_pairs, st.floats(1e-3, 1e3))
def test_scale_invariance(pair, factor):
    assume(generic(pair))
    assert float(gli(*(pair * factor))) == pytest.approx(float(gli(*pair)), abs=1e-10)


@PROPS
@given(segment_pairs, st.integers(0, 2))
def test_mirror_flips_sign(pair, axis):
    assume(generic(pair))
    mirror = np.eye(3)
    mirror[axis, axis] = -1.0
    assert float(gli(*(pair @ mirror))) == pytest.approx(-float(gli(*pair)), abs=1e-12)


@PROPS
@given(segment_pairs)
def test_swap_symmetry_and_reversal(pair):
    a0, a1, b0, b1 = pair
    value = float(gli(a0, a1, b0, b1))
    swapped = float(gli(b0, b1, a0, a1))
    assert (value == 0.0) == (swapped == 0.0)  # the coplanarity test is swap symmetric
    if generic(pair):
        assert swapped == pytest.approx(value, abs=1e-12)
        assert float(gli(a1, a0, b0, b1)) == pytest.approx(-value, abs=1e-12)
        assert float(gli(a0, a1, b1, b0)) == pytest.approx(-value, abs=1e-12)
        assert float(gli(a1, a0, b1, b0)) == pytest.approx(value, abs=1e-12)


def test_segment_distance_helper():
    x, y, z = np.eye(3)
    assert segment_distance(-x, x, z - y, z + y) == pytest.approx(1.0)  # skew, interior
    assert segment_distance(0 * x, x, 2 * x, 3 * x) == pytest.approx(1.0)  # collinear gap
    assert segment_distance(0 * x, x, x + y, x + 2 * y) == pytest.approx(1.0)  # endpoint


@PROPS
@given(segment_pairs)
def test_magnitude_below_one_half(pair):
    value = float(gli(*pair))
    assert np.isfinite(value) and abs(value) < 0.5


def test_nearly_crossing_segments_approach_one_half():
    eps = 1e-6
    value = float(gli([-1.0, 0, 0], [1.0, 0, 0], [0, -1.0, -eps], [0, 1.0, -eps]))
    assert 0.4999 < abs(value) < 0.5


@PROPS
@given(
    arrays(np.float64, (5, 3), elements=coords),
    arrays(np.float64, (4, 3), elements=coords),
    st.integers(0, 2**32 - 1),
)
def test_writhe_matrix_rigid_motion_and_transpose(p, q, seed):
    w = writhe_matrix(p, q)
    rot = Rotation.random(random_state=seed).as_matrix()
    moved = writhe_matrix(p @ rot.T + 3.0, q @ rot.T + 3.0)
    for i in range(4):
        for j in range(3):
            if generic(np.stack((p[i], p[i + 1], q[j], q[j + 1]))):
                assert moved[i, j] == pytest.approx(w[i, j], abs=1e-9)
    np.testing.assert_allclose(writhe_matrix(q, p), w.T, atol=1e-12)


# --- degenerate pairs ----------------------------------------------------------------------

DEGENERATE = {
    "parallel": ([0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 1, 0]),
    "antiparallel": ([0, 0, 0], [1, 0, 0], [3, 1, 1], [-2, 1, 1]),
    "parallel_oblique": ([0.1, 0.2, 0.3], [0.4, 1.1, 0.9], [1.3, -0.7, 2.2], [2.2, 2.0, 4.0]),
    "collinear_disjoint": ([0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]),
    "collinear_overlapping": ([0, 0, 0], [2, 0, 0], [1, 0, 0], [3, 0, 0]),
    "identical": ([0.3, 0.1, 0.7], [1.1, 2.3, -0.4], [0.3, 0.1, 0.7], [1.1, 2.3, -0.4]),
    "touching_T": ([0, 0, 0], [2, 0, 0], [1, 0, 0], [1, 1, 1]),
    "touching_interior": ([0, 0, 0], [2, 2, 2], [1, 1, 1], [0.3, 7.0, -2.0]),
    "shared_a0_b0": ([0.2, 0.3, 0.4], [1.7, 0.1, 2.2], [0.2, 0.3, 0.4], [-1.1, 0.9, 0.5]),
    "shared_a1_b1": ([0.2, 0.3, 0.4], [1.7, 0.1, 2.2], [-1.1, 0.9, 0.5], [1.7, 0.1, 2.2]),
    "shared_a1_b0": ([0.2, 0.3, 0.4], [1.7, 0.1, 2.2], [1.7, 0.1, 2.2], [-1.1, 0.9, 0.5]),
    "shared_a0_b1": ([0.2, 0.3, 0.4], [1.7, 0.1, 2.2], [-1.1, 0.9, 0.5], [0.2, 0.3, 0.4]),
    "crossing_coplanar": ([-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0]),
    "coplanar_skew": ([0, 0, 0], [1, 0, 0], [2, 1, 0], [3, 5, 0]),
    "zero_length_a": ([1, 2, 3], [1, 2, 3], [0, 0, 0], [0, 1, 5]),
    "zero_length_b": ([0, 0, 0], [0, 1, 5], [1, 2, 3], [1, 2, 3]),
    "zero_length_both": ([1, 2, 3], [1, 2, 3], [4, 5, 6], [4, 5, 6]),
    "all_same_point": ([1, 1, 1], [1, 1, 1], [1, 1, 1], [1, 1, 1]),
    "nearly_coplanar": ([0, 0, 0], [1, 0, 0], [2, 1, 1e-13], [3, 5, 0]),
}


@pytest.mark.parametrize("name", sorted(DEGENERATE))
def test_degenerate_pairs_are_exactly_zero(name, backend):
    a0, a1, b0, b1 = (np.asarray(v, dtype=float) for v in DEGENERATE[name])
    for args in ((a0, a1, b0, b1), (b0, b1, a0, a1), (a1, a0, b0, b1)):
        value = gli(*args)
        assert value == 0.0 and not np.signbit(value)
    w = writhe_matrix(np.stack((a0, a1)), np.stack((b0, b1)))
    assert w.shape == (1, 1) and w[0, 0] == 0.0


@PROPS
@given(segment_pairs, st.floats(-5, 5), st.floats(0.01, 3))
def test_random_parallel_and_collinear_pairs_are_zero(pair, offset, factor):
    a0, a1, b0, _ = pair
    assume(np.linalg.norm(a1 - a0) > 1e-3)
    parallel_b1 = b0 + factor * (a1 - a0)
    collinear_b0 = a0 + offset * (a1 - a0)
    collinear_b1 = collinear_b0 + factor * (a1 - a0)
    assert gli(a0, a1, b0, parallel_b1) == 0.0
    assert gli(a0, a1, collinear_b0, collinear_b1) == 0.0
    assert gli(a0, a1, a1, b0) == 0.0  # shared endpoint


def test_adjacent_segments_of_one_polyline_are_zero(backend):
    rng = np.random.default_rng(2)
    p = rng.normal(size=(8, 3))
    w = writhe_matrix(p, p)
    assert np.all(np.diag(w) == 0.0)
    assert np.all(np.diag(w, 1) == 0.0) and np.all(np.diag(w, -1) == 0.0)
    np.testing.assert_allclose(w, w.T, atol=1e-12)


@pytest.mark.parametrize("factor", [1e-150, 1e150])
def test_extreme_magnitudes_stay_finite(factor, backend):
    rng = np.random.default_rng(3)
    p, q = rng.normal(size=(6, 3)), rng.normal(size=(5, 3)) + [0, 0, 1]
    ref = writhe_matrix(p, q)
    out = writhe_matrix(p * factor, q * factor)
    assert np.isfinite(out).all()
    np.testing.assert_allclose(out, ref, atol=1e-12)
    np.testing.assert_allclose(gli(p[:-1, None] * factor, p[1:, None] * factor,
                                   q[None, :-1] * factor, q[None, 1:] * factor), ref, atol=1e-12)


@pytest.mark.parametrize("factor", [1e-12, 1e-60, 1e-90])
def test_tiny_features_next_to_a_far_point(factor, backend):
    # One far point sets the scale; the tiny polylines keep their own, exact GLI values.
    rng = np.random.default_rng(10)
    p, q = rng.normal(size=(6, 3)), rng.normal(size=(5, 3)) + [0, 0, 1]
    far = np.concatenate((p * factor, [[1.0, 1.0, 1.0]]))
    out = writhe_matrix(far, q * factor)
    assert np.isfinite(out).all()
    np.testing.assert_allclose(out[:-1], writhe_matrix(p, q), atol=1e-12)


def test_all_points_identical_gives_zero_matrix(backend):
    w = writhe_matrix(np.ones((4, 3)), np.ones((3, 3)))
    assert w.shape == (3, 2) and np.all(w == 0.0)


# --- writhe matrix -------------------------------------------------------------------------


def test_writhe_matrix_equals_double_loop_of_gli(backend):
    rng = np.random.default_rng(4)
    p, q = rng.normal(size=(21, 3)), rng.normal(size=(15, 3)) + [0.5, 0, 0]
    w = writhe_matrix(p, q)
    assert w.shape == (20, 14) and w.dtype == np.float64
    loop = np.array([[float(gli(p[i], p[i + 1], q[j], q[j + 1])) for j in range(14)]
                     for i in range(20)])
    np.testing.assert_allclose(w, loop, atol=1e-12, rtol=0)
    assert np.abs(loop).max() > 1e-3
    assert linking(p, q) == pytest.approx(loop.sum(), abs=1e-12)


def test_writhe_matrix_accepts_lists_and_views(backend):
    p = [[0, 0, 0], [1, 0, 0], [1, 1, 0]]
    q = np.asarray([[0.5, 0.5, -1], [0.5, 0.5, 1], [9, 9, 9]], dtype=np.float32)[:, ::1]
    w = writhe_matrix(p, q)
    assert w.shape == (2, 2) and w.dtype == np.float64
    assert w[0, 0] == pytest.approx(quadrature_gli(*np.array(p[:2], float), *np.array(q[:2], float),
                                                   nodes=400), abs=1e-4)


# --- bad input -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("p", "q", "message"),
    [
        (
            np.zeros((5, 2)),
            np.zeros((3, 3)),
            r"p must have shape \(n\+1, 3\) with n >= 1, got \(5, 2\)",
        ),
        (np.zeros((1, 3)), np.zeros((3, 3)), r"p must have shape \(n\+1, 3\).*got \(1, 3\)"),
        (np.zeros(3), np.zeros((3, 3)), r"p must have shape \(n\+1, 3\).*got \(3,\)"),
        (np.zeros((3, 3)), np.zeros((2, 3, 3)), r"q must have shape \(m\+1, 3\) with m >= 1"),
        (np.zeros((3, 3)), np.zeros((0, 3)), r"q must have shape \(m\+1, 3\).*got \(0, 3\)"),
    ],
)
def test_bad_shapes_raise(p, q, message):
    with pytest.raises(ValueError, match=message):
        writhe_matrix(p, q)
    with pytest.raises(ValueError, match=message):
        linking(p, q)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_input_raises(bad):
    p, q = np.zeros((3, 3)), np.ones((4, 3))
    p[1, 2] = bad
    with pytest.raises(ValueError, match="p must contain only finite"):
        writhe_matrix(p, q)
    with pytest.raises(ValueError, match="q must contain only finite"):
        writhe_matrix(q, p)
    with pytest.raises(ValueError, match="b1 must contain only finite"):
        gli(q[0], q[1], q[2], p[1])


def test_gli_bad_shapes_raise():
    with pytest.raises(ValueError, match=r"a1 must have shape \(\.\.\., 3\), got \(2,\)"):
        gli(np.zeros(3), np.zeros(2), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match="must broadcast"):
        gli(np.zeros((2, 3)), np.zeros((3, 3)), np.zeros(3), np.zeros(3))


# --- backends ------------------------------------------------------------------------------


@pytest.mark.skipif(not HAS_NUMBA, reason="numba not installed")
def test_numba_and_numpy_backends_agree():
    _, numba_kernel = writhe_mod._resolve_backend("numba")
    _, numpy_kernel = writhe_mod._resolve_backend("numpy")
    rng = np.random.default_rng(5)
    cases = [(rng.normal(size=(21, 3)), rng.normal(size=(15, 3))) for _ in range(20)]
    cases += [hopf(), (torus_component(0, 60), torus_component(1, 60))]
    cases += [(np.array(DEGENERATE[k][:2], float), np.array(DEGENERATE[k][2:], float))
              for k in DEGENERATE]
    for p, q in cases:
        prepared = writhe_mod._prepare(p, q)
        if prepared is None:
            continue
        np.testing.assert_allclose(numba_kernel(*prepared), numpy_kernel(*prepared),
                                   atol=1e-12, rtol=0)


def test_backend_resolution(monkeypatch):
    assert writhe_mod._resolve_backend("numpy")[0] == "numpy"
    assert writhe_mod._resolve_backend(" NumPy ")[0] == "numpy"
    with pytest.raises(ValueError, match="WAM_TOPOLOGY_BACKEND"):
        writhe_mod._resolve_backend("cuda")
    expected = "numba" if HAS_NUMBA else "numpy"
    assert writhe_mod._resolve_backend(None)[0] == expected
    assert writhe_mod._resolve_backend("auto")[0] == expected

    def missing():
        raise ImportError("no numba")

    monkeypatch.setattr(writhe_mod, "_numba_kernel", missing)
    assert writhe_mod._resolve_backend("auto")[0] == "numpy"
    with pytest.raises(RuntimeError, match="numba"):
        writhe_mod._resolve_backend("numba")


def test_backend_env_var_is_read_on_first_use(monkeypatch):
    monkeypatch.setattr(writhe_mod, "_active", None)
    monkeypatch.setenv(writhe_mod.BACKEND_ENV, "numpy")
    a, b = hopf()
    assert abs(linking(a, b) - 1.0) < 1e-9
    assert writhe_mod._active[0] == "numpy"
