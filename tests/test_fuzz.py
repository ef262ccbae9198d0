"""Property-based fuzzing of the API and the command line: every outcome is a named error or a
correct value (never NaN, never another exception, never a traceback)."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import isd_control as isd
from isd_control.cli import main

NAMED = (isd.ParameterError, isd.ParameterTypeError)

junk_scalars = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-1e6, max_value=1e6),
    st.floats(min_value=1e-320, max_value=1e308),
    st.integers(min_value=-10**30, max_value=10**30),
    st.booleans(), st.none(), st.text(max_size=5),
    st.complex_numbers(allow_nan=False, max_magnitude=1e6),
)
values = st.one_of(
    junk_scalars,
    st.lists(st.floats(min_value=0.0, max_value=1e5), max_size=4),
    st.lists(st.lists(st.floats(min_value=0.0, max_value=1e5), max_size=3), max_size=3),
    st.lists(junk_scalars, max_size=3),
    st.builds(lambda n: np.linspace(0.0, 1.0, n), st.integers(0, 5)),
)
keys = st.sampled_from(["ms", "mu", "k", "kt", "c", "b", "e", "p", "m", "r", "zeta", "k2", ""])
params = st.dictionaries(keys, values, max_size=4)
layouts = st.sampled_from(["passive", "series", "parallel", "nope", 3, None])


def _check_rms(result):
    arr = result.as_array()
    assert not np.any(np.isnan(arr)), arr
    assert np.all(arr >= 0)


@pytest.mark.filterwarnings("ignore::isd_control.errors.AccuracyWarning")   # an outcome too
@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(layout=layouts, p=params, method=st.sampled_from(["fast", "control", "fast", "x"]))
def test_h2_rms_is_a_named_error_or_a_value(layout, p, method):
    try:
        r = isd.h2_rms(layout, p, method=method)
    except NAMED:
        return
    _check_rms(r)
    # and it is the right value: the other float route agrees where both are finite (one
    # design only: the control path takes no batches)
    arr = r.as_array()
    if arr.ndim == 1 and method == "fast" and np.all(np.isfinite(arr)):
        other = isd.h2_rms(layout, p, method="exact").as_array()
        np.testing.assert_allclose(arr, other, rtol=1e-10)      # measured <= 1e-12


@settings(max_examples=150, deadline=None)
@given(p=params, f_min=st.one_of(st.floats(-1, 50), st.just(0.05)),
       n_grid=st.one_of(st.integers(-5, 5000), st.just(4000)))
def test_frequency_peaks_is_a_named_error_or_a_value(p, f_min, n_grid):
    try:
        pk = isd.frequency_peaks("series", p, f_min=f_min, n_grid=n_grid)
    except NAMED:
        return
    for pair in pk.values():
        for peak in pair:
            assert not math.isnan(peak.gain) and peak.gain > 0
            assert f_min <= peak.frequency_hz <= 200.0


@settings(max_examples=100, deadline=None)
@given(gq=junk_scalars, v=junk_scalars, cutoff=st.one_of(junk_scalars, st.just(0.111)))
def test_road_model_is_a_named_error_or_valid(gq, v, cutoff):
    try:
        road = isd.RoadModel(gq=gq, v=v, cutoff=cutoff)
    except NAMED:
        return
    assert road.gq > 0 and road.v > 0 and road.cutoff >= 0
    assert math.isfinite(road.noise_gain) or road.noise_gain == math.inf


tokens = st.sampled_from([
    "rms", "peaks", "sweep", "optimize", "series", "passive", "parallel", "bogus", "--set",
    "c=1000", "c=0", "p=0", "p=abc", "e=1e200", "c=1e308", "b=300", "e=0.01", "--json",
    "--axis", "c=0:4000:3", "c=1,2", "e=0:0.1:x", "--speed", "-5", "20", "--road-class", "Z", "D",
    "--gain", "paper_eq10", "--method", "control", "--stall", "0", "2", "--seed", "-1",
    "--pop", "3", "--no-progress", "=", "--", "",
])


@settings(max_examples=200, deadline=None)
@given(argv=st.lists(tokens, max_size=8))
def test_the_command_line_never_shows_a_traceback(argv):
    import contextlib
    import io
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:                 # argparse: usage errors and --help
            code = exc.code if isinstance(exc.code, int) else 1
    assert code in (0, 2), (argv, err.getvalue())
    assert "Traceback" not in err.getvalue()
    if code == 2:
        assert len(err.getvalue().strip().splitlines()) <= 1 or "usage:" in err.getvalue()
