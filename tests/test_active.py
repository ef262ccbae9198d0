"""The H2-optimal active suspension: each value against an independent route."""

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

import isd_control as isd
from isd_control.optimization import active
from isd_control.optimization.active import active_closed_loop, active_plant, active_suspension

W3 = {"body_acceleration": 1.0, "suspension_working_space": 1.0, "dynamic_tire_load": 1.0}


def _weights_vector(plant, weights, ref):
    return np.array([weights.get(k, 0.0) / ref[k] ** 2 for k in plant.rows])


def test_the_riccati_cost_is_the_closed_loops_lyapunov_cost_and_scipy_gives_the_same_gain():
    # two equations: the Riccati solution's cost tr(Bwᵀ S Bw) and the closed loop's weighted
    # variances by Lyapunov on the quarter car's true road (its design model): equal to
    # rounding (1e-9: both solvers backward stable, the cost of order 1)
    r = active_suspension("passive", weights=W3)
    ref = isd.h2_rms("passive").as_dict()
    closed = sum(W3[k] * r.rms[k] ** 2 / ref[k] ** 2 for k in W3)
    assert abs(closed - r.lq_cost) < 1e-9 * r.lq_cost
    # the gain by scipy's Riccati solver (not slycot's, which control.lqr uses)
    plant, _, _ = active_plant("passive")
    Aa, Bw, Bu, Cz, Dzu, _, _ = plant.design_model()
    W = _weights_vector(plant, W3, ref)
    Q, R, N = Cz.T @ (W[:, None] * Cz), Dzu.T @ (W[:, None] * Dzu), Cz.T @ (W[:, None] * Dzu)
    S = scipy.linalg.solve_continuous_are(Aa, Bu, (Q + Q.T) / 2, R, s=N)
    K = np.linalg.solve(R, Bu.T @ S + N.T)
    np.testing.assert_allclose(-K, r.controller.D, rtol=1e-7)
    assert abs(np.trace(Bw.T @ S @ Bw) - r.lq_cost) < 1e-8 * r.lq_cost


def test_one_mass_on_the_road_is_hrovats_closed_form():
    # Hrovat (1997, Automatica 33, "Survey of advanced suspension developments and related
    # optimal control applications"): a body on the road with a force between them, x1 =
    # zs - zr, x2 = zs', road velocity white of intensity q², cost E[a²] + ϱ E[x1²]: the
    # optimum is a = -√ϱ x1 - √(2√ϱ) x2 and J = √2 ϱ^(3/4) q². Built as a description of
    # one coordinate whose "tire" is a spring to the road (k x1 is a state feedback: the
    # optimum absorbs it, any k), the road's low cut tiny so that its velocity is white:
    # a = 2e-5 rad/s against the closed loop's ϱ^(1/4) = 10 rad/s, an error of order 1e-6
    from isd_control.models.vehicle import Description, Output, Tire
    ms, k, rho = 320.0, 1000.0, 1e4
    body = Description(coordinates=("zs",), inputs=("road",), mass=((ms,),), struts=(),
                       tires=(Tire(0, k, 0),), outputs=(Output("acceleration", (1.0,)),
                                                        Output("tire", 0)), forces=((1.0,),))
    road = isd.RoadModel(cutoff=1e-6)
    plant = active.description_plant(body, road)
    W = np.array([1.0, rho / k ** 2])           # the "tire" output is k x1
    K, cost, ridge = active.lqr_gain(plant, W, 0.0)
    q = road.noise_gain
    closed = np.sqrt(2.0) * rho ** 0.75 * q ** 2
    assert ridge == 0.0
    assert abs(cost - closed) < 1e-5 * closed, (cost, closed)
    # the gain: u = ms a + k x1 with a the optimum above (x_f's gain is the road's, -K x1)
    np.testing.assert_allclose(K[0, :2], [ms * np.sqrt(rho) - k, ms * np.sqrt(2 * np.sqrt(rho))],
                               rtol=1e-5)


