"""The paper's robot–humanoid representation: Writhe matrices, total linking, Laplacian points.

Curves come in as world-frame polylines: the robot's ``r_r``/``r_l`` (8 points, 7 segments) and
the humanoid's ``h_arm``, ``h_c``, ``h_r``, ``h_l`` (11 points, 10 segments; the upper and lower
halves are the first and last 5 segments). Everything here is pure geometry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wam.topology import (
    delaunay_edges,
    kernel_laplacian_coordinates,
    laplacian_coordinates,
    writhe_matrix,
)

HALF = 5  # segments in the upper (first) and lower (last) half of a humanoid curve


def _upper(curve: np.ndarray) -> np.ndarray:
    return curve[: HALF + 1]


def _lower(curve: np.ndarray) -> np.ndarray:
    return curve[HALF:]


@dataclass(frozen=True)
class Representation:
    """One evaluation of the representation.

    Attributes:
        writhe: combined Writhe matrix, ``(20, 14)`` upright / ``(15, 14)`` horizontal.
        terms: the signed linking of each curve pair that enters the total linking.
        linking: total linking Γ (sum of the absolute terms).
        points: the landmark points of the Laplacian graph, ``(38, 3)`` / ``(49, 3)``.
    """

    writhe: np.ndarray
    terms: dict[str, float]
    linking: float
    points: np.ndarray

    def laplacian(self, edges: np.ndarray | None = None, graph: str = "step") -> np.ndarray:
        """Laplacian coordinates of the landmark points: on the ``kernel`` graph (``graph``,
        see ``GRAPHS``; ``edges`` unused), else on ``edges`` (default: their own Delaunay
        graph)."""
        if graph == "kernel":
            return kernel_laplacian_coordinates(self.points, KERNEL_BANDWIDTH)
        return laplacian_coordinates(self.points, edges)

    def graph(self) -> np.ndarray:
        """The Delaunay graph edges of the landmark points."""
        return delaunay_edges(self.points)


def upright(robot: dict[str, np.ndarray], human: dict[str, np.ndarray]) -> Representation:
    """``W_U = [[W(h_r, r_r), W(h_l, r_l)], [W(h_arm, r_r), W(h_arm, r_l)]]`` and
    ``Γ_U = |Γ(r_l,h_l)| + |Γ(r_l,h_arm)| + |Γ(r_r,h_r)| + |Γ(r_r,h_arm)|``; the graph has
    the 16 robot points and the 22 points of ``h_c`` and ``h_arm``."""
    r_r, r_l = robot["r_r"], robot["r_l"]
    blocks = {
        "r_r,h_r": writhe_matrix(human["h_r"], r_r),
        "r_l,h_l": writhe_matrix(human["h_l"], r_l),
        "r_r,h_arm": writhe_matrix(human["h_arm"], r_r),
        "r_l,h_arm": writhe_matrix(human["h_arm"], r_l),
    }
    writhe = np.block([
        [blocks["r_r,h_r"], blocks["r_l,h_l"]],
        [blocks["r_r,h_arm"], blocks["r_l,h_arm"]],
    ])
    return _assemble(writhe, blocks, [r_r, r_l, human["h_c"], human["h_arm"]])


def horizontal(robot: dict[str, np.ndarray], human: dict[str, np.ndarray]) -> Representation:
    """``W_H`` (15×14): the right arm against the upper halves of ``h_r``, ``h_c``, ``h_l``, the
    left arm against their lower halves; ``Γ_H`` the sum of the six absolute linkings; the graph
    has the 16 robot points and the 33 points of ``h_c``, ``h_l``, ``h_r``."""
    r_r, r_l = robot["r_r"], robot["r_l"]
    blocks = {}
    rows = []
    for name in ("h_r", "h_c", "h_l"):
        up = writhe_matrix(_upper(human[name]), r_r)
        low = writhe_matrix(_lower(human[name]), r_l)
        blocks[f"r_r,{name}_upper"], blocks[f"r_l,{name}_lower"] = up, low
        rows.append([up, low])
    writhe = np.block(rows)
    return _assemble(writhe, blocks, [r_r, r_l, human["h_c"], human["h_l"], human["h_r"]])


def _assemble(writhe: np.ndarray, blocks: dict[str, np.ndarray],
              point_sets: list[np.ndarray]) -> Representation:
    terms = {name: float(block.sum()) for name, block in blocks.items()}
    linking = float(sum(abs(v) for v in terms.values()))
    return Representation(writhe, terms, linking, np.concatenate(point_sets, axis=0))


BUILDERS = {"upright": upright, "horizontal": horizontal}
OBS_MODES = {"wl": ("writhe", "laplacian"), "w": ("writhe",), "pos": ("positions",)}
GRAPHS = ("kernel", "step", "episode")
"""The graph of the Laplacian coordinates: ``kernel`` = every pair of points, Gaussian weights of
bandwidth ``KERNEL_BANDWIDTH`` (smooth in the scene: no ties, the recipe's default);
``step`` = Delaunay graph of the current points at every step (the paper's); ``episode`` =
Delaunay graph of an episode's first observation, kept for its steps."""
KERNEL_BANDWIDTH = 0.30
"""Bandwidth ``h`` (m) of the ``kernel`` graph. Chosen to match the paper's Delaunay graph on
upright scenes (200 observations of random actions): with h = 0.30 m the coordinates have the
Delaunay ones' typical size (median |δ| 0.068 against 0.061 m) and correlate with them at
0.81 (0.48 at 0.15 m, 0.86 at 0.40 m); the Delaunay edges' median length is 0.53 m."""


def observation(rep: Representation, mode: str, edges: np.ndarray | None = None,
                graph: str = "step") -> dict[str, np.ndarray]:
    """The policy's observation (float32) of a representation in obs mode ``wl``/``w``/``pos``:
    the one place that decides what each mode sees (the env and ``wam.deploy`` use it).

    Args:
        rep: the representation of this step's curves.
        mode: a key of ``OBS_MODES``.
        edges: the Laplacian graph (``episode`` graphs); ``None``: the current Delaunay graph.
        graph: one of ``GRAPHS``; ``kernel`` ignores ``edges``.
    """
    parts = {"writhe": lambda: rep.writhe, "laplacian": lambda: rep.laplacian(edges, graph),
             "positions": lambda: rep.points}
    return {key: parts[key]().astype(np.float32) for key in OBS_MODES[mode]}


def arm_heights(robot: dict[str, np.ndarray], reference_z: float) -> tuple[float, float]:
    """``(z_r, z_l)``: mean height of each arm's curve points above ``reference_z``, 0 below."""
    z_r = max(0.0, float(robot["r_r"][:, 2].mean()) - reference_z)
    z_l = max(0.0, float(robot["r_l"][:, 2].mean()) - reference_z)
    return z_r, z_l
