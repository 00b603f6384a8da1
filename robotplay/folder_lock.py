"""One process per experiment folder: an exclusive ``flock`` on ``DIR/.robotplay.lock``,
held until the command ends (:func:`release_all`) or the process does: the operating system
releases it even on ``kill -9``. A second process on the same folder is refused before it
writes anything."""

from __future__ import annotations

import fcntl
import os
import sys
import time
from pathlib import Path

LOCKFILE = ".robotplay.lock"
_held: dict[Path, int] = {}  # folder -> open descriptor, kept until the process exits


class FolderInUse(Exception):
    """Another process holds the folder."""


def lock_folder(d: str | Path) -> Path:
    """Take ``d``'s lock for this process (``d`` must exist); idempotent. Raises
    :class:`FolderInUse` naming the holder's process id and start time."""
    d = Path(d).resolve()
    if d in _held:
        return d / LOCKFILE
    path = d / LOCKFILE
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(fd, 512, 0).decode(errors="replace").strip() or "another process"
        os.close(fd)
        raise FolderInUse(f"{d} is in use by {holder}") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, (f"process {os.getpid()} (started "
                   f"{time.strftime('%Y-%m-%d %H:%M:%S', time.localtime())}: "
                   f"{' '.join(sys.argv[:3])[:200]})\n").encode(), 0)
    _held[d] = fd
    return path


def unlock_folder(d: str | Path) -> None:
    """Release ``d``'s lock early (tests; a process that ends releases it anyway)."""
    fd = _held.pop(Path(d).resolve(), None)
    if fd is not None:
        os.close(fd)


def release_all() -> None:
    """Release every folder this process holds (the end of a command)."""
    for d in list(_held):
        unlock_folder(d)
