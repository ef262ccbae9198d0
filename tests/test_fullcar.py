"""The full car: the two-track road, the exact H2 by the realization against the frequency
integral of the polynomial model, the reductions to the half car and to quarter cars, the
whole car's force and moment balance, named errors."""

import dataclasses

import warnings

import numpy as np
import pytest
from scipy.integrate import quad

import isd_control as isd
from isd_control import FULL_CAR_DEFAULTS, FULL_CAR_OUTPUTS, FullCar, TwoTrackRoad
from isd_control.models.fullcar import CORNERS
from isd_control.models.road import ISOTROPIC_COHERENCE_FIT
from isd_control.models.vehicle import Output, assemble, statespace

#: ISO 2631-1:1997, 8.2.2 (comfort, seated, supporting seat surface): the multiplying
#: factors of the vibration total value, typed here from the standard's clause (the
#: module's SEAT_FACTORS are not used): roll (rx) 0.63 m/rad, pitch (ry) 0.40 m/rad,
#: vertical (z) 1.
ISO_ROLL, ISO_PITCH = 0.63, 0.40


def _vibration_total(seat, pitch, roll):
    return np.sqrt(seat**2 + (ISO_PITCH * pitch) ** 2 + (ISO_ROLL * roll) ** 2)


# -- the two-track road -----------------------------------------------------------------

def test_the_isotropic_coherence_is_the_surface_integral():
    # x K1(x) against the cross-spectrum of an isotropic surface with track spectrum ∝ κ⁻²
    # (2-D spectrum ∝ |k|⁻³) integrated across the road by QUADPACK
    for x in (0.05, 0.4, 1.0, 2.5, 6.0):
        f = lambda eta: (x * x + eta * eta) ** -1.5          # κ = x, B = 1
        cross = quad(f, 0, np.inf, weight="cos", wvar=1.0)[0]
        auto = quad(f, 0, np.inf)[0]
        # QAWF's Fourier integral to its default tolerance: ~1e-7 where γ is 1e-2
        assert isd.isotropic_coherence(x) == pytest.approx(cross / auto, rel=1e-6)


def test_the_rational_coherence_fit_is_the_minimax_one():
    # ISOTROPIC_COHERENCE_FIT recomputed: β minimizing max |1/(1 + (x/β)²) - x K1(x)|
    from scipy.optimize import minimize_scalar
    x = np.geomspace(1e-3, 40.0, 6000)
    iso = isd.isotropic_coherence(x)
    err = lambda lb: np.max(np.abs(1 / (1 + (x / np.exp(lb)) ** 2) - iso))
    best = minimize_scalar(err, bounds=(-2, 2), method="bounded", options={"xatol": 1e-10})
    beta, worst = ISOTROPIC_COHERENCE_FIT
    assert np.exp(best.x) == pytest.approx(beta, abs=1e-5)
    assert best.fun == pytest.approx(worst, abs=1e-3) and best.fun <= worst


@pytest.mark.parametrize("coherence", ["isotropic", "coherent", "independent", 0.7])
def test_each_track_keeps_the_one_track_spectrum(coherence):
    # |H_u|² + |H_w|² = q² / (ω² + a²): each track is the RoadModel's ISO 8608 road, and the
    # coherence (|H_u|² - |H_w|²) / that is the model's b² / (ω² + b²)
    road = isd.RoadModel(v=25.0)
    tt = TwoTrackRoad(road, coherence)
    den, nu, nw = tt.filters(track=1.5)
    w = np.geomspace(0.05, 300.0, 40)
    s = 1j * w
    su = np.abs(np.polyval(nu, s) / np.polyval(den, s)) ** 2
    sw = np.abs(np.polyval(nw, s) / np.polyval(den, s)) ** 2
    one = road.noise_gain ** 2 / (w ** 2 + road.pole ** 2)
    np.testing.assert_allclose(su + sw, one, rtol=1e-12)
    np.testing.assert_allclose((su - sw) / one, tt.coherence_function(w, 1.5), rtol=1e-9,
                               atol=1e-15)
    if coherence == "isotropic":
        # the fit against x K1(x) at x = κ B, κ = ω / v: within its stated error
        fit = tt.coherence_function(w, 1.5)
        assert np.max(np.abs(fit - isd.isotropic_coherence(w / 25.0 * 1.5))) <= ISOTROPIC_COHERENCE_FIT[1]


# -- the full car against independent routes ----------------------------------------------

def _ratio(num, den, s):
    """num(s) / den(s) for the rows of `num` (padded to one length), without overflow at
    large |s| (there both as s^n p(1/s))."""
    num = np.atleast_2d(num)
    if abs(s) <= 1:
        return (num @ s ** np.arange(num.shape[1] - 1, -1, -1)) / np.polyval(den, s)
    n, d = num.shape[1] - 1, len(den) - 1
    return s ** (n - d) * (num @ (1 / s) ** np.arange(num.shape[1])) / np.polyval(den[::-1], 1 / s)


