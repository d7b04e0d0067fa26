"""The report's generated sentences: each compares this reproduction's numbers with the paper's.

Every function takes ``results.json`` (and the paper's reference numbers where compared) and
returns markdown bullet lines; nothing here is a hand-written claim (those are in
``findings/``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from . import fmt
from .paper import PaperReference
from .tables import OBS_LABELS, OBS_ORDER

GAMMA_TXT = "Γ_U"


def load_clause(label: str, self_support_pct: float | None) -> str:
    """Who carries the person's weight in a lift ('' for other tasks)."""
    if not label.startswith("lift"):
        return ""
    if self_support_pct is None:
        return "the load was not recorded (a transport.csv from before the self_support column); "
    if self_support_pct == 0:
        return "the person carries none of their weight, Baxter's arms carry all of it; "
    return f"the person carries {self_support_pct:g} % of their weight on their own legs; "


def transport_sentences(results: Mapping) -> list[str]:
    """One sentence per task (a lift per self-support): its load, and the share of
    Γ-successful holds that held physically, per body."""
    out = []
    for label, bodies in results["transport"].items():
        load = load_clause(label, next(iter(bodies.values()))["self_support_pct"])
        parts = []
        for i, (body, r) in enumerate(bodies.items()):
            given = r["held_given_gamma_pct"]
            if given is None:
                head = "no hold was Γ-successful"
            elif i == 0:
                head = f"{given:.0f} % of the Γ-successful holds also held physically"
            else:
                head = f"{given:.0f} %"
            parts.append(
                f"{head} ({body}; Γ-success {r['gamma_success_pct']:.0f} % vs physical hold "
                f"{r['held_pct']:.0f} % of {r['n']} episodes, corr(Γ_U, held) = "
                f"{fmt.corr(r['corr_linking_held'])})"
            )
        out.append(f"- {label}: {load}{', '.join(parts)}.")
    return out


def success_sentences(results: Mapping, paper: PaperReference) -> list[str]:
    """Table II: per condition, the success rate against the paper's and the difference."""
    out = []
    for cond, r in results["success"].items():
        ref = paper["success"].get(cond)
        if ref is None:
            ref_txt = "paper: no number (qualitative only)"
        elif ref.get("std") is None:
            ref_txt = f"paper {ref['mean']:.1f} % ({ref.get('note', 'no s.d.')}, no s.d.)"
        else:
            ref_txt = f"paper {ref['mean']:.1f} ± {ref['std']:.1f} %"
        if r is None:
            out.append(f"- {cond}: no data (not evaluated) — {ref_txt}.")
        else:
            diff = "" if ref is None else f"difference {r['mean'] - ref['mean']:+.1f} points; "
            out.append(
                f"- {cond}: {r['mean']:.1f} ± {r['std']:.1f} % vs {ref_txt}; {diff}"
                f"{r['n_batches']} batches, {r['n_episodes']} episodes."
            )
    return out


def reward_sentences(results: Mapping) -> list[str]:
    """Fig. 6a: the smoothed final reward per observation mode and their ordering against the
    paper's (its Fig. 6a data are not published, so only the ordering is compared)."""
    training = {k: v for k, v in results["training"].items() if v is not None}
    finals = {
        k: v["final_reward_smoothed"]
        for k, v in training.items()
        if v.get("final_reward_smoothed") is not None
    }
    out = []
    for k, v in finals.items():
        rate = training[k]["success_rate_mean"]
        out.append(
            f"- {OBS_LABELS.get(k, k)}: smoothed reward mean at the last episode "
            f"r = {fmt.num(v, 3)} "
            f"({training[k]['n_seeds']} seeds; training success rate "
            f"{fmt.num(None if rate is None else 100 * rate, 1)} %)."
        )
    comparable = (results.get("groups") or {}).get("comparable", True)
    if len(finals) >= 2 and (not comparable or not set(finals) <= set(OBS_ORDER)):
        out.append("- The curves are of configs that differ in more than the observation mode "
                   "(see the heading): no ordering is compared with the paper's.")
    elif len(finals) >= 2:
        ranking = sorted(finals, key=lambda k: -finals[k])
        ours = " > ".join(OBS_LABELS.get(k, k) for k in ranking)
        paper_rank = [k for k in OBS_ORDER if k in finals]
        verdict = "matches" if ranking == paper_rank else "differs from"
        out.append(
            f"- Ordering at the last episode: {ours}; this {verdict} the paper's ordering "
            f"({' > '.join(OBS_LABELS[k] for k in paper_rank)}; Sec. V-A: W+L converges after "
            "about 600 episodes, W is worse, P fails). The paper's Fig. 6a data are not in its "
            "LaTeX source, so only the ordering is compared."
        )
    return out or ["- No training data."]


def _nearest(episodes: Sequence[int], target: int) -> int:
    """Index of the episode nearest ``target``."""
    return min(range(len(episodes)), key=lambda i: abs(episodes[i] - target))


def online_sentences(results: Mapping, paper: PaperReference) -> list[str]:
    """Fig. 6b: the last online-evaluation Γ_U per observation mode (W+L against the paper's
    curve at the nearest episode)."""
    ref = paper["online_eval"]
    out = []
    for obs, r in results["online_eval"].items():
        if r is None:
            out.append(f"- {OBS_LABELS.get(obs, obs)}: no data.")
            continue
        ep = r["episodes"][-1]
        text = (
            f"- {OBS_LABELS.get(obs, obs)}: {fmt.num(r['linking'][-1])} at episode {ep} "
            f"({fmt.ci(r['lower'][-1], r['upper'][-1])}, {r['n_seeds']} seeds)"
        )
        if obs == "wl":
            i = _nearest(ref["episodes"], ep)
            j = _nearest(ref["band_episodes"], ep)
            text += (
                f" vs paper W+L {ref['linking'][i]:.2f} at episode {ref['episodes'][i]} "
                f"(95 % CI {ref['band_lower'][j]:.2f}–{ref['band_upper'][j]:.2f})"
            )
        out.append(text + ".")
    return out


def noise_sentences(results: Mapping, paper: PaperReference) -> list[str]:
    """Fig. 8: the final Γ_U per perception-noise σ against the paper's curve."""
    out = []
    for key, mean in results["noise"].items():
        ref = paper["noise"].get(key)
        ref_txt = (
            f"paper {ref['linking'][-1]:.2f} (band {ref['lower'][-1]:.2f}–{ref['upper'][-1]:.2f})"
            if ref
            else "paper: not reported"
        )
        if mean is None:
            out.append(f"- σ = {key} m: no data (not evaluated) — {ref_txt}.")
            continue
        ci = results["noise_ci95"][key]
        out.append(
            f"- σ = {key} m: {GAMMA_TXT} at step {ci['steps'][-1]} = {fmt.num(mean[-1])} "
            f"({fmt.ci(ci['lower'][-1], ci['upper'][-1])}, n = {ci['n']} episodes) vs {ref_txt}."
        )
    return out
