"""What every page is made of: the ``Context`` a page reads, the ``Page`` it returns, the one
formatting of numbers (missing: ``n/a``; a missing text ``–``) and tables, the budget an
evaluation ran, and the single-run files pages show (Fig. 4/7, videos)."""

from __future__ import annotations

import functools
import io
import json
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from .collect import Collection
from .evaluate_missing import SUCCESS, last_call
from .stats import PaperReference

DPI = 200
PAGES = {"generalization": "Generalisation", "water": "The person in water",
         "transport": "Transport after holding", "horizontal": "The horizontal hold",
         "provenance": "Cost and provenance"}
"""The pages beyond the paper: ``reports/<name>.md`` and its title (the main page links them)."""
TEXTS = Path(__file__).with_name("texts.md")
"""The pages' fixed paragraphs: ``## <name>``, then paragraphs with ``{placeholders}``."""
VIDEO_PREFIX = "video_"
EVALUATE_CONTROLS = ("python -m wam.evaluate \"run_dir='{runs}'\" "
                     "\"protocols=[generalization,controls]\"")
PAIR_LABELS = {"wl-w": "W+L − W", "w-pos": "W − P", "wl-pos": "W+L − P"}


@dataclass(frozen=True)
class Context:
    """What a page may show: ``collection`` (the runs as the paper's sections show them,
    ``groups.shown``), ``everything`` (every run of every domain), ``results`` (results.json),
    ``paper``, ``meta`` (command, commit, machine, calibration, reproduction) and ``out``."""

    collection: Collection
    everything: Collection
    results: Mapping[str, Any]
    paper: PaperReference
    meta: Mapping[str, Any]
    out: Path


@dataclass
class Page:
    """A page's text (``lines``, without its title) and the files it shows (name → bytes)."""

    name: str
    title: str
    lines: list[str]
    files: dict[str, bytes] = field(default_factory=dict)

    def figure(self, name: str, fig: Figure | bytes | None, caption: str) -> None:
        """Add a figure (a Figure, PNG bytes, or None: nothing) with its caption."""
        if fig is None:
            return
        self.files[name] = png(fig) if isinstance(fig, Figure) else fig
        self.lines += [f"![{Path(name).stem.replace('_', ' ')}]({name})", "", caption, ""]

    def text(self) -> str:
        """The page as markdown, machine paths removed."""
        return scrub("\n".join([f"# {self.title}", "", *self.lines]).rstrip() + "\n")


@functools.lru_cache(maxsize=1)
def _texts() -> dict[str, list[str]]:
    sections = TEXTS.read_text(encoding="utf-8").split("\n## ")[1:]
    return {name.strip(): [" ".join(par.split()) for par in body.strip().split("\n\n")]
            for name, _, body in (section.partition("\n") for section in sections)}


def prose(name: str, **values: Any) -> str:
    """The paragraphs of section ``name`` of ``texts.md`` (each one line), ``values`` filled in."""
    return "\n".join(par.format(**values) for par in _texts()[name])


def png(fig: Figure, dpi: int = DPI) -> bytes:
    """The figure as PNG bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> list[str]:
    """A markdown table's lines, closed by an empty line."""
    head = ("| " + " | ".join(header) + " |").replace("|  |", "| |")
    return [head, "|" + "---|" * len(header),
            *("| " + " | ".join(str(c) for c in row) + " |" for row in rows), ""]


_ABSOLUTE = re.compile(r"(?<![\w.~])/(?:[\w.=+@-]+/)+")


def scrub(text: str) -> str:
    """``text`` without machine paths: an absolute path keeps what follows its last ``runs/``."""
    def short(match: re.Match[str]) -> str:
        _, sep, tail = match.group(0).rpartition("/runs/")
        return f"runs/{tail}" if sep else ""
    return _ABSOLUTE.sub(short, text)


def link(name: str, title: str | None = None) -> str:
    return f"[{title or PAGES[name]}]({name}.md)"


def num(x: Any, digits: int = 2, sign: str = "") -> str:
    """``x`` with ``digits`` decimals (``sign="+"``: always signed); ``n/a`` when missing or
    not finite."""
    return "n/a" if x is None or not math.isfinite(x) else f"{x:{sign}.{digits}f}"


def pct(x: Any) -> str:
    return num(x, 1)


