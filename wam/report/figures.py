"""One function per report figure; each returns a matplotlib Figure and writes nothing.

Figures are built on ``matplotlib.figure.Figure`` directly (no pyplot, so no GUI backend
and no global figure state) and sized for an IEEE column (3.5 in wide; Fig. 7 spans both
columns like the paper's hold figure). Statistics come from ``wam.report.tables``, so the
plotted numbers are the ones written to results.json.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import matplotlib
import matplotlib.image as mpimg
import numpy as np
import pandas as pd
from matplotlib.artist import Artist
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter

from .paper import PaperReference
from .tables import (
    CONDITIONS,
    OBS_LABELS,
    SMOOTH_WINDOW,
    SUCCESS_THRESHOLD,
    noise_curves,
    online_curves,
    reward_curves,
)

if TYPE_CHECKING:
    from matplotlib.typing import RcKeyType

COLUMN_WIDTH_IN = 3.5
PAGE_WIDTH_IN = 7.16
OBS_COLORS = {"wl": "#0072BD", "w": "#D95319", "pos": "#77AC30"}
# Colours of the paper's Fig. 8 (mycolor4, 3, 2, 1 for sigma = 0, 0.1, 0.2, 0.3).
SIGMA_COLORS = {0.0: "#0072BD", 0.1: "#77AC30", 0.2: "#FFA700", 0.3: "#A2142F"}
STYLE: dict[RcKeyType, Any] = {
    "font.size": 7,
    "axes.titlesize": 7,
    "axes.labelsize": 7,
    "xtick.labelsize": 6.5,
    "ytick.labelsize": 6.5,
    "legend.fontsize": 6,
    "legend.frameon": False,
    "lines.linewidth": 1.0,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "image.interpolation": "nearest",
}
GAMMA = r"$\Gamma_{\mathrm{U}}$"
GAMMA_H = r"$\Gamma_{\mathrm{H}}$"


@contextmanager
def _style() -> Iterator[None]:
    with matplotlib.rc_context(STYLE):
        yield


def _obs_color(obs: str, i: int) -> str:
    return OBS_COLORS.get(obs, f"C{3 + i}")


def _sigma_color(sigma: float, i: int) -> str:
    return SIGMA_COLORS.get(round(float(sigma), 6), f"C{4 + i}")


def fig6a_reward(episodes: pd.DataFrame) -> Figure:
    """Fig. 6a: smoothed per-episode reward mean vs episode for W+L / W / P, ± 1 s.d. over seeds."""
    curves = reward_curves(episodes)
    if curves.empty:
        raise ValueError("fig6a_reward: no episode data")
    with _style():
        fig = Figure(figsize=(COLUMN_WIDTH_IN, 2.7), layout="constrained")
        ax = fig.add_subplot()
        for i, (obs, c) in enumerate(curves.groupby("obs", sort=False)):
            color = _obs_color(obs, i)
            n = int(c["n_seeds"].max())
            ax.fill_between(c["episode"], c["lower"], c["upper"], color=color, alpha=0.2, lw=0)
            ax.plot(
                c["episode"], c["mean"], color=color, label=f"{OBS_LABELS.get(obs, obs)} (n={n})"
            )
        handles, labels = ax.get_legend_handles_labels()
        handles.append(Patch(facecolor="0.6", alpha=0.4, lw=0))
        labels.append("band: ±1 s.d. over seeds")
        fig.legend(handles, labels, loc="outside lower center", ncols=2)
        ax.set_xlabel("Episode")
        ax.set_ylabel("Reward mean $r$ per step")
        ax.set_title(f"(a) Training reward ({SMOOTH_WINDOW}-point centred rolling mean)")
        ax.set_xlim(left=0)
    return fig


def fig6b_online_eval(online_eval: pd.DataFrame, paper: PaperReference) -> Figure:
    """Fig. 6b: online-evaluation Γ_U vs episode (log x), 95 % t-CI over seeds, paper overlaid."""
    curves = online_curves(online_eval)
    if curves.empty:
        raise ValueError("fig6b_online_eval: no online evaluation data")
    ref = paper["online_eval"]
    with _style():
        fig = Figure(figsize=(COLUMN_WIDTH_IN, 2.7), layout="constrained")
        ax = fig.add_subplot()
        ax.fill_between(
            ref["band_episodes"],
            ref["band_lower"],
            ref["band_upper"],
            color="0.5",
            alpha=0.15,
            lw=0,
            label="paper W+L 95 % CI",
        )
        ax.plot(ref["episodes"], ref["linking"], color="0.15", ls="--", lw=0.8, label="paper W+L")
        for i, (obs, c) in enumerate(curves.groupby("obs", sort=False)):
            color = _obs_color(obs, i)
            n = int(c["n"].max())
            ax.fill_between(c["episode"], c["lower"], c["upper"], color=color, alpha=0.18, lw=0)
            ax.plot(
                c["episode"], c["mean"], color=color, label=f"{OBS_LABELS.get(obs, obs)} (n={n})"
            )
        ax.axhline(
            SUCCESS_THRESHOLD, color="0.4", ls=":", lw=0.7,
            label=rf"$\Gamma_{{\mathrm{{ref}}}} = {SUCCESS_THRESHOLD:g}$",
        )
        handles, labels = ax.get_legend_handles_labels()
        # Ours first, then the paper, the threshold and the band explanation.
        order = [*range(2, len(labels) - 1), 1, 0, len(labels) - 1]
        handles = [handles[i] for i in order] + [Patch(facecolor="0.6", alpha=0.4, lw=0)]
        labels = [labels[i] for i in order] + ["band: 95 % t-CI over seeds"]
        fig.legend(handles, labels, loc="outside lower center", ncols=2)
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))
        ax.set_xlabel("Episode (log scale)")
        ax.set_ylabel(f"{GAMMA} after 10 steps")
        ax.set_title("(b) Online evaluation (deterministic policy)")
        ax.set_ylim(bottom=min(0.0, float(np.nanmin(curves["lower"].fillna(0)))))
    return fig


def _noise_panel(ax, curves: dict[float, dict], title: str) -> None:
    for i, (sigma, c) in enumerate(sorted(curves.items())):
        color = _sigma_color(sigma, i)
        ax.fill_between(c["steps"], c["lower"], c["upper"], color=color, alpha=0.15, lw=0)
        ax.plot(c["steps"], c["linking"], color=color, marker="o", ms=1.8, label=f"{sigma:g}")
    ax.axhline(SUCCESS_THRESHOLD, color="0.4", ls=":", lw=0.7)
    ax.set_xlabel("Step")
    ax.set_title(title)
    ax.set_xticks(range(0, 11, 2))
    ax.set_xlim(0, 10)


def fig8_noise(noise: pd.DataFrame, paper: PaperReference) -> Figure:
    """Fig. 8: Γ_U vs step per perception-noise σ with 95 % t-CI, beside the paper's curves."""
    curves = noise_curves(noise)
    if curves.empty:
        raise ValueError("fig8_noise: no noise evaluation data")
    ours = {
        float(s): {
            "steps": c["step"].to_numpy(),
            "linking": c["mean"].to_numpy(),
            "lower": c["lower"].to_numpy(),
            "upper": c["upper"].to_numpy(),
        }
        for s, c in curves.sort_values("step").groupby("sigma")
    }
    theirs = {float(s): v for s, v in paper["noise"].items()}
    n = int(curves["n"].min())
    with _style():
        fig = Figure(figsize=(COLUMN_WIDTH_IN, 2.5), layout="constrained")
        ax1, ax2 = fig.subplots(1, 2, sharey=True)
        _noise_panel(ax1, ours, f"(a) this reproduction ({n} episodes/σ)")
        _noise_panel(ax2, theirs, "(b) paper Fig. 8")
        ax1.set_ylabel(f"{GAMMA}")
        ax2.tick_params(labelleft=True)
        sigmas = sorted(set(ours) | set(theirs))
        handles: list[Artist] = [
            Line2D([], [], color=_sigma_color(s, i), marker="o", ms=1.8)
            for i, s in enumerate(sigmas)
        ]
        labels = [f"σ = {s:g} m" for s in sigmas]
        handles.append(Patch(facecolor="0.6", alpha=0.4, lw=0))
        labels.append("band: 95 % CI")
        fig.legend(handles, labels, loc="outside lower center", ncols=3)
        ax1.set_ylim(0, 2.6)
    return fig


