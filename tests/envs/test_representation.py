"""Tests of the robot–humanoid representation (pure geometry, no MuJoCo).

Curves are synthetic: random walks for the block-layout checks, and hand-built lines and arcs
for the checks that the total linking measures how much an arm wraps around a body curve.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from wam.envs import representation
from wam.envs.representation import arm_heights, horizontal, upright
from wam.topology import laplacian_coordinates, linking, writhe_matrix

HUMAN_NAMES = ("h_arm", "h_c", "h_r", "h_l")
Builder = Callable[[dict[str, np.ndarray], dict[str, np.ndarray]], representation.Representation]


def random_walk(rng: np.random.Generator, n_points: int, start: np.ndarray) -> np.ndarray:
    """A polyline of ``n_points`` points with steps of about 10 cm from ``start``."""
    steps = rng.normal(0.0, 0.1, size=(n_points - 1, 3))
    return np.vstack([start, start + np.cumsum(steps, axis=0)])


def synthetic_curves(seed: int) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Robot curves (8 points) and humanoid curves (11 points) that tangle with each other."""
    rng = np.random.default_rng(seed)
    robot = {k: random_walk(rng, 8, rng.normal(0.0, 0.2, 3)) for k in ("r_r", "r_l")}
    human = {k: random_walk(rng, 11, rng.normal(0.0, 0.2, 3)) for k in HUMAN_NAMES}
    return robot, human


def far_away(n_points: int, x: float) -> np.ndarray:
    """A short straight curve at ``x`` metres along the world x axis, far from everything."""
    return np.column_stack([np.full(n_points, x), np.linspace(0.0, 0.1, n_points),
                            np.zeros(n_points)])


def vertical_line(n_points: int = 11, half_length: float = 0.5) -> np.ndarray:
    """A straight body curve along the world z axis through the origin, top first."""
    z = np.linspace(half_length, -half_length, n_points)
    return np.column_stack([np.zeros(n_points), np.zeros(n_points), z])


def wrapping_arm(radius: float = 0.15, turns: float = 0.9) -> np.ndarray:
    """An 8-point arm polyline going ``turns`` of the way around the z axis at z = 0."""
    angle = np.linspace(0.0, 2 * np.pi * turns, 8)
    return np.column_stack([radius * np.cos(angle), radius * np.sin(angle), np.zeros(8)])


def beside_arm(distance: float = 0.6, length: float = 0.3) -> np.ndarray:
    """An 8-point straight arm polyline passing the z axis at ``distance``, not around it."""
    y = np.linspace(-length / 2, length / 2, 8)
    return np.column_stack([np.full(8, distance), y, np.zeros(8)])


def isolated_scene(r_r: np.ndarray) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """``r_r`` next to a vertical ``h_r``; every other curve tens of metres away."""
    robot = {"r_r": r_r, "r_l": far_away(8, -40.0)}
    human = {"h_r": vertical_line(), "h_l": far_away(11, 40.0), "h_c": far_away(11, 60.0),
             "h_arm": far_away(11, 80.0)}
    return robot, human


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_upright_writhe_block_layout(seed: int) -> None:
    robot, human = synthetic_curves(seed)
    w = upright(robot, human).writhe
    assert w.shape == (20, 14)
    np.testing.assert_array_equal(w[:10, :7], writhe_matrix(human["h_r"], robot["r_r"]))
    np.testing.assert_array_equal(w[:10, 7:], writhe_matrix(human["h_l"], robot["r_l"]))
    np.testing.assert_array_equal(w[10:, :7], writhe_matrix(human["h_arm"], robot["r_r"]))
    np.testing.assert_array_equal(w[10:, 7:], writhe_matrix(human["h_arm"], robot["r_l"]))
    assert np.abs(w).max() > 1e-3, "synthetic curves should tangle"


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_upright_linking_is_sum_of_absolute_block_sums(seed: int) -> None:
    robot, human = synthetic_curves(seed)
    rep = upright(robot, human)
    w = rep.writhe
    blocks = [w[:10, :7], w[:10, 7:], w[10:, :7], w[10:, 7:]]
    assert rep.linking == pytest.approx(sum(abs(b.sum()) for b in blocks), abs=1e-12)
    expected_terms = {
        "r_r,h_r": linking(human["h_r"], robot["r_r"]),
        "r_l,h_l": linking(human["h_l"], robot["r_l"]),
        "r_r,h_arm": linking(human["h_arm"], robot["r_r"]),
        "r_l,h_arm": linking(human["h_arm"], robot["r_l"]),
    }
    assert rep.terms.keys() == expected_terms.keys()
    for name, value in expected_terms.items():
        assert rep.terms[name] == pytest.approx(value, abs=1e-12), name
    assert rep.linking == pytest.approx(sum(abs(v) for v in expected_terms.values()), abs=1e-12)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_horizontal_writhe_rows_are_curve_halves(seed: int) -> None:
    robot, human = synthetic_curves(seed)
    w = horizontal(robot, human).writhe
    assert w.shape == (15, 14)
    for k, name in enumerate(("h_r", "h_c", "h_l")):
        rows = slice(5 * k, 5 * (k + 1))
        upper, lower = human[name][0:6], human[name][5:11]
        np.testing.assert_array_equal(w[rows, :7], writhe_matrix(upper, robot["r_r"]))
        np.testing.assert_array_equal(w[rows, 7:], writhe_matrix(lower, robot["r_l"]))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_horizontal_linking_is_sum_of_six_absolute_linkings(seed: int) -> None:
    robot, human = synthetic_curves(seed)
    rep = horizontal(robot, human)
    pairs = [(human[n][0:6], robot["r_r"]) for n in ("h_r", "h_c", "h_l")]
    pairs += [(human[n][5:11], robot["r_l"]) for n in ("h_r", "h_c", "h_l")]
    expected = sum(abs(linking(h, r)) for h, r in pairs)
    assert len(rep.terms) == 6
    assert rep.linking == pytest.approx(expected, abs=1e-12)
    assert rep.linking == pytest.approx(sum(abs(v) for v in rep.terms.values()), abs=1e-12)
    w = rep.writhe
    block_sums = [w[5 * k:5 * (k + 1), c].sum() for k in range(3) for c in (slice(0, 7),
                                                                              slice(7, 14))]
    assert rep.linking == pytest.approx(sum(abs(s) for s in block_sums), abs=1e-12)


