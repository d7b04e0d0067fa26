"""The examples' rule (``wam.protocols.pictures.choose``, ``transport_pictures.choose_strips``)
on fake episode results: random placements by seed, the worst held, a failed one, captions
from the data."""

from __future__ import annotations

import math

from wam.protocols.pictures import Drawn, choose, image_name, rule, summary
from wam.protocols.transport_pictures import StripPicker, choose_strips, strip_why

SEED = 100


def drawn(*linkings: float) -> list[Drawn]:
    return [Drawn(SEED + k, g, g > 1.5) for k, g in enumerate(linkings)]


def test_choose_random_worst_held_and_first_failed() -> None:
    eps = drawn(1.83, 1.2, 1.52, 1.9, 0.9, 1.6)
    picks = choose(eps)
    assert [(p.kind, p.episode.seed) for p in picks] == [
        ("random", SEED), ("worst-held", SEED + 2), ("failed", SEED + 1)]
    assert [p.why for p in picks] == ["random placement, seed 100: Γ 1.83 held",
                                      "worst held of 6: Γ 1.52",
                                      "failed (2 of 6 failed): Γ 1.20"]
    assert summary(eps) == {"drawn": 6, "held": 4, "failed": 2}
    assert [image_name("slim", p) for p in picks] == ["slim", "slim-worst-held", "slim-failed"]


def test_choose_k_random_placements_are_the_first_k_by_seed() -> None:
    picks = choose(drawn(1.7, 1.8, 1.9, 1.6), k=2)
    assert [(p.kind, p.episode.seed) for p in picks] == [
        ("random", SEED), ("random-2", SEED + 1), ("worst-held", SEED + 3)]


def test_choose_merges_an_episode_chosen_twice_and_skips_missing_kinds() -> None:
    all_held = choose(drawn(1.6, 1.8))  # the first is also the worst held; none failed
    assert len(all_held) == 1 and all_held[0].kind == "random"
    assert all_held[0].why == "random placement, seed 100: Γ 1.60 held; also the worst held of 2"
    none_held = choose(drawn(1.0, 0.5))
    assert [p.kind for p in none_held] == ["random"]
    assert none_held[0].why.endswith("Γ 1.00 failed; also the failed (2 of 2 failed)")


def test_rule_names_its_numbers() -> None:
    text = rule(20, 1, 4_000_000)
    assert "20 deterministic episodes (seeds 4000000–4000019)" in text
    assert "shown: the first (a random placement)," in text
    assert "the first 2 (random placements)" in rule(20, 2, 0)


def _row(body: str, k: int, held: int, linking: float = 1.7, moved: float = 1.0) -> dict:
    return {"body": body, "episode": k, "held": held, "final_linking": linking,
            "robot_displacement": moved}


def test_strips_are_the_first_held_and_the_first_not_held_transported() -> None:
    rows = [_row("standard", 0, 0, moved=math.nan),  # unstable: never transported
            _row("standard", 1, 0, 1.54), _row("standard", 2, 1, 1.92), _row("slim", 0, 1)]
    chosen = choose_strips(rows)
    assert list(chosen) == ["held", "not held"]
    assert chosen["held"]["episode"] == 2 and chosen["not held"]["episode"] == 1
    assert strip_why("held", chosen["held"], rows) == (
        "first held (2 of 3 held): standard body, episode 2, Γ 1.92")
    assert strip_why("not held", chosen["not held"], rows) == (
        "first not held (1 of 3 not held): standard body, episode 1, Γ 1.54")
    assert list(choose_strips([r for r in rows if r["held"]])) == ["held"]


def test_strip_picker_keeps_the_first_of_each_kind() -> None:
    picker = StripPicker()
    frames = [(0.0, None)]
    picker.offer(_row("standard", 0, 1), frames)  # type: ignore[arg-type]
    picker.offer(_row("standard", 1, 1), frames)  # type: ignore[arg-type]
    assert picker.wants() and picker.strips["held"][0]["episode"] == 0
    picker.offer(_row("standard", 2, 0, moved=math.nan), frames)  # type: ignore[arg-type]
    assert picker.wants()
    picker.offer(_row("standard", 3, 0), frames)  # type: ignore[arg-type]
    assert not picker.wants() and picker.strips["not held"][0]["episode"] == 3