def _integral_rms(car, params, road, weighting=None):
    """RMS by the frequency integral: the polynomial model (Cramer's rule, assemble) at jω,
    the wheels' inputs weighted by the two processes' filters and e^(-jωτ), integrated by
    QUADPACK's adaptive rule for vector integrands (scipy's quad_vec)."""
    from scipy.integrate import quad_vec
    body, corners = car.resolve(params)
    det, nums = assemble(car.assembly(body, corners))
    den, nu, nw = road.filters(body["tf"] + body["tr"])
    tau = (body["lf"] + body["lr"]) / road.v
    sources = ((np.array([1, 1, 1, 1]), nu), (np.array([1, -1, 1, -1]), nw))
    delays = np.array([0.0, 0.0, tau, tau])
    names = car.row_outputs
    k = len(names)
    out_weights = [None if weighting is None else car.weighting_of(name) for name in names]
    filters = {w: isd.weighting_coefficients(w) for w in set(out_weights) if w is not None}
    width = max(len(x) for part in nums for x in part)
    rows = [np.array([np.concatenate([np.zeros(width - len(x)), x]) for x in part]) for part in nums]

    def spectrum(w):
        s = 1j * w
        g = np.array([_ratio(r, det, s) for r in rows])             # inputs x outputs
        total = np.zeros(k)
        for weights, num in sources:
            h = _ratio(num, den, s)[0] if np.any(num) else 0.0
            total += np.abs(h * ((weights * np.exp(-s * delays)) @ g)) ** 2
        for i, w in enumerate(out_weights):
            if w is not None:
                total[i] *= abs(_ratio(filters[w][0], filters[w][1], s)[0]) ** 2
        return total

    var = np.zeros(k)
    for a, b in ((0.0, 1.0), (1.0, 30.0), (30.0, 300.0), (300.0, np.inf)):
        var += quad_vec(spectrum, a, b, epsrel=1e-10, epsabs=0, limit=4000)[0]
    rms = np.sqrt(var / np.pi)                      # two-sided unit-intensity noise
    if car.seat:                                    # a_v from the rows, by the standard's factors
        at = {n: rms[i] for i, n in enumerate(names)}
        rms = np.append(rms, _vibration_total(at["seat_acceleration"], at["pitch_acceleration"],
                                              at["roll_acceleration"]))
    return rms


@pytest.mark.parametrize("front, rear, params, coherence, seat", [
    ("passive", "passive", {}, "isotropic", None),
    ("series", "parallel", {"karf": 18000.0, "karr": 6000.0, "tr": 0.72, "ix": 520.0}, 0.9, None),
    ("series", "series", {"fl_c": 1300.0, "rr_b": 250.0, "karf": 9000.0}, "independent", None),
    ("series", "passive", {"seat_x": -0.8, "seat_y": -0.4, "seat_c": 700.0}, "isotropic",
     "suspended"),
])
def test_exact_h2_against_the_frequency_integral(front, rear, params, coherence, seat):
    # the realization (physical state space, road filters, one copy per delay, Lyapunov
    # and e^{Aτ}) against Cramer's rule's transfer functions integrated by adaptive
    # Gauss-Kronrod (QUADPACK's 21-point rule, scipy's quad_vec, asked for 1e-10): two
    # routes that share only the description of the car. 1e-6 (the figure) leaves
    # the quadrature room over its oscillating integrand (e^{-jωτ})
    car = FullCar(front, rear, seat=seat)
    road = TwoTrackRoad(isd.RoadModel(v=22.0), coherence)
    exact = isd.h2_rms(car, params, road).as_array()
    np.testing.assert_allclose(exact, _integral_rms(car, params, road), rtol=1e-6)


