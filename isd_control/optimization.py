"""The paper's optimization: the unified objective (eq. 11), a pymoo GA, a certified optimum,
and the three-way trade-off (NSGA-II Pareto fronts).

J(X) = BA/BA_p + SWS/SWS_p + DTL/DTL_p + punishment, X = [e, c, p], with the
punishment 100 when any RMS value is worse than the passive car's. Every RMS
value is proportional to the road's noise gain q, so J does not depend on
the road roughness Gq or on the gain convention (only on the speed, through
the filter pole 0.111 v).

Only the inertance b(e, p) enters the dynamics: designs with the same b and c
are the same car, so an optimum is a curve in the (e, p) plane
(:func:`equivalent_geometries`). The certification therefore searches the
(b, c) plane: a dense grid, then a local polish.
"""

from dataclasses import dataclass, field
import sys
import time

import numpy as np
import scipy.optimize

from .errors import ParameterError, ParameterTypeError
from .h2 import RMSResult, h2_rms
from .inerter import FLYWHEEL_MASS, FLYWHEEL_RADIUS, inertance
from .layouts import as_car
from .quarter_car import OUTPUTS, PASSIVE_DAMPING

__all__ = ["PAPER_BOUNDS", "PUNISHMENT", "UnifiedObjective", "OptimizationResult", "Certificate",
           "optimize", "certify", "equivalent_geometries", "ParetoFront", "pareto_front"]

#: Bounds of X = [e (m), c (N s/m), p (m)], paper section 3.1.
PAPER_BOUNDS = (np.array([0.0, 0.0, 0.005]), np.array([0.1, 4000.0, 0.03]))

#: The paper's punishment for a design worse than passive in any RMS value.
PUNISHMENT = 100.0

VARIABLES = ("e", "c", "p")


def _check_bounds(bounds):
    if bounds is None:
        return PAPER_BOUNDS[0].copy(), PAPER_BOUNDS[1].copy()
    try:
        lb, ub = (np.asarray(b, dtype=float) for b in bounds)
    except (TypeError, ValueError):
        raise ParameterTypeError("bounds", bounds, "must be (lb, ub), each of length 3 "
                                 "for [e, c, p]") from None
    if lb.shape != (3,) or ub.shape != (3,):
        raise ParameterError("bounds", bounds, "lb and ub must each have length 3 ([e, c, p])")
    if not (np.all(np.isfinite(lb)) and np.all(np.isfinite(ub))):
        raise ParameterError("bounds", bounds, "must be finite")
    if np.any(lb > ub):
        i = int(np.argmax(lb > ub))
        raise ParameterError("bounds", bounds,
                             f"lb > ub for {VARIABLES[i]} ({lb[i]} > {ub[i]})")
    if lb[0] < 0 or lb[1] < 0 or lb[2] <= 0:
        raise ParameterError("bounds", bounds, "need e >= 0, c >= 0 and p > 0")
    return lb, ub


