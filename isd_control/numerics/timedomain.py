"""Time domain: exact random-road simulation, time responses and Monte Carlo RMS.

The car (any layout) driven by the shaping-filter road is a linear system
driven by white noise. :func:`simulate` stacks the road filter and the
displacement-input state spaces of several designs into one system driven by
the *same* noise, and samples it exactly: x[k+1] = Φ x[k] + η[k] with
Φ = exp(A dt) and η ~ N(0, Q_d), Q_d = ∫₀^dt e^{Aτ} B Bᵀ e^{Aᵀτ} dτ (Van Loan's
method), started from the stationary distribution. Every design therefore
sees the same road realization, and the samples are exact in distribution at
any step dt; no zero-order hold or Euler step on white noise is involved.

For a road profile given as samples, :func:`road_response` computes the
response to the piecewise-linear road through them (first-order hold, exact
for that input).
"""

from dataclasses import dataclass

import numpy as np

from ..errors import (ParameterError, ParameterTypeError, UnsupportedError, check_choice, check_count, check_finite,
                      check_memory, check_number, check_seed)
from ..models.layouts import as_car, as_vehicle, design_list
from ..models.quarter_car import OUTPUTS, RMSResult
from ..models.road import RoadModel
from .mc_stats import two_sided_p
from .streaming import Simulation, check_samples, stream_outputs

__all__ = ["simulate", "road_response", "monte_carlo_rms", "MonteCarloRMS"]

_DEFAULT_ROAD = RoadModel()


def _joint_system(designs, road, weighting=None):
    """Road filter and all designs in one state space driven by the road noise w."""
    a, q = road.pole, road.noise_gain
    if a <= 0:
        raise ParameterError("road", road, "needs cutoff > 0 (a stationary road) to simulate")
    blocks = []
    for label, layout, params in designs:
        car = as_car(layout)
        A, B, C, D = car.statespace_matrices(car.resolve(params, scalar=True),
                                             input="displacement", weighting=weighting)
        blocks.append((A, B, C, D))
    n = 1 + sum(b[0].shape[0] for b in blocks)
    A_j = np.zeros((n, n))
    A_j[0, 0] = -a
    B_j = np.zeros((n, 1))
    B_j[0, 0] = q
    C_j = np.zeros((3 * len(blocks), n))
    i = 1
    for d, (A, B, C, D) in enumerate(blocks):
        m = A.shape[0]
        A_j[i:i + m, i:i + m] = A
        A_j[i:i + m, 0] = B[:, 0]
        C_j[3 * d:3 * d + 3, i:i + m] = C
        C_j[3 * d:3 * d + 3, 0] = D[:, 0]
        i += m
    return A_j, B_j, C_j


def _check_timing(duration, dt, A, designs):
    duration = check_number("duration", duration, low=0.0, unit="s")
    dt = check_number("dt", dt, low=0.0, unit="s")
    lam = np.linalg.eigvals(A)
    if np.any(lam.real >= -1e-12 * np.maximum(np.abs(lam), 1.0)):
        raise ParameterError("params", [d[2] for d in designs], "the car is not asymptotically stable "
                             "(for example c = 0): its random response has no stationary RMS")
    tau = 1.0 / np.min(-lam.real)
    if duration < 5 * tau:
        raise ParameterError("duration", duration,
                             f"must be at least 5 time constants of the slowest mode "
                             f"(5 x {tau:.3g} s = {5 * tau:.3g} s)")
    if dt > duration / 10:
        raise ParameterError("dt", dt, f"must be at most duration/10 = {duration / 10:.3g} s")
    return duration, dt


