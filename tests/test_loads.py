"""Loads on the strut: element forces and velocities, the flywheel, by independent routes."""

import math

import numpy as np
import pytest

import isd_control as isd
from isd_control.optimization.atlas import structure_car
from isd_control import Damper, Inerter, Spring, parallel, series
from isd_control.networks.structures import enumerate_networks


def _lyap_rms(A, B, C):
    """RMS outputs of dx = A x dt + B dw (unit white noise), y = C x: Lyapunov."""
    import scipy.linalg
    X = scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T)
    return np.sqrt(np.diag(C @ X @ C.T))


def _road(road):
    return road.pole, road.noise_gain


def test_series_layout_against_equations_of_motion():
    # k ∥ (b — c), the node y between the inerter (on the body) and the damper (on the wheel):
    # b (zs'' - y'') = c (y' - zu') (massless node), ms zs'' = -k (zs - zu) - c (y' - zu'),
    # mu zu'' = k (zs - zu) + c (y' - zu') - kt (zu - zr); states zs, vs, zu, vu, w = y', zr
    car = isd.get_layout("series")
    v = car.resolve(scalar=True)
    ms, mu, kt, k, b, c = (v[x] for x in ("ms", "mu", "kt", "k", "b", "c"))
    road = isd.RoadModel()
    a, q = _road(road)
    A = np.zeros((6, 6))
    A[0, 1] = 1.0
    A[1, :] = [-k / ms, 0, k / ms, c / ms, -c / ms, 0]          # vs' = (-k(zs-zu) - c(w - vu))/ms
    A[2, 3] = 1.0
    A[3, :] = [k / mu, 0, -(k + kt) / mu, -c / mu, c / mu, kt / mu]
    A[4, :] = A[1, :] + np.array([0, 0, 0, c / b, -c / b, 0])   # w' = vs' - (c/b)(w - vu)
    A[5, 5] = -a
    B = np.zeros((6, 1))
    B[5, 0] = q
    C = np.array([[0, 1, 0, -1, 0, 0], [k, 0, -k, 0, 0, 0],        # spring: velocity, force
                  [0, 1, 0, 0, -1, 0], [0, 0, 0, -c, c, 0],        # inerter: vs - w, c(w - vu)
                  [0, 0, 0, -1, 1, 0], [0, 0, 0, -c, c, 0]])       # damper: w - vu, c(w - vu)
    ref = _lyap_rms(A, B, C)
    loads = isd.strut_loads("series")
    ours = [getattr(loads[n], q_) for n in ("k", "b", "c") for q_ in ("velocity", "force")]
    np.testing.assert_allclose(ours, ref, rtol=1e-9)     # Lyapunov solve: ~1e-12 here


def test_tuned_strut_against_equations_of_motion():
    # k ∥ (b — (c ∥ k1)): node y; F = c (y' - zu') + k1 (y - zu) through b and through (c ∥ k1)
    net = parallel(Spring("k"), series(Inerter("b"), parallel(Damper("c"), Spring("k1"))))
    p = {"b": 300.0, "c": 1300.0, "k1": 9000.0}
    car = isd.as_car(net)
    v = car.resolve(p, scalar=True)
    ms, mu, kt, k = (v[x] for x in ("ms", "mu", "kt", "k"))
    b, c, k1 = p["b"], p["c"], p["k1"]
    road = isd.RoadModel()
    a, q = _road(road)
    # states zs, vs, zu, vu, y, w = y', zr
    F = np.array([0, 0, -k1, -c, k1, c, 0])                       # the series force
    A = np.zeros((7, 7))
    A[0, 1] = A[2, 3] = A[4, 5] = 1.0
    body = np.array([-k, 0, k, 0, 0, 0, 0]) - F
    A[1] = body / ms
    A[3] = (np.array([k, 0, -k - kt, 0, 0, 0, kt]) + F) / mu
    A[5] = A[1] - F / b                                           # y'' = zs'' - F / b
    A[6, 6] = -a
    B = np.zeros((7, 1))
    B[6, 0] = q
    C = np.array([[0, 1, 0, -1, 0, 0, 0], [k, 0, -k, 0, 0, 0, 0],
                  [0, 1, 0, 0, 0, -1, 0], F,
                  [0, 0, 0, -1, 0, 1, 0], [0, 0, 0, -c, 0, c, 0],
                  [0, 0, 0, -1, 0, 1, 0], [0, 0, -k1, 0, k1, 0, 0]])
    ref = _lyap_rms(A, B, C)
    loads = isd.strut_loads(net, p)
    ours = [getattr(loads[n], q_) for n in ("k", "b", "c", "k1") for q_ in ("velocity", "force")]
    np.testing.assert_allclose(ours, ref, rtol=1e-9)


