"""Accuracy of the two float routes against the exact reference (method="exact": the same model
polynomials in 60-digit arithmetic), and the exact handling of cancellations.

Measured ranges (each parameter of the car and strut scaled independently, log-uniform, by up
to 10^d from the layout's defaults; docs in README "How the numbers are checked"):
* fast path: <= 3e-13 for d = 1, <= 4e-13 for d = 2, <= 6e-13 for d = 4, no inf/finite
  disagreement (also for nine layouts at d = 3, where float64 once called a nearly undamped
  design unstable: see UNDAMPED); before the checks it was 1e-6 with inf/finite
  disagreements at d = 2.
* control path: accepted only within CONTROL_TOL = 1e-8 of a checked value, else the exact value
  with an AccuracyWarning; measured <= 2e-12 for d = 1 on the paper's layouts.
"""

import warnings

import numpy as np
import pytest

import isd_control as isd
from isd_control import Damper, Inerter, Spring, parallel, series
from isd_control.errors import AccuracyWarning

USER = isd.QuarterCar(parallel(Spring(), series(Inerter(), parallel(Damper(), Spring("k2")))),
                      {"k2": 30000.0, "b": 300.0}, name="user")
CARS = {"passive": isd.get_layout("passive"), "series": isd.get_layout("series"),
        "parallel": isd.get_layout("parallel"), "user": USER}


def rel_err(a, ref):
    a, ref = np.asarray(a, float), np.asarray(ref, float)
    assert not np.any(np.isnan(a))
    assert np.array_equal(np.isinf(a), np.isinf(ref)), (a, ref)      # no inf/finite mix-up
    fin = np.isfinite(ref)
    return float(np.max(np.abs(a[fin] / ref[fin] - 1.0), initial=0.0))


def designs(car, decades, n, seed):
    rng = np.random.default_rng(seed)
    v0 = car.resolve()
    return {k: v0[k] * 10.0 ** rng.uniform(-decades, decades, n) for k in v0}


def exact(car, P):
    n = len(next(iter(P.values())))
    return np.array([isd.h2_rms(car, {k: float(v[i]) for k, v in P.items()}, method="exact")
                     .as_array() for i in range(n)])


@pytest.mark.parametrize("layout", ["passive", "series", "parallel"])
def test_paper_designs_agree_with_the_exact_reference(layout):
    ref = isd.h2_rms(layout, method="exact").as_array()
    # float64 rounding of a well-conditioned recursion: a few ulp
    assert rel_err(isd.h2_rms(layout).as_array(), ref) < 1e-14
    assert rel_err(isd.h2_rms(layout, method="control").as_array(), ref) < 1e-13


@pytest.mark.parametrize("name", list(CARS))
def test_within_a_decade_of_the_defaults_both_paths_agree_to_1e_9(name):
    car = CARS[name]
    P = designs(car, 1, 25, seed=11)
    ref = exact(car, P)
    assert rel_err(isd.h2_rms(car, P).as_array(), ref) < 1e-11      # measured <= 3e-13
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)             # none needed in range
        ctrl = np.array([isd.h2_rms(car, {k: float(v[i]) for k, v in P.items()},
                                    method="control").as_array() for i in range(25)])
    assert rel_err(ctrl, ref) < 1e-8 if name == "user" else rel_err(ctrl, ref) < 1e-9


@pytest.mark.slow
@pytest.mark.parametrize("decades, tol", [(2, 1e-11), (4, 1e-11)])
@pytest.mark.parametrize("name", list(CARS))
def test_far_from_the_defaults_the_fast_path_stays_exact(name, decades, tol):
    car = CARS[name]
    P = designs(car, decades, 60, seed=decades)
    ref = exact(car, P)
    batch = isd.h2_rms(car, P).as_array()
    assert rel_err(batch, ref) < tol         # measured 4e-13 (d = 2) and 6e-13 (d = 4)
    scalar = np.array([isd.h2_rms(car, {k: float(v[i]) for k, v in P.items()}).as_array()
                       for i in range(60)])
    assert rel_err(scalar, ref) < tol
    # far out, control.lyap may disagree with the checked value: then the exact value comes
    # back with an AccuracyWarning. Ignoring those warnings made this a test that could not
    # fail (issue 27 audit): the values control.lyap gave must be within CONTROL_TOL of the
    # 60-digit route, and most designs must have been its own (measured: 0-40 of 60 fall back)
    ctrl, fell = [], []
    for i in range(60):
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            ctrl.append(isd.h2_rms(car, {k: float(v[i]) for k, v in P.items()},
                                   method="control").as_array())
        fell.append(any(issubclass(w.category, AccuracyWarning) for w in seen))
    ctrl, fell = np.array(ctrl), np.array(fell)
    assert (~fell).sum() >= 15, f"control.lyap's value was accepted for {(~fell).sum()} of 60"
    assert rel_err(ctrl[~fell], ref[~fell]) < 1e-8       # measured <= 4.4e-9
    assert rel_err(ctrl[fell], ref[fell]) < 1e-11 if fell.any() else True