def test_iso_weighting_against_the_frequency_integral_and_the_half_car():
    # the weightings appended as filter states per output and delay (a cascade of the
    # Annex A sections) against |W(jω)|² inside the integral (the product polynomial), and,
    # on coherent tracks, against the half car's weighted polynomial route
    car = FullCar("series", "parallel", seat="suspended")
    params = {"karf": 12000.0}
    road = TwoTrackRoad(isd.RoadModel(v=20.0))
    got = isd.h2_rms(car, params, road, weighting="iso")
    assert got.weighting == "iso"
    # the seat's a_v included: the weighted seat, roll and pitch by the standard's factors
    np.testing.assert_allclose(got.as_array(), _integral_rms(car, params, road, "iso"), rtol=1e-6)
    # weighting changes the accelerations only
    plain = isd.h2_rms(car, params, road)
    assert got.fl_suspension_working_space == pytest.approx(plain.fl_suspension_working_space, rel=1e-12)
    assert got.heave_acceleration != pytest.approx(plain.heave_acceleration, rel=1e-3)
    car = FullCar("series", "parallel")
    d = FULL_CAR_DEFAULTS
    full = isd.h2_rms(car, params, TwoTrackRoad(isd.RoadModel(v=20.0), "coherent"), weighting="iso")
    half = isd.h2_rms(isd.HalfCar("series", "parallel"), {"ms": d["ms"] / 2, "iy": d["iy"] / 2},
                      isd.RoadModel(v=20.0), weighting="iso")
    for a, b in (("heave_acceleration", "heave_acceleration"),
                 ("pitch_acceleration", "pitch_acceleration"),
                 ("rl_body_acceleration", "rear_body_acceleration"),
                 ("fr_dynamic_tire_load", "front_dynamic_tire_load")):
        assert getattr(full, a) == pytest.approx(getattr(half, b), rel=1e-9), a


@pytest.mark.parametrize("front, rear", [("passive", "passive"), ("series", "parallel")])
def test_coherent_tracks_give_the_half_car(front, rear):
    # coherent tracks and a car symmetric left to right (no anti-roll bar acts: no relative
    # roll): no roll, and heave, pitch and each corner are the half car's with half the
    # body (its polynomial route, a RoadModel: independent of the full car's realization)
    road = isd.RoadModel(v=18.0)
    d = FULL_CAR_DEFAULTS
    full = isd.h2_rms(FullCar(front, rear), {"karf": 15000.0}, TwoTrackRoad(road, "coherent"))
    half = isd.h2_rms(isd.HalfCar(front, rear), {"ms": d["ms"] / 2, "iy": d["iy"] / 2}, road)
    assert full.roll_acceleration <= 1e-7 * full.pitch_acceleration      # rounding of a zero
    pairs = [("heave_acceleration", "heave_acceleration"),
             ("pitch_acceleration", "pitch_acceleration")]
    for c, axle in (("fl", "front"), ("fr", "front"), ("rl", "rear"), ("rr", "rear")):
        pairs += [(f"{c}_body_acceleration", f"{axle}_body_acceleration"),
                  (f"{c}_suspension_working_space", f"{axle}_suspension_working_space"),
                  (f"{c}_dynamic_tire_load", f"{axle}_dynamic_tire_load")]
    got = [getattr(full, a) for a, _ in pairs]
    want = [getattr(half, b) for _, b in pairs]
    # two Lyapunov routes of different realizations in float64: 1e-9
    np.testing.assert_allclose(got, want, rtol=1e-9)


def test_dynamic_index_one_with_coherent_tracks_gives_four_quarter_cars():
    # iy = ms lf lr and coherent tracks: each corner is a quarter car of sprung mass
    # ms lr / (2 L) (front) or ms lf / (2 L) (rear) on the one-track road. (With incoherent
    # tracks no inertia decouples them: four corners, three body coordinates.)
    d = FULL_CAR_DEFAULTS
    ms, lf, lr = d["ms"], d["lf"], d["lr"]
    road = isd.RoadModel(v=20.0)
    full = isd.h2_rms(FullCar("series", "passive"), {"iy": ms * lf * lr},
                      TwoTrackRoad(road, "coherent"))
    qf = isd.h2_rms("series", {"ms": ms * lr / (2 * (lf + lr)), "mu": d["muf"], "kt": d["ktf"]}, road)
    qr = isd.h2_rms("passive", {"ms": ms * lf / (2 * (lf + lr)), "mu": d["mur"], "kt": d["ktr"]}, road)
    for c, q in (("fl", qf), ("fr", qf), ("rl", qr), ("rr", qr)):
        got = [getattr(full, f"{c}_{k}") for k in ("body_acceleration",
                                                    "suspension_working_space", "dynamic_tire_load")]
        np.testing.assert_allclose(got, q.as_array(), rtol=1e-9)


