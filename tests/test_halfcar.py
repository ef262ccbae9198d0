"""The half car: the decoupling invariant, the exact delayed-road H2 by three routes, Monte Carlo."""

import numpy as np
import pytest

import isd_control as isd
from isd_control import HALF_CAR_DEFAULTS, HALF_CAR_OUTPUTS, HalfCar, h2_rms
from isd_control.numerics.delayed import delayed_h2, delayed_monte_carlo
from isd_control.models.halfcar import half_car_polynomials


@pytest.mark.parametrize("front, rear", [("passive", "passive"), ("series", "series"),
                                         ("series", "parallel"), ("parallel", "passive")])
@pytest.mark.parametrize("v", [10.0, 20.0, 35.0])
def test_dynamic_index_one_decouples_into_quarter_cars(front, rear, v):
    # iy = ms lf lr: the corners are this package's quarter cars with ms lr/L and ms lf/L,
    # whatever the delay (it changes heave and pitch only)
    d = dict(HALF_CAR_DEFAULTS)
    ms, lf, lr = d["ms"], d["lf"], d["lr"]
    road = isd.RoadModel(v=v)
    r = h2_rms(HalfCar(front, rear), {"iy": ms * lf * lr}, road)
    qf = isd.h2_rms(front, {"ms": ms * lr / (lf + lr), "mu": d["muf"], "kt": d["ktf"]}, road)
    qr = isd.h2_rms(rear, {"ms": ms * lf / (lf + lr), "mu": d["mur"], "kt": d["ktr"]}, road)
    np.testing.assert_allclose(
        [r.front_body_acceleration, r.front_suspension_working_space, r.front_dynamic_tire_load],
        qf.as_array(), rtol=1e-9)
    np.testing.assert_allclose(
        [r.rear_body_acceleration, r.rear_suspension_working_space, r.rear_dynamic_tire_load],
        qr.as_array(), rtol=1e-9)


def test_heave_and_pitch_depend_on_the_delay_even_when_decoupled():
    d = dict(HALF_CAR_DEFAULTS)
    p = {"iy": d["ms"] * d["lf"] * d["lr"]}
    a = h2_rms(HalfCar("passive", "passive"), p, isd.RoadModel(v=10.0))
    b = h2_rms(HalfCar("passive", "passive"), p, isd.RoadModel(v=30.0))
    assert abs(a.pitch_acceleration / b.pitch_acceleration - 1) > 0.01


def _integral_rms(car, params, road):
    """The frequency-integral route (benchmarks/baselines.py, also the benchmark's baseline)."""
    import os
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                    "benchmarks"))
    try:
        from baselines import half_car_integral_rms
    finally:
        sys.path.pop(0)
    return half_car_integral_rms(car, params, road)


@pytest.mark.parametrize("layouts", [("passive", "passive"), ("series", "parallel")])
def test_exact_delay_against_the_frequency_integral(layouts):
    car = HalfCar(*layouts)
    road = isd.RoadModel()
    r = h2_rms(car, road=road).as_array()
    ref = _integral_rms(car, None, road)
    for k in range(len(HALF_CAR_OUTPUTS)):
        # quad to 1e-12 per piece, the Fourier parts by QUADPACK's QAWF: 1e-6 is the route's
        # own accuracy (measured agreement 2e-7)
        assert ref[k] == pytest.approx(r[k], rel=1e-6), HALF_CAR_OUTPUTS[k]


def test_pade_route_converges_to_the_exact_value():
    import control
    car = HalfCar("series", "series")
    road = isd.RoadModel()
    body, front, rear = car.resolve()
    tau = (body["lf"] + body["lr"]) / road.v
    den, nf, nr = half_car_polynomials(car, body, front, rear, road)
    exact = h2_rms(car, road=road).as_array()
    errors = []
    for order in (6, 8, 10, 12, 14):
        pn, pd = control.pade(tau, order)
        errs = []
        for k in (0, 1, 6):                      # heave, pitch, front tire load
            num = np.polyadd(np.polymul(nf[k], pd), np.polymul(nr[k], pn))
            D = np.polymul(den, pd)
            v = isd.h2_variance_polynomial(D, [num])[0]
            errs.append(abs(np.sqrt(v) / exact[k] - 1))
        errors.append(max(errs))
    # measured: 3e-3, 4e-5, 2e-9, 2e-10, 2e-13 (rising order converges to the exact value; the
    # low orders are not monotone: order 4 is worse than 2)
    assert errors[-1] < 1e-10 and all(b < a for a, b in zip(errors, errors[1:])), errors


