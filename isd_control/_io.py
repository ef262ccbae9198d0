"""Atomic file writes: a temporary file in the same folder, then an atomic rename."""

import os
import tempfile

__all__ = ["atomic_write_bytes", "atomic_write_text", "umask", "pid_alive", "nearest_existing"]


def nearest_existing(path):
    """The path itself if it exists, else its nearest existing ancestor (where folders that
    are still missing would be created)."""
    probe = os.path.abspath(os.fspath(path))
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    return probe


def pid_alive(pid):
    """Whether a process of this id exists (a leftover of a dead writer can be removed)."""
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def umask():
    """The process's file-creation mask (read without changing it for long)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path, data):
    """Write `data` to `path` so that a reader sees either the old file or the whole new one.

    The file gets the permissions of an ordinary new file (0666 less the umask), not the
    0600 of a temporary file.
    """
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".tmp_")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fchmod(f.fileno(), 0o666 & ~umask())
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def atomic_write_text(path, text):
    """Text version of :func:`atomic_write_bytes` (UTF-8)."""
    atomic_write_bytes(path, text.encode("utf-8"))