def _eval(poly, s):
    out = 0.0
    for x in poly:
        out = out * s + (0.0 if isinstance(x, int) and x == 0 else x)
    return out


@pytest.mark.parametrize("n", [1, 2, 3])
def test_force_balance_on_the_transfer_functions(n):
    # parallel parts' forces add up to the group's, series parts carry one force and their
    # velocities add up; at the top the strut force is -ms times the body acceleration and
    # its velocity s times the working space (the standard outputs of the same car)
    for st in enumerate_networks(n):
        if "c" not in st.kinds.values():
            continue
        car = structure_car(st)
        vals = car.resolve({p: 400.0 + 250.0 * i for i, p in enumerate(st.parameters)}
                           | ({"k1": 3e4} if "k1" in st.parameters else {}), scalar=True)
        den, internal = car.element_polynomials(vals, input="displacement")
        P, nums = car.polynomials(vals, input="displacement")
        elements = list(st.strut.elements())
        for s in (0.7j, 6.0j, 30.0j, -0.3 + 2.0j):
            V = {id(e): _eval(a, s) / _eval(den, s) for e, (a, f) in zip(elements, internal)}
            Fo = {id(e): _eval(f, s) / _eval(den, s) for e, (a, f) in zip(elements, internal)}

            def group(net):
                if id(net) in V:
                    return V[id(net)], Fo[id(net)]
                parts = [group(p) for p in net.parts]
                if isinstance(net, isd.Parallel):
                    for vp, _ in parts:
                        assert vp == pytest.approx(parts[0][0], rel=1e-9)
                    return parts[0][0], sum(fp for _, fp in parts)
                for _, fp in parts:
                    assert fp == pytest.approx(parts[0][1], rel=1e-9)
                return sum(vp for vp, _ in parts), parts[0][1]

            v_strut, f_strut = group(st.strut)
            ba = _eval(nums[0], s) / _eval(P, s)
            sws = _eval(nums[1], s) / _eval(P, s)
            assert f_strut == pytest.approx(-vals["ms"] * ba, rel=1e-9), st.name
            assert v_strut == pytest.approx(s * sws, rel=1e-9), st.name


def test_flywheel_follows_the_geometry():
    # two geometries of one inertance: the same car and forces, the flywheel speed as 1/p
    e1, p1 = 0.046, 0.015
    b = float(isd.inertance(e1, p1))
    p2 = 0.02
    e2 = math.sqrt(b * (p2 / (2 * math.pi)) ** 2 / isd.FLYWHEEL_MASS - isd.FLYWHEEL_RADIUS ** 2 / 2)
    l1 = isd.strut_loads("series", {"e": e1, "p": p1})["b"]
    l2 = isd.strut_loads("series", {"e": e2, "p": p2})["b"]
    assert l1.force == pytest.approx(l2.force, rel=1e-12)
    assert l1.velocity == pytest.approx(l2.velocity, rel=1e-12)
    assert l1.flywheel_speed / l2.flywheel_speed == pytest.approx(p2 / p1, rel=1e-12)
    assert l1.flywheel_speed == pytest.approx(2 * math.pi * l1.velocity / p1, rel=1e-15)
    # the unbalance force: E[F^2] = (m e)^2 (3 s_w^4 + s_wd^2), with s_wd from the inerter force
    s_wd = 2 * math.pi * l1.force / (b * p1)
    assert l1.flywheel_acceleration == pytest.approx(s_wd, rel=1e-14)
    me = isd.FLYWHEEL_MASS * e1
    assert l1.unbalance_force == pytest.approx(me * math.sqrt(3 * l1.flywheel_speed ** 4
                                                              + s_wd ** 2), rel=1e-14)
    # Rice: the rate falls as exp(-u^2 / 2 s^2) from s_wd / (pi s) at u = 0
    assert l1.exceedance_rate(0.0) == pytest.approx(s_wd / (math.pi * l1.flywheel_speed))
    u = 2 * l1.flywheel_speed
    assert l1.exceedance_rate(u) / l1.exceedance_rate(0.0) == pytest.approx(math.exp(-2.0))
    # b given directly: no geometry, the flywheel is not defined
    direct = isd.strut_loads("series", {"b": b})["b"]
    assert math.isnan(direct.flywheel_speed) and direct.force == pytest.approx(l1.force, rel=1e-12)


