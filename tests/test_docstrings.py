"""One docstring style: Google (``Args:``, ``Returns:``, ``Raises:``), not reST or numpy fields."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "wam"
REST_FIELD = re.compile(r"^\s*:(param|type|returns?|rtype|raises?)\b[^:]*:", re.MULTILINE)
NUMPY_HEADING = re.compile(r"^\s*(Parameters|Returns|Raises|Attributes|Examples|Notes|See Also|"
                           r"Public API|Conventions)\n\s*-{3,}\s*$", re.MULTILINE)


def docstrings(path: Path) -> list[tuple[int, str]]:
    """Every docstring of the module at ``path`` (module, classes, functions) with its line."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    nodes = [tree, *(n for n in ast.walk(tree)
                     if isinstance(n, ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef))]
    out = []
    for node in nodes:
        doc = ast.get_docstring(node, clean=False)
        if doc:
            out.append((getattr(node, "lineno", 1), doc))
    return out


def _offenders(pattern: re.Pattern[str]) -> list[str]:
    return [f"{path.relative_to(PACKAGE.parent)}:{line}"
            for path in sorted(PACKAGE.rglob("*.py"))
            for line, doc in docstrings(path) if pattern.search(doc)]


@pytest.mark.parametrize("pattern", [REST_FIELD, NUMPY_HEADING], ids=["rest", "numpy"])
def test_no_other_docstring_style(pattern: re.Pattern[str]) -> None:
    assert _offenders(pattern) == []


def test_the_check_sees_both_styles(tmp_path: Path) -> None:
    module = tmp_path / "m.py"
    module.write_text('def f(x):\n    """Do.\n\n    :param x: a value.\n    """\n\n\n'
                      'def g(x):\n    """Do.\n\n    Parameters\n    ----------\n'
                      '    x : int\n    """\n')
    found = [doc for _, doc in docstrings(module)]
    assert REST_FIELD.search(found[0]) and not REST_FIELD.search(found[1])
    assert NUMPY_HEADING.search(found[1]) and not NUMPY_HEADING.search(found[0])
