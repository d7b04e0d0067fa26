"""A policy's SHA-256 is checked before it is loaded (``wam.agents.storage.verify_policy``):
against ``reports/policies.json`` for a shipped run, against ``summary.json``'s
``model_sha256`` (recorded by ``wam.run``) for any other run; a mismatch is refused with one line
naming the file, a run without any pin loads with a note that nothing was verified."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from wam.agents import storage
from wam.agents.manifest import SHIPPED_MANIFEST, read_manifest, resolve_policy
from wam.agents.storage import (
    MANIFEST,
    MODEL_FILE,
    MODEL_SHA_KEY,
    SUMMARY,
    UNVERIFIED,
    PolicyFileError,
    PolicyHashError,
    load_run_policy,
    pinned_sha256,
    sha256_file,
    verify_policy,
)

if TYPE_CHECKING:
    from conftest import Cli, TinyRun

SHIPPED = "upright-paper-wl"


@pytest.fixture(scope="module")
def shipped_dir() -> Path:
    run = resolve_policy(SHIPPED)
    if not (run / MODEL_FILE).is_file():
        pytest.skip(f"the shipped policy {SHIPPED} is not in this checkout")
    return run


def _copy(run: Path, where: Path, *, sha: str | None) -> Path:
    """A copy of a run folder's config, model and summary; ``sha`` recorded in the summary."""
    where.mkdir(parents=True)
    for name in ("config.yaml", MODEL_FILE):
        shutil.copy(run / name, where / name)
    summary = json.loads((run / "summary.json").read_text())
    summary.pop(MODEL_SHA_KEY, None)
    if sha is not None:
        summary[MODEL_SHA_KEY] = sha
    (where / "summary.json").write_text(json.dumps(summary))
    return where


def _tamper(zip_path: Path) -> None:
    """Flip one byte in the middle of the file (the zip may still open: the hash must catch it)."""
    data = bytearray(zip_path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    zip_path.write_bytes(bytes(data))


def test_every_shipped_policy_matches_the_manifest() -> None:
    records = read_manifest(SHIPPED_MANIFEST)
    present = [r for r in records
               if (SHIPPED_MANIFEST.parent.parent / r["run_dir"] / MODEL_FILE).is_file()]
    if not present:
        pytest.skip("no shipped policy in this checkout")
    for record in present:
        zip_path = resolve_policy(record["name"]) / MODEL_FILE
        digest, kind, where = pinned_sha256(zip_path)
        assert (digest, kind) == (record["sha256"], MANIFEST) and record["name"] in where
        assert verify_policy(zip_path) == MANIFEST


def test_the_shipped_policy_loads_by_name(shipped_dir: Path, capsys) -> None:
    cfg, model = load_run_policy(resolve_policy(SHIPPED))
    assert str(cfg.obs.name) == "wl" and model.policy is not None
    assert "note:" not in capsys.readouterr().err  # verified, nothing to say


def test_a_shipped_run_is_pinned_by_the_manifest_not_its_summary(shipped_dir: Path,
                                                                 tmp_path: Path,
                                                                 monkeypatch) -> None:
    """A tampered shipped file is refused, even if its summary.json claimed the new bytes."""
    repo = tmp_path / "repo"
    run = _copy(shipped_dir, repo / "reports" / "runs" / "r" / "seed=0", sha=None)
    manifest = repo / "reports" / "policies.json"
    record = next(r for r in read_manifest(SHIPPED_MANIFEST) if r["name"] == SHIPPED)
    manifest.write_text(json.dumps({"policies": [
        {**record, "run_dir": "reports/runs/r/seed=0"}]}))
    assert verify_policy(run / MODEL_FILE, manifest) == MANIFEST
    _tamper(run / MODEL_FILE)
    summary = json.loads((run / "summary.json").read_text())
    (run / "summary.json").write_text(json.dumps({**summary,
                                                  MODEL_SHA_KEY: sha256_file(run / MODEL_FILE)}))
    with pytest.raises(PolicyHashError) as info:
        verify_policy(run / MODEL_FILE, manifest)
    message = str(info.value)
    assert "\n" not in message and str(run / MODEL_FILE) in message
    assert record["sha256"] in message and str(manifest) in message
    monkeypatch.setattr(storage, "SHIPPED_MANIFEST", manifest)  # the default manifest
    with pytest.raises(PolicyHashError):
        load_run_policy(run)


def test_a_run_folder_is_pinned_by_its_summary(shipped_dir: Path, tmp_path: Path) -> None:
    run = _copy(shipped_dir, tmp_path / "run", sha=sha256_file(shipped_dir / MODEL_FILE))
    assert verify_policy(run / MODEL_FILE) == SUMMARY
    cfg, model = load_run_policy(run)
    assert model.policy is not None
    _tamper(run / MODEL_FILE)
    with pytest.raises(PolicyHashError, match=rf"^{re.escape(str(run / MODEL_FILE))}: sha256 "
                                              r"[0-9a-f]{64} differs from [0-9a-f]{64}"):
        load_run_policy(run)
    with pytest.raises(PolicyHashError) as info:
        load_run_policy(run)
    assert str(run / "summary.json") in str(info.value) and "\n" not in str(info.value)
    assert isinstance(info.value, PolicyFileError)  # every caller's one-line error path


def test_a_run_without_a_recorded_hash_loads_unverified(shipped_dir: Path, tmp_path: Path,
                                                        capsys) -> None:
    run = _copy(shipped_dir, tmp_path / "old", sha=None)
    assert pinned_sha256(run / MODEL_FILE) is None
    assert verify_policy(run / MODEL_FILE) == UNVERIFIED
    assert capsys.readouterr().err == ""
    _, model = load_run_policy(run)  # loads as before, then says nothing was verified
    assert model.policy is not None
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"note: {run / MODEL_FILE}:")
    assert "unverified" in err