@pytest.mark.parametrize("seat", [None, "suspended"])
def test_the_whole_car_balances_forces_and_moments(seat):
    # the only external forces are the tires': ms z'' + Σ mu z_u'' = -Σ F_tire, and the same
    # for the moments about the centre of mass (pitch: arms x, roll: arms y); struts and
    # anti-roll bars are internal and cancel. In the frequency domain, per road input. The
    # suspended seat's mass m at (x_s, y_s) joins the sums as one more wheel would.
    car = FullCar("series", "parallel", seat=seat)
    params = {"karf": 20000.0, "karr": 5000.0, "tr": 0.7}
    body, corners = car.resolve(params)
    desc = car.assembly(body, corners)
    n = len(desc.coordinates)
    extra = tuple(Output("acceleration", tuple(1.0 if j == i else 0.0 for j in range(n)))
                  for i in range(3, 7))          # the wheels (the seat's coordinate is its
    #                                              deflection: its mass moves as the output)
    rows = len(desc.outputs)
    desc = dataclasses.replace(desc, outputs=desc.outputs + extra)
    A, B, C, D = statespace(desc)
    idx = {name: i for i, name in enumerate(car.row_outputs)}
    mu = [body["muf"], body["muf"], body["mur"], body["mur"]]
    x = [body["lf"], body["lf"], -body["lr"], -body["lr"]]
    y = [body["tf"], -body["tf"], body["tr"], -body["tr"]]
    if seat:
        mu, x, y = mu + [body["seat_m"]], x + [body["seat_x"]], y + [body["seat_y"]]
    for w in (0.7, 6.0, 40.0):
        H = C @ np.linalg.solve(1j * w * np.eye(len(A)) - A, B) + D       # outputs x inputs
        wheel = list(H[rows:]) + ([H[idx["seat_acceleration"]]] if seat else [])
        tire = np.array([H[idx[f"{c}_dynamic_tire_load"]] for c in CORNERS])
        force = body["ms"] * H[idx["heave_acceleration"]] + sum(m * a for m, a in zip(mu, wheel))
        pitch = body["iy"] * H[idx["pitch_acceleration"]] + sum(m * xi * a for m, xi, a in zip(mu, x, wheel))
        roll = body["ix"] * H[idx["roll_acceleration"]] + sum(m * yi * a for m, yi, a in zip(mu, y, wheel))
        scale = np.max(np.abs(tire))
        arms = np.array(x[:4])[:, None], np.array(y[:4])[:, None]     # the tires' arms
        np.testing.assert_allclose(force, -tire.sum(axis=0), atol=1e-9 * scale)
        np.testing.assert_allclose(pitch, -(arms[0] * tire).sum(axis=0), atol=1e-9 * scale)
        np.testing.assert_allclose(roll, -(arms[1] * tire).sum(axis=0), atol=1e-9 * scale)


@pytest.mark.parametrize("seat", [None, "suspended"])
def test_the_realization_is_cramers_rule(seat):
    # the physical state space and the polynomial model of one description agree at jω
    car = FullCar("series", "parallel", seat=seat)
    body, corners = car.resolve({"karf": 12000.0})
    desc = car.assembly(body, corners)
    A, B, C, D = statespace(desc)
    det, nums = assemble(desc)
    for w in (0.9, 8.0, 60.0):
        s = 1j * w
        H = C @ np.linalg.solve(s * np.eye(len(A)) - A, B) + D
        P = np.array([[np.polyval(nums[j][k], s) for j in range(4)]
                      for k in range(len(desc.outputs))]) / np.polyval(det, s)
        np.testing.assert_allclose(H, P, rtol=1e-8, atol=1e-12 * np.max(np.abs(P)))


def test_monte_carlo_z_scores_against_the_exact_value():
    # the two road processes simulated exactly (Van Loan, the rear rows a delay behind),
    # each by its own child generator; their mean squares add. 15 correlated outputs: the
    # half car's bound of 4.5 on |z|
    from isd_control.numerics.delayed import delayed_monte_carlo
    car = FullCar("series", "parallel", seat="suspended")
    params = {"karf": 15000.0}
    road = TwoTrackRoad(isd.RoadModel(v=20.0))
    ref = isd.h2_rms(car, params, road)
    mc = delayed_monte_carlo(car, params, road, duration=40.0, seed=3, n_replicates=8)
    z = np.array(list(mc.z_scores(ref).values()))
    assert np.all(np.abs(z) < 4.5), z
    assert mc.rms.roll_acceleration > 0 and len(z) == len(FULL_CAR_OUTPUTS) + 2
    # a_v per replicate from the replicate's own mean squares (the estimate combines them)
    assert mc.rms.seat_vibration_total == pytest.approx(_vibration_total(
        mc.rms.seat_acceleration, mc.rms.pitch_acceleration, mc.rms.roll_acceleration), rel=1e-12)


def test_points_control_route_and_symmetry():
    car = FullCar("series", "series")
    road = TwoTrackRoad(isd.RoadModel(v=20.0))
    r = isd.h2_rms(car, {}, road)
    c = isd.h2_rms(car, {}, road, method="control")
    np.testing.assert_allclose(c.as_array(), r.as_array(), rtol=1e-8)    # control.lyap
    # a symmetric car: left and right corners equal (mirror images of one road model)
    for a, b in (("fl", "fr"), ("rl", "rr")):
        for k in ("body_acceleration", "suspension_working_space", "dynamic_tire_load"):
            assert getattr(r, f"{a}_{k}") == pytest.approx(getattr(r, f"{b}_{k}"), rel=1e-10)
    # a body point at a corner is that corner's body acceleration
    from isd_control.numerics.delayed import delayed_h2
    p = delayed_h2(car, {}, road, points={"over fl": (1.2, 0.75)})
    assert p.points["over fl"] == pytest.approx(r.fl_body_acceleration, rel=1e-10)


