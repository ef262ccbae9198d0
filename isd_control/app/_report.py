"""Report folders, complete or absent: built beside the target, swapped in whole (private helper).

A report is a folder of files (markdown, CSV/JSON tables, PNG figures) and a
``manifest.json`` with a format marker (:data:`REPORT_FORMAT`) and the SHA-256 of
every file. An existing folder is replaced only if it is empty or is such a report,
unchanged: its manifest is ours and every file in it is one the manifest lists, with
its checksum (a listed file that was deleted loses nothing and is allowed). Anything
else (a user's notes added to a report, an edited table, a ``manifest.json`` someone
else wrote) is refused, naming what is foreign, both before the work starts and again
just before the swap. A target that is a symbolic link or a read-only folder is
refused too (the link would be replaced by a folder; the read-only flag says: do not
touch). :func:`write_report_folder` builds it
in ``.NAME.building-<pid>-ns<namespace>-*`` beside the target and renames it into place at the end,
so that an interrupted run leaves the previous report intact and a finished one is never
a mix of two runs; leftovers of killed runs (their pid gone) are removed.
:func:`check_report_folder` refuses a target that is not a report folder, before any
work is done.
"""

import csv
import hashlib
import io
import json
import os
import re
import shutil
import stat
import tempfile

import numpy as np

from .._io import (atomic_write_bytes, atomic_write_text, nearest_existing, pid_alive, read_regular,
                   sha256_of_file, umask)
from ..errors import ParameterError, check_path

__all__ = ["MANIFEST", "REPORT_FORMAT", "REPORT_FORMAT_VERSION", "ReportFolder",
           "check_report_folder", "replace_problem", "report_files", "write_report_folder", "plain", "md_table"]

#: Name of the manifest file in a report folder.
MANIFEST = "manifest.json"
#: The marker in a report's manifest ("format") and its version ("format_version").
REPORT_FORMAT, REPORT_FORMAT_VERSION = "isd_control report", 1
_MANIFEST_LIMIT = 1 << 24            # largest manifest read [bytes]
_HEX64 = re.compile(r"[0-9a-f]{64}\Z")


def plain(v):
    """A table cell as a plain JSON/CSV value (numpy scalars to Python, inf/nan as text)."""
    if isinstance(v, (np.floating, float)):
        v = float(v)
        return v if np.isfinite(v) else str(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def md_table(rows, cols, fmt=None, headers=None):
    """A markdown table of `rows` (dicts) in the columns `cols` (floats by `fmt`, default
    .6g), each headed by its key or by `headers` (where a unit such as [%] belongs)."""
    fmt, headers = fmt or {}, headers or {}
    head = ("| " + " | ".join(headers.get(c, c) for c in cols) + " |\n|" + "---|" * len(cols)
            + "\n")
    body = ""
    for r in rows:
        cells = [format(r[c], fmt.get(c, ".6g")) if isinstance(r[c], float) else str(r[c])
                 for c in cols]
        body += "| " + " | ".join(cells) + " |\n"
    return head + body


class ReportFolder:
    """Files of one report, written into a private folder, each checksummed.

    Parameters
    ----------
    path : str
        The (private, still being built) folder.
    """

    def __init__(self, path):
        self.path, self.files, self.units = path, {}, {}

    def write(self, name, data):
        """Write bytes `data` as file `name` (atomically) and record its SHA-256."""
        atomic_write_bytes(os.path.join(self.path, name), data)
        self.files[name] = hashlib.sha256(data).hexdigest()

    def table(self, name, rows, units=None):
        """Write `rows` (dicts) as ``name.csv`` and ``name.json``; `units` (column -> unit)
        head the CSV columns (``spring_force [N]``) and are listed in the manifest.

        The columns are every key of any row, in the order they first appear (rows of
        different kinds, such as simulated rows with standard errors beside linearized
        ones, keep all their columns); a row without a column has an empty CSV cell and
        a JSON null there. A table without rows is refused (a report never has an empty
        table).
        """
        rows = [{k: plain(v) for k, v in r.items()} for r in rows]
        if not rows:
            raise ValueError(f"table {name!r} has no rows")
        columns = list(dict.fromkeys(k for r in rows for k in r))
        rows = [{k: r.get(k) for k in columns} for r in rows]
        units = {k: u for k, u in (units or {}).items() if k in columns}
        if units:
            self.units[name] = units
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow([f"{k} [{units[k]}]" if k in units else k for k in columns])
        w.writerows(["" if r[k] is None else r[k] for k in columns] for r in rows)
        self.write(f"{name}.csv", buf.getvalue().encode())
        self.write(f"{name}.json", (json.dumps(rows, indent=1) + "\n").encode())

    def figure(self, name, fig):
        """Write a matplotlib figure as ``name.png`` (no timestamp: deterministic) and close it."""
        import matplotlib.pyplot as plt
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=90, metadata={"Software": None})
        plt.close(fig)
        self.write(f"{name}.png", buf.getvalue())
        return f"{name}.png"

    def manifest(self, content):
        """Write :data:`MANIFEST`: `content` plus the checksums of every file written."""
        data = {"format": REPORT_FORMAT, "format_version": REPORT_FORMAT_VERSION, **content,
                **({"units": dict(sorted(self.units.items()))} if self.units else {}),
                "files": dict(sorted(self.files.items()))}
        atomic_write_text(os.path.join(self.path, MANIFEST), json.dumps(data, indent=1) + "\n")