@dataclass(frozen=True, eq=False)
class UnifiedObjective:
    """The unified objective J of the paper's eq. (11), vectorized over designs.

    Parameters
    ----------
    layout : str, Network or QuarterCar
        The ISD layout (its strut must use ``c`` and ``b``).
    params : mapping, optional
        Fixed parameters (vehicle: ``ms, mu, k, kt``; flywheel ``m, r``).
    passive : RMSResult, optional
        Reference RMS values; default the passive car with c = 1000 N s/m on
        the same vehicle and road.
    road : RoadModel, optional
    bounds : (lb, ub), optional
        Bounds of [e, c, p]; default :data:`PAPER_BOUNDS`.

    Examples
    --------
    >>> J = UnifiedObjective("series")
    >>> round(float(J([0.046, 1317.0, 0.015])), 4)      # the paper's Table 2 design
    2.8217
    """

    layout: object
    params: dict = field(default_factory=dict)
    passive: object = None
    road: object = None
    bounds: object = None

    def __post_init__(self):
        object.__setattr__(self, "layout", as_car(self.layout))
        params = dict(self.params or {})
        for key in VARIABLES + ("b",):
            if key in params:
                raise ParameterError(key, params[key], "is a design variable; give only fixed "
                                     "vehicle and flywheel parameters")
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "bounds", _check_bounds(self.bounds))
        if self.passive is None:
            vehicle = {k: v for k, v in params.items() if k in ("ms", "mu", "k", "kt")}
            ref = h2_rms("passive", {"c": PASSIVE_DAMPING, **vehicle}, self.road)
        elif isinstance(self.passive, RMSResult):
            ref = self.passive
        else:
            raise ParameterTypeError("passive", self.passive, "must be an RMSResult")
        arr = ref.as_array()
        if not np.all(np.isfinite(arr) & (arr > 0)):
            raise ParameterError("passive", arr, "reference RMS values must be finite and > 0")
        object.__setattr__(self, "passive", ref)

    def ratios(self, X=None, *, b=None, c=None):
        """RMS values divided by the passive ones, shape ``(..., 3)``.

        Give either `X` (``[..., 3]`` array of e [m], c [N s/m], p [m]) or
        `b` [kg] and `c` [N s/m] directly.
        """
        if X is not None:
            X = np.asarray(X, dtype=float)
            if X.shape[-1:] != (3,):
                raise ParameterError("X", X.shape, "last axis must be [e, c, p]")
            design = {"e": X[..., 0], "c": X[..., 1], "p": X[..., 2]}
        else:
            design = {"b": np.asarray(b, dtype=float), "c": np.asarray(c, dtype=float)}
        rms = h2_rms(self.layout, {**self.params, **design}, self.road).as_array()
        return rms / self.passive.as_array()

    @staticmethod
    def combine(ratios):
        """J from ratios: their sum plus the punishment where any exceeds 1 (inf stays inf)."""
        ratios = np.asarray(ratios, dtype=float)
        return ratios.sum(axis=-1) + PUNISHMENT * np.any(ratios > 1.0, axis=-1)

    def __call__(self, X=None, *, b=None, c=None):
        """J at designs `X` (``[..., 3]``: e, c, p) or at `b`, `c`; inf where unbounded."""
        return self.combine(self.ratios(X, b=b, c=c))

    @property
    def b_range(self):
        """(b_min, b_max) [kg]: the inertances reachable within the bounds (eq. 2)."""
        lb, ub = self.bounds
        m = self.params.get("m", FLYWHEEL_MASS)
        r = self.params.get("r", FLYWHEEL_RADIUS)
        return float(inertance(lb[0], ub[2], m, r)), float(inertance(ub[0], lb[2], m, r))


def equivalent_geometries(b, bounds=None, n=60, m=FLYWHEEL_MASS, r=FLYWHEEL_RADIUS):
    """The (e, p) pairs within the bounds that give the inertance b (eq. 2).

    p = 2π √((m r²/2 + m e²) / b), for e across its bounds, kept where p is
    within its bounds.

    Parameters
    ----------
    b : float
        Inertance [kg].
    bounds : (lb, ub), optional
        Bounds of [e, c, p]; default :data:`PAPER_BOUNDS`.
    n : int
        Points along e.

    Returns
    -------
    ndarray, shape (k, 2)
        Columns e [m], p [m] (empty if b is out of reach).

    Examples
    --------
    >>> ep = equivalent_geometries(499.43)
    >>> bool(np.allclose(inertance(ep[:, 0], ep[:, 1]), 499.43))
    True
    """
    lb, ub = _check_bounds(bounds)
    e = np.linspace(lb[0], ub[0], int(n))
    p = 2 * np.pi * np.sqrt((0.5 * m * r**2 + m * e**2) / float(b))
    keep = (p >= lb[2]) & (p <= ub[2])
    return np.column_stack([e[keep], p[keep]])


@dataclass(frozen=True)
class Certificate:
    """An independent optimum: dense (b, c) grid and local polish.

    Attributes
    ----------
    b, c : float
        Inertance [kg] and damping [N s/m] of the certified optimum.
    objective : float
        Its J.
    feasible : bool
        Whether any design in the bounds avoids the punishment.
    max_ratio_min : float
        The smallest, over the grid, of the worst RMS ratio to passive (> 1
        means no design improves all three).
    n_grid : int
        Grid points evaluated.

    Examples
    --------
    >>> certify(UnifiedObjective("parallel"), n_b=40, n_c=40).feasible
    False
    """

    b: float
    c: float
    objective: float
    feasible: bool
    max_ratio_min: float
    n_grid: int