def test_a_rigid_seat_is_the_body_point_and_the_half_cars_point():
    # a rigid seat moves with the body: its acceleration is the body point's (points=); on
    # coherent tracks a symmetric car does not roll, so it is the half car's point at x
    from isd_control.numerics.delayed import delayed_h2
    road = TwoTrackRoad(isd.RoadModel(v=20.0), "coherent")
    car = FullCar("series", "passive", seat="rigid")
    params = {"seat_x": 0.5, "seat_y": 0.4}
    r = delayed_h2(car, params, road, points={"p": (0.5, 0.4)}, weighting="iso")
    # (two rows alike, each with its own weighting filter states: the Lyapunov rounding)
    assert r.seat_acceleration == pytest.approx(r.points["p"], rel=1e-10)
    d = FULL_CAR_DEFAULTS
    half = delayed_h2(isd.HalfCar("series", "passive"), {"ms": d["ms"] / 2, "iy": d["iy"] / 2},
                      isd.RoadModel(v=20.0), points={"p": 0.5}, weighting="iso")
    assert r.seat_acceleration == pytest.approx(half.points["p"], rel=1e-9)
    # no roll: a_v is the seat and the pitch alone
    assert r.seat_vibration_total == pytest.approx(
        np.hypot(half.points["p"], ISO_PITCH * half.pitch_acceleration), rel=1e-8)
    # the rigid seat adds no dynamics: every other output is the seatless car's
    # (roll is a rounded zero in both, ~1e-8 relative to pitch, so it is compared so)
    plain = delayed_h2(FullCar("series", "passive"), {}, road, weighting="iso")
    keep = [i for i, k in enumerate(FULL_CAR_OUTPUTS) if k != "roll_acceleration"]
    # (the seat's weighting filter enlarges the Lyapunov equation: its rounding, 1e-12)
    np.testing.assert_allclose(r.as_array()[keep], plain.as_array()[keep], rtol=1e-10)
    assert max(r.roll_acceleration, plain.roll_acceleration) <= 1e-7 * plain.pitch_acceleration


def test_a_stiff_seat_suspension_approaches_the_rigid_seat_with_its_mass_on_the_body():
    # seat_k -> infinity: the seat mass m moves with the body point (x, 0), so the car is the
    # rigid-seat car whose body carries m there: mass ms + m, its centre of mass d = m x /
    # (ms + m) further forward (lf - d, lr + d, the seat at x - d), pitch inertia about it
    # iy + ms d² + m (x - d)² (the seat on the centre line: roll inertia and products of
    # inertia unchanged). A limit checked on the physical outputs, not the seat's own.
    road = TwoTrackRoad(isd.RoadModel(v=20.0), "isotropic")
    x, m = 0.4, 20.0
    stiff = isd.h2_rms(FullCar("passive", "passive", seat="suspended"),
                       {"seat_x": x, "seat_y": 0.0, "seat_m": m, "seat_k": 1e9, "seat_c": 2e4}, road)
    b = FULL_CAR_DEFAULTS
    d = m * x / (b["ms"] + m)
    rigid = isd.h2_rms(FullCar("passive", "passive", seat="rigid"),
                       {"seat_x": x - d, "seat_y": 0.0, "ms": b["ms"] + m, "lf": b["lf"] - d,
                        "lr": b["lr"] + d, "iy": b["iy"] + b["ms"] * d * d + m * (x - d) ** 2},
                       road)
    keys = ["seat_acceleration", "roll_acceleration", "pitch_acceleration"] + [
        f"{c}_{k}" for c in CORNERS for k in ("body_acceleration", "suspension_working_space",
                                              "dynamic_tire_load")]
    # the gap is the seat's own resonance (1.1 kHz) against the road band: (ω/ω_s)² ~ 1e-5
    # (measured 2.7e-5)
    np.testing.assert_allclose([getattr(stiff, k) for k in keys],
                               [getattr(rigid, k) for k in keys], rtol=1e-4)


