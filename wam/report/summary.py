"""The first screen of the report: every claim of the paper, the paper's number, this
project's under the paper's protocol and under the recommended recipe (each a distribution
over seeds, ``stats``), and the verdict; then how this setup differs from the paper's.

The claims and their goals are ``targets.yaml``'s; every number is ``results.json``'s.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from . import fmt
from .page import PAGES, link, table
from .paper import PaperReference
from .protocols import LABELS
from .stats import goal_verdict
from .tables import OBS_LABELS
from .targets import goal_of, load_targets, lookup, paper_value

PAIR_LABELS = {"wl-w": "W+L − W", "w-pos": "W − P", "wl-pos": "W+L − P"}


def _digits(x: float | None) -> int:
    return 1 if x is not None and abs(x) >= 5 else 2


def dist_cell(dist: Mapping[str, Any] | None, digits: int) -> str:
    """``mean [lower, upper], IQM x (n seeds)``; ``mean (1 seed)``; ``—`` without data."""
    if not dist:
        return "—"
    mean = fmt.num(dist["mean"], digits)
    if dist.get("ci95") is None:
        return f"{mean} (1 seed)"
    lo, hi = dist["ci95"]
    iqm = f", IQM {fmt.num(dist['iqm'], digits)}" if "iqm" in dist else ""
    return f"{mean} [{fmt.num(lo, digits)}, {fmt.num(hi, digits)}]{iqm} ({dist['n']} seeds)"


def _ordering_cell(ordering: Mapping[str, Any] | None) -> str:
    pairs = (ordering or {}).get("pairs") or {}
    if not pairs:
        return "—"
    return "; ".join(f"{PAIR_LABELS.get(k, k)} {dist_cell(p, 1).split(' (')[0]}"
                     for k, p in pairs.items())


def _paper_cell(paper: PaperReference, claim: Mapping[str, Any]) -> str:
    paths = claim.get("paper") or []
    value = paper_value(paper, claim)
    if value is None:
        return "not reported"
    ref = lookup(paper, paths[0]) if len(paths) == 1 else None
    if isinstance(ref, dict):
        return (f"{fmt.num(value, 1)} ± {fmt.num(ref['std'], 2)} (batch s.d.)"
                if ref.get("std") is not None else f"{fmt.num(value, 1)} (text only)")
    return fmt.num(value, _digits(value))


def seed_verdict(dist: Mapping[str, Any] | None, goal: float) -> str:
    """Whether every seed reaches ``goal``: ``every seed ≥ 98: met (10 seeds)`` or ``every
    seed ≥ 98: missed on seeds 3, 5 (82.8, 90.2)``."""
    if not dist:
        return "no data"
    seeds = {s: v for s, v in dist["seeds"].items()}
    low = {s: v for s, v in seeds.items() if v < goal}
    head = f"every seed ≥ {fmt.num(goal, 0)} %: "
    if not low:
        return head + f"met ({len(seeds)} seeds)"
    return head + (f"missed on seed{'s' if len(low) > 1 else ''} {', '.join(low)} "
                   f"({', '.join(fmt.num(v, 1) for v in low.values())} %)")


def _cell(res: Mapping[str, Any] | None, claim: Mapping[str, Any], goal: float | None
          ) -> tuple[str, str]:
    """A claim's cell and verdict for one protocol's results."""
    dist = lookup(res, claim["path"]) if res else None
    if dist is None and res and claim.get("evaluate"):
        return "not evaluated", "not evaluated"
    cell = dist_cell(dist, _digits(goal if goal is not None else (dist or {}).get("mean")))
    verdict = "—" if goal is None else goal_verdict(dist, goal, bool(claim.get("at_most")))
    if claim.get("every_seed") is not None and dist:
        verdict = f"mean {verdict}; {seed_verdict(dist, float(claim['every_seed']))}"
    return cell, verdict


def claim_rows(results: Mapping[str, Any], paper: PaperReference) -> list[list[str]]:
    """One row per claim of ``targets.yaml``: claim, paper, paper protocol, recipe, verdict."""
    protocols = results.get("protocols") or {}
    rows = []
    for claim in load_targets()["claims"]:
        cells, verdicts = [], []
        goal = None if "ordering" in claim else goal_of(paper, claim)
        for name in LABELS:
            res = protocols.get(name)
            if "ordering" in claim:
                ordering = lookup(res, ["ordering", claim["ordering"]]) if res else None
                cells.append(_ordering_cell(ordering))
                verdicts.append((ordering or {}).get("verdict", "no data"))
                continue
            cell, verdict = _cell(res, claim, goal)
            cells.append(cell)
            verdicts.append(verdict)
        paper_cell = ("W+L > W > P" if "ordering" in claim else _paper_cell(paper, claim))
        if goal is not None and claim.get("goal") != "paper":
            paper_cell += f"; goal {'≤' if claim.get('at_most') else '≥'} " \
                          f"{fmt.num(goal, 0 if goal >= 5 and float(goal).is_integer() else 2)}"
            if claim.get("every_seed") is not None:
                paper_cell += f" (mean), ≥ {fmt.num(float(claim['every_seed']), 0)} (every seed)"
        rows.append([claim["claim"], paper_cell, *cells, " · ".join(verdicts)])
    return rows


def not_evaluated(results: Mapping[str, Any]) -> list[str]:
    """The command that evaluates each protocol's rows marked ``not evaluated``."""
    out = []
    for name, label in LABELS.items():
        res = (results.get("protocols") or {}).get(name)
        claims = [c["claim"] for c in load_targets()["claims"] if c.get("evaluate")
                  and res and lookup(res, c["path"]) is None]
        if claims and res is not None:
            experiments = dict.fromkeys(g.split("/")[0] for g in res["groups"].values())
            commands = " and ".join(f"`{fmt.EVALUATE_CONTROLS.format(runs=f'<runs>/{e}')}`"
                                    for e in experiments)
            out.append(f"- {label}: {'; '.join(claims)}: not evaluated; {commands} (`<runs>`: "
                       "the folder the report was made from).")
    return [*out, *([""] if out else [])]


