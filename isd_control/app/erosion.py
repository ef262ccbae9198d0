"""How much of an inerter strut's benefit survives a real device: the erosion study.

For the paper's series optimum (or any strut with inerters: an atlas structure, a
synthesized network), the RMS ratios to the passive car as the device departs from the
ideal: friction (statistical linearization per inerter on the exact H2 route, and Monte
Carlo), a finite coupling stiffness between screw and flywheel (a linear spring in series
with each inerter: exact, for the series strut the network k ∥ (b — k_c — c)), backlash
across that coupling and end stops (Monte Carlo). Compute with :func:`erosion_study`, draw
with :func:`erosion_plot`.
"""

from dataclasses import dataclass
import math

import numpy as np

from .._progress import Progress
from ..errors import (ParameterError, ParameterTypeError, check_count, check_flag, check_mapping,
                      check_seed)
from ..models.layouts import as_car
from ..models.quarter_car import OUTPUTS
from ..numerics.h2 import h2_rms
from ..numerics.devices import Device
from ..numerics.workers import resolve_workers
from ..numerics.nonlinear import linearized_backlash, linearized_friction, nonlinear_monte_carlo

__all__ = ["ErosionStudy", "erosion_study", "erosion_plot", "EROSION_DEFAULTS", "DeviceDesign",
           "design_for_friction"]

#: The default ranges of the study: friction [N], coupling stiffness [N/m], backlash [m]
#: (across a coupling of 2e6 N/m), end-stop travel [m].
EROSION_DEFAULTS = {"friction": (0.0, 25.0, 50.0, 100.0, 150.0, 200.0),
                    "coupling": (1e4, 3e4, 1e5, 3e5, 1e6),
                    "backlash": (0.0, 5e-4, 1e-3, 2e-3),
                    "stop_travel": (0.03, 0.02, 0.015, 0.01)}

_BACKLASH_COUPLING = 2e6
_UNITS = {"friction": "N", "coupling": "N/m", "backlash": "m", "stop_travel": "m"}


@dataclass(frozen=True)
class ErosionStudy:
    """The erosion of the series design's benefit by the device's imperfections.

    Attributes
    ----------
    rows : list of dict
        ``parameter`` (``"friction"``, ``"coupling"``, ``"backlash"``, ``"stop_travel"``),
        ``value`` (SI) and its ``unit``, ``route`` (``"linearized"``, ``"exact"``, ``"monte carlo"``), the
        RMS ratio of each output to the passive car (``ratio_<output>``) and for Monte
        Carlo its standard error (``se_<output>``).
    passive : dict
        The passive car's exact RMS values.
    ideal : dict
        The ideal series design's exact RMS values.
    vanishing_friction : float
        The friction [N] at which the linearized body-acceleration ratio reaches 1 (the
        benefit gone); inf where it stays below 1 up to 1 kN.
    params : dict
        The design.
    layout : str
        The strut's name.

    Examples
    --------
    >>> st = erosion_study(monte_carlo=False, friction=(0.0,), coupling=(1e6,))
    >>> [r["route"] for r in st.rows]
    ['linearized', 'exact']
    """

    rows: list
    passive: dict
    ideal: dict
    vanishing_friction: float
    params: dict
    layout: str = "series"

    def table(self, parameter):
        """The rows of one parameter, in order."""
        return [r for r in self.rows if r["parameter"] == parameter]


def _ratios(rms, passive):
    return {f"ratio_{k}": float(np.ravel(getattr(rms, k))[0]) / passive[k] for k in OUTPUTS}