@pytest.mark.filterwarnings("ignore:Input \"a\" has an eigenvalue pair")
def test_stiff_elements_balanced_or_recomputed_never_silently_wrong():
    # a seat of 1e9 N/m on the body: the realization balanced before the Lyapunov solve
    # agrees with the frequency integral (unbalanced it was 4e-3 off: measured)
    road = TwoTrackRoad(isd.RoadModel(v=20.0), "isotropic")
    car = FullCar("passive", "passive", seat="suspended")
    p = {"seat_x": 0.4, "seat_y": 0.0, "seat_m": 20.0, "seat_k": 1e9, "seat_c": 2.8e5}
    np.testing.assert_allclose(isd.h2_rms(car, p, road).as_array(), _integral_rms(car, p, road),
                               rtol=1e-6)
    # struts of 1e8 N/m (the wheels nearly locked to the body): accepted, and on coherent
    # tracks with the decoupling pitch inertia the quarter car's exact route agrees
    d = FULL_CAR_DEFAULTS
    full = isd.h2_rms(FullCar("passive", "passive"), {"k": 1e8, "iy": d["ms"] * d["lf"] * d["lr"]},
                      TwoTrackRoad(isd.RoadModel(v=20.0), "coherent"))
    quarter = isd.h2_rms("passive", {"k": 1e8, "ms": d["ms"] * d["lr"] / (2 * (d["lf"] + d["lr"]))},
                         isd.RoadModel(v=20.0))
    assert full.fl_body_acceleration == pytest.approx(quarter.body_acceleration, rel=1e-6)
    # 1e10 N/m: the terms cancel beyond float64's reach: recomputed in high precision (not
    # refused, not silently wrong; tests/test_accuracy.py checks the value on every vehicle)
    with warnings.catch_warnings():
        warnings.simplefilter("error", isd.AccuracyWarning)
        assert np.all(np.isfinite(isd.h2_rms(FullCar("passive", "passive"), {"k": 1e10},
                                             road).as_array()))


def test_ties_per_axle_and_per_corner():
    car = FullCar("series", "series")
    both = isd.h2_rms(car, {"front_c": 1500.0})
    corners = isd.h2_rms(car, {"fl_c": 1500.0, "fr_c": 1500.0})
    assert both.as_array().tolist() == corners.as_array().tolist()
    every = isd.h2_rms(car, {"b": 300.0})
    each = isd.h2_rms(car, {f"{c}_b": 300.0 for c in CORNERS})
    assert every.as_array().tolist() == each.as_array().tolist()
    one = isd.h2_rms(car, {"fl_c": 2500.0})
    assert one.fl_suspension_working_space != one.fr_suspension_working_space