def certify(objective, n_b=300, n_c=300):
    """Certify the optimum of a :class:`UnifiedObjective` by grid search and polish.

    The grid spans b over its reachable range (log-spaced) and c over its
    bounds; the best grid point is polished by Nelder-Mead in (log b, c),
    clipped to the bounds.

    Returns
    -------
    Certificate

    Examples
    --------
    >>> cert = certify(UnifiedObjective("series"), n_b=60, n_c=60)
    >>> cert.feasible, bool(2.78 < cert.objective < 2.80)
    (True, True)
    """
    lb, ub = objective.bounds
    b_lo, b_hi = objective.b_range
    B = np.geomspace(b_lo, b_hi, int(n_b))[:, None]
    c_lo = max(lb[1], ub[1] * 1e-4)
    C = np.linspace(c_lo, ub[1], int(n_c))[None, :]
    R = objective.ratios(b=B, c=C)
    J = objective.combine(R)
    i, j = np.unravel_index(np.argmin(J), J.shape)
    worst = np.max(R, axis=-1)
    feasible = bool(np.any(worst <= 1.0))

    def f(z):
        b = np.exp(np.clip(z[0], np.log(b_lo), np.log(b_hi)))
        c = np.clip(z[1], c_lo, ub[1])
        return float(objective(b=b, c=c))

    z0 = np.array([np.log(B[i, 0]), C[0, j]])
    res = scipy.optimize.minimize(f, z0, method="Nelder-Mead",
                                  options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 4000,
                                           "initial_simplex": [z0, z0 + [0.02, 0], z0 + [0, 20.0]]})
    zb = res.x if res.fun <= J[i, j] else z0
    b = float(np.exp(np.clip(zb[0], np.log(b_lo), np.log(b_hi))))
    c = float(np.clip(zb[1], c_lo, ub[1]))
    return Certificate(b, c, float(min(res.fun, J[i, j])), feasible, float(worst.min()),
                       int(B.size * C.size))


@dataclass(frozen=True)
class OptimizationResult:
    """Result of :func:`optimize`.

    Attributes
    ----------
    layout : str
    x : dict
        Best design: ``e`` [m], ``c`` [N s/m], ``p`` [m] and the inertance ``b`` [kg].
    objective : float
        J at `x`.
    feasible : bool
        True when no punishment applies (every RMS value better than passive).
    rms : RMSResult
        RMS values at `x`.
    ratios : dict
        RMS values over the passive ones.
    history : ndarray
        Best J after each generation.
    n_generations, n_evaluations : int
    equivalent_geometries : ndarray
        (e, p) pairs in the bounds with the same b: the optimum is this curve.
    certificate : Certificate or None
        The independent grid-and-polish optimum, if computed.
    seed : int or None
    wall_time : float
        Seconds spent in the GA.

    Examples
    --------
    >>> res = optimize("series", seed=0, stall_generations=10, certify_result=False)
    >>> sorted(res.x), res.feasible
    (['b', 'c', 'e', 'p'], True)
    """

    layout: str
    x: dict
    objective: float
    feasible: bool
    rms: RMSResult
    ratios: dict
    history: np.ndarray
    n_generations: int
    n_evaluations: int
    equivalent_geometries: np.ndarray
    certificate: object
    seed: object
    wall_time: float

    @property
    def gap(self):
        """float: J of the GA minus the certified J (None without a certificate)."""
        return None if self.certificate is None else self.objective - self.certificate.objective

    def summary(self):
        """A few lines of text: the optimum, its feasibility and the certification."""
        x = self.x
        lines = [f"{self.layout}: GA optimum e = {x['e']:.4g} m, c = {x['c']:.5g} N s/m, "
                 f"p = {x['p']:.4g} m (b = {x['b']:.4g} kg), J = {self.objective:.5g} "
                 f"after {self.n_generations} generations"]
        lines.append("  ratios to passive: " + ", ".join(f"{k} {v:.4f}" for k, v in self.ratios.items()))
        if not self.feasible:
            lines.append("  NOT FEASIBLE: no design found that is better than passive in all three "
                         "RMS values; J includes the punishment of 100")
        if self.certificate is not None:
            cert = self.certificate
            if cert.feasible:
                lines.append(f"  certified (grid {cert.n_grid} + polish): b = {cert.b:.4g} kg, "
                             f"c = {cert.c:.5g} N s/m, J = {cert.objective:.5g}; "
                             f"gap GA - certified = {self.gap:.2e}")
            else:
                lines.append(f"  certified: no feasible design within the bounds (the best "
                             f"worst-case RMS ratio over {cert.n_grid} grid designs is "
                             f"{cert.max_ratio_min:.3f} > 1)")
        return "\n".join(lines)


