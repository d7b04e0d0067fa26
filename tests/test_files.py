"""wam.files: durable atomic writes leave the old file or the new one, never a temp file."""

from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path

import pytest

from wam import files
from wam.files import atomic_path, atomic_write_bytes, atomic_write_json, atomic_write_text


def test_writes_bytes_text_and_json_into_a_new_folder(tmp_path: Path) -> None:
    folder = tmp_path / "a" / "b"
    atomic_write_bytes(folder / "x.bin", b"\x00\x01")
    atomic_write_text(folder / "x.txt", "Γ_U ≥ 2\nline 2\n")
    atomic_write_json(folder / "x.json", {"a": 1, "nan": math.nan})
    assert (folder / "x.bin").read_bytes() == b"\x00\x01"
    assert (folder / "x.txt").read_bytes() == "Γ_U ≥ 2\nline 2\n".encode()
    text = (folder / "x.json").read_text()
    assert text.endswith("}\n") and text.startswith('{\n  "a": 1')
    assert json.loads(text)["a"] == 1
    assert sorted(p.name for p in folder.iterdir()) == ["x.bin", "x.json", "x.txt"]
    assert stat.S_IMODE((folder / "x.bin").stat().st_mode) == files.FILE_MODE


def test_json_default_converts_numpy_scalars(tmp_path: Path) -> None:
    np = pytest.importorskip("numpy")
    atomic_write_json(tmp_path / "x.json", {"v": np.float32(0.5), "i": np.int64(3)})
    assert json.loads((tmp_path / "x.json").read_text()) == {"v": 0.5, "i": 3.0}


def test_replaces_an_existing_file_only_after_the_new_content_is_synced(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "out.txt"
    path.write_text("old")
    events: list[str] = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd: int) -> None:
        events.append("fsync")
        real_fsync(fd)

    def replace(src: str | Path, dst: str | Path) -> None:
        src, dst = Path(src), Path(dst)
        assert dst == path and src.parent == path.parent and src != path
        assert path.read_text() == "old" and src.read_text() == "new"
        events.append("replace")
        real_replace(src, dst)

    monkeypatch.setattr(files.os, "fsync", fsync)
    monkeypatch.setattr(files.os, "replace", replace)
    atomic_write_text(path, "new")
    assert path.read_text() == "new"
    assert events[:2] == ["fsync", "replace"]
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_an_exception_leaves_the_old_file_and_no_temp_file(tmp_path: Path) -> None:
    path = tmp_path / "model.zip"
    path.write_bytes(b"old")
    with pytest.raises(RuntimeError, match="writer died"), atomic_path(path) as tmp:
        tmp.write_bytes(b"half")
        raise RuntimeError("writer died")
    assert path.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["model.zip"]


def test_unserialisable_json_writes_nothing(tmp_path: Path) -> None:
    path = tmp_path / "results.json"
    path.write_text("{}\n")
    with pytest.raises(ValueError):
        atomic_write_json(path, {"x": math.nan}, allow_nan=False)
    with pytest.raises(TypeError):
        atomic_write_json(path, {"x": object()}, default=None)
    assert path.read_text() == "{}\n"
    assert [p.name for p in tmp_path.iterdir()] == ["results.json"]


def test_atomic_path_keeps_the_suffix_in_the_same_folder(tmp_path: Path) -> None:
    target = tmp_path / "final_model.zip"
    with atomic_path(target) as tmp:
        assert tmp.parent == tmp_path and tmp.suffix == ".zip" and tmp.name.startswith(".")
        assert tmp.exists() and not target.exists()
        tmp.write_bytes(b"zip")
    assert target.read_bytes() == b"zip" and not tmp.exists()


RENAMES = ("os.replace(", "os.rename(", "mkstemp(", "NamedTemporaryFile(", ".rename(tmp",
           ".replace(path")
"""What a module renaming temporary files itself would call (``wam/files.py`` does, alone)."""


def test_no_module_but_files_renames_temporary_files() -> None:
    """Every durable write goes through ``wam.files`` (issue 27 §8: ``deploy/export.py`` and
    ``video.py`` used to write their own temporary file and rename it)."""
    package = Path(files.__file__).resolve().parent
    offenders = [f"{p.relative_to(package.parent)}: {needle}"
                 for p in sorted(package.rglob("*.py")) if p.name != "files.py" or
                 p.parent != package
                 for needle in RENAMES if needle in p.read_text(encoding="utf-8")]
    assert offenders == []
