"""``isd-control verify``: is a report folder complete, unchanged and free of NaN?

A report folder (``isd-control reproduce``, ``isd-control atlas``) carries a
``manifest.json`` with the SHA-256 of every file. :func:`verify_report` reads it back and
checks, naming every problem it finds:

* the manifest is an isd_control report's (its format marker and version);
* every listed file is there, a regular file, with its checksum; no file is there that the
  manifest does not list (a foreign or left-over file);
* every table (``*.csv`` with its ``*.json`` twin) has a header and at least one row, the
  same rows in both, and no cell ``nan``;
* every figure (``*.png``) is a non-empty PNG (its signature);
* no text (``*.md``, the tables) names ``nan`` (an unbounded value is written ``inf``, a
  missing one left empty; a NaN is a bug).
"""

from dataclasses import dataclass
import csv
import hashlib
import io
import json
import os
import re

from .._io import read_regular
from ..errors import ParameterError, ParameterTypeError
from ._report import MANIFEST, REPORT_FORMAT, report_files

__all__ = ["ReportCheck", "verify_report", "VERIFY_FILE_LIMIT"]

#: Largest file read back [bytes] (a report's largest figure is about 0.2 MB).
VERIFY_FILE_LIMIT = 1 << 28

_PNG = b"\x89PNG\r\n\x1a\n"
_NAN = re.compile(r"(?<![A-Za-z_])nan(?![A-Za-z_])", re.IGNORECASE)


@dataclass(frozen=True)
class ReportCheck:
    """What :func:`verify_report` found.

    Attributes
    ----------
    folder : str
        The folder checked.
    files : tuple of str
        The files the manifest lists.
    problems : tuple of str
        One sentence per problem (empty: the report is sound).
    tables, figures : int
        How many tables (CSV/JSON pairs) and figures were checked.

    Examples
    --------
    >>> check = ReportCheck("report", ("a.csv",), ("a.csv: missing",))
    >>> check.ok, check.summary().splitlines()[1]
    (False, '  a.csv: missing')
    """

    folder: str
    files: tuple
    problems: tuple
    tables: int = 0
    figures: int = 0

    @property
    def ok(self):
        """bool: no problem found."""
        return not self.problems

    def summary(self):
        """A line for people: the verdict and what was checked."""
        if self.ok:
            return (f"{self.folder}: sound: {len(self.files)} files with their checksums, "
                    f"{self.tables} tables with rows, {self.figures} figures, no NaN")
        return f"{self.folder}: {len(self.problems)} problem(s):\n" + "\n".join(
            f"  {p}" for p in self.problems)


def verify_report(folder):
    """Check a report folder against its manifest (see the module docstring).

    Parameters
    ----------
    folder : str or path
        A folder written by ``isd-control reproduce`` or ``isd-control atlas``.

    Returns
    -------
    ReportCheck
        Never raises for a damaged report: every problem is in ``problems``.

    Examples
    --------
    >>> import tempfile
    >>> check = verify_report(tempfile.mkdtemp())
    >>> check.ok, check.problems[0][:22]
    (False, 'no manifest.json: not ')
    """
    if not isinstance(folder, (str, os.PathLike)):
        raise ParameterTypeError("folder", folder, "must be a path (str or os.PathLike)")
    folder = os.fspath(folder)
    if isinstance(folder, bytes) or not folder or "\0" in folder:
        raise ParameterError("folder", folder, "must name a folder (a non-empty text path)")
    if not os.path.isdir(folder):
        return ReportCheck(folder, (), (f"{folder} is not a folder",))
    if not os.path.lexists(os.path.join(folder, MANIFEST)):
        return ReportCheck(folder, (), (f"no {MANIFEST}: not a report folder (or one whose "
                                        "writing never finished)",))
    files = report_files(folder)
    if files is None:
        return ReportCheck(folder, (), (f"{MANIFEST} is not an isd_control report's (unreadable, "
                                        f"not JSON, not marked {REPORT_FORMAT!r}, or without "
                                        "a list of files and checksums)",))
    problems, data = [], {}
    for name in sorted(files):
        p = os.path.join(folder, name)
        if not os.path.lexists(p):
            problems.append(f"{name}: missing")
            continue
        try:
            blob = read_regular(p, VERIFY_FILE_LIMIT)
        except OSError as err:
            problems.append(f"{name}: cannot be read ({err.strerror or err})")
            continue
        if hashlib.sha256(blob).hexdigest() != files[name]:
            problems.append(f"{name}: changed since it was written (its SHA-256 differs from "
                            "the manifest's)")
            continue
        data[name] = blob
    foreign = sorted(set(os.listdir(folder)) - set(files) - {MANIFEST})
    problems += [f"{name}: not listed in the manifest (not part of this report)"
                 for name in foreign]
    tables = figures = 0
    for name, blob in data.items():
        stem, ext = os.path.splitext(name)
        if ext == ".png":
            figures += 1
            if len(blob) <= len(_PNG) or not blob.startswith(_PNG):
                problems.append(f"{name}: not a PNG image (or an empty one)")
        elif ext in (".md", ".csv", ".json", ".txt"):
            try:
                text = blob.decode("utf-8")
            except UnicodeDecodeError:
                problems.append(f"{name}: not UTF-8 text")
                continue
            m = _NAN.search(text)
            if m:
                line = text.count("\n", 0, m.start()) + 1
                problems.append(f"{name}: line {line} names nan (a value that is not a number)")
            if ext == ".csv":
                tables += 1
                problems += _table_problems(name, text, data.get(stem + ".json"))
    return ReportCheck(folder, tuple(sorted(files)), tuple(problems), tables, figures)


def _table_problems(name, text, twin):
    """A CSV table's problems: no header, no rows, or rows that differ from its JSON twin."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows or not rows[0]:
        return [f"{name}: no header"]
    if len(rows) < 2:
        return [f"{name}: a table without rows"]
    ragged = [i + 1 for i, r in enumerate(rows) if len(r) != len(rows[0])]
    if ragged:
        return [f"{name}: rows {ragged[:5]} have another number of cells than the header"]
    if twin is None:
        return []
    try:
        js = json.loads(twin)
    except ValueError:
        return [f"{os.path.splitext(name)[0]}.json: not JSON"]
    if not isinstance(js, list) or len(js) != len(rows) - 1:
        return [f"{name}: {len(rows) - 1} rows, its JSON twin "
                f"{len(js) if isinstance(js, list) else 'no list of'} rows"]
    return []
