"""One function per figure; each returns a matplotlib Figure and writes nothing.

Built on ``matplotlib.figure.Figure`` (no pyplot: no GUI backend, no global state), sized for an
IEEE column (3.5 in; Fig. 7 spans both like the paper's). The statistics are ``stats``', so the
plotted numbers are those of results.json.
"""

from __future__ import annotations

import textwrap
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

from .stats import (
    CONDITIONS,
    OBS_LABELS,
    SMOOTH_WINDOW,
    SUCCESS_THRESHOLD,
    PaperReference,
    noise_curves,
    online_curves,
    reward_curves,
)

if TYPE_CHECKING:
    from matplotlib.typing import RcKeyType

COLUMN_WIDTH_IN, PAGE_WIDTH_IN = 3.5, 7.16
OBS_COLORS = {"wl": "#0072BD", "w": "#D95319", "pos": "#77AC30"}
SIGMA_COLORS = {0.0: "#0072BD", 0.1: "#77AC30", 0.2: "#FFA700", 0.3: "#A2142F"}
"""The paper's Fig. 8 colours (mycolor4, 3, 2, 1 for σ = 0, 0.1, 0.2, 0.3)."""
STYLE: dict[RcKeyType, Any] = {
    "font.size": 7, "axes.titlesize": 7, "axes.labelsize": 7, "xtick.labelsize": 6.5,
    "ytick.labelsize": 6.5, "legend.fontsize": 6, "legend.frameon": False,
    "lines.linewidth": 1.0, "axes.spines.top": False, "axes.spines.right": False,
    "image.interpolation": "nearest"}
GAMMA, GAMMA_H = r"$\Gamma_{\mathrm{U}}$", r"$\Gamma_{\mathrm{H}}$"
BAND = Patch(facecolor="0.6", alpha=0.4, lw=0)


@contextmanager
def _style() -> Iterator[None]:
    with matplotlib.rc_context(STYLE):
        yield


def _sigma_color(sigma: float, i: int) -> str:
    return SIGMA_COLORS.get(round(float(sigma), 6), f"C{4 + i}")


def _obs_bands(ax: Any, curves: pd.DataFrame, n: str, alpha: float) -> None:
    for i, (obs, c) in enumerate(curves.groupby("obs", sort=False)):
        color = OBS_COLORS.get(obs, f"C{3 + i}")
        ax.fill_between(c["episode"], c["lower"], c["upper"], color=color, alpha=alpha, lw=0)
        ax.plot(c["episode"], c["mean"], color=color,
                label=f"{OBS_LABELS.get(obs, obs)} (n={int(c[n].max())})")


def fig6a_reward(episodes: pd.DataFrame) -> Figure:
    """Fig. 6a: smoothed reward mean per episode for W+L / W / P, ± 1 s.d. over seeds."""
    curves = reward_curves(episodes)
    if curves.empty:
        raise ValueError("fig6a_reward: no episode data")
    with _style():
        fig = Figure(figsize=(COLUMN_WIDTH_IN, 2.7), layout="constrained")
        ax = fig.add_subplot()
        _obs_bands(ax, curves, "n_seeds", 0.2)
        handles, labels = ax.get_legend_handles_labels()
        fig.legend([*handles, BAND], [*labels, "band: ±1 s.d. over seeds"],
                   loc="outside lower center", ncols=2)
        ax.set(xlabel="Episode", ylabel="Reward mean $r$ per step",
               title=f"(a) Training reward ({SMOOTH_WINDOW}-point centred rolling mean)")
        ax.set_xlim(left=0)
    return fig


def fig6b_online_eval(online_eval: pd.DataFrame, paper: PaperReference) -> Figure:
    """Fig. 6b: online Γ_U per episode (log x), 95 % t-interval over seeds, the paper's over."""
    curves = online_curves(online_eval)
    if curves.empty:
        raise ValueError("fig6b_online_eval: no online evaluation data")
    ref = paper["online_eval"]
    with _style():
        fig = Figure(figsize=(COLUMN_WIDTH_IN, 2.7), layout="constrained")
        ax = fig.add_subplot()
        ax.fill_between(ref["band_episodes"], ref["band_lower"], ref["band_upper"], color="0.5",
                        alpha=0.15, lw=0, label="paper W+L 95 % CI")
        ax.plot(ref["episodes"], ref["linking"], color="0.15", ls="--", lw=0.8, label="paper W+L")
        _obs_bands(ax, curves, "n", 0.18)
        ax.axhline(SUCCESS_THRESHOLD, color="0.4", ls=":", lw=0.7,
                   label=rf"$\Gamma_{{\mathrm{{ref}}}} = {SUCCESS_THRESHOLD:g}$")
        handles, labels = ax.get_legend_handles_labels()
        order = [*range(2, len(labels) - 1), 1, 0, len(labels) - 1]  # ours, paper, threshold
        fig.legend([*(handles[i] for i in order), BAND],
                   [*(labels[i] for i in order), "band: 95 % t-CI over seeds"],
                   loc="outside lower center", ncols=2)
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))
        ax.set(xlabel="Episode (log scale)", ylabel=f"{GAMMA} after 10 steps",
               title="(b) Online evaluation (deterministic policy)")
        ax.set_ylim(bottom=min(0.0, float(np.nanmin(curves["lower"].fillna(0)))))
    return fig