def fig4_heatmaps(matrices: Mapping[str, np.ndarray]) -> Figure:
    """Fig. 4: W_U (20×14) and L_U (38×3) at the first and final step; colour scale per row."""
    for key in ("writhe_first", "writhe_final", "laplacian_first", "laplacian_final"):
        if key not in matrices:
            raise ValueError(f"fig4_heatmaps: matrices lack {key!r}")
    gamma = {
        k: float(np.asarray(matrices[f"linking_{k}"])) if f"linking_{k}" in matrices else None
        for k in ("first", "final")
    }
    with _style():
        fig = Figure(figsize=(COLUMN_WIDTH_IN, 4.0), layout="constrained")
        axes = fig.subplots(2, 2, height_ratios=[1, 1.3])
        rows = [
            (
                "writhe",
                r"$W_{\mathrm{U}}$",
                "robot segment",
                "human segment",
                r"$W_{i,j}$",
                "RdBu_r",
            ),
            (
                "laplacian",
                r"$L_{\mathrm{U}}$",
                "coordinate",
                "graph vertex",
                r"$\delta_i$",
                "PuOr_r",
            ),
        ]
        for r, (name, sym, xlab, ylab, cbar_label, cmap) in enumerate(rows):
            first = np.asarray(matrices[f"{name}_first"], dtype=float)
            final = np.asarray(matrices[f"{name}_final"], dtype=float)
            vmax = float(np.nanmax(np.abs(np.concatenate([first.ravel(), final.ravel()])))) or 1.0
            for c, (when, mat) in enumerate([("first", first), ("final", final)]):
                ax = axes[r, c]
                im = ax.imshow(mat, cmap=cmap, vmin=-vmax, vmax=vmax, aspect="auto")
                g = gamma[when]
                gtxt = f" ({GAMMA} = {g:.2f})" if g is not None else ""
                ax.set_title(f"{sym}, {when} step{gtxt}")
                ax.set_xlabel(xlab)
                ax.set_ylabel(ylab)
                if name == "laplacian" and mat.shape[1] == 3:
                    ax.set_xticks([0, 1, 2], ["x", "y", "z"])
            fig.colorbar(im, ax=axes[r, :], shrink=0.9, label=cbar_label)
    return fig


