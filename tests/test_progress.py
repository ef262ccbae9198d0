"""The one progress reporter: one redrawn line on a terminal, plain lines in a log."""

import io

import pytest

import isd_control as isd
from isd_control._progress import Progress


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_terminal_gets_one_redrawn_line():
    out = _Terminal()
    bar = Progress(True, "job", stream=out)
    for i in range(5):
        bar.update(f"step {i}")
    bar.update("done", final=True)
    text = out.getvalue()
    assert text.count("\n") == 1 and text.endswith("\n")        # one line, ended once
    assert text.count("\r") == 6                                 # each update redraws it
    assert text.rsplit("\r", 1)[-1].startswith("job: done")


def test_a_log_gets_plain_lines_without_carriage_returns():
    out = io.StringIO()
    bar = Progress(True, "job", stream=out, interval=3600.0)
    for i in range(100):
        bar.update(f"step {i}")
    bar.update("done", final=True)
    lines = out.getvalue().splitlines()
    assert "\r" not in out.getvalue()
    assert lines == ["job: step 0", "job: done"]                 # throttled: first and last


def test_off_unless_enabled():
    out = _Terminal()
    bar = Progress(False, "job", stream=out)
    bar.update("x", final=True)
    bar.log("y")
    assert out.getvalue() == ""


def test_long_runs_report_through_it(capsys):
    # the GA and the sweeps use the same reporter: plain lines on a captured (non-TTY) stderr
    isd.optimize("series", seed=0, stall_generations=5, certify_result=False, progress=True)
    isd.sweep("passive", c=[500.0, 1000.0], chunk_size=1, progress=True)
    err = capsys.readouterr().err
    assert "\r" not in err
    assert "GA series: generation 1," in err and "sweep: 2/2 chunks" in err


@pytest.mark.parametrize("kwargs, name", [
    ({"stall_generations": 0}, "stall_generations"), ({"pop_size": 1}, "pop_size"),
    ({"pop_size": 2.5}, "pop_size"), ({"max_generations": True}, "max_generations"),
])
def test_optimize_names_the_bad_count(kwargs, name):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=f"'{name}'"):
        isd.optimize("series", seed=0, certify_result=False, **kwargs)


def test_sections_are_timed_and_summarized():
    import io
    import time
    buf = io.StringIO()
    bar = Progress(True, "run", stream=buf)
    with bar.section("first"):
        time.sleep(0.01)
    with bar.section("second"):
        pass
    lines = buf.getvalue().splitlines()
    assert lines[0] == "run: first ..." and lines[1].startswith("run: first: ")
    assert list(bar.timings) == ["first", "second"] and bar.timings["first"] >= 0.01
    import re
    assert re.fullmatch(r"time per section: first \d+\.\d s, second \d+\.\d s; total \d+\.\d s",
                        bar.summary())
    quiet = Progress(False, "run", stream=buf)
    with quiet.section("x"):
        pass
    assert "x" in quiet.timings and len(buf.getvalue().splitlines()) == 4
