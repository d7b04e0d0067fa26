"""One process per run folder: an exclusive ``flock`` on ``<run>/.lock``.

The kernel drops the lock when its process ends in any way (also ``kill -9``), so a stale lock
file never blocks a rerun; the file holds the owner's pid for the message of the one refused.
"""

from __future__ import annotations

import fcntl
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

LOCK_FILE = ".lock"
BUSY_EXIT = 75
"""Exit code of a command refused because another process holds the run (EX_TEMPFAIL: try
again later)."""


class RunBusyError(RuntimeError):
    """Another process holds the run folder's lock."""


@contextmanager
def run_lock(run_dir: Path) -> Iterator[None]:
    """Hold the run folder's lock for the ``with`` block.

    Args:
        run_dir: an existing run folder.

    Raises:
        RunBusyError: another process holds it (one line naming the folder and the pid).
    """
    path = Path(run_dir) / LOCK_FILE
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            raise RunBusyError(f"{run_dir} is in use by another process (pid {owner}); "
                               "wait for it to finish, then rerun") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        os.close(fd)