def erosion_study(params=None, road=None, *, layout="series", friction=None, coupling=None,
                  backlash=None, stop_travel=None, monte_carlo=True, duration=20.0, dt=1e-3,
                  seed=0, n_replicates=4, progress=False, workers=1):
    """A strut's RMS ratios to passive as the device departs from the ideal.

    Parameters
    ----------
    params : mapping, optional
        The layout's values (default: its defaults, for the series layout the paper's
        optimum).
    road : RoadModel, optional
    layout : str, Network or QuarterCar
        Any strut with an inerter (default the paper's series strut); the device acts on
        each of its inerters (the friction linearized per inerter, the coupling exact in
        series with each, the simulation by the strut's node equations).
    friction, coupling, backlash, stop_travel : sequence of float, optional
        The values studied (:data:`EROSION_DEFAULTS`), SI units.
    monte_carlo : bool
        Also simulate (friction, backlash, stops; the coupling is exact alone).
    duration, dt : float
        Of each simulation [s].
    seed : int
    n_replicates : int
    progress : bool
        Progress lines on stderr (a count of the simulations, the time so far).
    workers : int or None
        Processes the simulations run in (default 1: this one; None: the CPUs this
        process may use, :func:`isd_control.get_workers`). Each simulation is seeded on
        its own, so the rows are the same bit for bit for any number of workers.

    Returns
    -------
    ErosionStudy

    Examples
    --------
    >>> st = erosion_study(monte_carlo=False, friction=(0.0, 100.0), coupling=(1e5,))
    >>> [round(r["ratio_body_acceleration"], 3) for r in st.table("friction")]
    [0.989, 1.013]
    >>> round(st.vanishing_friction)
    39
    """
    params = dict(check_mapping("params", params))
    bar = Progress(progress, "erosion")
    monte_carlo = check_flag("monte_carlo", monte_carlo)     # ("no" is not a yes)
    workers = resolve_workers(workers)                       # (None: the CPUs we may use)
    seed = check_seed("seed", seed)
    n_replicates = check_count("n_replicates", n_replicates, 2)
    ranges = {}
    for name, given in (("friction", friction), ("coupling", coupling), ("backlash", backlash),
                        ("stop_travel", stop_travel)):
        values = EROSION_DEFAULTS[name] if given is None else given
        if isinstance(values, (str, bytes)):        # ("12" is not the frictions 1 and 2)
            raise ParameterError(name, values, "must be a sequence of numbers, not a string")
        try:
            values = tuple(float(v) for v in values)
        except (TypeError, ValueError):
            raise ParameterError(name, given, "must be a sequence of numbers") from None
        ranges[name] = values
    car = as_car(layout)
    values = car.resolve(params)
    passive = h2_rms("passive", {k: values[k] for k in ("ms", "mu", "kt", "k") if k in values},
                     road).as_dict()
    ideal = h2_rms(car, params, road)
    rows = []
    for F in ranges["friction"]:
        lin = linearized_friction(params, Device(friction=F), road, layout=car)
        rows.append({"parameter": "friction", "value": F, "unit": "N", "route": "linearized",
                     **_ratios(lin.rms, passive)})
    for kc in ranges["coupling"]:
        # a linear coupling in series with each inerter: exact (its linearization is itself)
        rms = linearized_backlash(params, Device(coupling=kc), road, layout=car).rms
        rows.append({"parameter": "coupling", "value": kc, "unit": "N/m", "route": "exact",
                     **_ratios(rms, passive)})
    if monte_carlo:
        runs = [("friction", F, Device(friction=F)) for F in ranges["friction"]]
        runs += [("backlash", d, Device(backlash=d, coupling=_BACKLASH_COUPLING, smoothing=1e-4))
                 for d in ranges["backlash"]]
        runs += [("stop_travel", x, Device(stop_travel=x, stop_stiffness=2e5, smoothing=1e-4))
                 for x in ranges["stop_travel"]]
        tasks = [(layout, params, device, road, duration, dt, seed, n_replicates)
                 for _, _, device in runs]
        def done(i):
            bar.update(f"simulation {i + 1}/{len(runs)} done ({runs[i][0]} {runs[i][1]:g}), "
                       f"{bar.elapsed:.0f} s", final=i + 1 == len(runs))
        for (name, value, _), mc in zip(runs, _simulations(tasks, workers, done)):
            row = {"parameter": name, "value": value, "unit": _UNITS[name], "route": "monte carlo",
                   **_ratios(mc, passive)}
            row.update({f"se_{k}": float(mc.standard_error[k][0]) / passive[k] for k in OUTPUTS})
            rows.append(row)
    vanish = _vanishing_friction(params, road, passive["body_acceleration"], car)
    return ErosionStudy(rows, passive, ideal.as_dict(), vanish,
                        {k: float(v) for k, v in values.items()}, car.name)


def _simulate(task):
    """One simulation of the study (a module-level function: it runs in a worker process)."""
    layout, params, device, road, duration, dt, seed, n_replicates = task
    return nonlinear_monte_carlo(layout, params, device, road, duration=duration, dt=dt,
                                 seed=seed, n_replicates=n_replicates)