@pytest.mark.parametrize("call, match", [
    (lambda: isd.h2_rms(FullCar("passive", "passive"), {"tf": 0.0}), "'tf'"),
    (lambda: isd.h2_rms(FullCar("passive", "passive"), {"karf": -1.0}), "'karf'"),
    (lambda: isd.h2_rms(FullCar("series", "series"), {"c": 1.0, "fl_c": 2.0}), "fl_c"),
    (lambda: isd.h2_rms(FullCar("series", "series"), {"front_c": 1.0, "fl_c": 2.0}), "fl_c"),
    (lambda: isd.h2_rms(FullCar("series", "series"), {"front_x": 1.0}), "front_x"),
    (lambda: isd.h2_rms(FullCar("series", "series"), {"xx_c": 1.0}), "xx_c"),
    (lambda: isd.h2_rms(FullCar("passive", "passive"), weighting="Wk"), "weighting"),
    (lambda: isd.h2_rms(FullCar("passive", "passive"), road="C"), "road"),
    (lambda: TwoTrackRoad(coherence="partial"), "coherence"),
    (lambda: TwoTrackRoad(coherence=-0.5), "coherence"),
    (lambda: TwoTrackRoad(isd.RoadModel(cutoff=0.0)), "road"),
    (lambda: TwoTrackRoad().filters(track=0.0), "track"),
    (lambda: FullCar(3.0, "passive"), "front"),
    (lambda: FullCar("passive", "passive", seat="cushion"), "seat"),
    (lambda: isd.h2_rms(FullCar("passive", "passive", seat="rigid"), {"seat_x": 2.0}), "seat_x"),
    (lambda: isd.h2_rms(FullCar("passive", "passive", seat="rigid"), {"seat_y": -0.9}), "seat_y"),
    (lambda: isd.h2_rms(FullCar("passive", "passive", seat="rigid"), {"seat_y": np.nan}), "seat_y"),
    (lambda: isd.h2_rms(FullCar("passive", "passive", seat="suspended"), {"seat_m": 0.0}), "seat_m"),
    (lambda: isd.h2_rms(FullCar("passive", "passive", seat="suspended"), {"seat_c": -1.0}), "seat_c"),
    (lambda: isd.h2_rms(FullCar("passive", "passive", seat="rigid"), {"seat_k": 1e4}), "seat_k"),
    (lambda: isd.h2_rms(FullCar("passive", "passive"), {"seat_x": 0.3}), "seat_x"),
])
def test_full_car_bad_input(call, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        call()


# -- the batched route ------------------------------------------------------------------------

def _one_by_one(car, params, road):
    size = len(next(iter(params.values())))
    return np.array([isd.h2_rms(car, {k: v[i] for k, v in params.items()}, road).as_array()
                     for i in range(size)])


@pytest.mark.parametrize("car, road, params", [
    (FullCar("series", "parallel"), TwoTrackRoad(isd.RoadModel(v=25.0), "isotropic"),
     {"front_c": (300.0, 4000.0), "karf": (0.0, 30000.0), "lf": (0.9, 1.5), "tr": (0.6, 0.9)}),
    (FullCar("series", "series"), TwoTrackRoad(isd.RoadModel(), "independent"),
     {"rl_b": (50.0, 900.0), "c": (500.0, 3000.0), "ix": (300.0, 700.0)}),
    (FullCar("series", "passive", seat="suspended"), TwoTrackRoad(isd.RoadModel(v=25.0), 0.8),
     {"seat_c": (300.0, 3000.0), "seat_x": (-1.0, 1.0), "front_b": (50.0, 900.0)}),
    (isd.HalfCar("series", "parallel"), isd.RoadModel(v=15.0),
     {"front_c": (300.0, 4000.0), "rear_b": (50.0, 900.0), "lf": (0.9, 1.5), "iy": (700.0, 1500.0)}),
])
def test_a_batch_in_the_eigenbasis_equals_the_exact_route(car, road, params):
    # the batch (one eigendecomposition per design: the Lyapunov solution and e^{Aτ}
    # element by element) against each design alone (the full car: scipy's Lyapunov solver
    # and expm on the realization; the half car: its polynomial model), 1e-10 (the
    # conditioning bound EIG_COND_MAX keeps the eigenbasis's rounding below it)
    rng = np.random.default_rng(4)
    batch = {k: rng.uniform(lo, hi, 40) for k, (lo, hi) in params.items()}
    got = isd.h2_rms(car, batch, road).as_array()
    np.testing.assert_allclose(got, _one_by_one(car, batch, road), rtol=1e-10)


def test_the_batch_sends_what_it_cannot_vouch_for_to_the_exact_route(monkeypatch):
    # a damper of 0 N s/m in a series strut opens it (the strut loses its state), and an
    # eigenbasis bound of 0 refuses every design: both come out of the exact route
    import isd_control.numerics.delayed as delayed
    car = FullCar("series", "passive")
    batch = {"front_c": np.array([0.0, 1200.0, 2500.0])}
    ref = _one_by_one(car, batch, None)
    np.testing.assert_allclose(isd.h2_rms(car, batch).as_array(), ref, rtol=1e-10)
    calls = []
    original = delayed.delayed_h2

    def counting(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(delayed, "EIG_COND_MAX", 0.0)
    monkeypatch.setattr(delayed, "delayed_h2", counting)
    got = original(car, batch)
    assert len(calls) == 3                                   # every design alone
    np.testing.assert_allclose(got.as_array(), ref, rtol=1e-12)


# -- the frequency response ---------------------------------------------------------------------

def test_frequency_response_of_the_tracks():
    # the realization at jω against: the half car's polynomial route (common tracks, a car
    # symmetric left to right), Cramer's rule with e^(-jωτ) (every pattern), and the left
    # track alone as half the sum of the common and difference patterns (no roll in the one,
    # no heave in the other)

    def hfr(car, params=None, **kw):
        fr = isd.frequency_response(car, params, **kw)
        return fr.omega, fr.gain, fr.delay
    f = [0.7, 1.5, 4.0, 11.0]
    d = FULL_CAR_DEFAULTS
    car = FullCar("series", "parallel")
    _, common, tau = hfr(car, omega=f, hz=True, v=25.0)
    _, half, _ = hfr(isd.HalfCar("series", "parallel"), {"ms": d["ms"] / 2, "iy": d["iy"] / 2},
                     omega=f, hz=True, v=25.0)
    for a, b in (("heave_acceleration", "heave_acceleration"), ("pitch_acceleration", "pitch_acceleration"),
                 ("fl_suspension_working_space", "front_suspension_working_space"),
                 ("rr_dynamic_tire_load", "rear_dynamic_tire_load")):
        np.testing.assert_allclose(common[a], half[b], rtol=1e-10)
    _, diff, _ = hfr(car, omega=f, hz=True, v=25.0, tracks="difference")
    _, left, _ = hfr(car, omega=f, hz=True, v=25.0, tracks="left")
    np.testing.assert_allclose(left["heave_acceleration"], common["heave_acceleration"] / 2, rtol=1e-10)
    np.testing.assert_allclose(left["roll_acceleration"], diff["roll_acceleration"] / 2, rtol=1e-10)
    body, corners = car.resolve({"karf": 9000.0})
    det, nums = assemble(car.assembly(body, corners))
    _, got, _ = hfr(car, {"karf": 9000.0}, omega=f, hz=True, v=25.0, tracks="difference")
    w = 2 * np.pi * np.array(f)
    for k, name in enumerate(FULL_CAR_OUTPUTS):
        want = np.abs(sum(sign * np.polyval(nums[j][k], 1j * w) * np.exp(-1j * w * delay)
                          for j, (sign, delay) in enumerate(zip((1, -1, 1, -1), (0, 0, tau, tau))))
                      / np.polyval(det, 1j * w))
        if name in ("heave_acceleration", "pitch_acceleration"):   # zero by symmetry: both
            assert np.all(np.maximum(got[name], want) < 1e-10 * got["roll_acceleration"])  # rounded
            continue
        np.testing.assert_allclose(got[name], want, rtol=1e-8, err_msg=name)
    with pytest.raises(isd.ParameterError, match="tracks"):
        hfr(car, tracks="right")
    with pytest.raises(isd.ParameterError, match="tracks"):
        hfr(isd.HalfCar("passive", "passive"), tracks="common")


# -- time histories -----------------------------------------------------------------------------

def test_simulated_time_histories_of_the_full_car():
    # the records (each process simulated exactly, the rear rows a delay behind, the
    # processes' signals summed) against: the exact H2 value (z-scores of the replicates'
    # mean squares), the streamed Monte Carlo on coherent tracks (one process: the same
    # samples, so equal to rounding), and the leading wheel's road against its variance
    car = FullCar("series", "passive", seat="suspended")
    road = TwoTrackRoad(isd.RoadModel(v=20.0))
    reps = 12                      # the replicates' spread estimates each standard error
    sim = isd.simulate(car, road, duration=20.0, dt=0.002, seed=5, n_replicates=reps)
    exact = isd.h2_rms(car, {}, road)
    rec = sim.outputs[car.name]
    z = []
    for k in car.row_outputs:
        ms = (rec[k] ** 2).mean(axis=1)                        # per replicate
        z.append((ms.mean() - getattr(exact, k) ** 2) / (ms.std(ddof=1) / np.sqrt(reps)))
    assert np.all(np.abs(z) < 4.5), z                      # 16 correlated outputs (as above)
    ms = (sim.zr ** 2).mean(axis=1)
    assert abs(ms.mean() - road.road.variance) < 4.5 * ms.std(ddof=1) / np.sqrt(reps)
    coherent = TwoTrackRoad(isd.RoadModel(v=20.0), "coherent")
    one = isd.simulate(car, coherent, duration=20.0, dt=0.002, seed=2, n_replicates=3)
    mc = isd.monte_carlo_rms(car, road=coherent, duration=20.0, dt=0.002, seed=2, n_replicates=3)
    assert mc.dt == pytest.approx(one.t[1])
    for k in ("heave_acceleration", "fl_dynamic_tire_load", "seat_acceleration"):
        assert np.sqrt((one.outputs[car.name][k] ** 2).mean()) == pytest.approx(getattr(mc.rms, k),
                                                                                rel=1e-10)
    with pytest.raises(isd.ParameterError, match="weighting"):
        isd.simulate(car, weighting="Wk")
    with pytest.raises(isd.ParameterError, match="designs"):
        isd.simulate(["passive", ("car", car)])
    with pytest.raises(isd.ParameterError, match="outputs"):
        isd.simulate(car, outputs=["body_acceleration"])


def test_the_batch_of_a_symmetric_car_splits_into_its_two_halves():
    # left-right symmetric designs: the common process on the symmetric half (heave, pitch,
    # wheels in phase), the difference process on the antisymmetric one (roll): each half a
    # description of its own, checked against the whole car's exact route design by design
    # (the parametrized batch test above covers bars, geometry and a rigid seat too)
    road = TwoTrackRoad(isd.RoadModel(v=22.0), 0.8)
    sym = FullCar("series", "parallel", seat="rigid")
    batch = {"front_c": np.array([800.0, 1600.0]), "karf": np.array([0.0, 20000.0])}
    assert sym.mirror_parts(sym.resolve(batch, scalar=False), road) is not None
    np.testing.assert_allclose(isd.h2_rms(sym, batch, road).as_array(),
                               _one_by_one(sym, batch, road), rtol=1e-10)
    # not symmetric: a corner of its own, or the seat's mass off the centre line
    assert sym.mirror_parts(sym.resolve({"fl_c": np.array([900.0, 1000.0])}, scalar=False),
                            road) is None
    seated = FullCar("series", "parallel", seat="suspended")
    assert seated.mirror_parts(seated.resolve(batch, scalar=False), road) is None
    # coherent tracks: no difference process, so the roll of the batch is exactly 0 (the
    # whole car's route rounds it to ~1e-8 of pitch)
    coherent = isd.h2_rms(sym, batch, TwoTrackRoad(isd.RoadModel(), "coherent"))
    assert np.all(coherent.roll_acceleration == 0.0)
