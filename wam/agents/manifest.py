"""The manifest of the shipped policies (``reports/policies.json``) and their names.

No torch here: the deploy controller resolves a policy name before it knows whether the file
is an ONNX export (run without torch) or a torch zip.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

MANIFEST_FIELDS = ("name", "run_dir", "sha256", "scenario", "obs")
SHIPPED_MANIFEST = Path(__file__).resolve().parents[2] / "reports" / "policies.json"
"""The manifest of the policies shipped with the repository (``reports/policies.json``)."""


def read_manifest(path: str | Path) -> list[dict[str, Any]]:
    """The records of a shipped-policy manifest (``{"policies": [record, ...]}``).

    Args:
        path: the manifest JSON.

    Returns:
        The records; each has at least ``MANIFEST_FIELDS`` (extra fields are kept).

    Raises:
        ValueError: malformed manifest (one line).
    """
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise ValueError(f"{path}: cannot read the policy manifest ({err})") from None
    records = data.get("policies") if isinstance(data, dict) else None
    if not isinstance(records, list):
        raise ValueError(f"{path}: expected {{\"policies\": [...]}}")
    for i, record in enumerate(records):
        missing = [f for f in MANIFEST_FIELDS if not isinstance(record, dict) or f not in record]
        if missing:
            raise ValueError(f"{path}: policies[{i}] lacks {missing[0]!r}; required: "
                             f"{', '.join(MANIFEST_FIELDS)}")
    return records


def resolve_policy(name_or_path: str | Path, manifest: str | Path = SHIPPED_MANIFEST) -> Path:
    """A run folder, zip or ``.onnx`` file as given, or the run folder of a shipped policy's
    name in ``manifest``.

    Raises:
        ValueError: neither an existing path nor a listed name (one line, with the names).
    """
    path = Path(name_or_path)
    if path.exists() or path.suffix or len(path.parts) > 1:
        return path  # a path (a missing one fails where it is opened, naming the file)
    records = read_manifest(manifest) if Path(manifest).exists() else []
    for record in records:
        if record["name"] == str(name_or_path):
            return Path(manifest).resolve().parent.parent / record["run_dir"]
    names = ", ".join(r["name"] for r in records) or "none"
    raise ValueError(f"policy={str(name_or_path)!r} is neither a path nor a shipped policy; "
                     f"allowed: a run folder, a .zip or .onnx file, or one of: {names}")