def _simulations(tasks, workers, done=None):
    """The results of `tasks`, in order: here, or in `workers` processes (spawned: no state
    of this process is shared, a thread of it included; the pool is shut down, its
    processes ended, before this returns, whatever happens). ``done(i)`` is told of each
    result as it is collected."""
    n = min(workers, len(tasks))                   # (workers: a count, checked by the caller)
    results = []
    if n <= 1:
        for i, task in enumerate(tasks):
            results.append(_simulate(task))
            if done is not None:
                done(i)
        return results
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = [pool.submit(_simulate, task) for task in tasks]
        try:
            for i, f in enumerate(futures):
                results.append(f.result())
                if done is not None:
                    done(i)
        except BaseException:
            for f in futures:
                f.cancel()
            raise
    return results


def _vanishing_friction(params, road, passive_ba, car):
    """The friction at which the linearized body acceleration equals the passive car's."""
    from scipy.optimize import brentq

    def excess(F):
        return linearized_friction(params, Device(friction=F), road,
                                   layout=car).rms.body_acceleration - passive_ba

    if excess(0.0) >= 0:
        return 0.0
    if excess(1000.0) < 0:
        return math.inf
    return float(brentq(excess, 0.0, 1000.0, xtol=1e-3))


def erosion_plot(study, axes=None):
    """The ratios of each output to passive over each imperfection (a panel per parameter).

    Parameters
    ----------
    study : ErosionStudy
    axes : sequence of 4 matplotlib Axes, optional

    Returns
    -------
    fig, axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> fig, axes = erosion_plot(erosion_study(monte_carlo=False, friction=(0.0, 50.0),
    ...                                        coupling=(1e5, 1e6)))
    >>> len(axes)
    4
    """
    import matplotlib.pyplot as plt
    if not isinstance(study, ErosionStudy):
        raise ParameterError("study", type(study).__name__, "must be an ErosionStudy")
    if axes is None:
        # each panel its own y range: the friction panel's few per cent (the finding) would
        # be flattened by the end stops' tens of per cent on a shared axis
        fig, axes = plt.subplots(1, 4, figsize=(15, 3.6))
    else:
        try:
            axes = list(np.ravel(np.asarray(axes, dtype=object)))
        except TypeError:
            axes = []
        if len(axes) != 4 or not all(hasattr(a, "plot") and hasattr(a, "figure") for a in axes):
            raise ParameterTypeError("axes", axes, "needs 4 matplotlib Axes")
        fig = axes[0].figure
    units = {"friction": ("friction [N]", 1.0), "coupling": ("coupling stiffness [N/m]", 1.0),
             "backlash": ("backlash [mm]", 1e3), "stop_travel": ("end-stop travel [mm]", 1e3)}
    colors = dict(zip(OUTPUTS, ("tab:green", "tab:purple", "tab:red")))
    for ax, name in zip(axes, units):
        label, scale = units[name]
        if not study.table(name):
            ax.text(0.5, 0.5, f"{name.replace('_', ' ')}: not studied\n(simulated only; "
                    "monte_carlo=False)" if name in ("backlash", "stop_travel") else
                    f"{name.replace('_', ' ')}: not studied", ha="center", va="center",
                    transform=ax.transAxes, fontsize=8, color="0.35")
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_xlabel(label)
            continue
        for route, style in (("linearized", "-"), ("exact", "-"), ("monte carlo", "o")):
            rows = [r for r in study.table(name) if r["route"] == route]
            if not rows:
                continue
            x = np.array([r["value"] for r in rows]) * scale
            for k in OUTPUTS:
                y = np.array([r[f"ratio_{k}"] for r in rows])
                if route == "monte carlo":
                    ax.errorbar(x, y, yerr=[2 * r[f"se_{k}"] for r in rows], fmt=style,
                                color=colors[k], ms=4, capsize=2)
                else:
                    ax.plot(x, y, style, color=colors[k], label=f"{k.replace('_', ' ')}")
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.set_xlabel(label)
        if name == "coupling":
            ax.set_xscale("log")
    for ax in axes:
        if ax.has_data():
            ax.set_ylabel("RMS ratio to passive")
    axes[0].legend(fontsize=7)
    axes[0].set_title("friction (no body-acceleration benefit to lose)"
                      if study.vanishing_friction == 0 else
                      f"friction (benefit gone at {study.vanishing_friction:.0f} N)", fontsize=9)
    fig.suptitle(study.layout, fontsize=9)
    fig.tight_layout()
    return fig, axes