@pytest.mark.parametrize("p, float64_says_stable", [
    # a Routh pivot of 1e-16 of its scale: float64 calls it unstable (this design was reported
    # unbounded before); its variance is finite (found by random search at 10^+-3)
    ({"ms": 0.3912, "mu": 17890.0, "kt": 621.9, "k": 2582000.0, "b": 80.49, "c": 669500.0}, False),
    # a pivot of 3e-7 of its scale: stable, but too close to call in float64
    ({"ms": 1.03, "mu": 4471.0, "kt": 7.1e6, "k": 2.0e6, "c": 41.0, "b": 8.8e4}, True),
])
def test_nearly_marginal_designs_are_decided_by_the_exact_route(p, float64_says_stable):
    from isd_control.numerics.recursion import MARGIN_TOL, variance_from_polynomials
    car = isd.get_layout("series")
    den, nums = car.polynomials(car.resolve(p), isd.RoadModel())
    raw = np.array(variance_from_polynomials(den, nums))       # the bare float64 recursion
    assert np.all(np.isfinite(raw)) == float64_says_stable     # the precondition of the case
    ref = isd.h2_rms(car, p, method="exact").as_array()
    assert np.all(np.isfinite(ref))
    assert rel_err(isd.h2_rms(car, p).as_array(), ref) < 1e-9
    assert MARGIN_TOL > 3e-7


def test_the_control_path_never_returns_silent_zeros():
    for layout in ("series", "passive"):                 # zeros (series), SlycotError (passive)
        with pytest.warns(AccuracyWarning, match="ill-conditioned"):
            r = isd.h2_rms(layout, {"c": 1e12}, method="control").as_array()
        ref = isd.h2_rms(layout, {"c": 1e12}, method="exact").as_array()
        assert np.all(r > 0) and rel_err(r, ref) < 1e-12
        assert rel_err(isd.h2_rms(layout, {"c": 1e12}).as_array(), ref) < 1e-9


@pytest.mark.parametrize("method", ["fast", "control", "exact"])
def test_unbounded_is_inf_on_every_path(method):
    # the undamped car: poles on the imaginary axis
    for layout, p in (("passive", {"c": 0.0}), ("series", {"c": 0.0}), ("series", {"b": 0.0})):
        r = isd.h2_rms(layout, p, method=method).as_array()
        assert np.all(np.isposinf(r)), (layout, p, r)


# --- cancellations kept exact ------------------------------------------------------------

def _shuffled(net, rng):
    """The same network with every series/parallel group reordered and regrouped."""
    if not isinstance(net, (isd.Series, isd.Parallel)):
        return net
    parts = [_shuffled(p, rng) for p in net.parts]
    rng.shuffle(parts)
    join = isd.series if isinstance(net, isd.Series) else isd.parallel
    if len(parts) > 2 and rng.random() < 0.5:                  # regroup: associativity
        return type(net)((type(net)(tuple(parts[:2])),) + tuple(parts[2:]))
    return join(*parts)


def test_canonical_form_is_blind_to_order_and_grouping():
    rng = np.random.default_rng(0)
    nets = [parallel(Spring(), Damper(), series(Inerter(), Spring("k2")), series(Spring("k2"), Inerter())),
            parallel(Spring(), series(Inerter(), parallel(Damper(), Spring("k2"))), Damper("c3")),
            series(parallel(Spring(), Damper()), parallel(Inerter(), Spring("k2")), Damper("c3"))]
    vals = {"k": 22000.0, "c": 1000.0, "b": 300.0, "k2": 50000.0, "c3": 700.0}
    for net in nets:
        ref = isd.h2_rms(isd.QuarterCar(net), {k: v for k, v in vals.items() if k in net.symbols})
        for _ in range(10):
            other = _shuffled(net, rng)
            assert other.canonical_key == net.canonical_key
            r = isd.h2_rms(isd.QuarterCar(other), {k: v for k, v in vals.items()
                                                   if k in net.symbols})
            np.testing.assert_allclose(r.as_array(), ref.as_array(), rtol=1e-12)
    # and different networks have different keys
    assert nets[0].canonical_key != nets[1].canonical_key
    assert series(Spring(), Damper()).canonical_key != parallel(Spring(), Damper()).canonical_key