def test_keys_by_name_or_position():
    net = parallel(Spring("k"), series(Damper("c"), Damper("c")), Damper(500.0))
    loads = isd.strut_loads(net, {"c": 2000.0})
    assert list(loads) == ["k", 1, 2, 3]
    # two equal dampers in series share the force and the velocity
    assert loads[1].force == pytest.approx(loads[2].force, rel=1e-12)
    assert loads[1].velocity == pytest.approx(loads[2].velocity, rel=1e-12)
    assert loads[3].name is None and loads[3].kind == "damper"


def test_parallel_elements_share_the_velocity_and_passive_matches_h2():
    loads = isd.strut_loads("parallel")
    assert loads["k"].velocity == pytest.approx(loads["c"].velocity, rel=1e-12)
    assert loads["c"].velocity == pytest.approx(loads["b"].velocity, rel=1e-12)
    # the passive damper force is c times the working-space velocity; the spring force is k
    # times the working space (h2_rms of the standard outputs)
    p = isd.strut_loads("passive")
    r = isd.h2_rms("passive")
    assert p["k"].force == pytest.approx(22000.0 * r.suspension_working_space, rel=1e-12)
    assert p["c"].force == pytest.approx(1000.0 * p["c"].velocity, rel=1e-12)


def test_loads_bad_input():
    with pytest.raises(isd.ParameterError, match="open circuit"):
        isd.strut_loads("series", {"c": 0.0})
    with pytest.raises(isd.ParameterError, match="broadcast"):
        isd.strut_loads("series", {"c": [1000.0, 2000.0], "b": [100.0, 200.0, 300.0]})
    with pytest.raises(isd.ParameterTypeError, match="road"):
        isd.strut_loads("series", road="C")


def test_batch_equals_one_by_one():
    c = np.array([600.0, 1300.0, 3000.0])
    e = np.array([0.02, 0.046, 0.08])
    batch = isd.strut_loads("series", {"c": c, "e": e, "p": 0.015})
    for i in range(3):
        one = isd.strut_loads("series", {"c": float(c[i]), "e": float(e[i]), "p": 0.015})
        for key in ("k", "b", "c"):
            assert batch[key].force[i] == pytest.approx(one[key].force, rel=1e-13)
            assert batch[key].velocity[i] == pytest.approx(one[key].velocity, rel=1e-13)
        assert batch["b"].unbalance_force[i] == pytest.approx(one["b"].unbalance_force, rel=1e-13)


def _simulate_internal(layout, params, duration, dt, reps, seed):
    """Exact simulation of every element's velocity and force (the same polynomials through
    a state space and the Van Loan recursion), records of shape (2 n_el, reps, n_t)."""
    from isd_control.models.realization import simo_statespace
    from isd_control.numerics.streaming import stream_outputs
    from isd_control import _poly
    car = isd.as_car(layout)
    values = car.resolve(params, scalar=True)
    den, internal = car.element_polynomials(values, isd.RoadModel())
    n = len(den)
    nums = [_poly.to_array(_poly.pad_front(x, n)) for pair in internal for x in pair]
    A, B, C, D = simo_statespace(_poly.to_array(den), nums)
    assert np.all(D == 0)                      # strictly proper: finite variances
    n_t = int(duration / dt) + 1
    rec = np.empty((C.shape[0], reps, n_t))

    def keep(start, y):
        rec[:, :, start:start + y.shape[1]] = np.transpose(y, (0, 2, 1))
    stream_outputs(A, B, C, dt, n_t, reps, seed, keep)
    return rec