def test_the_optimum_is_below_every_passive_damper_of_the_same_cost():
    # a damper is a state feedback (u = -c δ'), so the LQ optimum's cost is below every
    # damper's, computed by h2_rms (the passive route) over a grid of c
    ref = isd.h2_rms("passive").as_dict()
    r = active_suspension("passive", weights=W3)
    c = np.linspace(200.0, 6000.0, 59)
    rms = isd.h2_rms("passive", {"c": c}).as_dict()
    cost = sum(W3[k] * rms[k] ** 2 / ref[k] ** 2 for k in W3)
    assert r.lq_cost < cost.min() * (1 - 1e-3)
    # and the passive car's own (c = 1000 N s/m) cost: each ratio 1, the cost 3
    assert r.lq_cost < 3.0


def test_full_state_optimum_does_not_depend_on_a_static_strut_but_its_force_does():
    # the strut's force k δ + c δ' is itself a state feedback: the optimum absorbs it
    # (1e-8: the same Riccati problem in another coordinate, solved to rounding); the
    # actuator then supplies what the strut no longer does
    soft = active_suspension("passive", {"c": 0.0}, weights=W3)
    firm = active_suspension("passive", {"c": 3000.0}, weights=W3)
    for k in W3:
        assert abs(soft.rms[k] - firm.rms[k]) < 1e-8 * soft.rms[k]
    assert soft.lq_cost == pytest.approx(firm.lq_cost, rel=1e-8)
    assert abs(soft.force_rms[0] - firm.force_rms[0]) > 10.0


def _generalized_plant(plant, W, sigma):
    """The H2 synthesis plant: inputs (road noise ξ, sensor noise v, forces u), outputs
    (W^½ z, measurements y)."""
    import control
    Aa, Bw, Bu, Cz, Dzu, Cm, Dmu = plant.design_model()
    nw, nv = Bw.shape[1], Cm.shape[0]
    Wh = np.sqrt(W)[:, None]
    B = np.hstack([Bw, np.zeros((Aa.shape[0], nv)), Bu])
    C = np.vstack([Wh * Cz, Cm])
    D = np.block([[np.zeros((Cz.shape[0], nw + nv)), Wh * Dzu],
                  [np.zeros((nv, nw)), np.diag(sigma), Dmu]])
    return control.ss(Aa, B, C, D)


def test_output_feedback_is_control_h2syn_and_a_frequency_integral():
    # the LQG controller (lqe + lqr, the separation principle) against control.h2syn
    # (slycot sb10hd) on the same generalized plant: both H2-optimal, so their closed
    # loops' costs agree to the solvers' rounding (1e-7); and the closed loop's cost by a
    # frequency integral of its transfer functions (quadrature to 1e-6)
    import control
    ref = isd.h2_rms("passive").as_dict()
    r = active_suspension("passive", weights=W3, feedback="output")
    plant, _, _ = active_plant("passive")
    W = _weights_vector(plant, W3, ref)
    sigma = np.array([active.SENSOR_NOISE[m.split()[0]] for m in plant.measurements])
    K = control.h2syn(_generalized_plant(plant, W, sigma), len(sigma), 1)
    ours = r.controller
    costs = []
    for ctrl in (K, ours):
        (A, Br, C, Dr), (Bv, Dv) = active_closed_loop(plant, ((ctrl.A, ctrl.B, ctrl.C, ctrl.D),
                                                              sigma))
        # the road filter appended: the closed loop from (ξ, v), its weighted rows
        q, a = plant.gain, plant.pole
        n = A.shape[0]
        Af = np.block([[A, q * Br], [np.zeros((1, n)), -a * np.eye(1)]])
        Bf = np.block([[np.zeros((n, 1)), Bv], [np.ones((1, 1)), np.zeros((1, Bv.shape[1]))]])
        Cf = np.hstack([C[:3], q * Dr[:3]])
        X = scipy.linalg.solve_continuous_lyapunov(Af, -Bf @ Bf.T)
        costs.append(float(np.sum(W * np.einsum("ij,jk,ik->i", Cf, X, Cf))))
        if ctrl is ours:
            def gain2(w):
                H = Cf @ np.linalg.solve(1j * w * np.eye(Af.shape[0]) - Af, Bf)
                return float(np.sum(W[:, None] * np.abs(H) ** 2))
            pieces = [scipy.integrate.quad(gain2, lo, hi, limit=400, epsrel=1e-10)[0]
                      for lo, hi in ((0, 1), (1, 10), (10, 100), (100, 1e3), (1e3, 1e4))]
            tail = scipy.integrate.quad(gain2, 1e4, np.inf, limit=400)[0]
            assert abs(sum(pieces) + tail - np.pi * costs[-1]) < 1e-6 * np.pi * costs[-1]
    assert abs(costs[0] - costs[1]) < 1e-7 * costs[1], costs
    # the closed loop's cost as active_suspension reports it: its RMS values
    reported = sum(W3[k] * r.rms[k] ** 2 / ref[k] ** 2 for k in W3)
    assert abs(reported - costs[1]) < 1e-9 * costs[1]