def simulate(designs, road=None, duration=10.0, dt=0.005, *, seed=None, n_replicates=None,
             outputs=None, decimate=1, weighting=None):
    """Exact simulation of several designs on the same random road.

    Parameters
    ----------
    designs : sequence
        Layout names, or ``(label, layout[, params])`` tuples. A half or full car (alone,
        or as the one design ``(label, car[, params])``) is simulated on its road with the
        rear wheels a wheelbase behind (``numerics.delayed.delayed_simulation``;
        `road` then its road, dt rounded to divide the delay, `weighting` None).
    road : RoadModel, optional
        Default ISO 8608 class C at 20 m/s.
    duration : float
        Length of each record [s]; at least five time constants of the slowest mode.
    dt : float
        Sample interval [s] (any value is exact at the sample times).
    seed : int or numpy.random.Generator, optional
        Passed to :func:`numpy.random.default_rng`.
    n_replicates : int, optional
        Independent realizations along a leading axis.
    outputs : sequence of str, optional
        Which of :data:`isd_control.OUTPUTS` to keep (default all); the others are
        not stored.
    decimate : int
        Keep every `decimate`-th sample (the simulation still steps at `dt`).
    weighting : {None, "Wk", "Wd", "We"}
        ISO 2631-1 frequency weighting of the body acceleration
        (:func:`isd_control.weighting_filter`), appended to the model exactly.

    Returns
    -------
    Simulation

    See Also
    --------
    monte_carlo_rms : RMS values and standard errors from replicates.
    road_response : the response to a road profile given as samples.
    time_response_plot : the records drawn.

    Examples
    --------
    >>> sim = simulate(["passive", "series"], duration=5.0, seed=1)
    >>> sim.labels, sim.outputs["series"]["body_acceleration"].shape
    (['passive', 'series'], (1001,))
    >>> simulate(["passive"], duration=5.0, seed=1, outputs=["dynamic_tire_load"],
    ...          decimate=10).outputs["passive"]["dynamic_tire_load"].shape
    (101,)
    """
    vehicle = _vehicle_design(designs)
    if vehicle is not None:
        return _simulate_vehicle(vehicle, road, duration, dt, seed, n_replicates, outputs,
                                 decimate, weighting)
    designs = design_list(designs)
    road = road if road is not None else _DEFAULT_ROAD
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    if outputs is not None and (isinstance(outputs, str) or
                                not isinstance(outputs, (list, tuple)) or not outputs):
        raise ParameterTypeError("outputs", outputs, "must be a non-empty list of names from "
                                 f"{', '.join(OUTPUTS)}")
    keep = list(OUTPUTS) if outputs is None else list(outputs)
    for name in keep:
        check_choice("outputs", name, OUTPUTS)
    decimate = check_count("decimate", decimate, 1, 10**9)
    A, B, C = _joint_system(designs, road, as_car(designs[0][1]).check_weighting(weighting))
    duration, dt = _check_timing(duration, dt, A, designs)
    seed = check_seed("seed", seed)
    if n_replicates is not None:
        n_replicates = check_count("n_replicates", n_replicates, 1)
    reps = 1 if n_replicates is None else n_replicates
    check_samples(duration, dt, reps)
    n_t = int(np.floor(duration / dt + 1e-9)) + 1
    # the rows to compute: the road, then the kept outputs of every design
    rows = [np.eye(1, A.shape[0])[0]] + [C[3 * d + OUTPUTS.index(name)]
                                         for d in range(len(designs)) for name in keep]
    n_keep = (n_t - 1) // decimate + 1
    check_memory("duration", duration, 8 * len(rows) * reps * n_keep,
                 f"{n_keep:,} samples x {reps} replicates x {len(rows)} records; shorten it, "
                 "raise dt or decimate, keep fewer outputs, or use monte_carlo_rms (streamed)")
    records = np.empty((len(rows), reps, n_keep))

    def store(start, y):                      # y: (rows, m, reps) at steps start..start+m-1
        first = -start % decimate
        idx = np.arange(first, y.shape[1], decimate)
        at = (start + first) // decimate
        records[:, :, at:at + idx.size] = np.transpose(y[:, idx], (0, 2, 1))

    stream_outputs(A, B, np.array(rows), dt, n_t, reps, seed, store)
    if n_replicates is None:
        records = records[:, 0]
    out = {}
    for d, (label, _, _) in enumerate(designs):
        out[label] = {name: records[1 + d * len(keep) + i] for i, name in enumerate(keep)}
    return Simulation(np.arange(n_keep) * dt * decimate, records[0], out)


def _vehicle_design(designs):
    """(label, vehicle, params) where `designs` is a vehicle with delayed road inputs (alone
    or the one design of a list), else None."""
    if getattr(designs, "road_inputs", None) is not None:
        car = as_vehicle(designs)
        return (car.name, car, None) if not car.closed_form else None
    if isinstance(designs, (str, bytes)) or not isinstance(designs, (list, tuple, dict)):
        return None
    listed = design_list(designs)
    delayed = [d for d in listed if len(getattr(d[1], "road_inputs", ())) > 1]
    if not delayed:
        return None
    if len(listed) > 1:
        raise ParameterError("designs", [d[0] for d in listed], "a half or full car is simulated "
                             "alone (its road is its own): give one design")
    return delayed[0]


def _steps_per_delay(car, params, road, dt):
    """The samples per wheelbase delay nearest to a step `dt` [s]."""
    dt = check_number("dt", dt, low=0.0, unit="s")
    model = car.road_model(road)
    tau = car.road_delays(car.resolve(params), model.v)[-1]
    return max(1, int(round(tau / dt)))