@dataclass(frozen=True)
class DeviceDesign:
    """The series strut designed for a rubbing inerter (:func:`design_for_friction`).

    Attributes
    ----------
    params : dict
        The design: ``b`` [kg], ``c`` [N s/m].
    objective : float
        Eq. (11)'s J of its linearized RMS ratios to passive (punished where one exceeds 1).
    ratios : dict
        Output -> linearized RMS ratio to the passive car.
    feasible : bool
        No ratio above 1.
    paper_objective : float
        The same J of the given (ideal-device) design with this friction.
    evaluations : int

    Examples
    --------
    >>> d = design_for_friction(0.0, bounds={"b": (450.0, 550.0), "c": (1250.0, 1400.0)},
    ...                         n_grid=2)
    >>> sorted(d.params), d.feasible
    (['b', 'c'], True)
    """

    params: dict
    objective: float
    ratios: dict
    feasible: bool
    paper_objective: float
    evaluations: int


def design_for_friction(friction, params=None, road=None, *, bounds=None, n_grid=16):
    """Re-optimize the series strut (b, c) for an inerter with Coulomb friction: eq. (11) on
    the statistically linearized RMS values (:func:`isd_control.linearized_friction`, the
    exact H2 route per design), a log grid over the bounds and the given design as starts
    (the result is never worse than the given design within the bounds), then a Nelder-Mead
    polish.

    Parameters
    ----------
    friction : float
        F_f [N].
    params : mapping, optional
        Fixed values of the series layout (and the ideal design to compare, default the
        paper's series optimum).
    road : RoadModel, optional
    bounds : mapping, optional
        ``{"b": (lo, hi), "c": (lo, hi)}`` [kg, N s/m]; default b 50-3000 kg, c 300-4000.
    n_grid : int
        Grid points per variable (log-spaced).

    Returns
    -------
    DeviceDesign

    Examples
    --------
    >>> d = design_for_friction(20.0, bounds={"b": (450.0, 550.0), "c": (1250.0, 1400.0)},
    ...                         n_grid=2)
    >>> sorted(d.params), d.objective <= d.paper_objective
    (['b', 'c'], True)
    """
    from scipy.optimize import minimize
    F = Device(friction=friction).friction
    n_grid = check_count("n_grid", n_grid, 2, 200)
    params = dict(check_mapping("params", params))
    rng = {"b": (50.0, 3000.0), "c": (300.0, 4000.0)}
    if bounds is not None:
        if not hasattr(bounds, "items") or set(bounds) - set(rng):
            raise ParameterError("bounds", bounds, "must map b and/or c to (lower, upper)")
        for k, v in bounds.items():
            try:
                lo, hi = (float(x) for x in v)
            except (TypeError, ValueError):
                raise ParameterError(f"bounds[{k!r}]", v, "must be (lower, upper)") from None
            if not 0 < lo < hi < math.inf:
                raise ParameterError(f"bounds[{k!r}]", v, "needs 0 < lower < upper")
            rng[k] = (lo, hi)
    car = as_car("series")
    base = car.resolve(params)
    fixed = {k: float(base[k]) for k in ("ms", "mu", "kt", "k")}
    passive = h2_rms("passive", fixed, road).as_array()
    from ..optimization.objective import Goal
    goal = Goal.parse(None)
    count = [0]

    def ratios(b, c):
        count[0] += 1
        lin = linearized_friction({**fixed, "b": b, "c": c}, Device(friction=F), road)
        return lin.rms.as_array() / passive

    def J(z):
        b, c = np.exp(z)
        if not (rng["b"][0] <= b <= rng["b"][1] and rng["c"][0] <= c <= rng["c"][1]):
            return math.inf
        return float(goal.value(ratios(b, c)))

    grid = [np.linspace(math.log(lo), math.log(hi), n_grid) for lo, hi in (rng["b"], rng["c"])]
    starts = [(zb, zc) for zb in grid[0] for zc in grid[1]]
    starts.append((math.log(float(base["b"])), math.log(float(base["c"]))))   # never worse
    best = min(((J(np.array(z)), *z) for z in starts), key=lambda t: t[0])
    res = minimize(J, np.array(best[1:]), method="Nelder-Mead",
                   options={"xatol": 1e-4, "fatol": 1e-10, "maxfev": 120})
    z = res.x if res.fun <= best[0] else np.array(best[1:])
    b, c = (float(v) for v in np.exp(z))
    R = ratios(b, c)
    paper = float(goal.value(ratios(float(base["b"]), float(base["c"]))))
    return DeviceDesign({"b": b, "c": c}, float(goal.value(R)), dict(zip(OUTPUTS, map(float, R))),
                        bool(goal.feasible(R)), paper, count[0])
