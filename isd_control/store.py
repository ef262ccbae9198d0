"""The disk store of a sweep: complete or absent, verified when read, one sweep per store.

A store is a folder:

* ``sweep.json``: the metadata (format version, package version, the sweep's
  fingerprint and its description), created once and exclusively (a hard
  link of a finished temporary file: of two processes starting together,
  exactly one creates it; the other finds it and is refused if its sweep
  differs).
* ``chunks.json``: the ledger, the SHA-256 of every finished chunk file and of
  every assembled result file.
* ``chunk_NNNNNN.npy``: one array per finished chunk; ``result_<name>.npy``:
  the assembled results, memory-mapped by readers.
* ``.lock``: every write happens while holding an exclusive ``flock`` on it
  (released by the kernel if the process dies, so it is never stale);
  ``chunk_NNNNNN.claim``: a chunk being computed, with the owner's pid, so that
  two writers of the same sweep share the chunks rather than both computing
  all of them.

Every file is written beside its final name and renamed; since writes happen
only under the lock, a temporary file found while holding it is left over from a
killed run and is removed. A chunk whose bytes do not match the ledger is never
used: it is recomputed, with a :class:`StoreWarning` naming the file. A store with
chunks but no valid metadata is refused.
"""

import contextlib
import fcntl
import glob
import hashlib
import io
import json
import os
import warnings

import numpy as np

from ._io import atomic_write_bytes, atomic_write_text, pid_alive, umask
from ._version import __version__
from .errors import ParameterError

__all__ = ["ChunkStore", "StoreWarning", "STORE_FORMAT"]

#: Version of the store layout; part of every fingerprint, so that a store written by
#: another layout (or another package version) is never resumed.
STORE_FORMAT = 2

_META, _LEDGER, _LOCK = "sweep.json", "chunks.json", ".lock"


class StoreWarning(UserWarning):
    """A damaged file in a store was found and is being recomputed.

    Examples
    --------
    >>> issubclass(StoreWarning, UserWarning)
    True
    """