@pytest.mark.slow
def test_loads_monte_carlo_rice_and_unbalance():
    params = {"e": 0.046, "p": 0.015}
    loads = isd.strut_loads("series", params)
    dt, T, reps = 0.001, 60.0, 12
    rec = _simulate_internal("series", params, T, dt, reps, seed=7)
    # RMS of every element velocity and force: z-scores over the replicates' mean squares
    ms = np.mean(rec ** 2, axis=2)                                    # (outputs, reps)
    est = np.sqrt(ms.mean(axis=1))
    se = ms.std(axis=1, ddof=1) / np.sqrt(reps) / (2 * est)
    ref = np.array([getattr(loads[k], q) for k in ("k", "b", "c") for q in ("velocity", "force")])
    z = (est - ref) / se
    assert np.all(np.abs(z) < 4.5), z
    # the flywheel: omega = 2 pi v / p, its rate 2 pi F / (b p)
    fly = loads["b"]
    b = float(isd.inertance(0.046, 0.015))
    w = 2 * np.pi * rec[2] / 0.015
    wd = 2 * np.pi * rec[3] / (b * 0.015)
    me = isd.FLYWHEEL_MASS * 0.046
    f2 = (me ** 2 * (w ** 4 + wd ** 2)).mean(axis=1)                 # per replicate
    assert abs(f2.mean() - fly.unbalance_force ** 2) < 4.5 * f2.std(ddof=1) / np.sqrt(reps)
    # Rice: |omega| crossing u outward, counted in the records against the formula
    u = fly.flywheel_speed
    up = np.sum((w[:, :-1] < u) & (w[:, 1:] >= u)) + np.sum((w[:, :-1] > -u) & (w[:, 1:] <= -u))
    expected = fly.exceedance_rate(u) * T * reps
    assert abs(up - expected) < 5 * np.sqrt(expected) + 0.02 * expected   # Poisson + sampling


def test_element_rms_against_a_frequency_integral():
    from scipy.integrate import quad
    car = isd.get_layout("series")
    values = car.resolve(scalar=True)
    den, internal = car.element_polynomials(values, isd.RoadModel())
    loads = isd.strut_loads("series")

    def ev(p, s):
        return _eval(p, s)
    for (a, f), key in zip(internal, ("k", "b", "c")):
        for poly, q in ((a, "velocity"), (f, "force")):
            g = lambda w, poly=poly: abs(ev(poly, 1j * w) / ev(den, 1j * w)) ** 2   # noqa: E731
            edges = [0.0, 1.0, 10.0, 60.0, 300.0, 3000.0, 3e4, np.inf]
            var = sum(quad(g, lo, hi, limit=400, epsrel=1e-11)[0]
                      for lo, hi in zip(edges, edges[1:])) / np.pi
            # pieces to 1e-11, the tail beyond 3e4 rad/s included (without it the integral
            # fell 5e-10 short and the test allowed 1e-6, issue 27 audit): 1e-9 on the RMS
            assert np.sqrt(var) == pytest.approx(getattr(loads[key], q), rel=1e-9)


def test_limits_pick_the_point_on_the_equal_b_curve():
    V = {"e": (0.0, 0.1), "c": (0.0, 4000.0), "p": (0.005, 0.03)}
    free = isd.optimize("series", variables=V, algorithm="de", seed=0)
    speed = isd.strut_loads("series", free.params)["b"].flywheel_speed
    limit = 0.8 * speed
    res = isd.optimize("series", variables=V, algorithm="de", seed=0,
                       limits={"flywheel_speed": limit})
    got = isd.strut_loads("series", res.params)["b"]
    assert res.feasible and got.flywheel_speed <= limit * (1 + 1e-9)
    assert res.objective >= free.objective - 1e-9                       # a constraint costs
    assert abs(res.gap) < 1e-6                                           # certified
    # an impossible limit is infeasible and reported so
    none = isd.optimize("series", variables=V, algorithm="de", seed=0, stall_generations=20,
                        limits={"flywheel_speed": 1e-3}, certify_result=False)
    assert not none.feasible and none.objective > 100


