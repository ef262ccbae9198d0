"""The benchmark scripts write their tables into one generated page, the machine named.

Every script takes ``--docs PATH`` (``docs/performance.md``): what it prints is also written
into its own section of that page, between the markers ``<!-- begin NAME -->`` and
``<!-- end NAME -->``, headed by the command that made it, the date and the machine; the
page's other text stays. The page is written beside and renamed into place, so it is never
half-written. Nothing in it is typed by hand.
"""

import contextlib
import datetime
import io
import os
import platform
import sys

__all__ = ["machine_description", "write_section", "tee_into_docs", "SECTIONS"]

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
            f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
            f"python-control {control.__version__}")


def write_section(path, name, text):
    """Put `text` into section `name` of the page at `path` (created with every section)."""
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
    body = (f"`{SECTIONS[name]}`, {when}, on {machine_description()}:\n\n"
            + text.strip("\n") + "\n")
    head, rest = page.split(begin, 1)
    _, tail = rest.split(end, 1)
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