def _sha256(data):
    return hashlib.sha256(data).hexdigest()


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
        without valid metadata, or cannot be written.

    Examples
    --------
    >>> import tempfile, numpy as np
    >>> st = ChunkStore(tempfile.mkdtemp(), "f" * 64, {"demo": 1}, ["x"])
    >>> st.save(0, np.ones((3, 1))); st.completed()
    {0}
    >>> st.load(0).ravel().tolist()
    [1.0, 1.0, 1.0]
    """

    def __init__(self, path, fingerprint, description, names):
        self.path = os.fspath(path)
        self.fingerprint, self.names = fingerprint, list(names)
        self._depth = 0
        if os.path.exists(self.path) and not os.path.isdir(self.path):
            raise ParameterError("store", self.path, "is an existing file; give a folder")
        try:
            os.makedirs(self.path, exist_ok=True)
        except OSError as err:
            raise ParameterError("store", self.path, f"cannot be created ({err.strerror})") from None
        if not os.access(self.path, os.W_OK | os.X_OK):
            raise ParameterError("store", self.path, "is not writable")
        with self.lock():
            self._clean_stale()
            self._open_metadata(description)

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
        return _sha256(json.dumps(full, sort_keys=True, default=str).encode())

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
        fd = os.open(os.path.join(self.path, _LOCK), os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
            self._depth = 1
            yield
        finally:
            self._depth = 0
            os.close(fd)                      # releases the lock

    def _clean_stale(self):
        """Under the lock: temporary files and dead writers' claims are leftovers."""
        for f in glob.glob(os.path.join(self.path, ".tmp_*")):
            with contextlib.suppress(FileNotFoundError):
                os.remove(f)
        for f in glob.glob(os.path.join(self.path, "chunk_*.claim")):
            if not self._claim_alive(f):
                with contextlib.suppress(FileNotFoundError):
                    os.remove(f)

    def _open_metadata(self, description):
        meta_path = os.path.join(self.path, _META)
        meta = {"store_format": STORE_FORMAT, "package_version": __version__,
                "fingerprint": self.fingerprint, "names": self.names, "sweep": description}
        if not os.path.exists(meta_path):
            if glob.glob(os.path.join(self.path, "chunk_*.npy")) or \
                    glob.glob(os.path.join(self.path, "result_*.npy")):
                raise ParameterError("store", self.path, "has chunks but no metadata "
                                     f"({_META}): it may hold another sweep; use an empty folder")
            atomic_write_text(os.path.join(self.path, ".tmp_meta"),
                              json.dumps(meta, indent=1, default=str))
            try:
                # exclusive creation: link fails if another process created it first
                os.link(os.path.join(self.path, ".tmp_meta"), meta_path)
            except FileExistsError:
                pass
            finally:
                os.remove(os.path.join(self.path, ".tmp_meta"))
        try:
            with open(meta_path) as f:
                old = json.load(f)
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

    # -- the ledger ------------------------------------------------------------
    def _ledger(self):
        try:
            with open(os.path.join(self.path, _LEDGER)) as f:
                led = json.load(f)
            if led.get("fingerprint") == self.fingerprint:
                return led
        except (OSError, ValueError, AttributeError):
            pass
        return {"fingerprint": self.fingerprint, "chunks": {}, "results": {}}

    def _write_ledger(self, led):
        atomic_write_text(os.path.join(self.path, _LEDGER), json.dumps(led, sort_keys=True))

    def completed(self):
        """set of int: chunks recorded in the ledger (not yet verified)."""
        return {int(i) for i in self._ledger()["chunks"]}

    def chunk_path(self, i):
        """Path of chunk `i`."""
        return os.path.join(self.path, f"chunk_{i:06d}.npy")

    # -- claims ----------------------------------------------------------------
    def _claim_path(self, i):
        return os.path.join(self.path, f"chunk_{i:06d}.claim")

    def _claim_alive(self, path):
        try:
            with open(path) as f:
                pid = int(f.read().strip() or 0)
        except (OSError, ValueError):
            return False
        return pid > 0 and pid_alive(pid)

    def claim(self, i):
        """Take chunk `i` for computing; False if it is done or a live writer has it."""
        with self.lock():
            if str(i) in self._ledger()["chunks"]:
                return False
            path = self._claim_path(i)
            if os.path.exists(path):
                if self._claim_alive(path) and not self._own_claim(path):
                    return False
                os.remove(path)
            atomic_write_text(path, str(os.getpid()))
            return True

    def _own_claim(self, path):
        with open(path) as f:
            return f.read().strip() == str(os.getpid())

    def release(self, i):
        """Give up a claim (after an error)."""
        with self.lock(), contextlib.suppress(FileNotFoundError):
            os.remove(self._claim_path(i))

    # -- chunks ------------------------------------------------------------------
    def save(self, i, array):
        """Write chunk `i` and record its checksum (atomically, under the lock)."""
        buf = io.BytesIO()
        np.save(buf, np.ascontiguousarray(array, dtype=float))
        data = buf.getvalue()
        with self.lock():
            atomic_write_bytes(self.chunk_path(i), data)
            led = self._ledger()
            led["chunks"][str(i)] = _sha256(data)
            led["results"] = {}
            self._write_ledger(led)
            with contextlib.suppress(FileNotFoundError):
                os.remove(self._claim_path(i))

    def load(self, i, expected_rows=None):
        """Chunk `i` verified against the ledger; None (with a warning) if missing or damaged."""
        led = self._ledger()
        sha = led["chunks"].get(str(i))
        path = self.chunk_path(i)
        if sha is None:
            return None
        try:
            with open(path, "rb") as f:
                data = f.read()
        except OSError:
            data = None
        ok = data is not None and _sha256(data) == sha
        arr = None
        if ok:
            try:
                arr = np.load(io.BytesIO(data), allow_pickle=False)
                ok = arr.ndim == 2 and arr.shape[1] == len(self.names) and \
                    (expected_rows is None or arr.shape[0] == expected_rows)
            except ValueError:
                ok = False
        if not ok:
            warnings.warn(f"store chunk {path} is missing or damaged (checksum mismatch); "
                          "recomputing it", StoreWarning, stacklevel=3)
            with self.lock():
                led = self._ledger()
                led["chunks"].pop(str(i), None)
                led["results"] = {}
                self._write_ledger(led)
                with contextlib.suppress(FileNotFoundError):
                    os.remove(path)
            return None
        return arr

    # -- results -------------------------------------------------------------------
    def result_path(self, name):
        """Path of the assembled result `name`."""
        return os.path.join(self.path, f"result_{name}.npy")

    def _results_valid(self, led, total):
        if sorted(led.get("results", {})) != sorted(self.names):
            return False
        for name, sha in led["results"].items():
            try:
                with open(self.result_path(name), "rb") as f:
                    if _sha256(f.read()) != sha:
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
            led = self._ledger()
            if not self._results_valid(led, total):
                tmp = {n: os.path.join(self.path, f".tmp_result_{n}.npy") for n in self.names}
                try:
                    maps = {n: np.lib.format.open_memmap(tmp[n], mode="w+", dtype=float,
                                                         shape=(total,)) for n in self.names}
                    for i, (a, b) in enumerate(bounds):
                        arr = self.load(i, b - a)
                        if arr is None:
                            arr = recompute(i)
                            self.save(i, arr)
                        for k, n in enumerate(self.names):
                            maps[n][a:b] = arr[:, k]
                    for n in self.names:
                        maps[n].flush()
                    del maps
                    sums = {}
                    for n in self.names:
                        with open(tmp[n], "rb") as f:
                            sums[n] = _sha256(f.read())
                        os.chmod(tmp[n], 0o666 & ~umask())
                        os.replace(tmp[n], self.result_path(n))
                    led = self._ledger()
                    led["results"] = sums
                    self._write_ledger(led)
                finally:
                    for p in tmp.values():
                        with contextlib.suppress(FileNotFoundError):
                            os.remove(p)
        return {n: np.load(self.result_path(n), mmap_mode="r") for n in self.names}