def corr(x: Any) -> str:
    return num(x, 2, "+")


def text(x: Any) -> str:
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else str(x)


def unique(values: pd.Series) -> str:
    return ", ".join(sorted({str(v) for v in values.dropna()})) or "n/a"


def digits_of(x: float | None) -> int:
    return 1 if x is not None and abs(x) >= 5 else 2


def dist_cell(dist: Mapping[str, Any] | None, digits: int) -> str:
    """``mean [lower, upper], IQM x (n seeds)``; ``mean (1 seed)``; ``—`` without data."""
    if not dist:
        return "—"
    mean = num(dist["mean"], digits)
    if dist.get("ci95") is None:
        return f"{mean} (1 seed)"
    lo, hi = dist["ci95"]
    iqm = f", IQM {num(dist['iqm'], digits)}" if "iqm" in dist else ""
    return f"{mean} [{num(lo, digits)}, {num(hi, digits)}]{iqm} ({dist['n']} seeds)"


def seeds_cell(dist: Mapping[str, Any] | None, digits: int) -> str:
    """Every seed's value: ``0: 98.2, 1: 97.0``."""
    return ", ".join(f"{s}: {num(v, digits)}" for s, v in (dist or {}).get("seeds", {}).items())


def budget(collection: Collection, paths: Iterable[str], protocols: Sequence[str],
           form: str = "{b} × {e}") -> str:
    """The budget the evaluations of the runs at ``paths`` ran (issue #26): ``form`` filled with
    the ``batches`` (``b``; ``es``: its plural ending) and ``episodes`` (``e``) of each run's
    last ``eval/meta.json`` call that ran any of ``protocols``, else (a run published without
    its ``meta.json``) for Table II counted from its rows; distinct budgets joined by `` or ``;
    ``?`` where neither records one."""
    calls = dict(zip(collection.runs["path"], collection.runs["eval_calls"], strict=True))
    out = []
    for path in dict.fromkeys(paths):
        run_calls = calls.get(path)
        call = last_call(run_calls if isinstance(run_calls, list) else [], protocols)
        rows = collection.success[collection.success["path"] == path]
        if not call and len(rows) and set(protocols) & set(SUCCESS):
            first = rows[rows["condition"] == rows["condition"].iloc[0]]
            call = {"batches": first["batch"].nunique(),
                    "episodes": len(first) // first["batch"].nunique()}
        b, e = call.get("batches", "?"), call.get("episodes", "?")
        out.append(form.format(b=b, e=e, es="" if b == 1 else "es"))
    return " or ".join(dict.fromkeys(out)) or form.format(b="?", e="?", es="es")


def primary_first(dirs: list[Path], collection: Collection) -> list[Path]:
    """``dirs`` with the primary evaluation folder (``primary_eval_dir``) moved to the front."""
    primary = primary_eval_dir(collection)
    return [primary, *(d for d in dirs if d != primary)] if primary in dirs else dirs


def primary_eval_dir(collection: Collection) -> Path | None:
    """The evaluation folder of single-run figures (Fig. 4, Fig. 7, videos): the complete
    upright, standard, W+L, σ = 0 run with ``eval/`` of the lowest seed, else the first."""
    runs = collection.complete_runs
    runs = runs[runs["has_eval"]]
    if runs.empty:
        return None
    score = ((runs["obs"] != "wl").astype(int) * 8 + (runs["scenario"] != "upright").astype(int)
             * 4 + (runs["body"] != "standard").astype(int) * 2
             + (~np.isclose(runs["sigma"].astype(float), 0.0)).astype(int))
    best = runs.assign(_score=score.to_numpy()).sort_values(["_score", "seed", "path"]).iloc[0]
    return collection.root / best["path"] / "eval"


def load_matrices(eval_dir: Path) -> dict[str, np.ndarray] | None:
    """Arrays of ``eval/matrices.npz`` (W_U, L_U, Γ at the first/final step), or None."""
    if not (eval_dir / "matrices.npz").exists():
        return None
    with np.load(eval_dir / "matrices.npz") as data:
        return {k: np.asarray(data[k]) for k in data.files}


def load_holds(eval_dir: Path) -> dict[str, Any] | None:
    """``eval/holds.json`` as ``{rule, conditions: {condition: {drawn, held, failed,
    examples: [{why, linking, image}]}}, matrices}``, or None. A file from before the rule
    (``{condition: {linking, image}}``, one centre-placed episode each) reads as rule None,
    each condition's one example ``centre-placed``."""
    path = eval_dir / "holds.json"
    if not path.exists():
        return None
    holds = json.loads(path.read_text(encoding="utf-8"))
    if "rule" in holds:
        return dict(holds)
    return {"rule": None, "matrices": None, "conditions": {
        cond: {"examples": [{**hold, "why": "centre-placed" + (
            f": Γ {hold['linking']:.2f}" if hold.get("linking") is not None else "")}]}
        for cond, hold in holds.items()}}


def holds_caption(holds: Mapping[str, Any], what: str) -> str:
    """Fig. 7's caption from ``holds.json``: how the ``what`` were chosen (its rule, or
    centre-placed for a file without one) and, per condition, how many of the drawn held."""
    conds = holds["conditions"]
    if holds.get("rule") is None:
        return f"{what} (pictures protocol, one centre-placed episode each: {', '.join(conds)})."
    counts = "; ".join(f"{c}: {e['held']} of {e['drawn']} held" for c, e in conds.items()
                       if "drawn" in e)
    return f"{what}, chosen by the pictures protocol's rule: {holds['rule']}. Drawn: {counts}."


def episode_videos(collection: Collection) -> dict[str, Path]:
    """``{name: gif}`` of every complete evaluated run's ``eval/videos/`` (``protocols=[video]``,
    ``wam.transport video=true``), the primary evaluation's first; a name is never replaced."""
    runs = collection.runs
    out: dict[str, Path] = {}
    for eval_dir in primary_first([Path(d) for d in runs.loc[runs["complete"] & runs["has_eval"],
                                                                 "eval_dir"]], collection):
        for gif in sorted((eval_dir / "videos").glob("*.gif")):
            out.setdefault(gif.stem, gif)
    return out


def video_why(gif: Path) -> tuple[str, str | None]:
    """What a video shows and the rule it was chosen by, from its ``videos.json``; without
    them, the old rule's words (the first, centre-placed episode) and None."""
    path = gif.parent.parent / "videos.json"
    videos = json.loads(path.read_text(encoding="utf-8")) if path.is_file() else {}
    entry = (videos.get("videos") or {}).get(gif.stem) if "rule" in videos else None
    return ((entry["why"], videos["rule"]) if entry
            else ("the first deterministic episode of the video protocol", None))


def add_videos(page: Page, ctx: Context, horizontal: bool) -> None:
    """The upright (or horizontal) videos, each a relative link when inside the report's folder
    (``reports/runs``: no second copy in git), else a copy ``video_<name>.gif``; captioned
    with what ``videos.json`` says they show, the rules once after them."""
    lines, out, root = [], ctx.out.resolve(), ctx.everything.root
    rules: dict[str, Any] = {}
    for name, gif in episode_videos(ctx.everything).items():
        if name.startswith("horizontal") != horizontal:
            continue
        if gif.resolve().is_relative_to(out):
            target = gif.resolve().relative_to(out).as_posix()
        else:
            target = f"{VIDEO_PREFIX}{name}.gif"
            page.files[target] = gif.read_bytes()
        run = gif.parent.parent.parent
        where = run.relative_to(root) if run.is_relative_to(root) else run.name
        why, rule = video_why(gif)
        if rule is not None:
            rules.setdefault(rule, where)
        lines += [f"![{name}]({target})", "", f"*{name.replace('_', ' ')}* (`{where}`, {why})",
                  ""]
    if lines:
        page.lines += ["## Videos", "", *lines, *(f"Videos of `{where}` chosen by the video "
                                                  f"protocol's rule: {rule}." for rule, where
                                                  in rules.items()), *([""] if rules else [])]


def report_groups(results: Mapping[str, Any]) -> list[str]:
    """Every group the report shows (the paper sections', the protocols', the seeds')."""
    shown = results.get("groups") or {}
    out = [*(shown.get("training") or {}).values(), *(shown.get("success") or {}).values(),
           shown.get("noise") or "", *(shown.get("transport") or {}).values()]
    for res in (results.get("protocols") or {}).values():
        out += list(res["groups"].values())
    out.append((results.get("horizontal_seeds") or {}).get("group") or "")
    return [g for g in dict.fromkeys(out) if g]
