"""Reference numbers reported in Yuan et al., ICRA 2019, shipped as a data file.

The values were extracted once from the paper's LaTeX source by
``tools/extract_paper_reference.py``; the package only reads the bundled JSON so that reports
never depend on the paper being present at run time.
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path
from typing import Any

REFERENCE_PATH = Path(__file__).with_name("paper_reference.json")

PaperReference = dict[str, Any]


@lru_cache(maxsize=1)
def _load_cached(path: str) -> str:
    return Path(path).read_text(encoding="utf-8")


def load_paper_reference(path: str | Path | None = None) -> PaperReference:
    """Load the paper's Table II, Fig. 6b and Fig. 8 numbers (success in percent).

    Returns a fresh dict on every call so callers may mutate it freely.
    """
    return json.loads(_load_cached(str(path or REFERENCE_PATH)))