def test_landmark_points_order() -> None:
    robot, human = synthetic_curves(4)
    up = upright(robot, human).points
    assert up.shape == (38, 3)
    np.testing.assert_array_equal(
        up, np.concatenate([robot["r_r"], robot["r_l"], human["h_c"], human["h_arm"]]))
    hz = horizontal(robot, human).points
    assert hz.shape == (49, 3)
    np.testing.assert_array_equal(
        hz, np.concatenate([robot["r_r"], robot["r_l"], human["h_c"], human["h_l"],
                            human["h_r"]]))


@pytest.mark.parametrize("builder", [upright, horizontal])
def test_laplacian_of_landmark_points(builder: Builder) -> None:
    robot, human = synthetic_curves(5)
    rep = builder(robot, human)
    lap = rep.laplacian()
    assert lap.shape == rep.points.shape
    np.testing.assert_allclose(lap, laplacian_coordinates(rep.points), atol=1e-12)


def test_builders_registry() -> None:
    assert representation.BUILDERS == {"upright": upright, "horizontal": horizontal}


def test_arm_heights_mean_above_reference_clipped_at_zero() -> None:
    r_r = np.column_stack([np.zeros(8), np.zeros(8), np.linspace(1.0, 1.6, 8)])  # mean 1.3
    r_l = np.column_stack([np.zeros(8), np.zeros(8), np.linspace(0.6, 1.2, 8)])  # mean 0.9
    z_r, z_l = arm_heights({"r_r": r_r, "r_l": r_l}, reference_z=1.15)
    assert z_r == pytest.approx(0.15, abs=1e-12)
    assert z_l == 0.0
    z_r, z_l = arm_heights({"r_r": r_r, "r_l": r_l}, reference_z=0.5)
    assert (z_r, z_l) == (pytest.approx(0.8, abs=1e-12), pytest.approx(0.4, abs=1e-12))
    assert arm_heights({"r_r": r_r, "r_l": r_l}, reference_z=2.0) == (0.0, 0.0)


def test_wrapping_arm_links_more_than_an_arm_beside_the_body() -> None:
    wrap = upright(*isolated_scene(wrapping_arm()))
    beside = upright(*isolated_scene(beside_arm()))
    assert abs(wrap.terms["r_r,h_r"]) > 0.7
    assert abs(beside.terms["r_r,h_r"]) < 0.15
    assert wrap.linking > 0.7 > 0.15 > beside.linking
    for rep in (wrap, beside):
        others = [abs(v) for k, v in rep.terms.items() if k != "r_r,h_r"]
        assert max(others) < 1e-3


def test_wrapping_more_links_more() -> None:
    values = [upright(*isolated_scene(wrapping_arm(turns=t))).linking
              for t in (0.25, 0.5, 0.75, 0.95)]
    assert all(a < b for a, b in zip(values, values[1:], strict=False))


def test_wrapping_direction_flips_the_term_but_not_the_linking() -> None:
    arm = wrapping_arm()
    forward = upright(*isolated_scene(arm))
    backward = upright(*isolated_scene(arm[::-1].copy()))
    assert backward.terms["r_r,h_r"] == pytest.approx(-forward.terms["r_r,h_r"], abs=1e-12)
    assert backward.linking == pytest.approx(forward.linking, abs=1e-12)
