"""The H2-optimal active suspension of any vehicle: the limit beside the passive struts.

A force actuator acts across each suspension strut, in parallel with the strut the
vehicle holds (keep the passive spring with a ``"passive"`` layout and ``c=0``, or any
strut; with full-state feedback the optimum does not depend on a strut without internal
states, since its force is itself a state feedback: only the actuator's share of the force
does). The vehicle's physical realization (:func:`~isd_control.models.vehicle.statespace`
with the actuators as its ``forces``) is extended by the road's shaping filter under each
wheel, q/(s + a) of unit white noise, and the quadratic cost is

    J_LQ = Σ_i w_i E[y_i²] / y_i,passive² + ρ Σ_j E[u_j²],

the outputs y_i normalized by the passive vehicle's RMS values (the ratios of every goal)
and u_j the actuator forces [N]. Two controllers minimize it:

* ``feedback="state"``: full-state feedback u = -K x with the road under each wheel known
  (the LQR of ``control.care``, with the cross term of the accelerations' feedthrough;
  scipy's solver where slycot cannot vouch for its solution);
* ``feedback="output"``: the H2-optimal (LQG) controller from the measurements a car has,
  every coordinate's acceleration and every strut's deflection, each with white sensor
  noise of intensity σ² (``sensor_noise``): the Kalman filter (the dual Riccati equation)
  and the state feedback above, the separation principle (checked against
  ``control.h2syn`` in the tests).

The closed loop is evaluated on the vehicle's true road by the routes every passive vehicle
takes (:func:`~isd_control.numerics.delayed.vouched_variances` over
:func:`~isd_control.models.vehicle.process_realizations`): on the half and full car the
rear wheels' road is the front's a wheelbase later, and the full car's tracks are
correlated. Without ``preview`` the controller is designed on the road model under each
wheel alone, without that knowledge: on the quarter car it is the optimum, on the others
the optimum among controllers that do not use the road ahead. With ``preview=τ_p`` it
knows the road τ_p ahead of each track's first wheel (a look-ahead sensor; 0: the rear
wheels' road a wheelbase ahead of them, from the front), designed on all-pass delay chains
(:func:`allpass_delay`) and evaluated on the exact delays.

With ``objective=`` (default ``"eq11"``) the weights w_i are chosen to minimize the goal of
the ratios (:class:`~isd_control.optimization.objective.Goal`: eq. (11) with its
constraints), by a Nelder-Mead search over their logarithms from several starts.
"""

from dataclasses import dataclass, replace
import math
import warnings

import numpy as np

from ..errors import AccuracyError, ParameterError, ParameterTypeError, UnsupportedError, check_choice, \
    check_mapping, check_nonnegative, check_number
from ..models.layouts import as_vehicle
from ..models.road import TwoTrackRoad
from ..models.vehicle import Output, process_realizations, statespace
from ..numerics.delayed import vouched_variances
from ..numerics.h2 import h2_rms
from .objective import Goal

__all__ = ["ActiveResult", "active_suspension", "FEEDBACKS", "SENSOR_NOISE",
           "active_closed_loop", "active_plant", "description_plant", "ActivePlant",
           "lqr_gain", "riccati", "RoadPlan", "road_plan", "allpass_delay",
           "PREVIEW_STEP", "MAX_PREVIEW", "MIN_PREVIEW_STEP", "ActiveTradeoff",
           "active_tradeoff", "MAX_TRADEOFF_POINTS"]

#: The controllers :func:`active_suspension` designs.
FEEDBACKS = ("state", "output")

#: Default sensor noise of ``feedback="output"``: the intensity σ of white noise (σ² its
#: two-sided spectral density) on each kind of measurement: an acceleration [m/s² √s] and a
#: strut deflection [m √s]. Of the order of a good MEMS accelerometer (about 100 µg/√Hz)
#: and a linear position sensor (about 0.1 mm over the band); the user's own on request.
SENSOR_NOISE = {"acceleration": 1e-3, "deflection": 1e-4}

#: Starts of the weights' search (each a log10 of every free weight) and its iterations.
WEIGHT_STARTS = (-1.0, 0.0, 1.0, 2.0)
WEIGHT_MAXITER = 400

#: A force combination the weighted outputs do not see is priced at this fraction of the
#: largest eigenvalue of the force weight R (ρ = 0 and the full car's warp: the four
#: forces' combination that moves no part of the body): the optimum is then bounded.
RIDGE = 1e-6

#: The largest residual of a Riccati solution accepted, relative to its largest term. Loose
#: on purpose: the values reported are the closed loop's own (Lyapunov), exact for the gain
#: used; a gain off by ε is suboptimal only by O(ε²) in the cost. (The Kalman equations of
#: low sensor noise leave residuals of 3e-6 of their largest term in slycot and in scipy.)
RICCATI_RESIDUAL = 1e-4

#: The longest section of a preview delay chain [s] (:func:`allpass_delay`): a section's
#: phase error is (ω h)⁵/720, 3e-6 rad at the wheel hop's 60 rad/s for h = 5 ms (a delay of
#: τ: ceil(τ/h) sections). The closed loop is evaluated on the exact delay: at a preview of
#: 0.2 s its cost is within 0.1 % of the chains' design cost (a test), the controller
#: that close to the preview optimum; each halving of h about halves the gap.
PREVIEW_STEP = 5e-3

#: A preview design's weights are searched on sections this many times longer, by one
#: descent of at most PREVIEW_MAXITER steps from the optimum without preview.
PREVIEW_SEARCH_FACTOR = 4
PREVIEW_MAXITER = 60

#: The most points of one trade-off curve (:func:`active_tradeoff`).
MAX_TRADEOFF_POINTS = 10_000

#: The longest preview taken [s] (the road's correlation time 1/a is 0.45 s at 20 m/s).
MAX_PREVIEW = 10.0
#: The shortest section taken [s] (its chain's states: τ / step each).
MIN_PREVIEW_STEP = 1e-3


def _lyap(A, Q):
    import scipy.linalg
    return scipy.linalg.solve_continuous_lyapunov(A, -Q)