def test_twins_written_in_another_order_are_finite_on_both_paths():
    # the example: identical resonators, one written (b, k2), the other (k2, b)
    net = parallel(Spring("k"), Damper("c"), series(Inerter("b"), Spring("k2")),
                   series(Spring("k2"), Inerter("b")))
    car = isd.QuarterCar(net, {"b": 100.0, "k2": 50000.0})
    fast = isd.h2_rms(car).as_array()
    assert np.all(np.isfinite(fast))
    np.testing.assert_allclose(isd.h2_rms(car, method="control").as_array(), fast, rtol=1e-9)
    # independent route: two equal parallel branches are one branch of twice the admittance
    one = isd.QuarterCar(parallel(Spring("k"), Damper("c"), series(Inerter("b2"), Spring("k22"))),
                         {"b2": 200.0, "k22": 100000.0})
    np.testing.assert_allclose(isd.h2_rms(one).as_array(), fast, rtol=1e-12)


def test_a_branch_with_a_zero_element_in_series_vanishes_exactly():
    # series(b, c2) with c2 = 0 carries no force: the passive car, exactly (it was inf)
    car = isd.QuarterCar(parallel(Spring("k"), Damper("c"), series(Inerter("b"), Damper("c2"))),
                         {"b": 300.0})
    passive = isd.h2_rms("passive").as_array()
    for method in ("fast", "control", "exact"):
        np.testing.assert_allclose(isd.h2_rms(car, {"c2": 0.0}, method=method).as_array(),
                                   passive, rtol=1e-12)
    # continuous at the limit, and in a batch mixed with live branches
    batch = isd.h2_rms(car, {"c2": np.array([0.0, 1e-12, 1.0])}).as_array()
    np.testing.assert_allclose(batch[0], passive, rtol=1e-12)
    np.testing.assert_allclose(batch[1], passive, rtol=1e-9)
    assert not np.allclose(batch[2], passive, rtol=1e-6)


def test_different_branches_sharing_a_resonance_are_finite():
    # not identical, not structurally cancellable: k1/b1 = k2/b2 (one imaginary-axis factor)
    net = parallel(Spring("k"), Damper("c"), series(Inerter("b1"), Spring("k1")),
                   series(Inerter("b2"), Spring("k2")))
    car = isd.QuarterCar(net, {"b1": 100.0, "k1": 50000.0, "b2": 200.0, "k2": 100000.0})
    fast = isd.h2_rms(car).as_array()
    assert np.all(np.isfinite(fast))
    np.testing.assert_allclose(isd.h2_rms(car, method="control").as_array(), fast, rtol=1e-8)
    # the limit of detuned designs (no shared factor, well-conditioned) tends to it
    for eps in (1e-4, 1e-5):
        det = isd.h2_rms(car, {"k2": 100000.0 * (1 + eps)}).as_array()
        np.testing.assert_allclose(det, fast, rtol=50 * eps)


# a stiff spring in series with a small inerter network: the atlas's slow structures
STIFF = isd.QuarterCar(
    parallel(Spring(), series(Spring("k1"), parallel(Inerter(), series(Damper(), Spring("k2"))))),
    {"k1": 1e7, "k2": 3e4, "b": 50.0}, name="stiff")


@pytest.mark.skipif(isd.numerics.pipeline.WIDE_FLOAT is None, reason="numpy has no float wider than float64 here")
@pytest.mark.parametrize("name", ["series", "user", "stiff"])
def test_designs_float64_cannot_vouch_for_are_vouched_in_the_wider_float_or_exactly(name):
    # far from the defaults (10^+-3 per parameter) many designs are suspect in float64; the
    # wider float vouches for part of them with the same checks at its precision, the exact
    # route takes the rest: every value agrees with the 60-digit reference
    from isd_control.numerics.pipeline import wide_recheck as _wide_recheck
    from isd_control.numerics.recursion import ERROR_TOL, variances_checked
    car = STIFF if name == "stiff" else CARS[name]
    P = designs(car, 3, 300, seed=5)
    v = car.resolve(P)
    den, nums = car.polynomials(v, isd.RoadModel())
    _, suspect = variances_checked(den, nums)
    bad = np.flatnonzero(suspect)
    assert bad.size > 30                                  # the case is exercised
    sub = {k: np.broadcast_to(x, (300,))[bad] for k, x in v.items()}
    wide, ok = _wide_recheck(car, sub, isd.RoadModel(), None)
    ref = exact(car, {k: x[bad] for k, x in P.items()})
    # measured: 35-65 % of the suspects vouched, within 1.5e-12 of the reference
    assert ok.mean() > 0.25
    assert rel_err(np.sqrt(wide[:, ok].T), ref[ok]) < ERROR_TOL
    got = isd.h2_rms(car, P).as_array()[bad]
    assert rel_err(got, ref) < ERROR_TOL