def test_output_feedback_costs_more_the_noisier_its_sensors_and_tends_to_full_state():
    # with every state observable, the Kalman filter is exact as the noise vanishes: the
    # output-feedback cost falls to the full-state one, never below it
    state = active_suspension("passive", weights=W3).lq_cost
    ref = isd.h2_rms("passive").as_dict()
    costs = []
    for scale in (10.0, 1.0, 0.1, 0.01):
        noise = {k: v * scale for k, v in active.SENSOR_NOISE.items()}
        r = active_suspension("passive", weights=W3, feedback="output", sensor_noise=noise)
        costs.append(sum(W3[k] * r.rms[k] ** 2 / ref[k] ** 2 for k in W3))
    assert all(c > state for c in costs)
    assert all(a > b for a, b in zip(costs, costs[1:]))
    assert costs[-1] < state * (1 + 1e-3)


def test_monte_carlo_of_the_closed_loop_agrees_with_its_h2_values_and_power():
    # an independent route: the closed loop with its road filter sampled exactly (Van
    # Loan's discretization, no integration error), 24 replicates of 240 s; each mean
    # square's standard error from the replicates, z < 4.5
    r = active_suspension("passive", weights=W3)
    plant, _, _ = active_plant("passive")
    (A, Br, C, Dr), _ = active_closed_loop(plant, ("state", -np.asarray(r.controller.D)))
    q, a = plant.gain, plant.pole
    n = A.shape[0]
    Af = np.block([[A, q * Br], [np.zeros((1, n)), -a * np.eye(1)]])
    Bf = np.vstack([np.zeros((n, 1)), np.ones((1, 1))])
    Cf = np.hstack([C, q * Dr])
    dt, steps, reps = 2e-3, 120_000, 24
    M = scipy.linalg.expm(np.block([[-Af, Bf @ Bf.T], [np.zeros_like(Af), Af.T]]) * dt)
    Ad = M[n + 1:, n + 1:].T
    Qd = Ad @ M[:n + 1, n + 1:]
    L = np.linalg.cholesky((Qd + Qd.T) / 2)
    rng = np.random.default_rng(7)
    x = np.linalg.cholesky(scipy.linalg.solve_continuous_lyapunov(Af, -Bf @ Bf.T)) @ \
        rng.standard_normal((n + 1, reps))
    acc = np.zeros((Cf.shape[0], reps))
    power = np.zeros(reps)
    for _ in range(steps):
        x = Ad @ x + L @ rng.standard_normal((n + 1, reps))
        y = Cf @ x
        acc += y * y
        power += y[3] * y[4]                      # force u times the strut's rate δ'
    ms, pw = acc / steps, power / steps
    h2 = [r.rms[k] ** 2 for k in W3] + [r.force_rms[0] ** 2]
    for i, want in enumerate(h2):
        z = (ms[i].mean() - want) / (ms[i].std(ddof=1) / np.sqrt(reps))
        assert abs(z) < 4.5, (i, z)
    z = (pw.mean() - r.mean_power[0]) / (pw.std(ddof=1) / np.sqrt(reps))
    assert abs(z) < 4.5, z