def fig7_holds(holds_json: Mapping[str, Mapping], eval_dir: str | Path,
               gamma: str = GAMMA) -> Figure:
    """Fig. 7: rendered final holds per condition, captioned with the achieved Γ (``gamma``:
    its symbol, Γ_U upright, Γ_H horizontal)."""
    if not holds_json:
        raise ValueError("fig7_holds: no holds")
    eval_dir = Path(eval_dir)
    order = [c for c in CONDITIONS if c in holds_json] + sorted(
        c for c in holds_json if c not in CONDITIONS
    )
    with _style():
        fig = Figure(figsize=(PAGE_WIDTH_IN, 1.9), layout="constrained")
        axes = np.atleast_1d(fig.subplots(1, len(order)))
        for ax, cond in zip(axes, order, strict=True):
            entry = holds_json[cond]
            image = eval_dir / str(entry.get("image", ""))
            if image.is_file():
                ax.imshow(mpimg.imread(image))
            else:
                ax.text(0.5, 0.5, "image missing", ha="center", va="center", transform=ax.transAxes)
            link = entry.get("linking")
            caption = f"{cond}, {gamma} = {link:.2f}" if link is not None else cond
            ax.set_xlabel(caption, fontsize=7)
            ax.set_xticks([])
            ax.set_yticks([])
            for spine in ax.spines.values():
                spine.set_visible(False)
    return fig