@dataclass(frozen=True)
class ActivePlant:
    """The vehicle with an actuator across each strut, as the synthesis sees it.

    Attributes
    ----------
    A, Br, Bu, C, Dr, Du : ndarray
        The physical realization: x' = A x + Br r + Bu u, rows y = C x + Dr r + Du u (the
        vehicle's row outputs), r the road inputs [m], u the forces [N].
    Cm, Dmr, Dmu : ndarray
        The measurements: every coordinate's acceleration, then every strut's deflection.
    Cv : ndarray
        Each strut's extension rate δ' [m/s] (for the actuators' power).
    measurements : tuple of str
    actuators : tuple of str
        The struts' parameter prefixes (``""`` for the quarter car's one).
    rows : tuple of str
        The vehicle's row outputs (those of C).
    pole, gain : float
        The road model under each wheel: q/(s + a), a [rad/s], q [m/s].
    """

    A: np.ndarray
    Br: np.ndarray
    Bu: np.ndarray
    C: np.ndarray
    Dr: np.ndarray
    Du: np.ndarray
    Cm: np.ndarray
    Dmr: np.ndarray
    Dmu: np.ndarray
    Cv: np.ndarray
    measurements: tuple
    actuators: tuple
    rows: tuple
    pole: float
    gain: float

    def design_model(self, plan=None):
        """The realization the synthesis uses: the road filter's state under each wheel
        appended, x_a = (x, x_f), r = q x_f, x_f' = -a x_f + ξ; with a preview `plan`, one
        filter per source (a look-ahead sensor, or the front wheel of each track) and the
        other wheels' roads through its all-pass delay chains z: x_a = (x, x_f, z).

        Parameters
        ----------
        plan : RoadPlan, optional
            None: each wheel's road its own independent process, no preview.

        Returns
        -------
        Aa, Bw, Bu, Cz, Dzu, Cm, Dmu : ndarray
        """
        n, n_road = self.A.shape[0], self.Br.shape[1]
        q, a = self.gain, self.pole
        if plan is None:
            Rf, Ach, Bch, Rz = np.eye(n_road), np.zeros((0, 0)), np.zeros((0, n_road)), \
                np.zeros((n_road, 0))
        else:
            Rf, Ach, Bch, Rz = plan.chains()
        m, nz = Rf.shape[1], Ach.shape[0]
        N = n + m + nz
        Aa = np.zeros((N, N))
        Aa[:n, :n] = self.A
        Aa[:n, n:n + m] = q * self.Br @ Rf
        Aa[:n, n + m:] = self.Br @ Rz
        Aa[n:n + m, n:n + m] = -a * np.eye(m)
        Aa[n + m:, n:n + m] = q * Bch
        Aa[n + m:, n + m:] = Ach
        Bw = np.zeros((N, m))
        Bw[n:n + m] = np.eye(m)
        Bu = np.vstack([self.Bu, np.zeros((m + nz, self.Bu.shape[1]))])
        Cz = np.hstack([self.C, q * self.Dr @ Rf, self.Dr @ Rz])
        Cm = np.hstack([self.Cm, q * self.Dmr @ Rf, self.Dmr @ Rz])
        return Aa, Bw, Bu, Cz, self.Du, Cm, self.Dmu


def allpass_delay(delay, sections):
    """A realization of e^(-s τ) by `sections` second-order Padé sections in series,
    ((1 - s h/2 + (s h)²/12) / (1 + s h/2 + (s h)²/12))^N with h = τ/N: all-pass (the gain
    exact at every frequency), the phase within (ω h)⁵/720 per section where ω h < 1.

    Parameters
    ----------
    delay : float
        τ [s], > 0.
    sections : int

    Returns
    -------
    A, B, C, D : ndarray

    Examples
    --------
    >>> A, B, C, D = allpass_delay(0.1, 4)
    >>> H = (C @ np.linalg.solve(10j * np.eye(8) - A, B) + D)[0, 0]     # at ω = 10 rad/s
    >>> bool(abs(H - np.exp(-1j)) < 1e-5)      # 4 (ω h)⁵/720 = 5e-6
    True
    """
    from ..models.realization import cascade
    h = delay / sections
    return cascade([([h * h / 12, -h / 2, 1.0], [h * h / 12, h / 2, 1.0])] * sections)


@dataclass(frozen=True)
class RoadPlan:
    """How a preview design sees the road: sources (a filter state each, read by the
    controller) and each wheel's road as a delayed copy of its track's source.

    Attributes
    ----------
    source_of : tuple of int
        Per road input of the vehicle, its source.
    lag : tuple of float
        Per road input, its delay behind its source [s] (0: the source itself).
    source_delay, input_delay : tuple of float
        The sources' and the road inputs' delays on the true road [s], from the earliest.
    source_input : tuple of int
        Per source, the road input of its track whose process weight it has.
    step : float
        The longest all-pass section [s]: a delay τ is ceil(τ / step) sections
        (:func:`allpass_delay`).
    """

    source_of: tuple
    lag: tuple
    source_delay: tuple
    input_delay: tuple
    source_input: tuple
    step: float

    def chains(self):
        """(Rf, Ach, Bch, Rz): the road inputs r = Rf r_src + Rz z, the chains' states
        z' = Ach z + Bch r_src, r_src the sources' roads."""
        n_in, m = len(self.source_of), len(self.source_delay)
        Rf = np.zeros((n_in, m))
        blocks = []
        for j, (src, lag) in enumerate(zip(self.source_of, self.lag)):
            if lag == 0:
                Rf[j, src] = 1.0
                continue
            Ac, Bc, Cc, Dc = allpass_delay(lag, max(1, math.ceil(lag / self.step - 1e-9)))
            Rf[j, src] += Dc[0, 0]
            blocks.append((j, src, Ac, Bc, Cc))
        nz = sum(b[2].shape[0] for b in blocks)
        Ach, Bch, Rz = np.zeros((nz, nz)), np.zeros((nz, m)), np.zeros((n_in, nz))
        i = 0
        for j, src, Ac, Bc, Cc in blocks:
            k = Ac.shape[0]
            Ach[i:i + k, i:i + k] = Ac
            Bch[i:i + k, src] = Bc[:, 0]
            Rz[j, i:i + k] = Cc[0]
            i += k
        return Rf, Ach, Bch, Rz


def road_plan(car, resolved, road, preview, step=None):
    """The road as a preview design sees it: None without preview; else a sensor `preview`
    seconds ahead of each track's first wheel (0: that wheel's road itself, the rear's a
    wheelbase later still known), the track's other wheels its delayed copies."""
    if preview is None:
        return None
    step = PREVIEW_STEP if step is None else step
    delays = [float(d) for d in car.road_delays(resolved, _one_track(road).v)]
    tracks = car.road_tracks
    lead = {}
    for j, t in enumerate(tracks):
        if t not in lead or delays[j] < delays[lead[t]]:
            lead[t] = j
    order = sorted(lead)
    src = {t: i for i, t in enumerate(order)}
    input_delay = tuple(d + preview for d in delays)
    source_delay = tuple(delays[lead[t]] for t in order)
    return RoadPlan(source_of=tuple(src[t] for t in tracks),
                    lag=tuple(input_delay[j] - source_delay[src[t]] for j, t in enumerate(tracks)),
                    source_delay=source_delay, input_delay=input_delay,
                    source_input=tuple(lead[t] for t in order), step=step)


def _one_track(road):
    """The road model under one wheel (the full car's tracks each have the one-track
    spectrum)."""
    return road.road if isinstance(road, TwoTrackRoad) else road