def test_control_method_and_points():
    car = HalfCar("series", "series")
    a = h2_rms(car, points={"front": HALF_CAR_DEFAULTS["lf"], "cg": 0.0})
    b = h2_rms(car, method="control")
    np.testing.assert_allclose(a.as_array(), b.as_array(), rtol=1e-9)
    assert a.points["front"] == pytest.approx(a.front_body_acceleration, rel=1e-12)
    assert a.points["cg"] == pytest.approx(a.heave_acceleration, rel=1e-12)


@pytest.mark.slow
def test_monte_carlo_with_the_exact_delay(monkeypatch):
    # the rear input is the front one a wheelbase later on the same realization: z-scores of
    # every output against the exact H2, and the same estimate whatever the chunk size
    import isd_control.numerics.streaming as streaming
    car = HalfCar("series", "passive")
    ref = h2_rms(car)
    mc = delayed_monte_carlo(car, duration=120.0, seed=5, n_replicates=10)
    z = np.array(list(mc.z_scores(ref).values()))
    assert np.all(np.abs(z) < 4.5), z
    monkeypatch.setattr(streaming, "STREAM_CHUNK", 3001)       # chunks that split the delay buffer
    again = delayed_monte_carlo(car, duration=120.0, seed=5, n_replicates=10)
    np.testing.assert_allclose(again.rms.as_array(), mc.rms.as_array(), rtol=1e-9)


