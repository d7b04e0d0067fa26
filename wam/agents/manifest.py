"""The manifest of the shipped policies (``reports/policies.json``): their names, reading it,
writing it (``write_manifest``, the chain) and checking the policies against it
(``check_manifest``, ``--check``).

No torch here: the deploy controller resolves a policy name before it knows whether the file
is an ONNX export (run without torch) or a torch zip. Checking a policy against its pin before
it is loaded is ``wam.agents.storage.verify_policy``.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

MODEL_FILE = "final_model.zip"
"""A run's final policy (written by ``wam.run``)."""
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


def sha256_file(path: str | Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with Path(path).open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


SHIPPING_RULE = "seed 0: the rule stated before training (the first seed, never the best score)"
NOT_BY_RULE = ("another seed than 0: chosen by its final evaluation among the seeds trained, "
               "not by the rule (issue #28 trains every seed)")
"""The ``rule`` a manifest record states for how its seed was chosen."""


def manifest_record(run_dir: str | Path, root: str | Path, name: str) -> dict[str, Any]:
    """The manifest record of a shipped run: its folder (relative to ``root``), the SHA-256 of
    its ``final_model.zip``, the scenario, observation, domain and seed of its ``config.yaml``
    and its training command without the machine's paths and layout
    (``wam.runs.identity.portable_command``).

    Args:
        run_dir: the run folder (below ``root``).
        root: the folder record paths are relative to (the repository).
        name: the record's name.

    Returns:
        A record with ``MANIFEST_FIELDS``.
    """
    from wam.config import load_run_config
    from wam.runs.identity import portable_command

    run_dir = Path(run_dir)
    cfg = load_run_config(run_dir / "config.yaml")
    summary = run_dir / "summary.json"
    command = json.loads(summary.read_text()).get("command", "") if summary.exists() else ""
    command = portable_command(command)
    return {"name": name, "run_dir": run_dir.resolve().relative_to(Path(root).resolve()).as_posix(),
            "sha256": sha256_file(run_dir / MODEL_FILE), "scenario": str(cfg.scenario.name),
            "obs": str(cfg.obs.name), "domain": str(cfg.domain.name), "seed": int(cfg.seed),
            "rule": SHIPPING_RULE if int(cfg.seed) == 0 else NOT_BY_RULE, "command": command}


def policy_name(run_dir: str | Path) -> str:
    """The name a shipped run is picked by: ``<scenario>-<domain>-<obs>`` (``-seed<n>`` unless
    seed 0), e.g. ``upright-wide-wl``; a run of the recipe (the paper's domain with the tie-free
    ``kernel`` graph, ``conf/config.yaml``) is ``<scenario>-recipe-<obs>``, so it is never
    mistaken for the paper protocol's ``<scenario>-paper-<obs>``."""
    from wam.config import load_run_config

    cfg = load_run_config(Path(run_dir) / "config.yaml")
    label = str(cfg.domain.name)
    if label == "paper" and str(cfg.env.laplacian_graph) == "kernel":
        label = "recipe"
    name = f"{cfg.scenario.name}-{label}-{cfg.obs.name}"
    return name if int(cfg.seed) == 0 else f"{name}-seed{int(cfg.seed)}"


def write_manifest(path: str | Path, runs: str | Path, root: str | Path) -> list[dict[str, Any]]:
    """Pin every ``final_model.zip`` below ``runs`` in the manifest ``path`` (atomically).

    Args:
        path: the manifest JSON to write.
        runs: the shipped runs folder; a record's name is ``policy_name`` of its run.
        root: the folder record paths are relative to.

    Returns:
        The records written.
    """
    from wam.files import atomic_write_json

    runs = Path(runs)
    records = [manifest_record(z.parent, root, policy_name(z.parent))
               for z in sorted(runs.rglob(MODEL_FILE))]
    atomic_write_json(Path(path), {"policies": records})
    return records


def check_manifest(path: str | Path, root: str | Path, runs: str | Path | None = None,
                   published: str | Path | None = None) -> list[str]:
    """Problems of the policies below ``runs`` against the manifest (empty list: all match).

    Every ``final_model.zip`` below ``runs`` must be listed and match its SHA-256; every listed
    policy must exist. Records name their run folder relative to ``root`` (the repository); when
    the shipped folder ``published`` was copied to ``runs``, pass both and records under
    ``published`` are looked up in the copy.

    Args:
        path: the manifest JSON.
        root: the folder record paths are relative to.
        runs: the folder to check (default: ``published``, or ``root``).
        published: the shipped runs folder ``runs`` is a copy of.

    Returns:
        One line per problem.
    """
    root = Path(root)
    published = Path(published) if published is not None else None
    runs = Path(runs) if runs is not None else (published or root)
    problems, listed = [], set()
    for record in read_manifest(path):
        where = root / record["run_dir"]
        if published is not None:
            try:
                where = runs / where.resolve().relative_to(published.resolve())
            except ValueError:
                problems.append(f"{record['name']}: {record['run_dir']} is not below {published}")
                continue
        zip_path = where / MODEL_FILE
        listed.add(zip_path.resolve())
        if not zip_path.is_file():
            problems.append(f"{record['name']}: {zip_path} is missing")
        elif (digest := sha256_file(zip_path)) != record["sha256"]:
            problems.append(f"{record['name']}: {zip_path} has sha256 {digest}, the manifest "
                            f"pins {record['sha256']}")
    for zip_path in sorted(runs.rglob(MODEL_FILE)):
        if zip_path.resolve() not in listed:
            problems.append(f"{zip_path} is not in the manifest {path}")
    return problems
