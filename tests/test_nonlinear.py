"""Real devices: the nonlinear strut against the linear exact routes, step-halving orders,
Monte Carlo against H2, statistical linearization against Monte Carlo, named errors."""

import math

import numpy as np
import pytest

import isd_control as isd
from isd_control.numerics import nonlinear
from isd_control.numerics.devices import Device, SemiActive
from isd_control.numerics.nonlinear import linearized_friction, nonlinear_monte_carlo, skyhook_h2
from records import assert_ideal_is_exact, response_at, road




@pytest.mark.parametrize("layout", ["passive", "series"])
def test_the_ideal_device_is_the_linear_exact_solution(layout):
    # every nonlinear parameter at zero: the first-order-hold road's exact discretization
    # (road_response, python-control's c2d) against RK4 at four steps per road sample: the
    # integrator's error, measured 3e-8
    assert_ideal_is_exact(layout, *road(), rtol=1e-6)


@pytest.mark.parametrize("layout, device", [
    ("series", Device()),
    ("series", Device(friction=60.0, friction_velocity=5e-3)),
    ("series", Device(backlash=1e-3, coupling=2e6, smoothing=1e-4)),
    ("passive", Device(stop_travel=0.01, stop_stiffness=2e5, smoothing=1e-4)),
    ("passive", Device(rebound_ratio=2.0, friction_velocity=1e-2)),
])
def test_step_halving_shows_the_fourth_order(layout, device):
    # the smoothed right-hand side keeps RK4's order once the step resolves the smoothing:
    # against the finest of three steps h, h/2, h/4 the differences of a p-th order method
    # stand in the ratio (1 - 4^-p) / (2^-p - 4^-p): 17 (log2 4.09) for p = 4 (measured
    # 4.0 to 6.5 in log2 over four steps; 3.5 leaves room)
    tf, zf = road(1e-3, 1.0, seed=5)
    steps = (5e-4, 2.5e-4, 1.25e-4)
    runs = [response_at(layout, device, dt, tf, zf)["body_acceleration"] for dt in steps]
    errs = [np.max(np.abs(r - runs[-1])) for r in runs[:-1]]
    order = math.log2(errs[0] / errs[1])
    assert order > 3.5, (errs, order)


def test_monte_carlo_of_the_ideal_device_is_the_exact_h2():
    # z-scores of the three outputs against the exact H2 value (the replicates' spread)
    mc = nonlinear_monte_carlo("series", duration=30.0, dt=2e-3, seed=4, n_replicates=8)
    z = mc.z_scores(isd.h2_rms("series"))
    assert all(abs(float(v[0])) < 4.0 for v in z.values()), z
    # (the tire load passes the static load only in its 4-sigma tails)
    assert mc.friction_power[0] == 0.0 and mc.lift_off_fraction[0] < 1e-3
    # the flywheel speed from the inerter's stroke rate at the paper's pitch, beside the
    # exact H2 one (strut_loads): Monte Carlo error
    exact = isd.strut_loads("series")["b"].flywheel_speed
    assert mc.flywheel_speed[0] == pytest.approx(exact, rel=0.1)


@pytest.mark.slow
@pytest.mark.parametrize("friction", [25.0, 75.0, 150.0])
def test_statistical_linearization_against_monte_carlo(friction):
    # Coulomb friction in the inerter: c_eq = F_f sqrt(2/pi) / sigma_v by fixed point on
    # the exact H2 route, against the simulated device (tanh over 1 mm/s). Measured at
    # 60 s x 8 replicates: 0.2-0.7 % apart, within one standard error; here 20 s x 8, so 3 %
    lin = linearized_friction(device=Device(friction=friction))
    mc = nonlinear_monte_carlo("series", device=Device(friction=friction), duration=20.0,
                               dt=1e-3, seed=2, n_replicates=8)
    for k in ("body_acceleration", "suspension_working_space", "dynamic_tire_load"):
        assert getattr(mc, k)[0] == pytest.approx(getattr(lin.rms, k), rel=0.03), k
    # the friction's mean power E[F_f |v|] = F_f sqrt(2/pi) sigma_v = c_eq sigma_v^2 for a
    # Gaussian velocity; the sticking inerter's is not Gaussian: measured +2 %, -6 %, -10 %
    # at 25, 75, 150 N (the linearization's power is the worse estimate than its RMS)
    assert mc.friction_power[0] == pytest.approx(
        lin.equivalent_damping * lin.inerter_velocity ** 2, rel=0.15)
    # the fixed point: c_eq is the closed form at its own sigma_v
    assert lin.equivalent_damping == pytest.approx(
        friction * math.sqrt(2 / math.pi) / lin.inerter_velocity, rel=1e-8)


