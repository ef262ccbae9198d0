"""The disk store of a sweep: complete or absent, verified when read, one sweep per store.

A store is a folder:

* ``sweep.json``: the metadata (format version, package version, the sweep's
  fingerprint and its description), created once and exclusively (a hard
  link of a finished temporary file: of two processes starting together,
  exactly one creates it; the other finds it and is refused if its sweep
  differs).
* ``chunk_NNNNNN.npy``: one array per finished chunk (the ``.npy`` bytes), followed by
  its seal: the 32-byte SHA-256 of the sweep's fingerprint, the chunk's index and
  those bytes. A chunk moved to another position or another store, or edited with
  a seal recomputed without both, does not match.
* ``result_<name>.npy``: the assembled results, memory-mapped by readers, with
  their SHA-256 (bound to the fingerprint and the name) in ``results.json``,
  which is removed whenever a chunk changes.
* ``.lock``: every write happens while holding an exclusive ``flock`` on it
  (released by the kernel if the process dies, so it is never stale).
* ``.writer-<token>``: one per live writer, ``flock``-ed by it for its life;
  ``chunk_NNNNNN.claim``: a chunk being computed, naming its writer's token (and,
  for people, its pid and host). A claim is alive exactly while its writer's
  file is locked, so a dead writer's claim is never mistaken for a live one when
  its pid has been reused, and two writers of the same sweep share the chunks.

Every file is written beside its final name (a fresh, exclusively created
temporary file) and renamed; since writes happen only under the lock, a
temporary file found while holding it is left over from a killed run and is
removed. Nothing is ever written through a link: files are read with
``O_NOFOLLOW``, only if they are regular files of the size expected, so a link,
a named pipe, a device or a folder in a file's place is damage, named, and
either recomputed (files the store can replace) or refused (folders, the lock).
A chunk whose bytes do not match its seal is never used: it is recomputed,
with a :class:`StoreWarning` naming the file. A store with chunks but no valid
metadata is refused. The results are written with plain writes into
preallocated space, so a full disk is an error naming the store and the space
needed, and the store stays resumable. The store's work is constant per chunk
and its memory bounded by a chunk (files are hashed in blocks).
"""

import contextlib
import errno
import fcntl
import hashlib
import io
import json
import os
import re
import secrets
import socket
import stat
import tempfile
import warnings

import numpy as np

from .._io import (NotRegularFile, atomic_write_bytes, atomic_write_text, open_regular,
                   read_regular, sha256_of_file, umask)
from .._version import __version__
from ..errors import ParameterError

__all__ = ["ChunkStore", "StoreWarning", "STORE_FORMAT"]

#: Version of the store layout; part of every fingerprint, so that a store written by
#: another layout (or another package version) is never resumed.
STORE_FORMAT = 3

_META, _RESULTS, _LOCK, _WRITER = "sweep.json", "results.json", ".lock", ".writer-"
_CHUNK_RE = re.compile(r"chunk_(\d{6,})\.npy\Z")
_SEAL = 32                           # bytes of the digest that ends a chunk file
_TOKEN = re.compile(r"[0-9a-f]{32}\Z")
_SMALL = 1 << 20                     # largest metadata or claim file read [bytes]
_NPY_SLACK = 1 << 12                 # room for a .npy header beyond the data [bytes]


class StoreWarning(UserWarning):
    """A damaged file in a store was found and is being recomputed, or a sweep waits.

    Examples
    --------
    >>> issubclass(StoreWarning, UserWarning)
    True
    """


def _bound(fingerprint, what, data=b""):
    """SHA-256 hasher seeded with the sweep's fingerprint and the file's place in it."""
    h = hashlib.sha256(f"isd_control store {fingerprint} {what}\n".encode())
    h.update(data)
    return h


def _npy_header(total):
    """The .npy header of a flat float64 array of `total` elements (format 1.0)."""
    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        buf, {"descr": np.lib.format.dtype_to_descr(np.dtype("<f8")), "fortran_order": False,
              "shape": (total,)})
    return buf.getvalue()


def _write_all(fd, data):
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


