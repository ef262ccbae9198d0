"""The benchmark scripts write their tables into one generated page, the machine named.

Every script takes ``--docs PATH`` (``docs/performance.md``): what it prints is also written
into its own section of that page, between the markers ``<!-- begin NAME -->`` and
``<!-- end NAME -->``, headed by the command that made it, the date and the machine; the
page's other text stays. The page is written beside and renamed into place, so it is never
half-written. Nothing in it is typed by hand.

A section holds one table per kind of CPU (its model and SIMD level, ``cpu_kind()``), each
after a marker ``<!-- cpu KIND -->``: a run replaces its own CPU's table and keeps the
others, so a figure is never read as another machine's. (A section written before the
markers is read as the table of the CPU its header line names.)
"""

import contextlib
import datetime
import io
import os
import platform
import sys

__all__ = ["machine_description", "cpu_kind", "blas_description", "write_section",
           "tee_into_docs", "SECTIONS"]

#: The sections of the page, in order: name -> the command that makes it.
SECTIONS = {
    "run": "python benchmarks/run.py",
    "scaling": "python benchmarks/scaling.py --plot docs/benchmark_scaling.png",
    "montecarlo": "python benchmarks/montecarlo.py",
    "optimization": "python benchmarks/optimization.py",
    "atlas": "python benchmarks/atlas.py --full",
    "sweeps": "python benchmarks/sweeps.py",
    "store": "python benchmarks/store.py",
    "halfcar": "python benchmarks/halfcar.py",
    "nonlinear": "python benchmarks/nonlinear.py",
    "explore": "python benchmarks/explore.py",
    "bound": "python benchmarks/bound.py",
    "ladder": "python benchmarks/active.py",
    "atlas6": "python benchmarks/atlas.py --six",
    "ab": "python benchmarks/ab.py --baseline 317b15b --rounds 5",
    "reproduce": "python benchmarks/reproduce.py --baseline e096f50",
}


def _cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _simd():
    try:
        from numpy._core import _multiarray_umath as umath
    except ImportError:                                   # numpy < 2
        from numpy.core import _multiarray_umath as umath
    f = umath.__cpu_features__
    return "AVX-512" if f.get("AVX512F") else ("AVX2" if f.get("AVX2") else "no AVX2")


def cpu_kind():
    """The kind of CPU a figure belongs to: its model and SIMD level, e.g.
    ``"AMD EPYC (AVX2)"``."""
    return f"{_cpu_model()} ({_simd()})"


def blas_description():
    """numpy's BLAS and its threads, e.g. ``"openblas 0.3.29, 2 threads"``."""
    try:
        from threadpoolctl import threadpool_info
        info = [i for i in threadpool_info() if i.get("user_api") == "blas"]
    except Exception:                                 # noqa: BLE001 (informational only)
        info = []
    if not info:
        return "BLAS unknown"
    i = info[0]
    return f"{i.get('internal_api', 'BLAS')} {i.get('version') or ''}".strip() + \
        f", {i.get('num_threads')} threads"


def machine_description():
    """The machine and software a measurement ran on, in one line."""
    import control
    import numpy as np
    import scipy
    try:
        mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 1024**3
        mem = f", {mem:.0f} GiB"
    except (ValueError, OSError, AttributeError):
        mem = ""
    return (f"{_cpu_model()} ({platform.machine()}, {_simd()}), {os.cpu_count()} cores{mem}; "
            f"Python {platform.python_version()}, numpy {np.__version__} ({blas_description()}), "
            f"scipy {scipy.__version__}, python-control {control.__version__}")


_CPU_MARK = "<!-- cpu "


def _blocks(body):
    """{kind: text} of a section's body: its CPU blocks, or one block of the CPU its header
    line names (a section written before the markers)."""
    import re
    if _CPU_MARK not in body:
        if not body.strip():
            return {}
        m = re.search(r", on (.+?) \([^,()]+, ([^()]+)\),", body.split("\n", 1)[0])
        return {f"{m.group(1)} ({m.group(2)})" if m else "unknown CPU": body.strip("\n") + "\n"}
    out = {}
    for part in body.split(_CPU_MARK)[1:]:
        kind, _, text = part.partition(" -->\n")
        out[kind] = text.strip("\n") + "\n"
    return out


def write_section(path, name, text, cpu=None):
    """Put `text` into section `name` of the page at `path` (created with every section), as
    the table of CPU kind `cpu` (default this machine's, :func:`cpu_kind`); the tables of
    other CPU kinds in the section stay."""
    if name not in SECTIONS:
        raise ValueError(f"section {name!r} is not one of {sorted(SECTIONS)}")
    try:
        with open(path, encoding="utf-8") as f:
            page = f.read()
    except FileNotFoundError:
        page = "# Performance (generated)\n\n" + "".join(
            f"<!-- begin {n} -->\n<!-- end {n} -->\n\n" for n in SECTIONS)
    begin, end = f"<!-- begin {name} -->\n", f"<!-- end {name} -->"
    if begin not in page or end not in page:
        raise ValueError(f"{path} has no markers for section {name!r}")
    when = datetime.date.today().isoformat()
    head, rest = page.split(begin, 1)
    old, tail = rest.split(end, 1)
    blocks = _blocks(old)
    blocks[cpu or cpu_kind()] = (f"`{SECTIONS[name]}`, {when}, on {machine_description()}:\n\n"
                                 + text.strip("\n") + "\n")
    body = "\n".join(f"{_CPU_MARK}{kind} -->\n{blocks[kind]}" for kind in sorted(blocks))
    page = head + begin + body + end + tail
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class _Tee(io.TextIOBase):
    def __init__(self, out):
        self.out, self.buf = out, io.StringIO()

    def write(self, s):
        self.buf.write(s)
        return self.out.write(s)

    def flush(self):
        self.out.flush()


@contextlib.contextmanager
def tee_into_docs(path, name):
    """Print as usual; with a `path`, also write what was printed into section `name`."""
    if not path:
        yield
        return
    tee = _Tee(sys.stdout)
    with contextlib.redirect_stdout(tee):
        yield
    write_section(path, name, tee.buf.getvalue())