@pytest.mark.parametrize("call, match", [
    (lambda: h2_rms(HalfCar("series", "series"), road=isd.RoadModel(cutoff=0.0)), "cutoff"),
    (lambda: h2_rms(HalfCar("series", "series"), {"iy": -1.0}), "iy"),
    (lambda: h2_rms(HalfCar("series", "series"), {"front_x": 1.0}), "front_x"),
    (lambda: delayed_h2("series"), "car"),
    (lambda: HalfCar(3, "series"), "front"),
])
def test_half_car_bad_input(call, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        call()


def test_iso_weighting_decoupled_corners_are_weighted_quarter_cars():
    # Wk on the body above each axle: with dynamic index 1 it is the quarter car's weighted a_w
    d = dict(HALF_CAR_DEFAULTS)
    ms, lf, lr = d["ms"], d["lf"], d["lr"]
    r = isd.h2_rms(HalfCar("series", "passive"), {"iy": ms * lf * lr}, weighting="iso")
    assert r.weighting == "iso"
    qf = isd.h2_rms("series", {"ms": ms * lr / (lf + lr), "mu": d["muf"], "kt": d["ktf"]},
                    weighting="Wk")
    qr = isd.h2_rms("passive", {"ms": ms * lf / (lf + lr), "mu": d["mur"], "kt": d["ktr"]},
                    weighting="Wk")
    assert r.front_body_acceleration == pytest.approx(qf.body_acceleration, rel=1e-9)
    assert r.rear_body_acceleration == pytest.approx(qr.body_acceleration, rel=1e-9)
    plain = isd.h2_rms(HalfCar("series", "passive"), {"iy": ms * lf * lr})
    assert r.front_dynamic_tire_load == pytest.approx(plain.front_dynamic_tire_load, rel=1e-12)
    with pytest.raises(isd.ParameterError, match="weighting"):
        isd.h2_rms(HalfCar("series", "passive"), weighting="Wk")


@pytest.mark.bitwise
def test_h2_rms_accepts_the_half_car():
    car = HalfCar("series", "series")
    a = isd.h2_rms(car, {"front_c": 1500.0, "rear_e": 0.03})
    b = h2_rms(car, {"front_c": 1500.0, "rear_e": 0.03})
    np.testing.assert_array_equal(a.as_array(), b.as_array())
    # the strut parameters reach their strut: front_c changes the front working space most
    c = isd.h2_rms(car, {"front_c": 3000.0})
    assert c.front_suspension_working_space < a.front_suspension_working_space


def test_sweep_over_the_half_car_is_h2_at_every_point():
    car = HalfCar("series", "series")
    c = np.array([600.0, 2500.0])
    s = isd.sweep(car, {"rear_e": 0.03}, front_c=c, v=[12.0, 25.0])
    assert s.shape == (2, 2) and sorted(s.data) == sorted(HALF_CAR_OUTPUTS)
    for i, ci in enumerate(c):
        for j, v in enumerate((12.0, 25.0)):
            ref = isd.h2_rms(car, {"rear_e": 0.03, "front_c": float(ci)}, isd.RoadModel(v=v))
            for k in HALF_CAR_OUTPUTS:
                assert s[k][i, j] == pytest.approx(getattr(ref, k), rel=1e-13)


@pytest.mark.bitwise
def test_tied_parameters_set_both_axles():
    car = HalfCar("series", "series")
    a = isd.h2_rms(car, {"c": 1500.0, "e": 0.03})
    b = isd.h2_rms(car, {"front_c": 1500.0, "rear_c": 1500.0, "front_e": 0.03, "rear_e": 0.03})
    np.testing.assert_array_equal(a.as_array(), b.as_array())
    with pytest.raises(isd.ParameterError, match="not both"):
        isd.h2_rms(car, {"c": 1500.0, "front_c": 1000.0})


@pytest.mark.slow
def test_optimize_the_half_car_tied_and_together():
    # eq. (11)-style over the half car's six ratios against the passive half car: the passive
    # struts on both axles score exactly 6; tied series struts do better. Small searches
    # (a few seconds): the properties are of the half car's objective, not of the search's
    # depth, which the quarter-car tests cover.
    from isd_control.models.halfcar import HALF_CAR_GOAL_OUTPUTS
    car = HalfCar("series", "series")
    lo, hi = isd.UnifiedObjective("series").b_range
    tied_vars = {"c": (0.0, 4000.0), "b": (lo, hi)}
    res = isd.optimize(car, variables=tied_vars, algorithm="de", seed=0, pop_size=8,
                       stall_generations=3, certify_result=False)      # the optimize route runs
    assert sorted(res.params) == ["b", "c"] and list(res.ratios) == list(HALF_CAR_GOAL_OUTPUTS)
    tied = isd.certify(isd.UnifiedObjective(car, variables=tied_vars), n_starts=2, n_samples=64)
    assert tied.feasible and tied.objective < 6.0
    # independent: J recomputed from h2_rms of both cars at the optimum
    r = isd.h2_rms(car, tied.params)
    p = isd.h2_rms(HalfCar("passive", "passive"))
    ratios = np.array([getattr(r, k) / getattr(p, k) for k in HALF_CAR_GOAL_OUTPUTS])
    # feasible, so J is the plain sum of the six ratios (eq. 11 without its punishment)
    assert tied.objective == pytest.approx(float(ratios.sum()), rel=1e-12)
    passive = isd.UnifiedObjective(HalfCar("passive", "passive"), variables={"c": (900.0, 1100.0)})
    assert float(passive(params={"c": 1000.0})) == pytest.approx(6.0, rel=1e-12)
    # front and rear apart (c at the tied optimum): a tied name sets both axles, so the tied
    # optimum is a point of the larger space with the same J; its search does as well or better
    apart_obj = isd.UnifiedObjective(car, params={"c": tied.params["c"]},
                                     variables={"front_b": (lo, hi), "rear_b": (lo, hi)})
    b = tied.params["b"]
    assert float(apart_obj(params={"front_b": b, "rear_b": b})) == pytest.approx(
        tied.objective, rel=1e-12)
    apart = isd.certify(apart_obj, n_starts=2, n_samples=64)
    assert apart.objective <= tied.objective + 1e-6