def _simulate_vehicle(design, road, duration, dt, seed, n_replicates, outputs, decimate,
                      weighting):
    from .delayed import delayed_simulation
    label, car, params = design
    if weighting is not None:
        raise UnsupportedError("weighting", weighting, f"the {car.kind}'s simulation is "
                             "unweighted (its RMS values weighted: h2_rms(..., weighting='iso'))")
    decimate = check_count("decimate", decimate, 1, 10**9)
    keep = list(car.row_outputs) if outputs is None else outputs
    if isinstance(keep, str) or not isinstance(keep, (list, tuple)) or not keep:
        raise ParameterTypeError("outputs", outputs, "must be a non-empty list of names from "
                                 f"{', '.join(car.row_outputs)}")
    for name in keep:
        check_choice("outputs", name, car.row_outputs)
    sim = delayed_simulation(car, params, road, duration,
                             steps_per_delay=_steps_per_delay(car, params, road, dt),
                             seed=seed, n_replicates=n_replicates)
    rec = sim.outputs[car.name]
    return Simulation(sim.t[::decimate], sim.zr[..., ::decimate],
                      {label: {k: rec[k][..., ::decimate] for k in keep}})


def road_response(layout, params, t, zr):
    """Response of one design to a road profile given as samples.

    The road between samples is taken as linear (first-order hold), for which
    the discretization is exact; the car starts at rest on the first sample.

    Parameters
    ----------
    layout : str, Network or QuarterCar
    params : mapping or None
    t : array_like
        Equally spaced sample times [s].
    zr : array_like
        Road displacement [m] at `t`.

    Returns
    -------
    dict of str to ndarray
        Body acceleration [m/s²], suspension working space [m], dynamic tire
        load [N] at `t`.

    See Also
    --------
    simulate : responses to the random road, sampled exactly.
    nonlinear_response : the same with a real device.

    Examples
    --------
    >>> t = np.linspace(0, 2, 201)
    >>> y = road_response("passive", None, t, 0.01 * (t > 0.5))   # a 1 cm step
    >>> bool(abs(y["suspension_working_space"][-1]) < 1e-3)
    True
    """
    import control
    t = check_finite("t", t)
    zr = check_finite("zr", zr)
    if np.ndim(t) != 1 or np.shape(zr) != np.shape(t) or len(t) < 2:
        raise ParameterError("zr", np.shape(zr), f"must be 1-D and match t ({np.shape(t)})")
    dts = np.diff(t)
    if np.any(dts <= 0) or np.ptp(dts) > 1e-9 * max(dts[0], 1e-300) * len(t):
        raise ParameterError("t", t, "must be strictly increasing and equally spaced")
    car = as_car(layout)
    sys = car.system(params, input="displacement")
    dsys = control.c2d(sys, float(dts.mean()), method="foh")
    # at rest on the first sample: the outputs do not change when the whole car and road
    # are lifted by zr[0], so the response to zr - zr[0] from rest. (The continuous
    # equilibrium is not the first-order-hold discretization's state: started there, the
    # record began with a spurious transient, 25 % of the largest body acceleration on a
    # random road, found against a fine Runge-Kutta solution.)
    resp = control.forced_response(dsys, U=zr - zr[0], X0=0.0)
    y = np.atleast_2d(resp.outputs)
    return {name: y[i] for i, name in enumerate(OUTPUTS)}


@dataclass(frozen=True)
class MonteCarloRMS:
    """Monte Carlo RMS estimates with their standard errors.

    Attributes
    ----------
    body_acceleration, suspension_working_space, dynamic_tire_load : float
        RMS estimates [m/s², m, N], as in :class:`isd_control.RMSResult`.
    standard_error : RMSResult
        Standard error of each estimate (same units), from the spread of the
        independent replicates.
    duration : float
        Simulated time per replicate [s].
    n_replicates : int
        Independent replicates.
    layout : str
        Name of the layout simulated.
    weighting : str or None
        The ISO 2631-1 weighting carried by `body_acceleration`, or None.

    Examples
    --------
    >>> from isd_control import h2_rms
    >>> mc = monte_carlo_rms("series", duration=50.0, seed=2, n_replicates=5)
    >>> bool(abs(mc.z_scores(h2_rms("series"))).max() < 5), mc.n_replicates
    (True, 5)
    """

    body_acceleration: float
    suspension_working_space: float
    dynamic_tire_load: float
    standard_error: RMSResult
    duration: float
    n_replicates: int
    layout: str = ""
    weighting: object = None

    def as_dict(self):
        """The three RMS estimates keyed by :data:`isd_control.OUTPUTS`."""
        return {name: getattr(self, name) for name in OUTPUTS}

    def as_array(self):
        """The three RMS estimates as an array."""
        return np.array([getattr(self, n) for n in OUTPUTS])

    def z_scores(self, reference):
        """(estimate - reference) / standard error, per response.

        Parameters
        ----------
        reference : RMSResult
            For example :func:`isd_control.h2_rms` of the same design.
        """
        return (self.as_array() - reference.as_array()) / self.standard_error.as_array()

    def p_values(self, reference):
        """The two-sided probability of each z-score (:meth:`z_scores`) if the simulation
        is unbiased: Student's t with ``n_replicates - 1`` degrees of freedom
        (``isd_control.numerics.mc_stats.two_sided_p``). The three outputs share one
        road, so their z-scores, and these probabilities, are correlated.

        Parameters
        ----------
        reference : RMSResult

        Returns
        -------
        numpy.ndarray
            One probability per output, in :data:`isd_control.OUTPUTS` order.
        """
        return np.atleast_1d(two_sided_p(self.z_scores(reference), self.n_replicates))


