"""README.md from its template and data files: placeholders, sections, targets, findings."""

from __future__ import annotations

import string
from pathlib import Path

import pytest

from wam.report import readme, targets


def _placeholders(template: str) -> set[str]:
    return set(string.Template(template).get_identifiers())


def test_every_section_is_placed_and_every_placeholder_has_a_section() -> None:
    template = readme.TEMPLATE.read_text(encoding="utf-8")
    assert _placeholders(template) == set(readme.SECTIONS)


def test_render_expands_blocks_and_inline_placeholders() -> None:
    sections = {
        "two": lambda ctx: ["line a", "line b", ""],
        "none": lambda ctx: [],
        "word": lambda ctx: ["W+L"],
    }
    text = readme.render("# T ($word)\n\n${two}\n${none}\n$none\nend", None, sections)  # type: ignore[arg-type]
    assert text == "# T (W+L)\n\nline a\nline b\n\nend"


def test_render_names_an_unknown_placeholder() -> None:
    with pytest.raises(KeyError, match="nope"):
        readme.render("${nope}", None, {})  # type: ignore[arg-type]


def test_a_section_cannot_be_registered_twice() -> None:
    with pytest.raises(ValueError, match="defined twice"):
        readme.section("fig6a")(lambda ctx: [])


def test_targets_and_findings_come_from_the_data_files(tmp_path: Path) -> None:
    (tmp_path / "t.yaml").write_text(
        "numbers:\n  - label: x\n    path: [a, -1]\n    goal: 2\n    finding: f.md\n"
        "orderings: []\n")
    (tmp_path / "f.md").write_text("# the x target\n\nfirst line\nsecond line\n")
    found = targets.load_targets(tmp_path / "t.yaml")
    assert found.numbers == (targets.NumberTarget("x", ("a", -1), 2.0, "f.md"),)
    assert targets.load_finding("f.md", tmp_path) == ("the x target", "first line second line")
    missed = "\n".join(targets.section({"a": [3.0, 1.0]}, found, tmp_path))
    assert "| x | ≥ 2.00 | 1.00 | missed |" in missed
    assert "- the x target: first line second line" in missed
    met = "\n".join(targets.section({"a": [2.5]}, found, tmp_path))
    assert "| x | ≥ 2.00 | 2.50 | met |" in met and "causes" not in met


def test_a_finding_without_a_title_line_is_refused(tmp_path: Path) -> None:
    (tmp_path / "f.md").write_text("no title\n")
    with pytest.raises(ValueError, match="first line"):
        targets.load_finding("f.md", tmp_path)