def test_a_policy_that_fails_to_load_is_one_error_line_not_a_note(shipped_dir: Path,
                                                                  tmp_path: Path,
                                                                  capsys) -> None:
    run = _copy(shipped_dir, tmp_path / "broken", sha=None)
    (run / MODEL_FILE).write_bytes(b"not a zip")
    with pytest.raises(PolicyFileError, match="not a readable zip"):
        load_run_policy(run)
    assert capsys.readouterr().err == ""


def test_the_deploy_controller_refuses_a_tampered_policy(shipped_dir: Path,
                                                         tmp_path: Path) -> None:
    from wam.deploy import HoldingController

    run = _copy(shipped_dir, tmp_path / "run", sha=sha256_file(shipped_dir / MODEL_FILE))
    assert HoldingController.load(run).scenario == "upright"
    _tamper(run / MODEL_FILE)
    with pytest.raises(PolicyHashError, match=re.escape(str(run / MODEL_FILE))):
        HoldingController.load(run)
    with pytest.raises(PolicyHashError):
        HoldingController.load(run / MODEL_FILE)  # the zip itself, config beside it


def test_training_records_the_hash_of_the_final_model(tiny_run: TinyRun) -> None:
    summary = json.loads((tiny_run.run_dir / "summary.json").read_text())
    assert summary[MODEL_SHA_KEY] == sha256_file(tiny_run.run_dir / MODEL_FILE)
    assert verify_policy(tiny_run.run_dir / MODEL_FILE) == SUMMARY


def test_evaluate_refuses_a_tampered_policy_in_one_line(shipped_dir: Path, tmp_path: Path,
                                                        cli: Cli) -> None:
    run = _copy(shipped_dir, tmp_path / "run", sha=sha256_file(shipped_dir / MODEL_FILE))
    _tamper(run / MODEL_FILE)
    proc = cli("evaluate", f"run_dir='{run}'", "protocols=[success]", "batches=1",
               "episodes=1", "n_envs=1", "vec_env=dummy", timeout=180)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and str(run / MODEL_FILE) in lines[0] and "sha256" in lines[0]
    assert not (run / "eval" / "success.csv").exists()