def _resolved_description(car, params):
    resolved = car.resolve(params, scalar=True)
    parts = (resolved,) if car.closed_form else tuple(resolved)
    return resolved, car.assembly(*parts)


def active_plant(car, params=None, road=None):
    """The vehicle `car` with an actuator across each of its struts (one design).

    Parameters
    ----------
    car : str, Network, QuarterCar, HalfCar or FullCar
    params : mapping, optional
        One design (scalars), as :func:`isd_control.h2_rms` takes it.
    road : RoadModel or TwoTrackRoad, optional
        Needs ``cutoff > 0`` (a stationary road: the filter state is stabilizable).

    Returns
    -------
    ActivePlant, resolved, road
        The plant, the vehicle's resolved parameters and the checked road.

    Examples
    --------
    >>> p, _, _ = active_plant("passive")
    >>> p.measurements
    ('acceleration zs', 'acceleration zu', 'deflection')
    """
    car = as_vehicle(car)
    road = car.road_model(road)
    if not _one_track(road).pole > 0:
        raise UnsupportedError("road", road, "an active design needs a stationary road "
                               "(cutoff > 0): the road's own state is not stabilizable")
    params = check_mapping("params", params)
    if any(np.ndim(v) for v in params.values()):
        raise UnsupportedError("params", params, "an active design is of one vehicle: "
                               "scalars (loop over a batch)")
    resolved, desc = _resolved_description(car, params)
    n_struts = len(car.struts)                    # the suspension struts come first
    desc = replace(desc, forces=tuple(s.attach for s in desc.struts[:n_struts]))
    plant = description_plant(desc, _one_track(road), rows=tuple(car.row_outputs),
                              actuators=tuple(p for p, _ in car.struts))
    return plant, resolved, road


def description_plant(description, road, *, rows=None, actuators=None):
    """The plant of a described vehicle whose ``forces`` are its actuators.

    Parameters
    ----------
    description : Description
        With ``forces``: one actuator each (the measured deflections are along them).
    road : RoadModel
        The road under each wheel (``cutoff > 0``).
    rows : tuple of str, optional
        Names of the description's outputs (default ``"output i"``).
    actuators : tuple of str, optional
        Names of the forces (default ``"i_"``).

    Returns
    -------
    ActivePlant

    Examples
    --------
    >>> from isd_control.models.vehicle import Description, Output, Tire
    >>> body = Description(coordinates=("zs",), inputs=("road",), mass=((320.0,),),
    ...                    struts=(), tires=(Tire(0, 1000.0, 0),),
    ...                    outputs=(Output("acceleration", (1.0,)),), forces=((1.0,),))
    >>> from isd_control import RoadModel
    >>> description_plant(body, RoadModel()).A.shape     # one mass: zs and zs'
    (2, 2)
    """
    desc = description
    if not desc.forces:
        raise ParameterError("description", desc, "needs forces (the actuators)")
    n, n_road, nf = len(desc.coordinates), len(desc.inputs), len(desc.forces)
    rows = tuple(rows) if rows is not None else tuple(f"output {i}" for i in range(len(desc.outputs)))
    actuators = tuple(actuators) if actuators is not None else tuple(f"{i}_" for i in range(nf))
    eye = np.eye(n)
    meas = tuple(Output("acceleration", tuple(eye[i])) for i in range(n)) + \
        tuple(Output("displacement", tuple(g)) for g in desc.forces) + \
        tuple(Output("velocity", tuple(g)) for g in desc.forces)
    A, B, C, D = statespace(desc)
    _, _, Cx, Dx = statespace(replace(desc, outputs=meas))
    k = n + nf
    return ActivePlant(
        A=A, Br=B[:, :n_road], Bu=B[:, n_road:], C=C, Dr=D[:, :n_road], Du=D[:, n_road:],
        Cm=Cx[:k], Dmr=Dx[:k, :n_road], Dmu=Dx[:k, n_road:], Cv=Cx[k:],
        measurements=tuple(f"acceleration {c}" for c in desc.coordinates) +
        tuple(f"deflection {p.rstrip('_')}".rstrip() for p in actuators),
        actuators=actuators, rows=rows, pole=float(road.pole), gain=float(road.noise_gain))


def lqr_gain(plant, W, rho, plan=None):
    """The LQR gain on the plant's design model.

    Parameters
    ----------
    plant : ActivePlant
    W : ndarray
        One weight per row output, on its mean square [1/unit²].
    rho : float
        The weight on each force's mean square [1/N²].
    plan : RoadPlan, optional
        A preview design's road (:meth:`ActivePlant.design_model`).

    Returns
    -------
    K : ndarray
        u = -K x_a over the design model's state.
    cost : float
        The Riccati cost tr(Bwᵀ S Bw) for unit white noise under each wheel.
    ridge : float
        The weight [1/N²] added on force combinations no weighted output sees.
    """
    Aa, Bw, Bu, Cz, Dzu, _, _ = plant.design_model(plan)
    Q = Cz.T @ (W[:, None] * Cz)
    R = Dzu.T @ (W[:, None] * Dzu) + rho * np.eye(Dzu.shape[1])
    N = Cz.T @ (W[:, None] * Dzu)
    Q, R = (Q + Q.T) / 2, (R + R.T) / 2           # symmetric to the last bit (control.lqr checks)
    ev = np.linalg.eigvalsh(R)
    if not ev.max() > 0:
        raise ParameterError("weights", None, "the cost sees no actuator force: weight an "
                             "acceleration, or give force_weight > 0")
    ridge = 0.0
    if not ev.min() > RIDGE * ev.max():
        # a combination of the forces no weighted output sees (the full car's warp: the
        # body does not move): priced at RIDGE of the largest force weight, so that the
        # optimum is bounded (the cost moves by that fraction at most)
        ridge = RIDGE * ev.max()
        R = R + ridge * np.eye(R.shape[0])
    # a cost that leaves a motion free (the body's acceleration cancelled while its
    # position drifts, or held still while an unweighted wheel hops undamped) has no
    # stabilizing optimum: the Hamiltonian's eigenvalues on the imaginary axis say so
    # before any solver is asked
    Ri = np.linalg.inv(R)
    A2 = Aa - Bu @ Ri @ N.T
    H = np.block([[A2, -Bu @ Ri @ Bu.T], [-(Q - N @ Ri @ N.T), -A2.T]])
    lam = np.linalg.eigvals(H)
    if np.min(np.abs(lam.real)) <= 1e-9 * np.max(np.abs(lam)):
        raise ParameterError("weights", None, "leave a motion free of cost that the forces "
                             "can leave undamped or adrift (no stabilizing optimum: a body "
                             "whose acceleration alone is weighed drifts off, an unweighted "
                             "wheel hops): weight the working spaces and tire loads, or give "
                             "force_weight > 0")
    S = riccati(Aa, Bu, Q, R, N, "the LQR gain")
    K = np.linalg.solve(R, Bu.T @ S + N.T)
    return np.asarray(K), float(np.trace(Bw.T @ S @ Bw)), ridge