def test_designs_share_the_road_and_friction_erodes_the_series_benefit():
    # designs as one axis on common road realizations: two equal designs give equal
    # records; more friction raises the body acceleration of the series optimum
    mc = nonlinear_monte_carlo("series", {"c": [1317.0, 1317.0, 1600.0]},
                               Device(friction=80.0), duration=10.0, dt=2e-3, seed=1,
                               n_replicates=2)
    assert mc.body_acceleration[0] == mc.body_acceleration[1]
    ideal = nonlinear_monte_carlo("series", {"c": [1317.0]}, Device(), duration=10.0, dt=2e-3,
                                  seed=1, n_replicates=2)
    assert mc.body_acceleration[0] > ideal.body_acceleration[0]


@pytest.mark.parametrize("call, match", [
    (lambda: Device(friction=-1.0), "friction"),
    (lambda: Device(backlash=1e-3), "backlash"),
    (lambda: Device(stop_travel=0.0), "stop_travel"),
    (lambda: Device(coupling=-5.0), "coupling"),
    (lambda: Device(rebound_ratio=0.0), "rebound_ratio"),
    (lambda: Device(friction="high"), "friction"),
    (lambda: nonlinear_monte_carlo(3.0, duration=5.0), "layout"),
    (lambda: nonlinear_monte_carlo("passive", device=Device(friction=10.0), duration=5.0), "device"),
    (lambda: nonlinear_monte_carlo("series", device=Device(stop_travel=0.01, stop_stiffness=1e9),
                                   duration=5.0, dt=1e-3), "largest stable step"),
    (lambda: nonlinear_monte_carlo("series", {"c": 0.0}, duration=5.0), "c"),
    (lambda: nonlinear_monte_carlo("series", duration=5.0, n_replicates=1), "n_replicates"),
    (lambda: linearized_friction(device=Device(stop_travel=0.02)), "device"),
])
def test_bad_input(call, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        call()


def test_a_diverging_design_is_a_named_error_not_nan(monkeypatch):
    # a step beyond the stability limit (the check switched off): the integration stops
    # with an error naming the design, no NaN is returned as an RMS
    monkeypatch.setattr(nonlinear, "RK4_STABILITY", 1e9)
    with pytest.raises(isd.ParameterError, match="diverged"):
        nonlinear_monte_carlo("series", {"c": [1000.0, 1300.0]},
                              Device(stop_travel=0.001, stop_stiffness=1e9, smoothing=1e-4),
                              duration=5.0, dt=5e-3, seed=0, n_replicates=2)


def test_cli_nonlinear(capsys):
    import json
    from isd_control.cli import main
    assert main(["nonlinear", "series", "--friction", "60", "--duration", "4", "--dt", "2e-3",
                 "--replicates", "2", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    ref = nonlinear_monte_carlo("series", device=Device(friction=60.0), duration=4.0, dt=2e-3,
                                seed=0, n_replicates=2)
    assert d["body_acceleration"]["monte_carlo"] == pytest.approx(ref.body_acceleration[0],
                                                                  rel=1e-12)
    assert d["body_acceleration"]["linearized"] == pytest.approx(
        linearized_friction(device=Device(friction=60.0)).rms.body_acceleration, rel=1e-12)
    assert main(["nonlinear", "series", "--backlash", "1e-3", "--duration", "2"]) == 2
    err = capsys.readouterr().err
    assert "backlash" in err and "Traceback" not in err


# -- semi-active struts -------------------------------------------------------------------------



def test_a_semi_active_law_with_no_range_is_the_passive_strut():
    # c_min = c_max = c (b_min = b_max = b): the law cannot act, the records are the
    # passive (ideal series) ones to the last bit
    kw = dict(duration=6.0, dt=2e-3, seed=3, n_replicates=2)
    a = nonlinear_monte_carlo("passive", **kw)
    b = nonlinear_monte_carlo("passive", control=SemiActive("skyhook", "continuous",
                                                            c_min=1000.0, c_max=1000.0), **kw)
    assert a.body_acceleration.tolist() == b.body_acceleration.tolist()
    bb = isd.get_layout("series").resolve()["b"]
    s = nonlinear_monte_carlo("series", **kw)
    t = nonlinear_monte_carlo("series", control=SemiActive("inerter", b_min=bb, b_max=bb), **kw)
    assert s.dynamic_tire_load.tolist() == t.dynamic_tire_load.tolist()


def test_the_ideal_skyhook_simulated_is_its_exact_h2():
    # the active reference: the simulator (its force -c_sky v_s on the body) against the
    # closed Lyapunov solution of the same linear car, z-scores; gain 0 is the passive car
    mc = nonlinear_monte_carlo("passive", duration=30.0, dt=1e-3, seed=3, n_replicates=6,
                               control=SemiActive("ideal skyhook", gain=2500.0))
    exact = skyhook_h2(gain=2500.0)
    for k, v in exact.items():
        assert abs(getattr(mc, k)[0] - v) < 4 * mc.standard_error[k][0], k
    assert exact["body_acceleration"] < 0.8 * isd.h2_rms("passive").body_acceleration


def test_skyhook_and_groundhook_trade_comfort_for_road_holding():
    # on common roads: the continuous skyhook lowers the body acceleration, the groundhook
    # the tire load, against the passive strut (measured -20 % and -11 % at 30 s x 6), and
    # the damper stays in its passive range (it only dissipates)
    kw = dict(duration=4.0, dt=1e-3, seed=3, n_replicates=4)
    passive = nonlinear_monte_carlo("passive", **kw)
    sky = nonlinear_monte_carlo("passive", control=SemiActive("skyhook", "continuous"), **kw)
    ground = nonlinear_monte_carlo("passive", control=SemiActive("groundhook"), **kw)
    assert sky.body_acceleration[0] < 0.9 * passive.body_acceleration[0]
    assert ground.dynamic_tire_load[0] < 0.95 * passive.dynamic_tire_load[0]
    law = SemiActive("skyhook", "continuous")
    v = np.random.default_rng(0).standard_normal((3, 10_000))
    c = law.damping(v[0], v[1], v[2])
    assert np.all((c >= law.c_min) & (c <= law.c_max))


@pytest.mark.parametrize("call, match", [
    (lambda: SemiActive("sky"), "law"),
    (lambda: SemiActive("skyhook", mode="half"), "mode"),
    (lambda: SemiActive("skyhook", c_min=5000.0), "c_min"),
    (lambda: SemiActive("inerter", b_min=0.0), "b_min"),
    (lambda: nonlinear_monte_carlo("passive", control=SemiActive("inerter"), duration=2.0), "control"),
    (lambda: nonlinear_monte_carlo("series", control=SemiActive("ideal skyhook"), duration=2.0), "control"),
    (lambda: nonlinear_monte_carlo("series", device=Device(coupling=1e5),
                                   control=SemiActive("skyhook"), duration=2.0), "control"),
    (lambda: nonlinear_monte_carlo("passive", control="skyhook", duration=2.0), "control"),
    (lambda: skyhook_h2(gain=-1.0), "gain"),
])
def test_semi_active_bad_input(call, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        call()


def test_the_slipping_clutch(monkeypatch):
    # a clutch of 1e6 N never slips: the rigid inerter (1e-6); a weak one lets the flywheel
    # go (its speed falls) and the series strut loses its inerter (the body acceleration
    # rises: measured +0.6 % at 500 N and +159 % at 50 N over 10 s x 4, +35 % at 50 N in
    # these short records); the slip's Newton steps converged
    kw = dict(duration=3.0, dt=1e-3, seed=2, n_replicates=2, settle=1.0)
    ideal = nonlinear_monte_carlo("series", **kw)
    weak = nonlinear_monte_carlo("series", device=Device(clutch_force=50.0), **kw)
    assert weak.flywheel_speed[0] < 0.6 * ideal.flywheel_speed[0]
    assert weak.body_acceleration[0] > 1.2 * ideal.body_acceleration[0]
    tf, zf = road(1e-3, 1.0, seed=5)
    rigid = response_at("series", Device(), 1e-3, tf, zf)["body_acceleration"]
    strong = response_at("series", Device(clutch_force=1e6), 1e-3, tf, zf)["body_acceleration"]
    assert np.max(np.abs(strong - rigid)) <= 1e-5 * np.max(np.abs(rigid))
    slip = response_at("series", Device(clutch_force=50.0), 1e-3, tf, zf)["body_acceleration"]
    monkeypatch.setattr(nonlinear, "CLUTCH_NEWTON", 16)
    finer = response_at("series", Device(clutch_force=50.0), 1e-3, tf, zf)["body_acceleration"]
    assert np.max(np.abs(finer - slip)) <= 1e-10 * np.max(np.abs(slip))
    with pytest.raises(isd.ParameterError, match="clutch"):
        Device(clutch_force=100.0, coupling=1e5)
    with pytest.raises(isd.ParameterError, match="device"):
        linearized_friction(device=Device(friction=10.0, clutch_force=100.0))


@pytest.mark.slow
def test_statistical_linearization_of_the_backlash():
    # the dead band's equivalent stiffness k_c erfc(δ_b / (2 sqrt(2) σ_x)) on the exact
    # network k ∥ (b — k_eq — c), against the simulated backlash: the change from the
    # linear coupling (backlash 0) on common roads. Measured at 1 mm across 2e6 N/m:
    # body acceleration +1.42 % predicted, the simulation's change 0.23 % off it; working
    # space 0.20 % off; tire load 0.84 % off (the linearization overstates its benefit)
    from isd_control.numerics.nonlinear import linearized_backlash
    kw = dict(duration=10.0, dt=1e-3, seed=7, n_replicates=4)
    l0 = linearized_backlash(device=Device(coupling=2e6)).rms
    l1 = linearized_backlash(device=Device(backlash=1e-3, coupling=2e6))
    m0 = nonlinear_monte_carlo("series", device=Device(coupling=2e6), **kw)
    m1 = nonlinear_monte_carlo("series", device=Device(backlash=1e-3, coupling=2e6), **kw)
    for k, tol in (("body_acceleration", 0.01), ("suspension_working_space", 0.01),
                   ("dynamic_tire_load", 0.015)):
        change_mc = float(getattr(m1, k)[0] / getattr(m0, k)[0])
        change_lin = getattr(l1.rms, k) / getattr(l0, k)
        assert change_mc == pytest.approx(change_lin, rel=tol), k
    # the fixed point: k_eq is the closed form at its own deflection
    assert l1.equivalent_stiffness == pytest.approx(
        2e6 * math.erfc(0.5e-3 / (math.sqrt(2) * l1.deflection)), rel=1e-8)
    with pytest.raises(isd.ParameterError, match="device"):
        linearized_backlash(device=Device(friction=10.0))


def test_exceedance_rates_against_rices_formula():
    # stops too soft to act (1e-6 N/m) at 1.5 sigma of the ideal passive deflection: their
    # entry rate is the Gaussian deflection's outward crossings of ±x, Rice's
    # (1/pi)(sigma_v/sigma_x) exp(-x²/(2 sigma_x²)) with the exact H2 sigma_x and the
    # damper's RMS velocity (strut_loads); ~400 crossings here: Poisson error ~5 %, so 15 %
    exact = isd.h2_rms("passive")
    sx = exact.suspension_working_space
    sv = isd.strut_loads("passive")["c"].velocity
    x = 1.5 * sx
    mc = nonlinear_monte_carlo("passive", device=Device(stop_travel=x, stop_stiffness=1e-6),
                               duration=20.0, dt=2e-3, seed=4, n_replicates=8)
    rice = sv / (math.pi * sx) * math.exp(-x * x / (2 * sx * sx))
    assert mc.stop_rate[0] == pytest.approx(rice, rel=0.15)
    # and the fraction of the time beyond ±x: P(|δ| > 1.5 sigma) = erfc(1.5 / sqrt(2))
    assert mc.stop_fraction[0] == pytest.approx(math.erfc(1.5 / math.sqrt(2)), rel=0.15)


def test_the_physics_is_chosen_by_the_struts_structure_not_by_its_name():
    # issue 39: after rebinding "series" to a strut without a spring, nonlinear_monte_carlo
    # raised KeyError: 'k' (with a spring it would have integrated the wrong model). Built-in
    # names cannot be rebound now, and the written-out models follow the structure.
    with pytest.raises(isd.ParameterError, match="built-in layout and cannot be replaced"):
        isd.register_layout("series", isd.parallel(isd.Damper("c"), isd.Inerter("b")), replace=True)
    assert isd.get_layout("series").strut.canonical_key == isd.parallel(
        isd.Spring("k"), isd.series(isd.Inerter("b"), isd.Damper("c"))).canonical_key
    from isd_control.models.layouts import builtin_strut
    # the series strut written in another order, under another name: the written-out series
    # model (identical to the name's, bit for bit) ...
    other = isd.QuarterCar(isd.parallel(isd.series(isd.Damper("c"), isd.Inerter("b")), isd.Spring("k")),
                           dict(isd.get_layout("series").defaults), eccentric="b")
    assert builtin_strut(other.strut) == "series"
    dev = Device(friction=40.0)
    kw = dict(duration=2.0, dt=2e-3, seed=3, n_replicates=2)
    a = nonlinear_monte_carlo(other, device=dev, **kw)
    b = nonlinear_monte_carlo("series", device=dev, **kw)
    for out in ("body_acceleration", "suspension_working_space", "dynamic_tire_load"):
        assert np.asarray(getattr(a, out)).tolist() == np.asarray(getattr(b, out)).tolist()
    # ... while a strut with the same names and another structure runs its own node
    # equations: the damper and the inerter in parallel, no spring
    car = isd.QuarterCar(isd.parallel(isd.Damper("c"), isd.Inerter("b"), isd.Spring("k2")),
                         {"c": 1500.0, "b": 200.0, "k2": 3e4})
    assert builtin_strut(car.strut) is None
    ideal = nonlinear_monte_carlo(car, duration=8.0, dt=2e-3, seed=3, n_replicates=3)
    # the ideal device simulated: its exact H2 value within the replicates' spread (the z
    # score of each output below 4.5: a false alarm about once in 10^5 per output)
    for out, z in ideal.z_scores(isd.h2_rms(car)).items():
        assert abs(float(np.ravel(z)[0])) < 4.5, out
