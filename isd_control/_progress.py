"""One progress reporter for every long run (optimization, sweeps, reports).

On a terminal it redraws one line in place; written to a file or a pipe (a log),
it prints plain lines, at most one per `interval` seconds plus the first and the
last, so that a log never fills with carriage returns.
"""

import contextlib
import sys
import time

from .errors import check_flag

__all__ = ["Progress"]


class Progress:
    """Progress lines on a stream (stderr by default), off unless `enabled`.

    Parameters
    ----------
    enabled : bool
        Report at all.
    label : str
        Prefix of every line.
    stream : file-like, optional
        Default ``sys.stderr`` (looked up at each write, so that captured
        streams work).
    interval : float
        Least time between two plain (non-terminal) lines [s].

    Examples
    --------
    >>> import io
    >>> buf = io.StringIO()
    >>> bar = Progress(True, "demo", stream=buf)
    >>> bar.update("step 1"); bar.update("step 2"); bar.update("done", final=True)
    >>> buf.getvalue().splitlines()
    ['demo: step 1', 'demo: done']
    """

    def __init__(self, enabled, label, *, stream=None, interval=1.0):
        # every public progress= keyword ends here: a flag, named as the user knows it
        self.enabled = check_flag("progress", enabled)
        self.label, self.interval = label, float(interval)
        self._stream = stream
        self.t0 = time.perf_counter()
        self._last = None
        self._width = 0
        #: Seconds spent in each :meth:`section`, in the order they ran.
        self.timings = {}

    @property
    def elapsed(self):
        """float: seconds since the reporter was made."""
        return time.perf_counter() - self.t0

    def _out(self):
        return self._stream if self._stream is not None else sys.stderr

    def _tty(self, out):
        try:
            return out.isatty()
        except (AttributeError, ValueError):
            return False

    def update(self, text, *, final=False):
        """Report `text`; `final` ends the line (terminal) or forces a line (log)."""
        if not self.enabled:
            return
        out = self._out()
        now = time.perf_counter()
        line = f"{self.label}: {text}"
        if self._tty(out):
            pad = max(0, self._width - len(line))
            out.write("\r" + line + " " * pad + ("\n" if final else ""))
            self._width = 0 if final else len(line)
        else:
            if not final and self._last is not None and now - self._last < self.interval:
                return
            out.write(line + "\n")
        self._last = now
        out.flush()

    def log(self, text):
        """A line that is always written (a step of a report, say)."""
        self.update(text, final=True)

    @contextlib.contextmanager
    def section(self, name):
        """Time a named step of a long run: a line as it starts, one with its time as it
        ends (:attr:`timings` keeps it, whether or not lines are written).

        Examples
        --------
        >>> import io
        >>> buf = io.StringIO()
        >>> bar = Progress(True, "demo", stream=buf)
        >>> with bar.section("step"):
        ...     pass
        >>> buf.getvalue().splitlines()[0], list(bar.timings)
        ('demo: step ...', ['step'])
        """
        self.log(f"{name} ...")
        t0 = time.perf_counter()
        yield self
        self.timings[name] = time.perf_counter() - t0
        self.log(f"{name}: {self.timings[name]:.1f} s (elapsed {self.elapsed:.0f} s)")

    def summary(self):
        """One line: the time of each section and the total [s].

        Examples
        --------
        >>> bar = Progress(False, "demo")
        >>> bar.timings = {"a": 1.25, "b": 2.0}
        >>> bar.summary()
        'time per section: a 1.2 s, b 2.0 s; total 3.2 s'
        """
        parts = ", ".join(f"{k} {v:.1f} s" for k, v in self.timings.items())
        return f"time per section: {parts}; total {sum(self.timings.values()):.1f} s"