def _kalman(plant, sigma):
    Aa, Bw, _, _, _, Cm, _ = plant.design_model()
    # the filter's Riccati equation is the dual of the regulator's (lqe's own reduction),
    # each measurement divided by its noise's σ (exact: unit measurement noise, so that
    # a quiet sensor's 1/σ² does not dwarf the other terms of the equation)
    sigma = np.asarray(sigma, dtype=float)
    Cn = Cm / sigma[:, None]
    P = riccati(Aa.T, Cn.T, Bw @ Bw.T, np.eye(len(sigma)), None, "the Kalman gain")
    return (P @ Cn.T) / sigma[None, :]


def riccati(A, B, Q, R, N, what):
    """The stabilizing solution S of Aᵀ S + S A - (S B + N) R⁻¹ (Bᵀ S + Nᵀ) + Q = 0:
    slycot's (``control.care``, as ``control.lqr`` takes it), else scipy's with balancing
    where slycot cannot vouch for its own; each kept only if its residual is small and
    its closed loop stable, else an :class:`~isd_control.AccuracyError` naming `what`."""
    import control
    import scipy.linalg
    Q = (Q + Q.T) / 2
    cross = N                             # None: no cross term (slycot's plain solver)
    N = np.zeros(B.shape) if N is None else N
    reason = None
    for route in ("slycot", "scipy"):
        try:
            if route == "slycot":
                S = np.asarray(control.care(A, B, Q, R, cross)[0])
            else:
                S = scipy.linalg.solve_continuous_are(A, B, Q, R, s=cross, balanced=True)
        except (Warning, ArithmeticError, np.linalg.LinAlgError, ValueError) as w:
            reason = str(w).strip().splitlines()[0] if str(w).strip() else type(w).__name__
            continue
        K = np.linalg.solve(R, B.T @ S + N.T)
        res = A.T @ S + S @ A - (S @ B + N) @ K + Q
        scale = np.abs(A.T @ S).max() + np.abs(Q).max() + np.abs((S @ B + N) @ K).max()
        if np.all(np.linalg.eigvals(A - B @ K).real < 0) and \
                np.abs(res).max() <= RICCATI_RESIDUAL * scale:
            return S
        reason = f"{route}'s residual {np.abs(res).max() / scale:.1g} of its terms"
    raise AccuracyError(what, f"neither Riccati solver (slycot's, scipy's balanced) could "
                        f"vouch for its solution ({reason})")


def active_closed_loop(plant, controller, plan=None):
    """The closed loop of the plant and a controller from the measurements to the forces.

    Parameters
    ----------
    plant : ActivePlant
    controller : (Ak, Bk, Ck, Dk) and sensor noise σ, or a gain
        ``((Ak, Bk, Ck, Dk), sigma)``: u = Ck xk + Dk y, xk' = Ak xk + Bk y with y the
        plant's measurements plus σ-weighted white noise; or ``("state", K)``: u = -K x_a,
        the design model's state (the road filter's x_f = r/q read from the road itself;
        with a `plan`, the sources' roads, and the delay chains the controller's states).
    plan : RoadPlan, optional
        The preview design's road (``("state", K)`` only).

    Returns
    -------
    (A, Br, C, Dr), (Bv, Dv)
        The closed loop with the road inputs r (with a plan: the sources' roads, then the
        vehicle's road inputs), its rows: the vehicle's row outputs, the forces u [N], the
        struts' extension rates [m/s]; and the sensor noise's input and feedthrough
        matrices (unit white noise).
    """
    n, m = plant.A.shape[0], plant.Br.shape[1]
    nu = plant.Bu.shape[1]
    if plan is not None:
        if controller[0] != "state":
            raise UnsupportedError("preview", plan, "is a full-state design's "
                                   "(feedback='state')")
        return _preview_loop(plant, controller[1], plan)
    if controller[0] == "state":
        K = controller[1]
        Ux, Uk, Ur = -K[:, :n], np.zeros((nu, 0)), -K[:, n:] / plant.gain
        Ak, Bk, Uv, S = np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((nu, 0)), None
        Cy, Dyr, Dyu, Bky = None, None, None, np.zeros((0, 0))
    else:
        (Ak, Bk, Ck, Dk), sigma = controller
        Ak, Bk, Ck, Dk = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (Ak, Bk, Ck, Dk))
        S = np.diag(np.asarray(sigma, dtype=float))
        Cy, Dyr, Dyu = plant.Cm, plant.Dmr, plant.Dmu
        E = np.linalg.inv(np.eye(nu) - Dk @ Dyu)        # u = E (Ck xk + Dk (Cy x + Dyr r + S v))
        Ux, Uk, Ur, Uv = E @ Dk @ Cy, E @ Ck, E @ Dk @ Dyr, E @ Dk @ S
        Bky = Bk
    nk = Ak.shape[0]
    A = np.zeros((n + nk, n + nk))
    A[:n, :n] = plant.A + plant.Bu @ Ux
    A[:n, n:] = plant.Bu @ Uk
    Br = np.vstack([plant.Br + plant.Bu @ Ur, np.zeros((nk, m))])
    Bv = np.zeros((n + nk, Uv.shape[1]))
    Bv[:n] = plant.Bu @ Uv
    if nk:
        A[n:, :n] = Bky @ (Cy + Dyu @ Ux)
        A[n:, n:] = Ak + Bky @ Dyu @ Uk
        Br[n:] = Bky @ (Dyr + Dyu @ Ur)
        Bv[n:] = Bky @ (S + Dyu @ Uv)
    C = np.vstack([np.hstack([plant.C + plant.Du @ Ux, plant.Du @ Uk]),
                   np.hstack([Ux, Uk]),
                   np.hstack([plant.Cv, np.zeros((plant.Cv.shape[0], nk))])])
    Dr = np.vstack([plant.Dr + plant.Du @ Ur, Ur, np.zeros((plant.Cv.shape[0], m))])
    Dv = np.vstack([plant.Du @ Uv, Uv, np.zeros((plant.Cv.shape[0], Uv.shape[1]))])
    return (A, Br, C, Dr), (Bv, Dv)