def groups_lines(results: Mapping[str, Any]) -> list[str]:
    """One line per protocol: its experiment, the config hash and seeds of every observation
    mode, and the training budget."""
    out = []
    for name, label in LABELS.items():
        res = (results.get("protocols") or {}).get(name)
        if not res:
            out.append(f"- {label}: no runs")
            continue
        parts = []
        for obs, group in res["groups"].items():
            n = (lookup(res, ["training", obs, "success"]) or {}).get("n", 0)
            parts.append(f"{OBS_LABELS.get(obs, obs)} `{group.rsplit('-', 1)[-1]}` ({n} seeds)")
        experiments = ", ".join(dict.fromkeys(g.split("/")[0] for g in res["groups"].values()))
        episodes = "/".join(str(e) for e in res.get("episodes") or []) or "?"
        out.append(f"- {label}: `{experiments}` {', '.join(parts)}, {episodes} episodes")
    return out


def horizontal_line(results: Mapping[str, Any]) -> list[str]:
    """The horizontal hold's line under the table (one policy; the paper gives no number)."""
    row = (results.get("success") or {}).get("horizontal")
    if not row:
        return []
    goal = float(load_targets()["horizontal"]["goal"])
    group = (results.get("groups") or {}).get("success", {}).get("horizontal", "?")
    verdict = "met" if row["mean"] >= goal else "missed"
    return [f"Horizontal hold (the paper shows it, Fig. 7, with no number): the shipped "
            f"horizontal policy (`{group}`, one policy, 5 × 100 episodes) holds the standard "
            f"body in {fmt.num(row['mean'], 1)} ± {fmt.num(row['std'], 2)} % (goal ≥ "
            f"{fmt.num(goal, 0)} %: {verdict}); {link('horizontal')}.", ""]


def differences(results: Mapping[str, Any], versions: Mapping[str, str]) -> list[str]:
    """How this setup differs from the paper's (about the setup; the versions and budgets are
    the runs')."""
    mujoco = versions.get("mujoco", "?")
    budget = "; ".join(
        f"{LABELS[n]} {'/'.join(map(str, r.get('episodes') or [])) or '?'} episodes per seed, "
        f"{max((lookup(r, ['training', o, 'success']) or {}).get('n', 0) for o in r['groups'])}"
        " seeds" for n, r in (results.get("protocols") or {}).items()) or "no runs"
    return ["**How this setup differs from the paper's**", "",
            f"- Simulator: MuJoCo {mujoco} with this project's scene (`wam/sim`), not the "
            "paper's simulation; the person's body and its three presets are this project's "
            "(`wam/sim/humanoid.py`).",
            "- Robot model: a Baxter arm model and joint controller of this project "
            "(`wam/sim/baxter.py`), not the paper's.",
            "- Network: Stable-Baselines3 recurrent PPO (LSTM policy; `algo=fast` in the "
            "paper protocol, `algo=perceive` in the recipe), not the paper's implementation.",
            f"- Budget: {budget} (the paper's Fig. 6 runs to 2000 episodes).",
            "- Water: the paper's person is held by a soft weld (`env.water=anchor`, every "
            "paper section); buoyancy (`buoyant`) is this project's addition "
            f"({link('water', 'water page')}).", ""]


def lines(results: Mapping[str, Any], paper: PaperReference,
          versions: Mapping[str, str]) -> list[str]:
    """The summary: table, the horizontal hold, the differences, the links to the pages."""
    header = ["claim", "paper", f"this project, {LABELS['paper']}",
              f"this project, {LABELS['recipe']}", "verdict (paper protocol · recipe)"]
    return ["Numbers: mean [95 % stratified-bootstrap interval], IQM over seeds (Agarwal et "
            "al. 2021); met / missed: the interval lies above / below the goal, undecided: the "
            "goal is inside it; an ordering is reproduced only when every paired difference's "
            "interval excludes zero (a tie is not met). Runs (config hashes):", "",
            *groups_lines(results), "",
            *table(header, claim_rows(results, paper)), *not_evaluated(results),
            *horizontal_line(results),
            *differences(results, versions),
            "Beyond the paper: " + " · ".join(link(name) for name in PAGES) + ".", ""]
