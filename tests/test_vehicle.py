"""The vehicle protocol and the general assembly routine (isd_control.models.vehicle)."""

import itertools

import numpy as np
import pytest

import isd_control as isd
from isd_control.optimization.atlas import structure_car
from isd_control.numerics.delayed import delayed_h2
from isd_control.networks.structures import enumerate_networks
from isd_control.models.vehicle import Vehicle, assemble, cancel_common_s


@pytest.mark.parametrize("n", [1, 2, 3])
def test_the_assembled_quarter_car_is_the_closed_form(n):
    # An independent route: Cramer's rule on the 2x2 polynomial system against the
    # hand-derived car_polynomials, for every atlas strut of n elements at random values:
    # the same three transfer functions on the imaginary axis (both exact rational functions, evaluated in float64: 1e-11 leaves
    # room for the rounding of ~10 coefficient products and Horner's rule)
    rng = np.random.default_rng(n)
    w = 1j * np.geomspace(0.1, 1e3, 40)
    for st in enumerate_networks(n):
        car = structure_car(st)
        typical = {isd.Spring: 22000.0, isd.Damper: 1500.0, isd.Inerter: 300.0}
        given = {el.symbol: typical[type(el)] for el in car.strut.elements()}
        values = {k: float(v) * rng.uniform(0.5, 2.0)
                  for k, v in car.resolve(given, scalar=True).items()}
        N, D = (np.array([float(x) for x in p]) for p in car.strut.admittance_polynomials(values))
        den, nums = assemble(car.assembly(values))
        den, nums = cancel_common_s(den, nums[0])
        P, ref = isd.car_polynomials(tuple(N), tuple(D), values["ms"], values["mu"], values["kt"])
        P = [float(x) for x in P]
        # the assembly keeps a common factor D (both rows were multiplied by the strut's
        # denominator): the same transfer functions, of higher degree
        assert len(np.trim_zeros(den, "f")) >= len(np.trim_zeros(P, "f")), st.name
        for got, want in zip(nums, ref):
            g = np.polyval(got, w) / np.polyval(den, w)
            h = np.polyval([float(x) for x in want], w) / np.polyval(P, w)
            np.testing.assert_allclose(g, h, rtol=1e-11, err_msg=st.name)


def _naive_det(M):
    """The permutation expansion (n! terms), for checking the memoized Laplace expansion."""
    n = len(M)
    total = np.zeros(1)
    for perm in itertools.permutations(range(n)):
        sign = np.linalg.det(np.eye(n)[list(perm)])
        term = np.array([1.0])
        for i, j in enumerate(perm):
            term = np.convolve(term, M[i][j])
        total = np.polyadd(total, round(sign) * term)
    return total


@pytest.mark.parametrize("n", [2, 4, 6])
def test_the_memoized_determinant_is_the_permutation_expansion(n):
    # small integer coefficients: every product and sum is exact in float64, so the two
    # expansions must agree exactly (whatever the order of their terms)
    from isd_control.models.vehicle import _det
    rng = np.random.default_rng(n)
    M = [[rng.integers(-3, 4, size=rng.integers(1, 4)).astype(float) * (rng.random() < 0.8)
          for _ in range(n)] for _ in range(n)]
    got = np.trim_zeros(_det(M), "f")
    want = np.trim_zeros(_naive_det(M), "f")
    np.testing.assert_array_equal(got, want)


def test_the_vehicles_implement_the_protocol():
    for car in (isd.get_layout("series"), isd.HalfCar("series", "parallel")):
        assert isinstance(car, Vehicle)
        assert set(car.goal_outputs) <= set(car.outputs)
        assert set(car.output_units) == set(car.outputs)
        assert car.weightings[0] is None
        assert isinstance(isd.h2_rms(car), car.result_type)
        assert len(car.struts) == len(car.road_inputs)
        passive, params = car.passive_counterpart({})
        assert isd.h2_rms(passive, params).as_array().shape == (len(car.outputs),)
    hc = isd.HalfCar("series", "parallel")
    assert hc.road_delays(hc.resolve(), 20.0) == (0.0, (1.2 + 1.4) / 20.0)


def test_a_vehicle_without_delays_is_not_sent_to_the_delayed_route():
    with pytest.raises(isd.ParameterTypeError, match="'car'"):
        delayed_h2(isd.get_layout("series"))


@pytest.mark.parametrize("call", [
    lambda car: isd.natural_frequencies(car),
    lambda car: isd.nonlinear_monte_carlo(car),
])
def test_quarter_car_functions_name_the_routes_that_take_every_vehicle(call):
    # a half car given to a quarter-car function: a type error naming the routes that take it
    with pytest.raises(isd.ParameterTypeError, match="is a half car.*frequency_response"):
        call(isd.HalfCar("series", "series"))


@pytest.mark.parametrize("layout", ["passive", "series", "parallel"])
def test_the_delayed_route_on_a_quarter_car_is_h2_rms(layout):
    # the protocol's model of the quarter car through the delayed route (scipy's Lyapunov
    # solution, one undelayed input) against Åström's recursion of h2_rms: two independent
    # routes; a Lyapunov solve of a balanced 5-state system is good to ~1e-12 here
    from isd_control.numerics.delayed import _lyap_scipy, delayed_variances
    car = isd.get_layout(layout)
    values = car.resolve(scalar=True)
    den, nums = car.model(values, isd.RoadModel())
    var = delayed_variances(den, nums, car.road_delays(values, 20.0), _lyap_scipy)
    np.testing.assert_allclose(np.sqrt(var), isd.h2_rms(layout).as_array(), rtol=1e-9)