def _preview_loop(plant, K, plan):
    """The preview design's closed loop: u = -Kx x - Kf r_src/q - Kz z, the chains
    z' = Ach z + Bch r_src inside the controller; inputs (r_src, r)."""
    n, n_road = plant.A.shape[0], plant.Br.shape[1]
    nu = plant.Bu.shape[1]
    _, Ach, Bch, _ = plan.chains()
    m, nz = Bch.shape[1], Ach.shape[0]
    Kx, Kf, Kz = K[:, :n], K[:, n:n + m], K[:, n + m:]
    Ux = np.hstack([-Kx, -Kz])                     # u over the states (x, z)
    Ue = np.hstack([-Kf / plant.gain, np.zeros((nu, n_road))])   # and over (r_src, r)
    A = np.zeros((n + nz, n + nz))
    A[:n, :n] = plant.A
    A[n:, n:] = Ach
    A[:n] += plant.Bu @ Ux
    B = np.zeros((n + nz, m + n_road))
    B[:n, m:] = plant.Br
    B[n:, :m] = Bch
    B[:n] += plant.Bu @ Ue
    Cx = np.hstack([plant.C, np.zeros((plant.C.shape[0], nz))])
    Dx = np.hstack([np.zeros((plant.C.shape[0], m)), plant.Dr])
    Cv = np.hstack([plant.Cv, np.zeros((plant.Cv.shape[0], nz))])
    C = np.vstack([Cx + plant.Du @ Ux, Ux, Cv])
    Dr = np.vstack([Dx + plant.Du @ Ue, Ue, np.zeros((plant.Cv.shape[0], m + n_road))])
    return (A, B, C, Dr), (np.zeros((n + nz, 0)), np.zeros((C.shape[0], 0)))


def _parts(car, resolved, road, realization, noise, rows, plan=None):
    """The closed loop's realizations per independent process (the road's, the sensor
    noise's), the rows `rows` of its outputs; and their delays (one output matrix per
    distinct delay of the loop's road inputs)."""
    A, Br, C, Dr = realization
    C, Dr = C[rows], Dr[rows]
    processes = car.noise_processes(resolved, road)
    if processes is None:                 # one road input, undelayed
        processes = (np.array([-road.pole]), [(np.array([road.noise_gain]), np.ones(1))],
                     None, 0.0)
    poles, procs, _, _ = processes
    delays = [float(d) for d in car.road_delays(resolved, _one_track(road).v)]
    if plan is not None:                  # the sources' roads, then the vehicle's
        pick = list(plan.source_input)
        procs = [(r, np.concatenate([np.asarray(w)[pick], w])) for r, w in procs]
        delays = list(plan.source_delay) + list(plan.input_delay)
    levels = sorted(set(delays))
    groups = [np.array([float(d == t) for d in delays]) for t in levels]
    parts = process_realizations((A, Br, C, Dr), poles, procs, groups)
    Bv, Dv = noise
    if Bv.shape[1]:
        if np.any(Dv[rows] != 0):
            raise ParameterError("controller", None, "feeds sensor noise straight through "
                                 "to an output: its variance is unbounded")
        parts.append((A, Bv, [C] + [np.zeros_like(C)] * (len(levels) - 1)))
    return parts, tuple(levels)


@dataclass(frozen=True)
class ActiveResult:
    """An H2-optimal active suspension and its closed-loop values.

    Attributes
    ----------
    vehicle : str
        The vehicle's kind.
    feedback : {"state", "output"}
    preview : float or None
        The look-ahead time [s] the design knew the road for (None: no preview).
    rms : dict
        Output -> RMS value of the closed loop on the vehicle's road (units in `units`).
    units : dict
    ratios : dict
        Goal output -> RMS ratio to the passive vehicle.
    J : float
        The goal's value of the ratios (eq. (11): their sum, punished where any > 1).
    goal : str
    weights : dict
        Row output -> the LQ weight w_i on its mean square over the passive one's.
    force_weight : float
        ρ [1/N²].
    actuators : tuple of str
    force_rms : tuple of float
        Each actuator's RMS force [N].
    mean_power : tuple of float
        E[u δ'] [W]: the mean power each actuator puts into the car (negative: it takes
        energy out on average, as a damper does).
    rms_power : tuple of float
        √E[(u δ')²] [W] (u and δ' jointly Gaussian: √(σ_u² σ_δ'² + 2 E[u δ']²)).
    lq_cost : float
        The design model's optimal cost tr(Bwᵀ S Bw) of the Riccati solution S (the
        closed loop's J_LQ on the quarter car without preview, whose design model is its
        road).
    controller : control.StateSpace
        From the measurements (``"output"``) or the design model's state (``"state"``:
        the vehicle's states and the road filters' x_f = r/q; a static gain, or with
        preview the delay chains as its states) to the actuator forces, u = y.
    route : str

    Examples
    --------
    >>> import isd_control as isd
    >>> r = isd.active_suspension("passive", weights={"body_acceleration": 1.0,
    ...     "suspension_working_space": 1.0, "dynamic_tire_load": 1.0}, feedback="output")
    >>> r.controller.ninputs, r.controller.noutputs, r.controller.input_labels
    (3, 1, ['acceleration zs', 'acceleration zu', 'deflection'])
    """

    vehicle: str
    feedback: str
    preview: object
    rms: dict
    units: dict
    ratios: dict
    J: float
    goal: str
    weights: dict
    force_weight: float
    actuators: tuple
    force_rms: tuple
    mean_power: tuple
    rms_power: tuple
    lq_cost: float
    controller: object
    route: str

    def as_dict(self):
        """The values as plain numbers and lists (JSON-ready), the controller left out."""
        return {"vehicle": self.vehicle, "feedback": self.feedback, "preview": self.preview,
                "rms": dict(self.rms),
                "units": dict(self.units), "ratios": dict(self.ratios), "J": self.J,
                "goal": self.goal, "weights": dict(self.weights),
                "force_weight": self.force_weight, "actuators": list(self.actuators),
                "force_rms": list(self.force_rms), "mean_power": list(self.mean_power),
                "rms_power": list(self.rms_power), "lq_cost": self.lq_cost, "route": self.route}


def _check_sensor_noise(plant, sensor_noise):
    spec = dict(SENSOR_NOISE)
    if sensor_noise is not None:
        sensor_noise = check_mapping("sensor_noise", sensor_noise)
        for k, v in sensor_noise.items():
            if k not in SENSOR_NOISE:
                raise ParameterError("sensor_noise", sensor_noise, "takes the keys "
                                     f"{', '.join(SENSOR_NOISE)}")
            spec[k] = check_nonnegative(f"sensor_noise[{k!r}]", v, "of the measurement's unit √s")
            if not spec[k] > 0:
                raise ParameterError(f"sensor_noise[{k!r}]", v, "must be > 0 (noise-free "
                                     "measurements of every state: feedback='state')")
    return np.array([spec[m.split()[0]] for m in plant.measurements], dtype=float)