class ChunkStore:
    """One sweep's chunks on disk (see the module docstring for the layout).

    Parameters
    ----------
    path : str
        The store folder (created if needed).
    fingerprint : str
        Hex digest of everything that changes the values (format and package
        version included by the caller through :meth:`fingerprint_of`).
    description : dict
        JSON-serializable description of the sweep, kept in the metadata.
    names : sequence of str
        The quantities, in the order of a chunk's columns.

    Raises
    ------
    ParameterError
        Naming ``store``: the path is a file, holds another sweep, has chunks
        without valid metadata, holds a folder, link or special file where the
        store keeps its lock, or cannot be written.

    Notes
    -----
    A store used for writing registers its writer; :meth:`close` (or leaving a
    ``with`` block) ends the registration, and a killed process's registration
    ends with it.

    Examples
    --------
    >>> import tempfile, numpy as np
    >>> with ChunkStore(tempfile.mkdtemp(), "f" * 64, {"demo": 1}, ["x"]) as st:
    ...     st.save(0, np.ones((3, 1))); st.completed()
    {0}
    >>> st.load(0).ravel().tolist()
    [1.0, 1.0, 1.0]
    """

    def __init__(self, path, fingerprint, description, names):
        self.path = os.fspath(path)
        self.fingerprint, self.names = fingerprint, list(names)
        self._depth, self._token, self._writer_fd, self._lock_fd = 0, None, None, None
        self._pid = os.getpid()
        if os.path.lexists(self.path) and not os.path.isdir(self.path):
            raise ParameterError("store", self.path, "is an existing file; give a folder")
        try:
            os.makedirs(self.path, exist_ok=True)
        except OSError as err:
            raise ParameterError("store", self.path, f"cannot be created ({err.strerror})") from None
        if not os.access(self.path, os.W_OK | os.X_OK):
            raise ParameterError("store", self.path, "is not writable")
        with self.lock(), self._space(_SMALL):
            self._clean_stale()
            self._open_metadata(description)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        for fd in (getattr(self, "_writer_fd", None), getattr(self, "_lock_fd", None)):
            if fd is not None:
                os.close(fd)                   # a registration ends; cleaned up later

    def close(self):
        """End this writer's registration (its claims are released) and close the lock
        (idempotent; the store can still be used, and registers again when it claims)."""
        if self._writer_fd is not None:
            with self.lock():
                for name in os.listdir(self.path):
                    if name.endswith(".claim") and \
                            self._claim_owner(os.path.join(self.path, name)) == self._token:
                        self._remove(os.path.join(self.path, name))
                self._remove(os.path.join(self.path, _WRITER + self._token))
                os.close(self._writer_fd)
                self._writer_fd, self._token = None, None
        if self._lock_fd is not None and not self._depth:
            os.close(self._lock_fd)
            self._lock_fd = None

    @staticmethod
    def fingerprint_of(description):
        """SHA-256 of a description, with the store format and package version added.

        Examples
        --------
        >>> a = ChunkStore.fingerprint_of({"x": 1})
        >>> a == ChunkStore.fingerprint_of({"x": 1}), a == ChunkStore.fingerprint_of({"x": 2})
        (True, False)
        """
        full = {"store_format": STORE_FORMAT, "package_version": __version__, **description}
        return hashlib.sha256(json.dumps(full, sort_keys=True, default=str).encode()).hexdigest()

    # -- files -----------------------------------------------------------------
    def _file(self, name):
        return os.path.join(self.path, name)

    def _refuse(self, path, what):
        raise ParameterError("store", self.path, f"holds {what} at {os.path.basename(path)}, "
                             "where the store keeps a file of its own; move it away")

    def _remove(self, path):
        """Remove a file (or a link, pipe, device node: never what it points to); a folder
        in its place is not the store's and is refused."""
        try:
            if stat.S_ISDIR(os.lstat(path).st_mode):
                self._refuse(path, "a folder")
            os.remove(path)
        except FileNotFoundError:
            pass

    def _replaceable(self, path):
        """Check that a file the store is about to replace is not a folder."""
        with contextlib.suppress(FileNotFoundError):
            if stat.S_ISDIR(os.lstat(path).st_mode):
                self._refuse(path, "a folder")

    @contextlib.contextmanager
    def _space(self, need):
        """A full disk becomes an error naming the store and the space needed."""
        try:
            yield
        except OSError as err:
            if err.errno not in (errno.ENOSPC, errno.EDQUOT):
                raise
            free = os.statvfs(self.path)
            raise ParameterError(
                "store", self.path, f"has no space left on its file system ({need} bytes needed, "
                f"{free.f_bavail * free.f_frsize} free); free some and run again: the "
                "finished chunks are kept") from None

    def _after_fork(self):
        """In a forked child, the inherited descriptors share the parent's locks (a flock
        belongs to the open file, not the process): drop them, and open its own."""
        if os.getpid() != self._pid:
            for fd in (self._lock_fd, self._writer_fd):
                if fd is not None:
                    os.close(fd)               # (the parent's locks stay: it has its own)
            self._lock_fd = self._writer_fd = self._token = None
            self._depth, self._pid = 0, os.getpid()

    # -- locking and housekeeping --------------------------------------------
    @contextlib.contextmanager
    def lock(self):
        """Hold the store's exclusive lock (a blocking ``flock``; re-entrant in one store object)."""
        if self._depth:
            self._depth += 1
            try:
                yield
            finally:
                self._depth -= 1
            return
        self._after_fork()
        if self._lock_fd is None:               # opened once, kept until close()
            path = self._file(_LOCK)
            try:
                self._lock_fd, _ = open_regular(path, os.O_RDWR | os.O_CREAT)
            except NotRegularFile as err:
                self._refuse(path, err.what)
        fcntl.flock(self._lock_fd, fcntl.LOCK_EX)
        self._depth = 1
        try:
            yield
        finally:
            self._depth = 0
            fcntl.flock(self._lock_fd, fcntl.LOCK_UN)

    def _clean_stale(self):
        """Under the lock: temporary files and dead writers' claims are leftovers."""
        for name in os.listdir(self.path):
            path = self._file(name)
            if name.startswith(".tmp_"):
                with contextlib.suppress(OSError):
                    if not stat.S_ISDIR(os.lstat(path).st_mode):   # a folder is not ours
                        os.remove(path)
            elif name.endswith(".claim") and self._claim_owner(path) is None:
                self._remove(path)
        for name in os.listdir(self.path):
            if name.startswith(_WRITER) and not self._writer_alive(name[len(_WRITER):]):
                with contextlib.suppress(OSError):
                    if not stat.S_ISDIR(os.lstat(self._file(name)).st_mode):
                        os.remove(self._file(name))

    def _open_metadata(self, description):
        meta_path = self._file(_META)
        meta = {"store_format": STORE_FORMAT, "package_version": __version__,
                "fingerprint": self.fingerprint, "names": self.names, "sweep": description}
        if not os.path.lexists(meta_path):
            if any(n.startswith(("chunk_", "result_")) for n in os.listdir(self.path)):
                raise ParameterError("store", self.path, "has chunks but no metadata "
                                     f"({_META}): it may hold another sweep; use an empty folder")
            tmp = self._file(".tmp_meta")
            self._replaceable(tmp)
            atomic_write_text(tmp, json.dumps(meta, indent=1, default=str))
            try:
                # exclusive creation: link fails if another process created it first
                os.link(tmp, meta_path)
            except FileExistsError:
                pass
            finally:
                os.remove(tmp)
        # read back with a limit sized for this sweep's own metadata (its axes' values are in
        # it: one axis of 43,000 values passed the fixed 1 MiB and the store refused itself)
        limit = _SMALL + 2 * len(json.dumps(meta, indent=1, default=str).encode())
        try:
            old = json.loads(read_regular(meta_path, limit))
        except (OSError, ValueError):
            raise ParameterError("store", self.path, f"has an unreadable {_META}; use an empty "
                                 "folder") from None
        if not isinstance(old, dict) or old.get("store_format") != STORE_FORMAT:
            raise ParameterError("store", self.path, "was written in another store format "
                                 f"({old.get('store_format') if isinstance(old, dict) else '?'}, "
                                 f"this is {STORE_FORMAT}); use an empty folder")
        if old.get("fingerprint") != self.fingerprint:
            raise ParameterError("store", self.path, "holds a different sweep (other layout, axes, "
                                 "parameters, road, options or package version); use an empty "
                                 "folder")

    # -- chunks on disk ----------------------------------------------------------------
    def completed(self):
        """set of int: the chunks on disk (verified when loaded)."""
        return {int(m.group(1)) for m in map(_CHUNK_RE.match, os.listdir(self.path)) if m}

    def chunk_path(self, i):
        """Path of chunk `i`."""
        return self._file(f"chunk_{i:06d}.npy")

    def _drop_results(self):
        self._remove(self._file(_RESULTS))

    # -- writers and claims ----------------------------------------------------------
    def _register(self):
        """Under the lock: this process's writer file, locked for as long as it writes."""
        if self._writer_fd is not None:
            return
        token = secrets.token_hex(16)
        fd = os.open(self._file(_WRITER + token),
                     os.O_RDWR | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o666)
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        _write_all(fd, json.dumps(self._whoami(token)).encode())
        self._writer_fd, self._token = fd, token

    @staticmethod
    def _whoami(token):
        return {"token": token, "pid": os.getpid(), "host": socket.gethostname()}

    def _writer_alive(self, token):
        """Whether a writer's file is locked by a live process (its own included)."""
        if token == self._token:
            return True
        if not _TOKEN.match(token):
            return False
        try:
            fd, _ = open_regular(self._file(_WRITER + token))
        except OSError:
            return False
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            return True                        # its writer holds it
        finally:
            os.close(fd)                       # (and our shared lock with it)
        return False

    def _claim_info(self, path):
        """The claim's content, or None if it is not a readable claim."""
        try:
            info = json.loads(read_regular(path, _SMALL))
        except (OSError, ValueError):
            return None
        if not isinstance(info, dict) or not isinstance(info.get("token"), str):
            return None
        return info

    def _claim_owner(self, path):
        """The live writer's token of a claim, or None if it is stale or unreadable."""
        info = self._claim_info(path)
        if info is None or not self._writer_alive(info["token"]):
            return None
        return info["token"]

    def claimants(self, chunks):
        """Who holds live claims on `chunks`: a list of ``{"pid", "host", "chunks"}``.

        Examples
        --------
        >>> import tempfile
        >>> ChunkStore(tempfile.mkdtemp(), "f" * 64, {}, ["x"]).claimants([0, 1])
        []
        """
        owners = {}
        with self.lock():
            for i in chunks:
                path = self._file(f"chunk_{i:06d}.claim")
                info = self._claim_info(path)
                if info is not None and info["token"] != self._token and \
                        self._writer_alive(info["token"]):
                    key = (info.get("pid"), info.get("host"))
                    owners.setdefault(key, []).append(i)
        return [{"pid": p, "host": h, "chunks": c} for (p, h), c in owners.items()]

    def claim(self, i):
        """Take chunk `i` for computing; False if it is done or a live writer has it."""
        with self.lock():
            if os.path.lexists(self.chunk_path(i)):
                return False
            path = self._file(f"chunk_{i:06d}.claim")
            if os.path.lexists(path):
                owner = self._claim_owner(path)
                if owner is not None and owner != self._token:
                    return False
                if owner == self._token:
                    return True
                self._remove(path)             # stale: its writer is gone
            self._register()
            with self._space(_SMALL):       # readers read claims under the lock only: no rename
                fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW |
                             os.O_CLOEXEC, 0o666)
                try:
                    _write_all(fd, json.dumps(self._whoami(self._token)).encode())
                finally:
                    os.close(fd)
            return True

    def release(self, i):
        """Give up a claim (after an error)."""
        with self.lock():
            self._remove(self._file(f"chunk_{i:06d}.claim"))

    # -- chunks ------------------------------------------------------------------
    def save(self, i, array):
        """Write chunk `i`, sealed (atomically, under the lock)."""
        buf = io.BytesIO()
        np.save(buf, np.ascontiguousarray(array, dtype=float))
        data = buf.getvalue()
        data += _bound(self.fingerprint, f"chunk {i}", data).digest()
        with self.lock():
            self._drop_results()
            path = self.chunk_path(i)
            self._replaceable(path)
            with self._space(len(data)):
                atomic_write_bytes(path, data)
            self._remove(self._file(f"chunk_{i:06d}.claim"))

    def load(self, i, expected_rows=None):
        """Chunk `i` verified against its seal; None (with a warning) if missing or damaged.

        Only a regular file of at most the expected size is read: a link, a pipe, a
        device or an oversized file in the chunk's place is damage, named in the warning.
        """
        path = self.chunk_path(i)
        rows = expected_rows if expected_rows is not None else 1 << 28
        problem, arr = None, None
        try:
            data = read_regular(path, 8 * rows * len(self.names) + _NPY_SLACK + _SEAL)
        except FileNotFoundError:
            return None
        except OSError as err:
            problem = str(err)
        else:
            body, seal = data[:-_SEAL], data[-_SEAL:]
            if len(data) < _SEAL or _bound(self.fingerprint, f"chunk {i}", body).digest() != seal:
                problem = "checksum mismatch"
            else:
                try:
                    arr = np.load(io.BytesIO(body), allow_pickle=False)
                    if arr.ndim != 2 or arr.shape[1] != len(self.names) or arr.dtype != float \
                            or (expected_rows is not None and arr.shape[0] != expected_rows):
                        problem = f"wrong shape {arr.shape}"
                except ValueError:
                    problem = "not an array"
        if problem is not None:
            warnings.warn(f"store chunk {path} is damaged ({problem}); recomputing it",
                          StoreWarning, stacklevel=3)
            with self.lock():
                self._drop_results()
                self._remove(path)
            return None
        return arr

    # -- results -------------------------------------------------------------------
    def result_path(self, name):
        """Path of the assembled result `name`."""
        return self._file(f"result_{name}.npy")

    def _results_valid(self, total):
        try:
            sums = json.loads(read_regular(self._file(_RESULTS), _SMALL))
        except (OSError, ValueError):
            return False
        if not isinstance(sums, dict) or sorted(sums) != sorted(self.names):
            return False
        size = len(_npy_header(total)) + 8 * total
        for name, sha in sums.items():
            path = self.result_path(name)
            try:
                # the size first: a planted huge file or device is never read
                if os.lstat(path).st_size != size or \
                        sha256_of_file(path, _bound(self.fingerprint, f"result {name}")) != sha:
                    return False
            except OSError:
                return False
        return True

    def assemble(self, bounds, recompute):
        """The results as memory-mapped arrays, assembled once and verified.

        Parameters
        ----------
        bounds : list of (start, stop)
            The chunks' ranges of flattened grid points.
        recompute : callable
            ``recompute(i)`` returns chunk `i` again (for a damaged chunk).

        Returns
        -------
        dict of str to ndarray
            Flat, read-only memory maps of ``result_<name>.npy``.
        """
        total = bounds[-1][1] if bounds else 0
        with self.lock():
            if not self._results_valid(total):
                self._assemble(bounds, recompute, total)
            return {n: np.load(self.result_path(n), mmap_mode="r") for n in self.names}

    def _assemble(self, bounds, recompute, total):
        self._drop_results()
        header = _npy_header(total)
        size = len(header) + 8 * total
        files = {}
        try:
            with self._space(size * len(self.names)):
                for n in self.names:
                    self._replaceable(self.result_path(n))
                    fd, tmp = tempfile.mkstemp(dir=self.path, prefix=f".tmp_result_{n}-")
                    files[n] = [fd, tmp, _bound(self.fingerprint, f"result {n}")]
                    try:                             # ENOSPC now, not in the middle
                        os.posix_fallocate(fd, 0, size)
                    except OSError as err:           # (a file system may not support it)
                        if err.errno not in (errno.EOPNOTSUPP, errno.EINVAL, errno.ENOSYS):
                            raise
                    _write_all(fd, header)
                    files[n][2].update(header)
                for i, (a, b) in enumerate(bounds):
                    arr = self.load(i, b - a)
                    if arr is None:
                        arr = recompute(i)
                        self.save(i, arr)
                    for k, n in enumerate(self.names):
                        col = np.ascontiguousarray(arr[:, k], dtype="<f8").tobytes()
                        _write_all(files[n][0], col)
                        files[n][2].update(col)
                for n, (fd, tmp, h) in files.items():
                    os.ftruncate(fd, size)          # (fallocate never makes it longer)
                    os.fchmod(fd, 0o666 & ~umask())
                    os.fsync(fd)
            for n, (fd, tmp, h) in files.items():
                os.replace(tmp, self.result_path(n))
                files[n][1] = None
            atomic_write_text(self._file(_RESULTS), json.dumps(
                {n: files[n][2].hexdigest() for n in self.names}, sort_keys=True))
        finally:
            for fd, tmp, _ in files.values():
                os.close(fd)
                if tmp is not None:
                    with contextlib.suppress(FileNotFoundError):
                        os.remove(tmp)
