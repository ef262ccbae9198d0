"""File safety: atomic writes (a temporary file in the same folder, then an atomic rename)
and reads that never follow a link, never block on a pipe and never read more than expected."""

import errno
import fcntl
import hashlib
import os
import stat
import tempfile

__all__ = ["atomic_write_bytes", "atomic_write_text", "umask", "pid_alive", "nearest_existing",
           "NotRegularFile", "open_regular", "read_regular", "sha256_of_file"]

_BLOCK = 1 << 20                     # bytes read at a time when hashing


class NotRegularFile(OSError):
    """A path holds something other than a regular file of the size expected (a link, a
    pipe, a device, a folder, or too many bytes); `what` says which."""

    def __init__(self, path, what):
        super().__init__(f"{os.path.basename(path)} is {what}")
        self.path, self.what = path, what


def _kind(mode):
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISLNK, "a symbolic link"),
                       (stat.S_ISFIFO, "a named pipe"), (stat.S_ISSOCK, "a socket"),
                       (stat.S_ISCHR, "a device"), (stat.S_ISBLK, "a device")):
        if test(mode):
            return name
    return "not a regular file"


def open_regular(path, flags=os.O_RDONLY, mode=0o666):
    """A descriptor (and its ``fstat``) of the regular file at `path`: never through a
    link, never blocking on a named pipe or a device.

    Raises
    ------
    FileNotFoundError
        Nothing is there.
    NotRegularFile
        Something else is there (a link, pipe, device or folder), named in ``what``.
    """
    try:
        fd = os.open(path, flags | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, mode)
    except OSError as err:
        if err.errno in (errno.ELOOP, errno.EMLINK):
            raise NotRegularFile(path, "a symbolic link") from None
        if err.errno in (errno.EISDIR, errno.ENXIO, errno.ENODEV, errno.EOPNOTSUPP):
            try:
                what = _kind(os.lstat(path).st_mode)
            except OSError:
                raise err from None
            raise NotRegularFile(path, what) from None
        raise
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        os.close(fd)
        raise NotRegularFile(path, _kind(st.st_mode))
    fcntl.fcntl(fd, fcntl.F_SETFL, fcntl.fcntl(fd, fcntl.F_GETFL) & ~os.O_NONBLOCK)
    return fd, st


def read_regular(path, limit):
    """The bytes of the regular file at `path`, of at most `limit` bytes (else
    :class:`NotRegularFile`); see :func:`open_regular`."""
    fd, st = open_regular(path)
    with os.fdopen(fd, "rb") as f:
        if st.st_size > limit:
            raise NotRegularFile(path, f"a file of {st.st_size} bytes (at most {limit} expected)")
        data = f.read(limit + 1)
    if len(data) > limit:
        raise NotRegularFile(path, f"a file growing beyond {limit} bytes")
    return data


def sha256_of_file(path, hasher=None):
    """SHA-256 hex digest of the regular file at `path`, read in blocks (bounded memory);
    `hasher` (a ``hashlib`` object, possibly seeded) is updated instead of a new one."""
    h = hasher if hasher is not None else hashlib.sha256()
    fd, _ = open_regular(path)
    with os.fdopen(fd, "rb") as f:
        for block in iter(lambda: f.read(_BLOCK), b""):
            h.update(block)
    return h.hexdigest()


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
    0600 of a temporary file. The temporary file is created exclusively under a random
    name (never through a planted link), and the rename replaces whatever is at `path`
    (a link is replaced, not followed).
    """
    atomic_write_stream(path, lambda f: f.write(data))


def atomic_write_stream(path, write):
    """:func:`atomic_write_bytes` for content written piece by piece: ``write(f)`` writes
    into the temporary file object `f` (a large array streamed, never whole in memory)."""
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".tmp_")
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fchmod(f.fileno(), 0o666 & ~umask())
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.lexists(tmp):
            os.remove(tmp)
        raise


def atomic_write_text(path, text):
    """Text version of :func:`atomic_write_bytes` (UTF-8)."""
    atomic_write_bytes(path, text.encode("utf-8"))