def check_report_folder(out):
    """Refuse a target that may not be replaced by a report, before any work is done.

    A new path, an empty folder and an unchanged previous report may be replaced;
    a file, a symbolic link, a read-only folder, the working directory (or a folder
    holding it), and a folder with anything that is not an unchanged report of ours
    are refused (see the module docstring).

    Examples
    --------
    >>> import tempfile, os
    >>> d = tempfile.mkdtemp(); open(os.path.join(d, "notes.txt"), "w").close()
    >>> try:
    ...     check_report_folder(d)
    ... except ParameterError as err:
    ...     print(err.name)
    out
    """
    out = os.fspath(out)
    if not isinstance(out, str) or not out.strip():
        # "" resolves to the working directory, which the swap would move away
        raise ParameterError("out", out, "must name a folder (an empty path is the working "
                             "directory, which is never replaced)")
    check_path("out", out)
    full = os.path.realpath(out)
    here = os.path.realpath(os.getcwd())
    if here == full or here.startswith(full.rstrip(os.sep) + os.sep):
        raise ParameterError("out", out, f"contains the working directory {here}; give a "
                             "folder beside or below it")
    if os.path.islink(out):
        raise ParameterError("out", out, f"is a symbolic link (to {os.readlink(out)}); give "
                             "the folder itself: a link is never replaced")
    if os.path.exists(out):
        if not os.path.isdir(out):
            raise ParameterError("out", out, "is an existing file; give a folder for the report")
        if not os.stat(out).st_mode & stat.S_IWUSR or not os.access(out, os.W_OK):
            raise ParameterError("out", out, "is a read-only folder; it is not replaced")
        problem = replace_problem(out)
        if problem:
            raise ParameterError("out", out, problem)
    probe = nearest_existing(os.path.dirname(os.path.abspath(out)))   # new folders go below it
    if not os.path.isdir(probe) or not os.access(probe, os.W_OK | os.X_OK):
        raise ParameterError("out", out, f"cannot be written: {probe} is not a writable folder")
    return out


def _some(names, n=4):
    return ", ".join(names[:n]) + (f" and {len(names) - n} more" if len(names) > n else "")


def report_files(folder):
    """The files and SHA-256 checksums the report manifest of `folder` lists, or None where
    the folder holds no manifest of an isd_control report (unreadable, not JSON, another
    program's, or a list of files that is not names and checksums).

    Examples
    --------
    >>> import tempfile
    >>> report_files(tempfile.mkdtemp()) is None
    True
    """
    try:
        manifest = json.loads(read_regular(os.path.join(folder, MANIFEST), _MANIFEST_LIMIT))
    except (OSError, ValueError):
        return None
    files = manifest.get("files") if isinstance(manifest, dict) else None
    legacy = isinstance(manifest, dict) and "format" not in manifest and \
        str(manifest.get("generator", "")).startswith("isd_control")      # reports of <= 0.3.0
    ours = isinstance(manifest, dict) and (legacy or (
        manifest.get("format") == REPORT_FORMAT and
        manifest.get("format_version") == REPORT_FORMAT_VERSION))
    if not ours or not isinstance(files, dict) or not all(
            isinstance(k, str) and os.sep not in k and k not in (".", "..", MANIFEST) and
            isinstance(v, str) and _HEX64.match(v) for k, v in files.items()):
        return None
    return dict(files)