@pytest.mark.parametrize("limits, match", [
    ({"flywheel_speed": -1.0}, "limit"), ({"x.force": 10.0}, "no element"),
    ({"c.flywheel_speed": 1.0}, "quantities"), ({"speed": 1.0}, "limits"),
])
def test_bad_limits(limits, match):
    V = {"e": (0.0, 0.1), "c": (0.0, 4000.0), "p": (0.005, 0.03)}
    with pytest.raises(isd.ParameterError, match=match):
        isd.UnifiedObjective("series", variables=V, limits=limits)
    with pytest.raises(isd.ParameterError, match="geometry"):
        isd.UnifiedObjective("series", variables={"b": (100.0, 900.0), "c": (0.0, 4000.0)},
                             limits={"flywheel_speed": 5.0})


def test_spectra_integrate_to_the_variances():
    f = np.geomspace(1e-3, 1e4, 200_001)
    sp = isd.element_spectra("series", frequency=f)
    loads = isd.strut_loads("series")
    for key in ("k", "b", "c"):
        for q in ("force", "velocity"):
            var = np.trapezoid(getattr(sp, q)[key], f)   # fine log grid: trapezoid to ~1e-4
            assert var == pytest.approx(getattr(loads[key], q) ** 2, rel=2e-3)


def test_cli_loads(capsys):
    import json
    from isd_control.cli import main
    assert main(["loads", "series", "--set", "e=0.046", "p=0.015", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    ref = isd.strut_loads("series", {"e": 0.046, "p": 0.015})
    assert d["b"]["flywheel_speed"] == pytest.approx(ref["b"].flywheel_speed, rel=1e-14)
    assert main(["loads", "series", "--set", "b=500", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["b"]["flywheel_speed"] is None   # not defined
    assert main(["loads", "series", "--set", "c=0"]) == 2
    assert "open circuit" in capsys.readouterr().err


# -- the half and the full car: each strut's loads ----------------------------------------------

D = isd.FULL_CAR_DEFAULTS


@pytest.mark.parametrize("layout", ["passive", "series", "parallel"])
def test_full_car_corner_loads_are_the_quarter_cars_when_decoupled(layout):
    # coherent tracks and pitch dynamic index 1: each corner is a quarter car (the quarter
    # car's element polynomials and its own exact route, independent of the realization)
    ms, lf, lr = D["ms"], D["lf"], D["lr"]
    road = isd.RoadModel(v=20.0)
    full = isd.strut_loads(isd.FullCar(layout, layout), {"iy": ms * lf * lr},
                           isd.TwoTrackRoad(road, "coherent"))
    front = isd.strut_loads(layout, {"ms": ms * lr / (2 * (lf + lr)), "mu": D["muf"], "kt": D["ktf"]}, road)
    rear = isd.strut_loads(layout, {"ms": ms * lf / (2 * (lf + lr)), "mu": D["mur"], "kt": D["ktr"]}, road)
    for corner, ref in (("fl", front), ("fr", front), ("rl", rear), ("rr", rear)):
        for key in ref:
            got = full[corner][key]
            # two Lyapunov routes of different realizations in float64
            assert (got.force, got.velocity) == pytest.approx((ref[key].force, ref[key].velocity),
                                                              rel=1e-9), (corner, key)
        if layout == "series":                     # the flywheel from the corner's geometry
            assert full[corner]["b"].flywheel_speed == pytest.approx(ref["b"].flywheel_speed, rel=1e-9)


def test_vehicle_loads_obey_the_physics_and_batch():
    # on an incoherent road with anti-roll bars: the series inerter and damper carry one
    # force; a spring's force is k times its strut's working space (h2_rms's output); the
    # half car's struts are the full car's on coherent tracks with half the body
    car = isd.FullCar("series", "passive")
    params = {"karf": 15000.0, "rr_c": 1400.0}
    road = isd.TwoTrackRoad(isd.RoadModel(v=25.0), 0.6)
    loads = isd.strut_loads(car, params, road)
    rms = isd.h2_rms(car, params, road)
    for c in ("fl", "fr"):
        assert loads[c]["b"].force == pytest.approx(loads[c]["c"].force, rel=1e-10)
    k = isd.get_layout("passive").resolve()["k"]
    for c in ("rl", "rr"):
        assert loads[c]["k"].force == pytest.approx(k * getattr(rms, f"{c}_suspension_working_space"),
                                                    rel=1e-9)
    half = isd.strut_loads(isd.HalfCar("series", "passive"), {"ms": D["ms"] / 2, "iy": D["iy"] / 2},
                           isd.RoadModel(v=25.0))
    coherent = isd.strut_loads(car, {}, isd.TwoTrackRoad(isd.RoadModel(v=25.0), "coherent"))
    for key in ("k", "b", "c"):
        assert half["front"][key].force == pytest.approx(coherent["fl"][key].force, rel=1e-9)
    batch = isd.strut_loads(isd.HalfCar("series", "series"), {"front_c": [900.0, 2100.0]})
    for i, c in enumerate((900.0, 2100.0)):
        one = isd.strut_loads(isd.HalfCar("series", "series"), {"front_c": c})
        assert batch["front"]["b"].force[i] == one["front"]["b"].force


def test_cli_loads_of_each_strut(capsys):
    import json
    from isd_control.cli import main
    assert main(["loads", "series", "--vehicle", "full", "--set", "fl_c=1500", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    ref = isd.strut_loads(isd.FullCar("series", "series"), {"fl_c": 1500.0},
                          isd.TwoTrackRoad(isd.RoadModel()))
    assert sorted(d) == ["fl", "fr", "rl", "rr"]
    assert d["fl"]["c"]["force"] == pytest.approx(ref["fl"]["c"].force, rel=1e-14)
    assert main(["loads", "passive", "--vehicle", "half"]) == 0
    assert "rear strut:" in capsys.readouterr().out
    assert main(["loads", "series", "--vehicle", "full", "--set", "xx_c=1"]) == 2
    assert "xx_c" in capsys.readouterr().err


def test_vehicle_load_limits_per_strut_and_tied():
    # "front_c.force" limits the front strut's damper, "b.velocity" every strut's inerter;
    # each limit's ratio is the strut's load (strut_loads) over it, and a design beyond a
    # limit is infeasible and punished
    car = isd.HalfCar("series", "series")
    obj = isd.UnifiedObjective(car, variables={"front_b": (50, 800), "rear_b": (50, 800),
                                               "c": (500, 4000)},
                               limits={"front_c.force": 380.0, "b.velocity": 0.05})
    assert sorted(obj.limits) == [(("front", "b"), "velocity"), (("front", "c"), "force"),
                                  (("rear", "b"), "velocity")]
    X = np.array([[300.0, 300.0, 1000.0], [600.0, 100.0, 3000.0]])
    got = obj.limit_ratios(X)
    for i, x in enumerate(X):
        loads = isd.strut_loads(car, {"front_b": x[0], "rear_b": x[1], "c": x[2]})
        want = {(("front", "c"), "force"): loads["front"]["c"].force / 380.0,
                (("front", "b"), "velocity"): loads["front"]["b"].velocity / 0.05,
                (("rear", "b"), "velocity"): loads["rear"]["b"].velocity / 0.05}
        np.testing.assert_allclose(got[i], [want[k] for k in obj.limits], rtol=1e-12)
    a = obj.assess(X)
    assert not a.feasible[1] and a.J[1] > 100          # 4.4 times the inerter velocity limit
    for limits, match in (({"front_x.force": 1.0}, "front_x"), ({"front_c.speed": 1.0}, "quantities"),
                          ({"front_b.flywheel_speed": 1.0}, "geometry"), ({"c.force": -1.0}, "> 0")):
        with pytest.raises(isd.ParameterError, match=match):
            isd.UnifiedObjective(car, variables={"front_b": (50, 800)}, limits=limits)
    # a flywheel limit through the tied geometry e
    fly = isd.UnifiedObjective(car, variables={"e": (0.0, 0.1), "front_c": (500, 3000)},
                               limits={"front_b.flywheel_speed": 20.0})
    ref = isd.strut_loads(car, {"e": 0.05, "front_c": 1000.0})["front"]["b"].flywheel_speed / 20.0
    assert fly.limit_ratios(np.array([[0.05, 1000.0]]))[0, 0] == pytest.approx(ref, rel=1e-12)