# issue 22 (13): a nearly undamped design whose Routh pivot float64 computed at -2.9e-4 of its
# scale (clearly "unstable"); its variances are finite (and huge). Both float paths returned
# inf without a warning; a passive strut cannot be unstable, so float64's verdict is never
# trusted and the exact route decides.
UNDAMPED = isd.QuarterCar(parallel(Spring(), Inerter(), series(Damper(), Spring("k1"))),
                          {"k1": 30000.0, "b": 300.0}, name="b-ck")
P_UNDAMPED = {"ms": 9.61530183986963, "mu": 728.6817455825916, "kt": 85379067.05472827,
              "b": 120142.70815016839, "c": 8209.55550447738, "k1": 112.2068202375841}


def test_a_design_float64_calls_unstable_is_decided_by_the_exact_route():
    from isd_control.numerics.recursion import core as _core
    den, nums = UNDAMPED.polynomials(UNDAMPED.resolve(P_UNDAMPED), isd.RoadModel())
    _, stable, margin = _core(den, nums)
    assert not stable and margin < -1e-4                 # the precondition: float64 says unstable
    ref = isd.h2_rms(UNDAMPED, P_UNDAMPED, method="exact").as_array()
    assert np.all(np.isfinite(ref)) and ref[0] > 1e10
    assert rel_err(isd.h2_rms(UNDAMPED, P_UNDAMPED).as_array(), ref) < 1e-12
    batch = {k: np.full(3, v) for k, v in P_UNDAMPED.items()}
    assert rel_err(isd.h2_rms(UNDAMPED, batch).as_array(), np.tile(ref, (3, 1))) < 1e-12
    with pytest.warns(AccuracyWarning, match="ill-conditioned"):   # control.lyap: inf
        assert rel_err(isd.h2_rms(UNDAMPED, P_UNDAMPED, method="control").as_array(), ref) < 1e-12


NINE = {**CARS, "b-ck": UNDAMPED,
        "c-bk": isd.QuarterCar(parallel(Spring(), series(Inerter(), Spring("k1")), Damper()),
                               {"k1": 30000.0, "b": 300.0}),
        "c-(b|k)": isd.QuarterCar(parallel(Spring(), series(Damper(), parallel(Inerter(),
                                  Spring("k1")))), {"k1": 30000.0, "b": 300.0}),
        "bck": isd.QuarterCar(parallel(Spring(), series(Inerter(), Damper(), Spring("k1"))),
                              {"k1": 30000.0, "b": 300.0}),
        "c-(c|b)": isd.QuarterCar(parallel(Spring(), series(Damper("c1"), parallel(
            Damper("c2"), Inerter()))), {"c1": 1500.0, "c2": 1500.0, "b": 300.0})}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(NINE))
def test_inf_and_finite_agree_with_the_exact_route_within_three_decades(name):
    # the audit's setting: every parameter within 10^±3 of its default, each design of the
    # fast batch against the exact route (300 a layout, 2,700 in all)
    car = NINE[name]
    P = designs(car, 3, 300, seed=22)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        got = isd.h2_rms(car, P).as_array()
    assert rel_err(got, exact(car, P)) < 1e-11             # and no inf/finite mix-up (rel_err)


# ---- one accuracy rule for every vehicle (issue 39, item 3) ----------------------------------
# Struts of 1e10 N/m (the wheels locked to the body) make every vehicle ill-conditioned in
# float64. On coherent tracks with the pitch inertia that decouples the axles
# (iy = ms lf lr), each corner of the half and full car is a quarter car of body mass
# ms lr / (lf + lr) (half car) or half that (full car): the quarter car's 60-digit route is an
# independent reference for the front corner.

def _stiff_cases():
    hd, fd = isd.HALF_CAR_DEFAULTS, isd.FULL_CAR_DEFAULTS
    half = (isd.HalfCar("passive", "passive"), {"k": 1e10, "iy": hd["ms"] * hd["lf"] * hd["lr"]},
            isd.RoadModel(v=20.0), "front_",
            {"k": 1e10, "ms": hd["ms"] * hd["lr"] / (hd["lf"] + hd["lr"]), "mu": hd["muf"],
             "kt": hd["ktf"]})
    full = (isd.FullCar("passive", "passive"), {"k": 1e10, "iy": fd["ms"] * fd["lf"] * fd["lr"]},
            isd.TwoTrackRoad(isd.RoadModel(v=20.0), "coherent"), "fl_",
            {"k": 1e10, "ms": fd["ms"] * fd["lr"] / (2 * (fd["lf"] + fd["lr"]))})
    return {"half": half, "full": full}