class _Evaluator:
    """One vehicle, road and feedback: the closed loop of given weights, evaluated."""

    def __init__(self, car, params, road, feedback, sigma_spec, force_weight, preview=None,
                 step=None):
        self.car = as_vehicle(car)
        self.plant, self.resolved, self.road = active_plant(self.car, params, road)
        self.plan = road_plan(self.car, self.resolved, self.road, preview, step)
        self.feedback = feedback
        self.rho = force_weight
        self.sigma = _check_sensor_noise(self.plant, sigma_spec) if feedback == "output" \
            else None
        self.params = check_mapping("params", params)
        ref_car, ref_params = self.car.passive_counterpart(self.params)
        ref = h2_rms(ref_car, ref_params, self.road).as_dict()
        self.ref = ref
        self.row_ref = np.array([ref[k] for k in self.plant.rows])

    def controller(self, weights):
        w = np.array([weights.get(k, 0.0) for k in self.plant.rows])
        bad = [k for k, wi, r in zip(self.plant.rows, w, self.row_ref)
               if wi > 0 and not 0 < r < math.inf]
        if bad:
            raise ParameterError("weights", {k: weights[k] for k in bad}, "weigh outputs "
                                 "whose passive RMS is positive and finite on this road (the "
                                 "weights are on ratios to it): these are "
                                 f"{', '.join(f'{k} = {self.ref[k]:g}' for k in bad)}")
        W = np.where(w > 0, w / np.where(w > 0, self.row_ref, 1.0) ** 2, 0.0)
        K, cost, self.ridge = lqr_gain(self.plant, W, self.rho, self.plan)
        if self.feedback == "state":
            return ("state", K), cost
        L = _kalman(self.plant, self.sigma)
        Aa, _, Bu, _, _, Cm, Dmu = self.plant.design_model()
        # x̂' = Aa x̂ + Bu u + L (y - Cm x̂ - Dmu u), u = -K x̂
        Ak = Aa - Bu @ K - L @ Cm + L @ Dmu @ K
        return ((Ak, L, -K, np.zeros((K.shape[0], Cm.shape[0]))), self.sigma), cost

    def variances(self, controller):
        realization, noise = active_closed_loop(self.plant, controller, self.plan)
        k = len(self.plant.rows)
        na = len(self.plant.actuators)
        rows = list(range(k + 2 * na))
        names = list(self.plant.rows) + [f"force {a}" for a in self.plant.actuators] + \
            [f"rate {a}" for a in self.plant.actuators]
        parts, delays = _parts(self.car, self.resolved, self.road, realization, noise, rows,
                               self.plan)
        return vouched_variances(parts, delays, _lyap, names), realization, noise

    def evaluate(self, weights, *, powers=False):
        controller, cost = self.controller(weights)
        var, realization, noise = self.variances(controller)
        k = len(self.plant.rows)
        na = len(self.plant.actuators)
        ms = self.car.combine(var[:k])
        rms = dict(zip(self.car.outputs, (float(x) for x in np.sqrt(ms))))
        out = {"rms": rms, "controller": controller, "cost": cost,
               "force_var": var[k:k + na], "rate_var": var[k + na:]}
        if powers:
            # E[u δ'] by polarization on the normalized sum (u/σ_u + δ'/σ_δ'): its variance
            # is 2 + 2 corr, exact to rounding whatever the units' scales
            su, sd = np.sqrt(var[k:k + na]), np.sqrt(var[k + na:])
            A, Br, C, Dr = realization
            Bv, Dv = noise
            fu, fd = C[k:k + na], C[k + na:]
            safe = lambda s: np.where(s > 0, s, 1.0)    # noqa: E731
            Csum = fu / safe(su)[:, None] + fd / safe(sd)[:, None]
            Dsum = Dr[k:k + na] / safe(su)[:, None] + Dr[k + na:] / safe(sd)[:, None]
            Dvs = Dv[k:k + na] / safe(su)[:, None] + Dv[k + na:] / safe(sd)[:, None]
            parts, delays = _parts(self.car, self.resolved, self.road, (A, Br, Csum, Dsum),
                                   (Bv, Dvs), list(range(na)), self.plan)
            vs = vouched_variances(parts, delays, _lyap, [f"power {a}" for a in
                                                          self.plant.actuators])
            corr = np.clip((vs - 2.0) / 2.0, -1.0, 1.0)
            mean = corr * su * sd
            out["mean_power"] = mean
            out["rms_power"] = np.sqrt(su ** 2 * sd ** 2 + 2 * mean ** 2)
        return out


def _controller_system(plant, controller, plan=None):
    import control
    forces = [f"force {a.rstrip('_')}".rstrip() for a in plant.actuators]
    if controller[0] == "state":
        K = controller[1]
        n = plant.A.shape[0]
        m = plant.Br.shape[1] if plan is None else len(plan.source_delay)
        inputs = [f"x{i}" for i in range(n)] + [f"road filter {i}" for i in range(m)]
        if plan is None:                 # a static gain over the design model's state
            return control.ss(np.zeros((0, 0)), np.zeros((0, K.shape[1])),
                              np.zeros((K.shape[0], 0)), -K, inputs=inputs, outputs=forces)
        # the preview controller: its delay chains driven by the sources' roads q x_f
        _, Ach, Bch, _ = plan.chains()
        Bk = np.hstack([np.zeros((Ach.shape[0], n)), plant.gain * Bch])
        return control.ss(Ach, Bk, -K[:, n + m:], -K[:, :n + m], inputs=inputs,
                          outputs=forces)
    (Ak, Bk, Ck, Dk), _ = controller
    return control.ss(Ak, Bk, Ck, Dk, inputs=list(plant.measurements), outputs=forces)