def monte_carlo_rms(layout, params=None, road=None, duration=200.0, dt=0.01, *, seed=None,
                    n_replicates=20, weighting=None):
    """RMS responses estimated by simulation, with standard errors.

    The estimate of each RMS is the square root of the mean square over all
    samples of `n_replicates` independent records (vectorized), each started
    in the stationary distribution; its standard error comes from the spread
    of the replicates' mean squares (delta method).

    Parameters
    ----------
    layout : str, Network, QuarterCar, HalfCar or FullCar
        A half or full car goes to ``numerics.delayed.delayed_monte_carlo`` (dt rounded to
        divide the wheelbase delay; its result a :class:`~isd_control.VehicleMonteCarlo`).
    params : mapping, optional
        Scalar parameters.
    road : RoadModel, optional
    duration : float
        Simulated time per replicate [s].
    dt : float
        Sample interval [s].
    seed : int or numpy.random.Generator, optional
        The same seed gives the same result.
    n_replicates : int
        Number of independent replicates (>= 2).
    weighting : {None, "Wk", "Wd", "We"}
        ISO 2631-1 frequency weighting of the body acceleration
        (:func:`isd_control.weighting_filter`), appended to the model exactly.

    Returns
    -------
    MonteCarloRMS

    See Also
    --------
    h2_rms : the same RMS values exactly, the reference of the z-scores.
    simulate : the records themselves.
    nonlinear_monte_carlo : the same statistics with a real device.

    Examples
    --------
    >>> from isd_control import h2_rms
    >>> mc = monte_carlo_rms("passive", duration=100.0, seed=0)
    >>> ref = h2_rms("passive")
    >>> bool(abs(mc.body_acceleration / ref.body_acceleration - 1) < 0.05)
    True
    """
    n_replicates = check_count("n_replicates", n_replicates, 2)
    vehicle = as_vehicle(layout)
    if not vehicle.closed_form:                  # the half and full car: the delayed route
        from .delayed import delayed_monte_carlo
        if weighting is not None:
            raise UnsupportedError("weighting", weighting, f"the {vehicle.kind}'s Monte Carlo "
                                 "is unweighted (its RMS values weighted: h2_rms(..., "
                                 "weighting='iso'))")
        return delayed_monte_carlo(vehicle, params, road, duration,
                                    steps_per_delay=_steps_per_delay(vehicle, params, road, dt),
                                    seed=seed, n_replicates=n_replicates)
    car = as_car(layout)
    road = road if road is not None else _DEFAULT_ROAD
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    designs = [(car.name, car, params)]
    A, B, C = _joint_system(designs, road, as_car(designs[0][1]).check_weighting(weighting))
    duration, dt = _check_timing(duration, dt, A, designs)
    seed = check_seed("seed", seed)
    check_samples(duration, dt, n_replicates)
    n_t = int(np.floor(duration / dt + 1e-9)) + 1
    sums = np.zeros((n_replicates, len(OUTPUTS)))

    def accumulate(start, y):                 # only the mean squares are kept
        sums[...] += np.einsum("omr,omr->ro", y, y)

    stream_outputs(A, B, C, dt, n_t, n_replicates, seed, accumulate)
    ms_rep = sums / n_t                       # mean square per replicate and output
    est, se = [], []
    for i in range(len(OUTPUTS)):
        ms = ms_rep[:, i]
        rms = float(np.sqrt(ms.mean()))
        est.append(rms)
        se.append(float(ms.std(ddof=1) / np.sqrt(n_replicates) / (2 * rms)))
    return MonteCarloRMS(*est, standard_error=RMSResult(*se, layout=car.name, method="monte carlo",
                                                        weighting=weighting),
                         duration=float(duration), n_replicates=n_replicates, layout=car.name,
                         weighting=weighting)
