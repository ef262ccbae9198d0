"""Property-based fuzzing of the API and the command line: every outcome is a named error or a
correct value (never NaN, never another exception, never a traceback)."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import isd_control as isd
from isd_control.cli import main

from fuzz_table import JUNK, TABLE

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
    # every other subcommand but the two that write reports (tests/test_cli.py, test_faults.py)
    "halfcar", "mc", "comfort", "loads", "front_c=900", "rear_b=0", "ms=nan", "--weighting",
    "Wk", "Wd", "iso", "none", "--duration", "30", "1e300", "--dt", "0.02", "nan",
    "--replicates", "2", "1e11", "--objective", "body_acceleration", "eq11", "v=20,20",
    "--exact", "exact", "inf", "\u2225", "k\n",
    # realize and its expressions (bound: a legitimately long run at its defaults, its
    # options' mistakes are tests/test_cli.py's)
    "realize", "1/(s-1)", "s^2", "1000+22000/s", "(s^2+s+1)/(s^2+s+4)", "s**0.5", "1/0",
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


# -- every public function's keywords (tests/fuzz_table.py) ----------------------------
#: Runs whose cost grows with a valid value (a duration, a count of replicates).
COSTLY = ("monte_carlo_rms", "simulate")


def _keyword_case(name):
    call, keywords, slow = TABLE[name]
    # the long runs take the junk values only: a random valid number (n_replicates=90000,
    # n_samples=2**23) is a legitimately long run, not a finding
    junk = st.sampled_from(JUNK)
    return st.tuples(st.sampled_from(keywords),
                     junk if slow or name in COSTLY else st.one_of(junk, junk_scalars, values))


def _is_named_or_a_value(name, keyword, value):
    import warnings
    call = TABLE[name][0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")             # warnings are outcomes too
        try:
            call(**{keyword: value})
        except NAMED as err:
            assert f"parameter {err.name!r} = " in str(err)
            return
    # a value: nothing to check beyond no exception (each function's tests check values)


FAST = [n for n, (_, _, slow) in TABLE.items() if not slow]
SLOW = [n for n, (_, _, slow) in TABLE.items() if slow]


def _fuzz(name, n):
    # derandomized: the same cases on every run (CI never turns red by chance); the search
    # was run with random seeds when the table was written
    @settings(max_examples=n, deadline=None, suppress_health_check=list(HealthCheck),
              database=None, derandomize=True)
    @given(case=_keyword_case(name))
    def run(case):
        _is_named_or_a_value(name, *case)
    run()


@pytest.mark.parametrize("name", FAST)
def test_every_keyword_is_a_named_error_or_a_value(name):
    _fuzz(name, 25)


@pytest.mark.slow
@pytest.mark.parametrize("name", SLOW)
def test_every_keyword_of_the_long_runs_is_a_named_error_or_a_value(name):
    _fuzz(name, 12)


def test_the_keyword_table_covers_the_public_api():
    # every public function or class of the toolbox with keywords is in the table, or is
    # named here with the reason it is not fuzzed there
    elsewhere = {
        # paths, clients and the reports they write: tests/test_faults.py, test_sweep.py
        "write_atlas_report", "atlas_report",
        # structural inputs (networks, cars, results) fuzzed through their builders
        "Network", "Series", "Parallel", "Bridge", "series", "parallel", "bridge", "HalfCar",
        "FullCar", "as_car",
        "get_layout", "register_layout", "unregister_layout", "network_layout", "compact_name",
        "car_polynomials", "geometry_keys", "h2_variance_polynomial", "h2_variance_statespace",
        "road_response", "time_response_plot", "pareto_plot", "atlas_plot", "atlas_summary",
        "load_spectrum_plot", "weighting_coefficients", "StrutLoads", "Variable", "Peak",
        "PeakPair", "PositiveRealClass", "ladder_table", "ladder_plot", "regret_table",
        "Envelope", "stiffness_plot",
        # a long run at every valid value: its keywords' mistakes are tests/test_ladder.py's
        "ladder",
        # the explorer's widgets: built by explore (in the table)
        "Explorer",
        # no arguments: tests/test_workers.py checks what it returns
        "get_workers",
    }
    missing = []
    for name in isd.__all__:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)    # the deprecated aliases
            obj = getattr(isd, name)
        if not callable(obj) or (isinstance(obj, type) and issubclass(obj, BaseException)):
            continue
        if isinstance(obj, type) and getattr(obj, "__dataclass_fields__", None) and \
                name not in TABLE and name not in elsewhere and name[0].isupper():
            continue                                   # result records, built by the API
        if name not in TABLE and name not in elsewhere:
            missing.append(name)
    assert not missing, missing


# ---- the admittance parser on generated expressions (issue 40) ---------------------------
# An expression tree of numbers (integers, decimals, exponent forms), s, + - * /, integer
# powers and parentheses, to depth 6: parse_admittance either gives N/D equal to the tree
# evaluated directly in complex arithmetic at a test point, or a named error; never another
# exception.

_NUMBER = st.one_of(st.integers(0, 10**6).map(str),
                    st.decimals(min_value=0, max_value=1e4, places=3, allow_nan=False,
                                allow_infinity=False).map(str),
                    st.tuples(st.integers(1, 9), st.integers(-6, 6)).map(lambda t: f"{t[0]}e{t[1]}"))
_LEAF = st.one_of(_NUMBER, st.just("s"))


def _compose(children):
    return st.one_of(
        st.tuples(children, st.sampled_from(["+", "-", "*", "/"]), children).map(
            lambda t: f"({t[0]} {t[1]} {t[2]})"),
        st.tuples(children, st.integers(-3, 3)).map(lambda t: f"({t[0]})^{t[1]}"),
        children.map(lambda c: f"-{c}"))


def _deep(depth):
    """Trees of at least `depth` levels of operations (hypothesis's recursive strategy left
    most of its examples a dozen characters long)."""
    tree = _LEAF
    for _ in range(depth):
        tree = _compose(tree)
    return tree


_EXPRESSION = st.one_of(st.recursive(_LEAF, _compose, max_leaves=40),
                        st.integers(3, 7).flatmap(_deep))


def _direct(text, s):
    """The expression evaluated by Python's complex arithmetic (^ as **), or None."""
    try:
        with np.errstate(all="raise"):
            v = eval(text.replace("^", "**"), {"__builtins__": {}}, {"s": s})  # noqa: S307
    except (ZeroDivisionError, OverflowError, FloatingPointError, ArithmeticError):
        return None
    v = complex(v)
    return v if math.isfinite(v.real) and math.isfinite(v.imag) else None


@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck),
          database=None, derandomize=True)
@given(text=_EXPRESSION)
def test_the_parser_on_generated_expressions_is_exact_or_a_named_error(text):
    from isd_control.networks.positive_real import parse_admittance
    try:
        num, den = parse_admittance(text)
    except NAMED as err:
        assert f"parameter {err.name!r} = " in str(err)
        return
    s = 0.37 + 1.13j                        # away from the roots a generated tree has
    want = _direct(text, s)
    d = np.polyval(den, s)
    if want is None or d == 0 or not np.all(np.isfinite(num)) or not np.all(np.isfinite(den)):
        return
    got = np.polyval(num, s) / d
    # the exact polynomials rounded to float, evaluated once: their rounding against the
    # direct route's, through the tree's cancellations (up to 40 leaves): a relative 1e-6
    # of the terms' size
    scale = max(abs(want), abs(got), 1e-300)
    assert abs(got - want) <= 1e-6 * scale or abs(want) > 1e250, (text, got, want)