def _noise_panel(ax: Any, curves: dict[float, dict], title: str) -> None:
    for i, (sigma, c) in enumerate(sorted(curves.items())):
        color = _sigma_color(sigma, i)
        ax.fill_between(c["steps"], c["lower"], c["upper"], color=color, alpha=0.15, lw=0)
        ax.plot(c["steps"], c["linking"], color=color, marker="o", ms=1.8, label=f"{sigma:g}")
    ax.axhline(SUCCESS_THRESHOLD, color="0.4", ls=":", lw=0.7)
    ax.set(xlabel="Step", title=title, xticks=range(0, 11, 2), xlim=(0, 10))


def fig8_noise(noise: pd.DataFrame, paper: PaperReference) -> Figure:
    """Fig. 8: Γ_U per step and perception-noise σ with 95 % t-interval, beside the paper's."""
    curves = noise_curves(noise)
    if curves.empty:
        raise ValueError("fig8_noise: no noise evaluation data")
    ours = {float(s): {"steps": c["step"].to_numpy(), "linking": c["mean"].to_numpy(),
                       "lower": c["lower"].to_numpy(), "upper": c["upper"].to_numpy()}
            for s, c in curves.sort_values("step").groupby("sigma")}
    theirs = {float(s): v for s, v in paper["noise"].items()}
    with _style():
        fig = Figure(figsize=(COLUMN_WIDTH_IN, 2.5), layout="constrained")
        ax1, ax2 = fig.subplots(1, 2, sharey=True)
        _noise_panel(ax1, ours, f"(a) this reproduction ({int(curves['n'].min())} episodes/σ)")
        _noise_panel(ax2, theirs, "(b) paper Fig. 8")
        ax1.set_ylabel(f"{GAMMA}")
        ax2.tick_params(labelleft=True)
        sigmas = sorted(set(ours) | set(theirs))
        handles: list[Artist] = [Line2D([], [], color=_sigma_color(s, i), marker="o", ms=1.8)
                                 for i, s in enumerate(sigmas)]
        fig.legend([*handles, BAND], [*(f"σ = {s:g} m" for s in sigmas), "band: 95 % CI"],
                   loc="outside lower center", ncols=3)
        ax1.set_ylim(0, 2.6)
    return fig


def fig4_heatmaps(matrices: Mapping[str, np.ndarray]) -> Figure:
    """Fig. 4: W_U (20×14) and L_U (38×3) at the first and final step; colour scale per row."""
    for key in ("writhe_first", "writhe_final", "laplacian_first", "laplacian_final"):
        if key not in matrices:
            raise ValueError(f"fig4_heatmaps: matrices lack {key!r}")
    gamma = {k: float(np.asarray(matrices[f"linking_{k}"])) if f"linking_{k}" in matrices
             else None for k in ("first", "final")}
    rows = [("writhe", r"$W_{\mathrm{U}}$", "robot segment", "human segment", r"$W_{i,j}$",
             "RdBu_r"),
            ("laplacian", r"$L_{\mathrm{U}}$", "coordinate", "graph vertex", r"$\delta_i$",
             "PuOr_r")]
    with _style():
        fig = Figure(figsize=(COLUMN_WIDTH_IN, 4.0), layout="constrained")
        axes = fig.subplots(2, 2, height_ratios=[1, 1.3])
        for r, (name, sym, xlab, ylab, cbar_label, cmap) in enumerate(rows):
            first = np.asarray(matrices[f"{name}_first"], dtype=float)
            final = np.asarray(matrices[f"{name}_final"], dtype=float)
            vmax = float(np.nanmax(np.abs(np.concatenate([first.ravel(), final.ravel()])))) or 1.0
            for c, (when, mat) in enumerate([("first", first), ("final", final)]):
                ax = axes[r, c]
                im = ax.imshow(mat, cmap=cmap, vmin=-vmax, vmax=vmax, aspect="auto")
                g = gamma[when]
                ax.set(title=f"{sym}, {when} step" + (f" ({GAMMA} = {g:.2f})" if g is not None
                                                      else ""), xlabel=xlab, ylabel=ylab)
                if name == "laplacian" and mat.shape[1] == 3:
                    ax.set_xticks([0, 1, 2], ["x", "y", "z"])
            fig.colorbar(im, ax=axes[r, :], shrink=0.9, label=cbar_label)
    return fig