def active_suspension(car, params=None, road=None, *, feedback="state", preview=None,
                      weights=None, objective=None, force_weight=0.0, sensor_noise=None,
                      preview_step=PREVIEW_STEP, weight_starts=WEIGHT_STARTS):
    """The H2-optimal active suspension of a vehicle, on its road.

    Parameters
    ----------
    car : str, Network, QuarterCar, HalfCar or FullCar
        The vehicle; an actuator acts across each of its struts, in parallel with it.
    params : mapping, optional
        One design of the vehicle (scalars), as :func:`isd_control.h2_rms` takes it.
    road : RoadModel or TwoTrackRoad, optional
        Default ISO 8608 class C at 20 m/s (the full car: its two tracks); needs
        ``cutoff > 0``.
    feedback : {"state", "output"}
        Full-state feedback with the road under each wheel known, or the H2-optimal
        controller of the measurements (every coordinate's acceleration, every strut's
        deflection) with `sensor_noise`.
    preview : float, optional
        ``feedback="state"``: the controller knows the road ahead. None: only the road
        under each wheel (no preview). A time τ_p >= 0 [s]: a sensor reads each track's
        road τ_p ahead of its first wheel, and every later wheel's road is that one
        delayed (the half and full car's rear wheels a wheelbase behind: with τ_p = 0,
        the wheelbase preview alone). The delays enter the design as all-pass chains of
        sections of at most `preview_step` (``allpass_delay``); the closed loop is
        evaluated on the exact delays.
    weights : mapping, optional
        Row output -> w_i >= 0, the LQ weight on its mean square over the passive
        vehicle's. Given, the controller is that of these weights; None: the weights
        that minimize `objective`.
    objective : str or mapping, optional
        The goal of the ratios the weights are chosen for (as :func:`isd_control.optimize`
        takes it; default ``"eq11"``). Only without `weights`.
    force_weight : float
        ρ >= 0 [1/N²] on each actuator's mean square (0: the force is free, the limit).
    sensor_noise : mapping, optional
        ``feedback="output"``: σ per measurement kind, ``{"acceleration": σ_a [m/s² √s],
        "deflection": σ_d [m √s]}``; default ``SENSOR_NOISE``.
    preview_step : float
        The longest section of a preview delay chain [s] (``PREVIEW_STEP``).
    weight_starts : sequence of float
        The weights' search starts, each the log10 of every free weight
        (``WEIGHT_STARTS``).

    Returns
    -------
    ActiveResult

    Raises
    ------
    ParameterError
        A weight or noise out of range, an unknown output, a singular cost (no weight on
        the accelerations and none on the force).
    UnsupportedError
        A batch of designs, a road without low cut (``cutoff=0``).

    See Also
    --------
    h2_rms : the passive vehicle's RMS values by the same route.
    optimize_positive_real : the best passive strut there is.

    Examples
    --------
    >>> import isd_control as isd
    >>> r = isd.active_suspension("passive", weights={"body_acceleration": 1.0,
    ...                           "suspension_working_space": 1.0, "dynamic_tire_load": 1.0})
    >>> r.ratios["body_acceleration"] < 1.0 and r.feedback
    'state'
    """
    check_choice("feedback", feedback, FEEDBACKS)
    rho = _force_weight(force_weight)
    if preview is not None:
        if feedback != "state":
            raise UnsupportedError("preview", preview, "is a full-state design's "
                                   "(feedback='state')")
        if isinstance(preview, bool) or not np.ndim(preview) == 0:
            raise ParameterTypeError("preview", preview, "must be a time [s] or None")
        preview = float(check_nonnegative("preview", preview, "s"))
        if 0 < preview < MIN_PREVIEW_STEP:
            raise ParameterError("preview", preview, f"must be 0 or at least "
                                 f"MIN_PREVIEW_STEP = {MIN_PREVIEW_STEP:g} s")
        if preview > MAX_PREVIEW:
            raise ParameterError("preview", preview, f"must be at most MAX_PREVIEW = "
                                 f"{MAX_PREVIEW:g} s (the road's correlation is gone long before)")
    if isinstance(preview_step, bool) or not np.ndim(preview_step) == 0:
        raise ParameterTypeError("preview_step", preview_step, "must be a time [s]")
    preview_step = float(check_nonnegative("preview_step", preview_step, "s"))
    if not MIN_PREVIEW_STEP <= preview_step:
        raise ParameterError("preview_step", preview_step, f"must be at least "
                             f"MIN_PREVIEW_STEP = {MIN_PREVIEW_STEP:g} s")
    ev = _Evaluator(car, params, road, feedback, sensor_noise, rho, preview, preview_step)
    car = ev.car
    rows = ev.plant.rows
    if weights is not None and objective is not None:
        raise ParameterError("objective", objective, "is for choosing the weights: give "
                             "weights or objective, not both")
    # a ratio needs a passive value: an output the passive car does not move on this road
    # (the roll of coherent tracks) is left out of the goal, and said so in the route
    ratio_outputs = tuple(k for k in car.goal_outputs if 0 < ev.ref[k] < math.inf)
    left_out = [k for k in car.goal_outputs if k not in ratio_outputs]
    goal = Goal.parse(objective, ratio_outputs)
    passive = np.array([ev.ref[k] for k in goal.outputs])

    def assess(rms):
        ratios = np.array([rms[k] for k in goal.outputs]) / passive
        return ratios, float(goal.value(ratios))

    if weights is not None:
        weights = check_mapping("weights", weights)
        for k, w in weights.items():
            if k not in rows:
                raise ParameterError("weights", weights, f"keys are the {car.kind}'s row "
                                     f"outputs: {', '.join(rows)}")
            check_nonnegative(f"weights[{k!r}]", w, "(a weight on a ratio squared)")
        chosen = {k: float(weights.get(k, 0.0)) for k in rows}
        route = "given weights"
    else:
        # a preview design's weights are searched on chains of PREVIEW_SEARCH_FACTOR times
        # longer sections (its cost grows with the chains' states cubed), the controller
        # then designed with the weights found on the chains asked for
        starts = _check_starts(weight_starts)
        if preview is None:
            chosen, _ = _search_weights(ev, goal, assess, rows, starts)
            route = f"weights minimizing {goal.label} (Nelder-Mead, {len(starts)} starts)"
        else:
            # from the optimum without preview (its search is cheap), one descent on the
            # preview design with chains of PREVIEW_SEARCH_FACTOR times longer sections
            # (the cost grows with the chains' states cubed); the controller is then that
            # of the weights found, on the chains asked for
            plain = _Evaluator(car, params, road, feedback, sensor_noise, rho)
            _, x0 = _search_weights(plain, goal, assess, rows, starts)
            coarse = _Evaluator(car, params, road, feedback, sensor_noise, rho, preview,
                                preview_step * PREVIEW_SEARCH_FACTOR)
            chosen, _ = _search_weights(coarse, goal, assess, rows, starts=[x0],
                                        maxiter=PREVIEW_MAXITER)
            route = (f"weights minimizing {goal.label} (Nelder-Mead from the optimum without "
                     f"preview, on chains of {preview_step * PREVIEW_SEARCH_FACTOR:g} s "
                     "sections)")
    got = ev.evaluate(chosen, powers=True)
    ratios, J = assess(got["rms"])
    if feedback == "output":
        kind = ("LQG (Kalman filter and LQR, Riccati by control.care), measured "
                "accelerations and deflections")
    elif preview is None:
        kind = "full-state LQR (Riccati by control.care), road under each wheel known"
    else:
        kind = (f"full-state LQR with preview (Riccati by control.care), the road "
                f"{preview:g} s ahead of the first wheels known, each delay by all-pass "
                f"sections of at most {preview_step:g} s")
    return ActiveResult(
        vehicle=car.kind, feedback=feedback, preview=preview, rms=got["rms"],
        units={k: car.output_units[k] for k in car.outputs},
        ratios=dict(zip(goal.outputs, (float(r) for r in ratios))), J=J, goal=goal.label,
        weights=chosen, force_weight=rho, actuators=ev.plant.actuators,
        force_rms=tuple(float(x) for x in np.sqrt(got["force_var"])),
        mean_power=tuple(float(x) for x in got["mean_power"]),
        rms_power=tuple(float(x) for x in got["rms_power"]),
        lq_cost=got["cost"], controller=_controller_system(ev.plant, got["controller"], ev.plan),
        route=f"{kind}; closed loop by the vehicle's Lyapunov route; {route}" +
        (f"; forces no weighted output sees priced at {ev.ridge:.3g} per N²" if ev.ridge else "")
        + (f"; left out of the goal (passive RMS 0 on this road): {', '.join(left_out)}"
           if left_out else ""))