@pytest.mark.parametrize("vehicle", ["quarter", "half", "full"])
def test_an_ill_conditioned_design_is_recomputed_not_refused_nor_wrong_on_every_vehicle(vehicle):
    road = isd.RoadModel(v=20.0)
    if vehicle == "quarter":
        quarter = {"k": 1e10}
        car, params, road_v, prefix = "passive", quarter, road, ""
    else:
        car, params, road_v, prefix, quarter = _stiff_cases()[vehicle]
    ref = isd.h2_rms("passive", quarter, road, method="exact")
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)    # vouched: no warning either
        one = isd.h2_rms(car, params, road_v)
        # the same design inside a batch beside an ordinary one: never a raise, each value
        # its own design's
        batch = isd.h2_rms(car, {**params, "k": [1e10, 2e4]}, road_v)
    for out in ("body_acceleration", "suspension_working_space", "dynamic_tire_load"):
        got = getattr(one, prefix + out)
        # the realization's entries (k/mu ~ 2e8 beside 1) are the floats given: their rounding
        # moves the variance by up to 1.5e-7 here (measured on both vehicles), float64 on the
        # unbalanced route by 8e-4 (what the rule catches)
        assert got == pytest.approx(getattr(ref, out), rel=1e-6), out
        assert np.ravel(getattr(batch, prefix + out))[0] == pytest.approx(got, rel=1e-9), out
    ordinary = isd.h2_rms(car, {**params, "k": 2e4}, road_v).as_array()
    np.testing.assert_allclose(batch.as_array()[1], ordinary, rtol=1e-9)


def test_a_realization_no_route_can_vouch_for_is_the_float_value_with_a_warning(monkeypatch):
    # the high-precision route fails (a defective state matrix has no eigenbasis): the value
    # of float64 is returned, finite, with an AccuracyWarning naming the output
    import isd_control.numerics.exact as exact_module

    def defective(*args, **kwargs):
        raise ZeroDivisionError("matrix is numerically singular")

    monkeypatch.setattr(exact_module, "statespace_variances_exact", defective)
    car, params, road, _, _ = _stiff_cases()["full"]
    with pytest.warns(AccuracyWarning, match="cancel by a factor"):
        got = isd.h2_rms(car, params, road).as_array()
    assert np.all(np.isfinite(got)) and np.all(got >= 0)


def test_the_high_precision_realization_route_against_a_closed_form():
    # x' = -a x + w, y = x and y(t - τ) added: Var = (1 + 1 + 2 e^{-a τ}) / (2 a)
    from isd_control.numerics.exact import statespace_variances_exact
    a, tau = 3.0, 0.4
    A, B, C = np.array([[-a]]), np.array([[1.0]]), np.array([[1.0]])
    got = statespace_variances_exact(A, B, [C, C], [0.0, tau])[0]
    assert got == pytest.approx((2 + 2 * np.exp(-a * tau)) / (2 * a), rel=1e-14)
    # an unstable realization is unbounded
    assert statespace_variances_exact(-A, B, [C], [0.0])[0] == np.inf


def test_a_mode_float64_puts_on_the_axis_is_reported_unbounded_with_a_warning():
    # issue 40: a wheelbase of 20 km (inside the parameters' range) returned inf for every
    # output without a word: a pitch mode of 2e8 rad/s beside wheel hops at 65 rad/s, whose
    # real part float64 puts at +2e-8. Unbounded is what float64 can say; it says so
    car = isd.HalfCar("passive", "passive")
    with pytest.warns(AccuracyWarning, match="imaginary axis"):
        r = isd.h2_rms(car, {"lf": 1e4, "lr": 1e4})
    assert np.all(np.isinf(r.as_array()))
    # with the pitch inertia that decouples the axles the same car is two quarter cars,
    # float64 resolves it, and no warning is given (the quarter car's 60-digit route agrees)
    d = isd.HALF_CAR_DEFAULTS
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)
        r = isd.h2_rms(car, {"lf": 1e4, "lr": 1e4, "iy": d["ms"] * 1e8})
    q = isd.h2_rms("passive", {"ms": d["ms"] / 2, "mu": d["muf"], "kt": d["ktf"]}, method="exact")
    assert r.front_body_acceleration == pytest.approx(q.body_acceleration, rel=1e-9)