class _Progress:
    """Progress line on stderr for long runs (off unless asked for)."""

    def __init__(self, enabled, label, every=20):
        self.enabled, self.label, self.every = bool(enabled), label, every
        self.t0 = time.perf_counter()

    def update(self, gen, best, stall, limit, final=False):
        if not self.enabled or (gen % self.every and not final):
            return
        sys.stderr.write(f"\r{self.label}: generation {gen}, best J {best:.6g}, "
                         f"no improvement for {stall}/{limit}, {time.perf_counter() - self.t0:.1f} s")
        if final:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _pymoo_problem(objective, n_obj):
    from pymoo.core.problem import Problem
    lb, ub = objective.bounds

    class _P(Problem):
        def __init__(self):
            super().__init__(n_var=3, n_obj=n_obj, xl=lb, xu=ub)

        def _evaluate(self, X, out, *args, **kwargs):
            R = objective.ratios(X)
            if n_obj == 1:
                out["F"] = objective.combine(R)[:, None]
            else:
                out["F"] = R

    return _P()


def optimize(layout, *, params=None, bounds=None, road=None, pop_size=40, stall_generations=200,
             max_generations=5000, tol=1e-12, seed=None, certify_result=True, progress=False):
    """Minimize the paper's unified objective with a genetic algorithm (pymoo).

    The whole population is evaluated in one vectorized call per generation.
    The run stops after `stall_generations` generations without an
    improvement of the best J by more than `tol` (the paper: 200), or at
    `max_generations`.

    Parameters
    ----------
    layout : str, Network or QuarterCar
        ``"series"`` or ``"parallel"`` (or any layout using ``c`` and ``b``).
    params : mapping, optional
        Fixed vehicle/flywheel parameters (``ms, mu, k, kt, m, r``).
    bounds : (lb, ub), optional
        Bounds of [e, c, p]; default :data:`PAPER_BOUNDS`.
    road : RoadModel, optional
        Only the speed matters (J is independent of the roughness).
    pop_size : int
        Population size (the paper: 40).
    stall_generations : int
    max_generations : int
    tol : float
    seed : int, optional
        The same seed gives the same result.
    certify_result : bool
        Also compute the independent :func:`certify` optimum.
    progress : bool
        Print a progress line on stderr.

    Returns
    -------
    OptimizationResult

    Examples
    --------
    >>> res = optimize("series", seed=1, stall_generations=30, certify_result=False)
    >>> res.feasible, bool(res.objective < 2.80)
    (True, True)
    """
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.callback import Callback
    from pymoo.core.termination import Termination
    from pymoo.optimize import minimize

    objective = UnifiedObjective(layout, params or {}, None, road, bounds)
    name = objective.layout.name
    bar = _Progress(progress, f"GA {name}")
    if int(pop_size) < 2 or int(stall_generations) < 1:
        raise ParameterError("pop_size", pop_size, "pop_size >= 2 and stall_generations >= 1")

    class Stall(Termination):
        def __init__(self):
            super().__init__()
            self.best, self.last = np.inf, 0

        def _update(self, algorithm):
            f = float(np.min(algorithm.opt.get("F")))
            gen = algorithm.n_gen
            if f < self.best - tol:
                self.best, self.last = f, gen
            stall = gen - self.last
            bar.update(gen, self.best, stall, stall_generations)
            if gen >= max_generations:
                return 1.0
            return stall / stall_generations

    class History(Callback):
        def __init__(self):
            super().__init__()
            self.best = []

        def notify(self, algorithm):
            self.best.append(float(np.min(algorithm.opt.get("F"))))

    hist = History()
    stall = Stall()
    t0 = time.perf_counter()
    res = minimize(_pymoo_problem(objective, 1), GA(pop_size=int(pop_size), eliminate_duplicates=True),
                   stall, seed=seed, callback=hist, verbose=False, copy_termination=False)
    wall = time.perf_counter() - t0
    bar.update(len(hist.best), stall.best, len(hist.best) - stall.last, stall_generations,
               final=True)
    X = np.atleast_2d(res.X)[0]
    e, c, p = (float(v) for v in X)
    ratios = objective.ratios(X)
    J = float(objective.combine(ratios))
    rms = h2_rms(objective.layout, {**objective.params, "e": e, "c": c, "p": p}, road)
    m = objective.params.get("m", FLYWHEEL_MASS)
    r = objective.params.get("r", FLYWHEEL_RADIUS)
    b = float(inertance(e, p, m, r))
    cert = certify(objective) if certify_result else None
    return OptimizationResult(
        layout=name, x={"e": e, "c": c, "p": p, "b": b}, objective=J,
        feasible=bool(np.all(ratios <= 1.0)), rms=rms,
        ratios=dict(zip(OUTPUTS, (float(x) for x in ratios))), history=np.array(hist.best),
        # pymoo increments n_gen once more after the last generation: count the history
        n_generations=len(hist.best), n_evaluations=int(res.algorithm.evaluator.n_eval),
        equivalent_geometries=equivalent_geometries(b, objective.bounds, m=m, r=r),
        certificate=cert, seed=seed, wall_time=wall)