#: The kinds of output the weights' search ties together (the same weight on every output
#: of a kind, each over its passive value): the search has as many free weights on every
#: vehicle (two, the first kind held at 1: only the weights' ratios matter).
WEIGHT_KINDS = ("acceleration", "suspension_working_space", "dynamic_tire_load")


def _kind(name):
    return next((k for k in WEIGHT_KINDS if name.endswith(k)), name)


def _force_weight(force_weight):
    """ρ checked: one number >= 0 [1/N²]."""
    if isinstance(force_weight, bool) or not np.ndim(force_weight) == 0:
        raise ParameterTypeError("force_weight", force_weight, "must be a number [1/N²]")
    return float(check_nonnegative("force_weight", force_weight, "1/N^2"))


def _check_starts(weight_starts):
    """The weights' search starts as floats in [-8, 8] (log10 of a weight), at least one."""
    if isinstance(weight_starts, (str, bytes)) or np.ndim(weight_starts) != 1 or \
            not len(weight_starts):
        raise ParameterTypeError("weight_starts", weight_starts, "must be a sequence of "
                                 "log10 weights (at least one)")
    starts = []
    for i, v in enumerate(weight_starts):
        v = check_number(f"weight_starts[{i}]", v)
        if abs(v) > 8:
            raise ParameterError(f"weight_starts[{i}]", v, "must be within [-8, 8] (the "
                                 "search's box of log10 weights)")
        starts.append(v)
    return starts


def _search_weights(ev, goal, assess, rows, starts=WEIGHT_STARTS, maxiter=WEIGHT_MAXITER):
    """The LQ weights of the goal's outputs that minimize its value: one weight per kind
    of output (:data:`WEIGHT_KINDS`), the first kind's held at 1; and their log10s (from
    `starts`: each a level for every free weight, or a vector of them)."""
    import scipy.optimize
    goal_rows = [k for k in goal.outputs if k in rows]
    if not goal_rows:
        raise UnsupportedError("objective", goal.label, "needs at least one row output")
    kinds = list(dict.fromkeys(_kind(k) for k in goal_rows))

    def weights_of(x):
        level = dict(zip(kinds, [0.0] + [float(v) for v in x]))
        return {k: 10.0 ** level[_kind(k)] if k in goal_rows else 0.0 for k in rows}

    def f(x):
        if np.any(np.abs(x) > 8):              # a weight beyond 1e±8: outside the search
            return math.inf
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                return assess(ev.evaluate(weights_of(x))["rms"])[1]
            except (np.linalg.LinAlgError, ValueError, ArithmeticError, Warning):
                return math.inf

    if len(kinds) == 1:
        return weights_of([]), np.zeros(0)
    starts = [np.broadcast_to(np.asarray(x0, dtype=float), (len(kinds) - 1,)) for x0 in starts]
    best = None
    for x0 in starts:
        r = scipy.optimize.minimize(f, np.asarray(x0, dtype=float), method="Nelder-Mead",
                                    options={"maxiter": maxiter, "xatol": 1e-4,
                                             "fatol": 1e-10})
        if best is None or r.fun < best.fun:
            best = r
    return weights_of(best.x), best.x


@dataclass(frozen=True)
class ActiveTradeoff:
    """The active suspension's trade-off: one LQ weight swept, the others held.

    Attributes
    ----------
    against : str
        The row output whose weight is swept.
    weights : ndarray
        Its weights (on its mean square over the passive car's).
    ratios : dict
        Output -> ndarray of RMS ratios to the passive car, one per weight.
    force_rms : ndarray
        The (first) actuator's RMS force [N], one per weight.
    fixed : dict
        The other row outputs' weights.

    Examples
    --------
    >>> t = active_tradeoff(weights=[1.0])
    >>> t.against, sorted(t.fixed)
    ('suspension_working_space', ['body_acceleration', 'dynamic_tire_load'])
    """

    against: str
    weights: np.ndarray
    ratios: dict
    force_rms: np.ndarray
    fixed: dict


def active_tradeoff(car="passive", params=None, road=None, *,
                    against="suspension_working_space", weights=None, fixed=None,
                    feedback="state", force_weight=0.0):
    """The trade-off curve of the H2-optimal active suspension: the weight of one output
    swept, every point the LQ optimum of its weights (a point of the Pareto front of the
    mean squares).

    Parameters
    ----------
    car : str, Network, QuarterCar, HalfCar or FullCar
    params : mapping, optional
    road : RoadModel or TwoTrackRoad, optional
    against : str
        The row output whose weight is swept (default the working space).
    weights : array_like, optional
        Its weights (> 0); default 17 from 1e-2 to 1e2.
    fixed : mapping, optional
        The other row outputs' weights; default 1 on each goal output.
    feedback : {"state", "output"}
    force_weight : float
        ρ [1/N²].

    Returns
    -------
    ActiveTradeoff

    Examples
    --------
    >>> t = active_tradeoff(weights=[0.1, 1.0, 10.0])
    >>> bool(t.ratios["suspension_working_space"][0] > t.ratios["suspension_working_space"][-1])
    True
    """
    check_choice("feedback", feedback, FEEDBACKS)
    rho = _force_weight(force_weight)
    ev = _Evaluator(car, params, road, feedback, None, rho)
    rows = ev.plant.rows
    if against not in rows:
        raise ParameterError("against", against, f"must be a row output: {', '.join(rows)}")
    w = np.logspace(-2, 2, 17) if weights is None else np.asarray(
        check_nonnegative("weights", weights), dtype=float).reshape(-1)
    if not w.size or np.any(w <= 0):
        raise ParameterError("weights", weights, "must be weights > 0, at least one")
    if w.size > MAX_TRADEOFF_POINTS:
        raise ParameterError("weights", weights, f"at most MAX_TRADEOFF_POINTS = "
                             f"{MAX_TRADEOFF_POINTS} points")
    base = {k: 1.0 for k in ev.car.goal_outputs if k in rows} if fixed is None else \
        dict(check_mapping("fixed", fixed))
    for k, v in base.items():
        if k not in rows:
            raise ParameterError("fixed", fixed, f"keys are row outputs: {', '.join(rows)}")
        check_nonnegative(f"fixed[{k!r}]", v)
    goal_rows = [k for k in ev.car.goal_outputs if k in rows]
    out = {k: np.empty(w.size) for k in goal_rows}
    force = np.empty(w.size)
    for i, wi in enumerate(w):
        got = ev.evaluate({**base, against: float(wi)})
        for k in goal_rows:
            out[k][i] = got["rms"][k] / ev.ref[k]
        force[i] = math.sqrt(got["force_var"][0])
    return ActiveTradeoff(against, w, out, force, {k: v for k, v in base.items() if k != against})