def fig7_holds(holds: Mapping[str, Any], eval_dir: str | Path, gamma: str = GAMMA) -> Figure:
    """Fig. 7: rendered final holds, one column per condition, one row per example
    (``page.load_holds``), each labelled with why it was chosen and its Γ (``gamma``: Γ's
    symbol, Γ_U upright, Γ_H horizontal)."""
    conds = holds["conditions"]
    if not conds:
        raise ValueError("fig7_holds: no holds")
    order = [c for c in CONDITIONS if c in conds] + sorted(set(conds) - set(CONDITIONS))
    rows = max(len(conds[c]["examples"]) for c in order)
    with _style():
        fig = Figure(figsize=(PAGE_WIDTH_IN, 1.9 * rows), layout="constrained")
        axes = np.asarray(fig.subplots(rows, len(order), squeeze=False))
        for c, cond in enumerate(order):
            for r, ax in enumerate(axes[:, c]):
                if r >= len(conds[cond]["examples"]):
                    ax.remove()
                    continue
                example = conds[cond]["examples"][r]
                image = Path(eval_dir) / str(example.get("image", ""))
                if image.is_file():
                    ax.imshow(mpimg.imread(image))
                else:
                    ax.text(0.5, 0.5, "image missing", ha="center", va="center",
                            transform=ax.transAxes)
                head, _, tail = str(example["why"]).rpartition(": ")
                why = "\n".join([cond, *textwrap.wrap(f"{head}:" if head else tail, 40),
                                 *(textwrap.wrap(tail, 40) if head else [])])
                ax.set_xlabel(why.replace("Γ", gamma), fontsize=6)
                ax.set(xticks=[], yticks=[])
                for spine in ax.spines.values():
                    spine.set_visible(False)
    return fig


def generalization_bars(table: pd.DataFrame) -> Figure:
    """Closed-loop success per grid condition (bars, ± s.d. over seeds) per representation ×
    training domain, the open-loop control as hollow markers."""
    conditions = list(dict.fromkeys(table["condition"]))
    groups = list(dict.fromkeys(zip(table["domain"], table["obs"], strict=True)))
    width = 0.8 / max(len(groups), 1)
    fig = Figure(figsize=(max(8.0, 0.6 * len(conditions) * max(1, len(groups) / 3)), 4.0))
    ax = fig.add_subplot()
    x = np.arange(len(conditions))
    for j, (domain, obs) in enumerate(groups):
        g = table[(table["domain"] == domain) & (table["obs"] == obs)].set_index("condition")
        g, pos = g.reindex(conditions), x - 0.4 + width * (j + 0.5)
        ax.bar(pos, g["closed_mean"], width, yerr=g["closed_sd"].fillna(0), capsize=2,
               label=f"{OBS_LABELS.get(obs, obs)}, {domain}")
        if "open_mean" in g:
            ax.plot(pos, g["open_mean"], "o", mfc="none", mec="k", ms=4)
    ax.set_xticks(x, conditions, rotation=45, ha="right")
    ax.set(ylabel="success (%)", ylim=(0, 105),
           title="Generalisation grid: closed loop (bars, ± s.d. over seeds), open loop (o)")
    ax.legend(fontsize=7, ncol=1, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    return fig


def horizontal_online(table: pd.DataFrame, smooth: int) -> Figure:
    """Fig. 6b of the horizontal runs: smoothed online Γ_H per episode, one line per run."""
    fig = Figure(figsize=(5.0, 3.0), layout="constrained")
    ax = fig.add_subplot()
    for run, g in table.groupby("run", sort=False):
        ax.plot(g["episode"].clip(lower=1), g["linking"], lw=1.0, label=str(run))
    ax.axhline(SUCCESS_THRESHOLD, color="0.4", ls=":", lw=0.8, label="Γ_ref")
    ax.set_xscale("log")
    ax.set(xlabel="Episode (log scale)", ylabel=f"Γ_H after 10 steps (mean of {smooth})",
           title="Horizontal: online evaluation by water model")
    ax.legend(fontsize=6, loc="upper left")
    return fig