@dataclass(frozen=True)
class ParetoFront:
    """Non-dominated designs of the three normalized RMS values (NSGA-II).

    Attributes
    ----------
    layout : str
    X : ndarray, shape (k, 3)
        Designs [e, c, p].
    F : ndarray, shape (k, 3)
        Their RMS ratios to passive, in the order of :data:`OUTPUTS`.
    b : ndarray
        Their inertances [kg].

    Examples
    --------
    >>> front = pareto_front("series", pop_size=12, n_generations=4, seed=1)
    >>> front.X.shape[1], front.dominated([5.0, 5.0, 5.0])
    (3, True)
    """

    layout: str
    X: np.ndarray
    F: np.ndarray
    b: np.ndarray

    def dominated(self, ratios, tol=0.0):
        """Whether a design with these ratios is dominated by a front member."""
        r = np.asarray(ratios, dtype=float)
        return bool(np.any(np.all(self.F <= r + tol, axis=1) & np.any(self.F < r - tol, axis=1)))


def pareto_front(layout, *, params=None, bounds=None, road=None, pop_size=100,
                 n_generations=150, seed=None, progress=False):
    """The three-way trade-off: NSGA-II over the three RMS ratios to passive.

    Parameters
    ----------
    layout : str, Network or QuarterCar
    params, bounds, road
        As for :func:`optimize`.
    pop_size : int
    n_generations : int
    seed : int, optional
    progress : bool

    Returns
    -------
    ParetoFront

    Examples
    --------
    >>> front = pareto_front("series", pop_size=20, n_generations=10, seed=0)
    >>> front.F.shape[1]
    3
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.callback import Callback
    from pymoo.optimize import minimize

    objective = UnifiedObjective(layout, params or {}, None, road, bounds)
    bar = _Progress(progress, f"NSGA-II {objective.layout.name}")

    class Report(Callback):
        def notify(self, algorithm):
            bar.update(algorithm.n_gen, float(np.min(np.sum(algorithm.opt.get("F"), axis=1))),
                       0, n_generations, final=algorithm.n_gen >= n_generations)

    res = minimize(_pymoo_problem(objective, 3), NSGA2(pop_size=int(pop_size)),
                   ("n_gen", int(n_generations)), seed=seed, callback=Report(), verbose=False)
    X = np.atleast_2d(res.X)
    F = np.atleast_2d(res.F)
    m = objective.params.get("m", FLYWHEEL_MASS)
    r = objective.params.get("r", FLYWHEEL_RADIUS)
    return ParetoFront(objective.layout.name, X, F, inertance(X[:, 0], X[:, 2], m, r))