def replace_problem(folder):
    """Why an existing folder may not be replaced by a report ('' if it may: empty, or an
    unchanged report of ours).

    Examples
    --------
    >>> import tempfile
    >>> replace_problem(tempfile.mkdtemp())
    ''
    """
    entries = sorted(os.listdir(folder))
    if not entries:
        return ""
    if MANIFEST not in entries:
        return (f"is a folder that holds other files ({_some(entries)}) and no report "
                f"({MANIFEST}); give an empty or new folder")
    files = report_files(folder)
    if files is None:
        return (f"holds a {MANIFEST} that is not an isd_control report's; give an empty or new "
                "folder")
    foreign = [e for e in entries if e != MANIFEST and e not in files]
    changed = []
    for name in sorted(set(files) & set(entries)):
        try:
            if sha256_of_file(os.path.join(folder, name)) != files[name]:
                changed.append(name)
        except OSError:
            changed.append(name)                 # a link, a folder, unreadable: not ours
    if foreign or changed:
        what = ([f"files that are not the report's: {_some(foreign)}"] if foreign else []) + \
            ([f"report files changed since it was written: {_some(changed)}"] if changed else [])
        return (f"holds a previous report with {'; '.join(what)}; move them away (or give a "
                "new folder): the report is not replaced")
    return ""


def write_report_folder(out, render):
    """Build a report with ``render(folder)`` beside `out` and swap it in whole.

    Parameters
    ----------
    out : str or path
        Report folder: created, or replaced if it holds a previous report.
    render : callable
        ``render(ReportFolder)`` writes every file (and the manifest).

    Returns
    -------
    str
        The absolute path of the folder.
    """
    import matplotlib
    matplotlib.use("Agg")
    out = os.path.abspath(check_report_folder(out))
    parent = os.path.dirname(out)
    os.makedirs(parent, exist_ok=True)
    _remove_stale(parent, os.path.basename(out))
    tmp = tempfile.mkdtemp(prefix=f".{os.path.basename(out)}.building-{_tag()}-", dir=parent)
    try:
        os.chmod(tmp, 0o777 & ~umask())
        render(ReportFolder(tmp))
        old = None
        if os.path.lexists(out):
            check_report_folder(out)          # again: files may have been added meanwhile
            old = tempfile.mkdtemp(prefix=f".{os.path.basename(out)}.old-{_tag()}-", dir=parent)
            os.rmdir(old)
            os.rename(out, old)
        os.rename(tmp, out)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def _pid_namespace():
    """This process's pid namespace (its inode, as /proc names it), or "0" where there is
    none to read: a pid is only judged dead in the namespace it was taken in."""
    try:
        return os.readlink("/proc/self/ns/pid").split("[")[-1].rstrip("]")
    except OSError:
        return "0"


def _tag():
    """``<pid>-ns<namespace>``: who builds or moves a report aside (parsed by _owner)."""
    return f"{os.getpid()}-ns{_pid_namespace()}"


def _owner(rest):
    """(pid, namespace or None) from the part of a leftover's name after its prefix."""
    pid, _, tail = rest.partition("-")
    ns = tail.split("-", 1)[0][2:] if tail.startswith("ns") else None
    return pid, ns


def _is_report_of_ours(folder):
    """A real folder (not a link) holding an unchanged, complete report of ours."""
    return (os.path.isdir(folder) and not os.path.islink(folder)
            and report_files(folder) is not None and replace_problem(folder) == "")


def _remove_stale(parent, base):
    """Half-built or half-swapped folders of runs that were killed (their pid is gone).

    A half-built folder is removed (a link of that name only unlinked). The previous report
    moved aside by a run killed between the two renames of the swap is put back where the
    report belongs when nothing, or an empty folder, is there; it is removed only when a
    complete report of ours stands in its place, and otherwise left where it is (never
    deleted beside a folder of someone else's). A leftover of another pid namespace (a
    container sharing the folder) is not judged: its pid means nothing here.
    """
    out = os.path.join(parent, base)
    here = _pid_namespace()
    for name in sorted(os.listdir(parent)):
        for kind in ("building", "old"):
            prefix = f".{base}.{kind}-"
            if not name.startswith(prefix):
                continue
            pid, ns = _owner(name[len(prefix):])
            if not pid.isdigit() or (ns is not None and ns != here) or pid_alive(pid):
                continue
            path = os.path.join(parent, name)
            if os.path.islink(path):
                os.unlink(path)                      # planted, not ours: never followed
                continue
            if kind == "building":
                shutil.rmtree(path, ignore_errors=True)
            elif not _is_report_of_ours(path):
                continue                             # not a report of ours: left alone
            elif not os.path.lexists(out):
                os.rename(path, out)                 # the only copy: restore it
            elif os.path.isdir(out) and not os.path.islink(out) and not os.listdir(out):
                os.rmdir(out)                        # an empty folder made in its place
                os.rename(path, out)
            elif _is_report_of_ours(out):
                shutil.rmtree(path, ignore_errors=True)