@pytest.mark.parametrize("vehicle", ["half", "full"])
def test_the_delayed_road_closed_loop_against_a_frequency_integral(vehicle):
    # the half and full car's closed loop on their true road (the rear the front a
    # wheelbase later: e^(-jωτ) exactly) by the frequency integral of its transfer functions
    # with the delay, against the Lyapunov + e^(Aτ) route active_suspension takes (1e-6:
    # the quadrature's tolerance); tracks coherent, so that one road drives every wheel
    if vehicle == "half":
        car, road = isd.HalfCar("passive", "passive"), isd.RoadModel()
        weights = {"heave_acceleration": 1.0, "pitch_acceleration": 1.0,
                   "front_suspension_working_space": 1.0, "rear_dynamic_tire_load": 1.0}
    else:
        car, road = isd.FullCar("passive", "passive"), isd.TwoTrackRoad(coherence="coherent")
        weights = {"heave_acceleration": 1.0, "pitch_acceleration": 1.0,   # no roll: the
                   "fl_suspension_working_space": 1.0}       # coherent tracks roll no car
    r = active_suspension(car, None, road, weights=weights, force_weight=1e-8)
    plant, resolved, _ = active_plant(car, None, road)
    (A, Br, C, Dr), _ = active_closed_loop(plant, ("state", -np.asarray(r.controller.D)))
    tau = car.road_delays(resolved, road.v if vehicle == "half" else road.road.v)[-1]
    delays = np.array(car.road_delays(resolved, 20.0))
    q, a = plant.gain, plant.pole
    k = car.row_outputs.index("heave_acceleration")

    def gain2(w):
        H = C[k] @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, Br) + Dr[k]
        road_in = q / (1j * w + a) * np.exp(-1j * w * delays)
        return abs(H @ road_in) ** 2

    # the delay's e^(-jωτ) oscillates with period 2π/τ = 48 rad/s: pieces of 10 rad/s up to
    # 2,000 rad/s, then decades (the integrand falls as ω⁻² and faster there)
    edges = np.concatenate([[0.0, 0.5, 2.0, 5.0], np.arange(10.0, 2001.0, 10.0), [1e4, 1e5]])
    total = sum(scipy.integrate.quad(gain2, lo, hi, limit=200, epsabs=0, epsrel=1e-10)[0]
                for lo, hi in zip(edges, edges[1:]))
    total += scipy.integrate.quad(lambda t: gain2(1e5 / t) * 1e5 / t ** 2, 0.0, 1.0,
                                  limit=200)[0]      # ω = 1e5 / t: the tail on a finite range
    assert tau > 0
    want = r.rms["heave_acceleration"] ** 2
    assert abs(total / np.pi - want) < 1e-6 * want, (total / np.pi, want)


def test_the_limit_lies_below_the_passive_struts_on_the_paper_car():
    # the eq. (11) J of the weights found: below the passive car's 3 and below the
    # paper's series optimum, evaluated by h2_rms; output feedback between the two
    ref = isd.h2_rms("passive").as_dict()
    series = isd.h2_rms("series", {"e": 0.046, "c": 1317, "p": 0.015}).as_dict()
    J_series = sum(series[k] / ref[k] for k in W3)
    state = active_suspension("passive")
    output = active_suspension("passive", feedback="output")
    assert state.J < J_series < 3.0
    assert state.J <= output.J * (1 + 1e-9)
    assert all(v < 1.0 + 1e-6 for v in state.ratios.values())      # eq. (11)'s constraints
    # the ratios are the closed loop's RMS values over the passive car's
    for key, v in state.ratios.items():
        assert v == pytest.approx(state.rms[key] / ref[key], rel=1e-12)


def test_bad_input_is_named():
    with pytest.raises(isd.ParameterError, match="feedback"):
        active_suspension("passive", feedback="lqr")
    with pytest.raises(isd.ParameterError, match="weights"):
        active_suspension("passive", weights={"pitch_acceleration": 1.0})
    with pytest.raises(isd.ParameterError, match="force_weight"):
        active_suspension("passive", weights=W3, force_weight=-1.0)
    with pytest.raises(isd.UnsupportedError, match="params"):
        active_suspension("passive", {"c": [1000.0, 2000.0]}, weights=W3)
    with pytest.raises(isd.UnsupportedError, match="cutoff"):
        active_suspension("passive", road=isd.RoadModel(cutoff=0.0), weights=W3)
    with pytest.raises(isd.ParameterError, match="sensor_noise"):
        active_suspension("passive", weights=W3, feedback="output",
                          sensor_noise={"acceleration": 0.0})
    with pytest.raises(isd.ParameterError, match="objective"):
        active_suspension("passive", weights=W3, objective="eq11")
    with pytest.raises(isd.ParameterError, match="weights"):
        active_suspension("passive", weights={"dynamic_tire_load": 0.0})
    with pytest.raises(isd.ParameterError, match="roll_acceleration = 0"):
        active_suspension(isd.FullCar("passive", "passive"),
                          road=isd.TwoTrackRoad(coherence="coherent"),
                          weights={"roll_acceleration": 1.0, "heave_acceleration": 1.0})