# ---- one function per quantity, over every vehicle (issue 39, item 4) ------------------------
# Each analysis on the half and the full car against an independent route: with the pitch
# inertia that decouples the axles (iy = ms lf lr) and both tracks alike, the front corner is
# a quarter car of body mass ms lr / (lf + lr) (the full car: half that) on the front wheel's
# road, undelayed; its outputs by the quarter car's closed-form polynomials are the reference.

def _decoupled(kind):
    if kind == "half":
        d = isd.HALF_CAR_DEFAULTS
        car = isd.HalfCar("series", "passive")
        quarter = {"ms": d["ms"] * d["lr"] / (d["lf"] + d["lr"]), "mu": d["muf"], "kt": d["ktf"]}
        road, prefix = isd.RoadModel(v=20.0), "front_"
    else:
        d = isd.FULL_CAR_DEFAULTS
        car = isd.FullCar("series", "passive")
        quarter = {"ms": d["ms"] * d["lr"] / (2 * (d["lf"] + d["lr"]))}
        road, prefix = isd.TwoTrackRoad(isd.RoadModel(v=20.0), "coherent"), "fl_"
    return car, {"iy": d["ms"] * d["lf"] * d["lr"]}, quarter, road, prefix


OUT3 = ("body_acceleration", "suspension_working_space", "dynamic_tire_load")


@pytest.mark.parametrize("kind", ["half", "full"])
def test_h2_rms_and_frequency_response_of_every_vehicle_against_the_quarter_car(kind):
    car, params, quarter, road, prefix = _decoupled(kind)
    ref = isd.h2_rms("series", quarter, isd.RoadModel(v=20.0))
    got = isd.h2_rms(car, params, road)
    for out in OUT3:
        # Lyapunov + e^{Aτ} on the physical realization against Åström's recursion on the
        # closed form: both exact, rounding only
        assert getattr(got, prefix + out) == pytest.approx(getattr(ref, out), rel=1e-9), out
    f = [0.5, 1.3, 4.0, 10.0, 30.0]
    fr = isd.frequency_response(car, params, f, hz=True)          # tracks alike: the default
    qr = isd.frequency_response("series", quarter, f, hz=True)
    assert fr.delay == pytest.approx((car.resolve()[0]["lf"] + car.resolve()[0]["lr"]) / 20.0)
    for out in OUT3:
        # complex responses, not only gains: the realization solved at jω against the
        # polynomials' ratio (1e-10: the solve's rounding at the stiff tire)
        np.testing.assert_allclose(fr.response[prefix + out], qr.response[out], rtol=1e-10)
        assert fr.units[prefix + out] == isd.GAIN_UNITS[out]
    # the python-control view of the same data
    assert fr.to_frd().noutputs == len(fr.response)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["half", "full"])
def test_frequency_peaks_of_every_vehicle_against_the_quarter_car(kind):
    car, params, quarter, _, prefix = _decoupled(kind)
    got = isd.frequency_peaks(car, params, n_grid=1000)
    ref = isd.frequency_peaks("series", quarter, n_grid=1000)
    for out in OUT3:
        for band in ("low", "high"):
            a, b = getattr(got[prefix + out], band), getattr(ref[out], band)
            # both Brent-refined to 1e-13 in log f; a flat peak's location is sensitive to the
            # gain's rounding (sqrt(eps) relative): 1e-6
            assert a.frequency_hz == pytest.approx(b.frequency_hz, rel=1e-6), (out, band)
            assert a.gain == pytest.approx(b.gain, rel=1e-9), (out, band)


@pytest.mark.parametrize("kind", ["half", "full"])
def test_strut_loads_of_every_vehicle_against_the_quarter_car(kind):
    car, params, quarter, road, prefix = _decoupled(kind)
    got = isd.strut_loads(car, params, road)[prefix.rstrip("_")]
    ref = isd.strut_loads("series", quarter, isd.RoadModel(v=20.0))
    for key in ("k", "c", "b"):
        assert got[key].force == pytest.approx(ref[key].force, rel=1e-8), key
        assert got[key].velocity == pytest.approx(ref[key].velocity, rel=1e-8), key


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["quarter", "half", "full"])
def test_monte_carlo_rms_of_every_vehicle_within_its_standard_errors_of_h2(kind):
    layout = "series" if kind == "quarter" else _decoupled(kind)[0]
    mc = isd.monte_carlo_rms(layout, duration=60.0, seed=4, n_replicates=6)
    z = mc.z_scores(isd.h2_rms(layout))
    z = np.ravel(list(z.values()) if isinstance(z, dict) else z)   # the quarter car's: an array
    # an independent route (sampled exactly, Van Loan) against the H2 norm: |z| < 4.5 for
    # every output (a false alarm about once in 10^5 per output)
    assert z.size >= 3 and np.max(np.abs(z)) < 4.5


def test_the_deprecated_half_car_names_warn_and_give_the_same_numbers():
    car = isd.HalfCar("series", "series")
    with pytest.warns(DeprecationWarning, match="h2_rms"):
        old = isd.half_car_h2(car, points={"seat": 0.3})
    new = isd.h2_rms(car, points={"seat": 0.3})
    assert old.as_array().tolist() == new.as_array().tolist()
    assert old.points == new.points
    with pytest.warns(DeprecationWarning, match="frequency_response"):
        w, gains, tau = isd.half_car_frequency_response(car, omega=[2.0], hz=True)
    fr = isd.frequency_response(car, omega=[2.0], hz=True)
    assert tau == fr.delay and gains.keys() == fr.gain.keys()
    from isd_control.numerics import delayed
    with pytest.warns(DeprecationWarning, match="VehicleMonteCarlo"):
        assert delayed.HalfCarMonteCarlo is delayed.VehicleMonteCarlo
