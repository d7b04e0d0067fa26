"""Durable atomic file writes: the one way every module of wam writes a result file.

A write goes to a temporary file in the target's own folder (so the final rename stays on one
file system), is flushed and ``os.fsync``-ed, then ``os.replace``-d onto the target, and the
folder is fsync-ed so the rename itself survives a crash. A reader therefore sees the old file
or the new one, never half of one; on any exception the temporary file is removed and the target
is left as it was.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

FILE_MODE = 0o644
"""Permissions of a written file (``mkstemp`` alone would give ``0o600``)."""


def _fsync_dir(folder: Path) -> None:
    """Flush a folder's entries (the rename) to disk; a no-op where folders cannot be opened."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path to write ``path``'s new content to; published on a clean exit.

    For writers that need a file name of their own (``model.save``, ``np.savez``, a CSV
    writer): the temporary file is in the same folder and ends with the target's suffix (some
    writers append a suffix otherwise). On a clean exit it is fsync-ed and renamed onto ``path``;
    on an exception it is removed and ``path`` is untouched.

    Args:
        path: the file to (re)place; its folder is created if missing.

    Yields:
        The temporary path (it exists, empty, when the block starts).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                                suffix=f".tmp{path.suffix}")
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, FILE_MODE)
        with tmp.open("rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    _fsync_dir(path.parent)


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Replace ``path`` durably and atomically by ``data``.

    Args:
        path: the file to write (its folder is created if missing).
        data: the complete new content.
    """
    with atomic_path(path) as tmp, tmp.open("wb") as fh:
        fh.write(data)


def atomic_write_text(path: str | Path, text: str) -> None:
    """Replace ``path`` durably and atomically by ``text`` in UTF-8.

    Args:
        path: the file to write (its folder is created if missing).
        text: the complete new content (written as is: no newline translation).
    """
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path: str | Path, data: Any, *,
                      default: Callable[[Any], Any] | None = float,
                      allow_nan: bool = True) -> None:
    """Replace ``path`` durably and atomically by ``data`` as indented JSON and a newline.

    Args:
        path: the file to write (its folder is created if missing).
        data: a JSON-serialisable value.
        default: converter of values ``json`` cannot serialise (default ``float``, for numpy
            scalars).
        allow_nan: whether NaN and infinities may be written (as ``json`` does by default);
            ``False`` raises ``ValueError`` before anything is written.
    """
    text = json.dumps(data, indent=2, default=default, allow_nan=allow_nan) + "\n"
    atomic_write_text(path, text)