def _cost(r, weights):
    return sum(w * r.ratios[k] ** 2 for k, w in weights.items())


def test_zero_preview_on_the_quarter_car_is_no_preview():
    # a sensor at the wheel knows what the road filter's state already says: the same
    # design (no chains), evaluated by the preview route (its own closed loop and groups)
    plain = active_suspension("passive", weights=W3)
    zero = active_suspension("passive", weights=W3, preview=0.0)
    for k in W3:
        assert zero.rms[k] == pytest.approx(plain.rms[k], rel=1e-10)
    assert zero.lq_cost == pytest.approx(plain.lq_cost, rel=1e-12)


def test_preview_lowers_the_cost_until_the_road_is_forgotten():
    # more of the road known, a lower cost (the design model's, and the exact delay's
    # evaluation), levelling off beyond the road's correlation time 1/a = 0.45 s: from
    # 0.4 s to 0.8 s it moves by less than 1 % of what the first 0.1 s gained (sections of
    # 10 ms: 160 of them for 0.8 s)
    costs, design = [], []
    for tp in (0.0, 0.05, 0.1, 0.2, 0.4, 0.8):
        r = active_suspension("passive", weights=W3, preview=tp, preview_step=1e-2)
        costs.append(_cost(r, W3))
        design.append(r.lq_cost)
    assert all(a > b for a, b in zip(design, design[1:]))
    assert all(a > b for a, b in zip(costs[:5], costs[1:5]))
    assert abs(costs[5] - costs[4]) < 0.01 * (costs[0] - costs[2])
    # the half car: the rear's road a wheelbase later, known from the front, is worth
    # something even without a look-ahead sensor
    hw = {k: 1.0 for k in isd.HalfCar("passive", "passive").goal_outputs}
    car = isd.HalfCar("passive", "passive")
    none = active_suspension(car, weights=hw)
    wheelbase = active_suspension(car, weights=hw, preview=0.0)
    assert _cost(wheelbase, hw) < 0.95 * _cost(none, hw)


def test_the_preview_chains_converge_on_the_exact_delay():
    # the design runs on all-pass chains, the evaluation on the exact delay: the gap
    # between the chains' cost and the exact delay's shrinks as the sections do
    gaps = []
    for step in (1e-2, 5e-3, 2.5e-3):
        r = active_suspension("passive", weights=W3, preview=0.1, preview_step=step)
        gaps.append(_cost(r, W3) - r.lq_cost)
    assert all(g > 0 for g in gaps)              # the exact delay is not what was designed for
    assert gaps[0] > gaps[1] > gaps[2]
    assert gaps[1] < 2e-3 * r.lq_cost            # PREVIEW_STEP's: within 0.2 %


def test_the_preview_closed_loop_against_a_frequency_integral_with_the_delay():
    # the sensor's road and the wheel's (the same road 0.1 s later, e^(-jω τ) exactly)
    # through the closed loop, integrated over frequency, against the Lyapunov route with
    # the delay's e^(Aτ) that active_suspension takes (quadrature to 1e-6)
    tp = 0.1
    r = active_suspension("passive", weights=W3, preview=tp)
    plant, resolved, road = active_plant("passive")
    plan = active.road_plan(isd.as_car("passive"), resolved, road, tp)
    n = plant.A.shape[0]
    m = len(plan.source_delay)
    K = -np.hstack([np.asarray(r.controller.D), np.asarray(r.controller.C)])
    (A, B, C, D), _ = active_closed_loop(plant, ("state", K), plan)
    assert A.shape[0] == n + r.controller.nstates and m == 1
    q, a = plant.gain, plant.pole
    k = 0                                       # the body acceleration

    def gain2(w):
        H = C[k] @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, B) + D[k]
        return abs((H[0] + H[1] * np.exp(-1j * w * tp)) * q / (1j * w + a)) ** 2

    edges = np.concatenate([[0.0, 0.5, 2.0, 5.0], np.arange(10.0, 2001.0, 10.0), [1e4, 1e5]])
    total = sum(scipy.integrate.quad(gain2, lo, hi, limit=200, epsabs=0, epsrel=1e-10)[0]
                for lo, hi in zip(edges, edges[1:]))
    total += scipy.integrate.quad(lambda t: gain2(1e5 / t) * 1e5 / t ** 2, 0.0, 1.0,
                                  limit=200)[0]
    want = r.rms["body_acceleration"] ** 2
    assert abs(total / np.pi - want) < 1e-6 * want, (total / np.pi, want)


def test_a_cost_that_leaves_a_wheel_free_is_named():
    # heave and pitch weighted, the front wheel not at all, forces free: the body can be
    # held still while the front wheel hops undamped at no cost (no stabilizing optimum)
    hw = {"heave_acceleration": 1.0, "pitch_acceleration": 1.0,
          "rear_suspension_working_space": 1.0, "rear_dynamic_tire_load": 1.0}
    with pytest.raises(isd.ParameterError, match="weights.*no stabilizing optimum"):
        active_suspension(isd.HalfCar("passive", "passive"), weights=hw)
    # priced forces make it well posed
    r = active_suspension(isd.HalfCar("passive", "passive"), weights=hw, force_weight=1e-6)
    assert r.ratios["heave_acceleration"] < 1.0


def test_preview_input_is_named():
    with pytest.raises(isd.UnsupportedError, match="preview"):
        active_suspension("passive", weights=W3, feedback="output", preview=0.1)
    with pytest.raises(isd.ParameterError, match="preview"):
        active_suspension("passive", weights=W3, preview=-0.1)
    with pytest.raises(isd.ParameterError, match="MAX_PREVIEW"):
        active_suspension("passive", weights=W3, preview=1e3)
    with pytest.raises(isd.ParameterError, match="MIN_PREVIEW_STEP"):
        active_suspension("passive", weights=W3, preview=0.1, preview_step=1e-6)
    with pytest.raises(isd.ParameterTypeError, match="preview"):
        active_suspension("passive", weights=W3, preview="long")


def test_the_tradeoff_is_a_pareto_front_below_the_passive_dampers():
    # more weight on the working space: less working space, more body acceleration, at
    # every step (each point the LQ optimum of its weights); every passive damper c lies
    # above the front: at its working space the front's body acceleration is lower
    t = isd.active_tradeoff(weights=np.logspace(-1.5, 1.5, 9))
    sws, acc = t.ratios["suspension_working_space"], t.ratios["body_acceleration"]
    assert np.all(np.diff(sws) < 0) and np.all(np.diff(acc) > 0)
    ref = isd.h2_rms("passive").as_dict()
    c = np.linspace(600.0, 4000.0, 12)
    p = isd.h2_rms("passive", {"c": c}).as_dict()
    ps, pa = p["suspension_working_space"] / ref["suspension_working_space"], \
        p["body_acceleration"] / ref["body_acceleration"]
    inside = (ps > sws.min()) & (ps < sws.max())
    assert inside.sum() >= 3
    front = np.interp(ps[inside], sws[::-1], acc[::-1])
    assert np.all(front < pa[inside])
    # each point is active_suspension's for its weights
    r = active_suspension("passive", weights={**t.fixed, "suspension_working_space":
                                              float(t.weights[4])})
    assert r.ratios["suspension_working_space"] == pytest.approx(sws[4], rel=1e-12)
    with pytest.raises(isd.ParameterError, match="against"):
        isd.active_tradeoff(against="pitch_acceleration")


def test_any_strut_even_a_python_control_one_gives_the_same_full_state_optimum():
    # the actuator can cancel any passive force, a strut with internal states too: the
    # full-state optimum of the quarter car is the same beside every strut (1e-9), here the
    # series strut given as python-control's TransferFunction and as its network; only the
    # actuator's share of the force differs
    import control
    s = control.tf("s")
    Y = 22000 / s + 1 / (1 / (540 * s) + 1 / 1400)
    tf = active_suspension(Y, weights=W3)
    net = active_suspension("series", {"b": 540.0, "c": 1400.0}, weights=W3)
    passive = active_suspension("passive", weights=W3)
    for k in W3:
        assert tf.rms[k] == pytest.approx(net.rms[k], rel=1e-9)
        assert tf.rms[k] == pytest.approx(passive.rms[k], rel=1e-9)
    assert tf.force_rms[0] == pytest.approx(net.force_rms[0], rel=1e-9)
    assert abs(tf.force_rms[0] - passive.force_rms[0]) > 10.0
