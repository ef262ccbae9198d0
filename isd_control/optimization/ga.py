"""Global optimization of any layout: the paper's GA (pymoo) or differential evolution (scipy).

The search runs in the objective's design space (:class:`isd_control.optimization.design.DesignSpace`;
for the paper's layouts X = [e, c, p]); the certificate
(:func:`isd_control.optimization.certificate.certify`), since only b(e, p) enters the dynamics,
searches the dynamic space (b instead of e, p) by a batched multi-start local search,
and the result reports the gap. The stall termination and the history of the best J
are plain pymoo pieces at module level (:class:`StallTermination`, :class:`BestHistory`).
"""

from dataclasses import dataclass
import time

import numpy as np
from pymoo.core.callback import Callback
from pymoo.core.termination import Termination

from .._progress import Progress
from ..errors import (MAX_GENERATIONS, ParameterError, check_choice, check_count, check_flag, check_mapping,
                      check_number, check_seed)
from ..models.inerter import FLYWHEEL_MASS, FLYWHEEL_RADIUS
from ..models.quarter_car import RMSResult
from ..numerics.h2 import h2_rms
from ..paper_data import GA_POPULATION, GA_STALL_GENERATIONS, PAPER_BOUNDS
from .certificate import certify
from .objective import UnifiedObjective, equivalent_geometries, pymoo_problem

__all__ = ["OptimizationResult", "optimize", "StallTermination", "BestHistory", "ALGORITHMS",
           "MAX_POPULATION"]

#: Global methods of :func:`optimize`: pymoo's GA (the paper's) and scipy's differential
#: evolution (vectorized over the population).
ALGORITHMS = ("ga", "de")

#: Largest population of :func:`optimize` (every generation is one batch of this many
#: designs, each holding its polynomials and its variances: about 10 kB).
MAX_POPULATION = 100_000

@dataclass(frozen=True)
class OptimizationResult:
    """Result of :func:`optimize`.

    Attributes
    ----------
    layout : str
    x : dict
        Best design: every design variable, and the inertance of each eccentric
        inerter whose geometry is varied (for the paper's layouts ``e`` [m],
        ``c`` [N s/m], ``p`` [m] and ``b`` [kg]).
    objective : float
        J at `x`.
    feasible : bool
        True when the goal's constraints hold (eq. 11: every RMS value better than
        passive, no punishment).
    rms : RMSResult
        RMS values at `x`.
    ratios : dict
        RMS values over the passive ones.
    history : ndarray
        Best J after each generation.
    n_generations, n_evaluations : int
    equivalent_geometries : ndarray or None
        (e, p) pairs within the device's bounds with the same b (one eccentric
        inerter): the optimum is this curve. None without an eccentric inerter.
    certificate : Certificate or None
        The independent multi-start optimum, if computed.
    seed : int or None
    wall_time : float
        Seconds spent in the global search.
    params : dict
        The design variables at the optimum (usable in ``h2_rms`` with the fixed ones).
    goal : str
        What was minimized (:attr:`isd_control.Goal.label`).
    algorithm : str
        ``"ga"`` or ``"de"``.

    Examples
    --------
    >>> res = optimize("series", seed=0, stall_generations=10, certify_result=False)
    >>> sorted(res.x), sorted(res.params), res.feasible
    (['b', 'c', 'e', 'p'], ['c', 'e', 'p'], True)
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
    equivalent_geometries: object
    certificate: object
    seed: object
    wall_time: float
    params: dict = None
    goal: str = ""
    algorithm: str = "ga"

    def __repr__(self):
        # one line (the history, the equivalent geometries and the certificate's designs
        # are arrays of hundreds of numbers: the fields hold them, the repr names them)
        x = ", ".join(f"{k}={v:.5g}" for k, v in self.x.items())
        cert = "" if self.certificate is None else (
            f", certified J={self.certificate.objective:.6g}" if self.certificate.feasible
            else ", certified: none feasible")
        return (f"OptimizationResult({self.layout!r}: J={self.objective:.6g}, "
                f"{'feasible' if self.feasible else 'NOT feasible'}, {x}, "
                f"{self.n_generations} generations{cert})")

    @property
    def gap(self):
        """float: J of the global search minus the certified J (None without a certificate)."""
        return None if self.certificate is None else self.objective - self.certificate.objective

    def summary(self):
        """A few lines of text: the optimum, its feasibility and the certification."""
        units = {"e": "m", "p": "m", "c": "N s/m", "b": "kg", "k": "N/m"}

        def fmt(d):
            return ", ".join(f"{k} = {v:.5g} {units.get(k.rstrip('0123456789'), '')}".rstrip()
                             for k, v in d.items())
        x = dict(self.x)
        derived = {k: x.pop(k) for k in list(x) if k not in (self.params or x)}
        lines = [f"{self.layout}: {self.algorithm.upper()} optimum {fmt(x)}"
                 + (f" ({fmt(derived)})" if derived else "")
                 + f", J = {self.objective:.5g} after {self.n_generations} generations"]
        lines.append("  ratios to passive: " + ", ".join(f"{k} {v:.4f}" for k, v in self.ratios.items()))
        if not self.feasible:
            lines.append("  NOT FEASIBLE: no design found that meets the constraints of the goal "
                         f"({self.goal}); J includes the punishment of 100")
        if self.certificate is not None:
            cert = self.certificate
            if cert.feasible:
                lines.append(f"  certified ({cert.n_evaluations} designs, {cert.n_starts} starts, "
                             f"{cert.n_agree} agree): {fmt(cert.params)}, J = {cert.objective:.5g}; "
                             f"gap global - certified = {self.gap:.2e}")
            else:
                lines.append(f"  certified: no feasible design within the bounds (the best "
                             f"worst-case RMS ratio over {cert.n_evaluations} designs is "
                             f"{cert.max_ratio_min:.3f} > 1)")
        return "\n".join(lines)


class StallTermination(Termination):
    """Stop after `stall_generations` without an improvement of the best J by more than `tol`.

    Parameters
    ----------
    stall_generations : int
        Generations without improvement (the paper: 200).
    max_generations : int
        Hard limit.
    tol : float
        Least improvement of J that counts.
    progress : Progress, optional
        Reporter told of every generation.

    Examples
    --------
    >>> term = StallTermination(10)
    >>> term.stall_generations, term.best
    (10, inf)
    """

    def __init__(self, stall_generations, max_generations=5000, tol=1e-12, progress=None):
        super().__init__()
        self.stall_generations, self.max_generations = int(stall_generations), int(max_generations)
        self.tol, self.progress = check_number("tol", tol, low=0.0, low_open=False), progress
        self.best, self.last = np.inf, 0

    def _update(self, algorithm):
        return self.update_value(float(np.min(algorithm.opt.get("F"))), algorithm.n_gen)

    def update_value(self, f, gen):
        """Record the best J `f` of generation `gen`; return the progress towards stopping
        (>= 1: stop)."""
        if f < self.best - self.tol:
            self.best, self.last = f, gen
        stall = gen - self.last
        if self.progress is not None:
            self.progress.update(f"generation {gen}, best J {self.best:.6g}, "
                                 f"no improvement for {stall}/{self.stall_generations}, "
                                 f"{self.progress.elapsed:.1f} s")
        if gen >= self.max_generations:
            return 1.0
        return stall / self.stall_generations


class BestHistory(Callback):
    """pymoo callback recording the best objective value after each generation.

    Examples
    --------
    >>> BestHistory().best
    []
    """

    def __init__(self):
        super().__init__()
        self.best = []

    def notify(self, algorithm):
        self.best.append(float(np.min(algorithm.opt.get("F"))))


def _geometry_curve(objective, x):
    """The (e, p) curve of equal b for a layout with one eccentric inerter, else None."""
    car, space = objective.layout, objective.space
    if len(car.eccentric) != 1 or len(car.struts) != 1:      # one inerter, one strut
        return None
    b = car.eccentric[0]
    e, p, m, r = car.geometry[b]
    rng = {v.name: (v.lower, v.upper) for v in space.variables}
    lb, ub = list(PAPER_BOUNDS[0]), list(PAPER_BOUNDS[1])
    if e in rng:
        lb[0], ub[0] = rng[e]
    if p in rng:
        lb[2], ub[2] = rng[p]
    values = {**dict(car.defaults), **objective.params, **x}
    b_value = values[b] if b in x else float(car.resolve({**objective.params, **x})[b])
    return equivalent_geometries(b_value, (lb, ub), m=float(values.get(m, FLYWHEEL_MASS)),
                                 r=float(values.get(r, FLYWHEEL_RADIUS)))


def _run_ga(objective, pop_size, stall, seed, hist):
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.optimize import minimize
    res = minimize(pymoo_problem(objective, 1), GA(pop_size=pop_size, eliminate_duplicates=True),
                   stall, seed=seed, callback=hist, verbose=False, copy_termination=False)
    # the GA works in internal coordinates (logarithms of log-scaled variables)
    return objective.space.from_internal(np.atleast_2d(res.X)[0]), int(res.algorithm.evaluator.n_eval)


def _run_de(objective, pop_size, stall, seed, hist):
    """scipy's differential evolution, the population evaluated in one call per generation;
    stopped by the same stall rule as the GA or by its own convergence (spread of J)."""
    import scipy.optimize
    space = objective.space
    lo, hi = space.internal_bounds
    n = len(lo)
    count = [0]

    def f(Z):
        count[0] += Z.shape[1]
        return objective(space.from_internal(Z.T))

    class _Gen:                      # pymoo-like view for StallTermination and BestHistory
        def __init__(self):
            self.n_gen = 0

    gen = _Gen()

    def callback(intermediate_result):
        gen.n_gen += 1
        hist.best.append(float(intermediate_result.fun))
        return stall.update_value(float(intermediate_result.fun), gen.n_gen) >= 1.0

    res = scipy.optimize.differential_evolution(
        f, list(zip(lo, hi)), popsize=max(1, -(-pop_size // n)), maxiter=stall.max_generations,
        tol=1e-8, atol=0.0, polish=False, init="sobol", updating="deferred", vectorized=True,
        rng=np.random.default_rng(seed), callback=callback)
    return space.from_internal(res.x), count[0]


def optimize(layout, *, params=None, bounds=None, road=None, pop_size=GA_POPULATION,
             stall_generations=GA_STALL_GENERATIONS, max_generations=5000, tol=1e-12, seed=None,
             certify_result=True, progress=False, variables=None, objective=None,
             algorithm="ga", weighting=None, limits=None):
    """Minimize an objective over the design variables of any layout.

    By default the paper's problem: eq. (11) over X = [e, c, p] with a genetic
    algorithm (pymoo). The whole population is evaluated in one vectorized call
    per generation. The run stops after `stall_generations` generations without an
    improvement of the best J by more than `tol` (the paper: 200), or at
    `max_generations` (differential evolution also when its population has
    converged).

    Parameters
    ----------
    layout : str, Network or QuarterCar
        ``"series"`` or ``"parallel"``, or any layout with `variables`.
    params : mapping, optional
        Fixed parameters (vehicle ``ms, mu, k, kt``, flywheel ``m, r``, any strut
        parameter not varied).
    bounds : (lb, ub), optional
        Bounds of the paper's [e, c, p]; default the paper's
        (:data:`isd_control.paper.PAPER_BOUNDS`). Only without `variables`.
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
        Also compute the independent :func:`certify` optimum and the gap.
    progress : bool
        Print a progress line on stderr.
    variables : mapping, optional
        Design variables and ranges, for example ``{"b": (87.7, 9475.0), "c": (0,
        4000), "k1": (1e3, 1e6)}`` (SI units; log scale where a range spans a decade,
        see :class:`isd_control.optimization.design.DesignSpace`); for an eccentric inerter its
        geometry (``e``, ``p``) or its inertance. Default the paper's [e, c, p].
    objective : str or mapping, optional
        ``"eq11"`` (default), a mapping output -> weight (weighted sum of the ratios to
        passive), or one output name (minimized with the other two not worse than
        passive); see :class:`isd_control.optimization.objective.Goal`.
    algorithm : {"ga", "de"}
        pymoo's GA (the paper's method) or scipy's differential evolution.
    weighting : {None, "Wk", "Wd", "We"}
        Optimize the ISO 2631-1 weighted body acceleration (against the weighted
        passive car) instead of the raw one.
    limits : mapping, optional
        Upper limits on loads as constraints, for example ``{"flywheel_speed": 20.0}``
        [rad/s RMS] with the inerter's e and p as variables (see
        :class:`isd_control.UnifiedObjective`).

    Returns
    -------
    OptimizationResult

    Examples
    --------
    >>> res = optimize("series", seed=1, stall_generations=30, certify_result=False)
    >>> res.feasible, bool(res.objective < 2.80)
    (True, True)
    >>> res = optimize("series", variables={"b": (87.7, 9475.0), "c": (0, 4000)},
    ...                objective="body_acceleration", algorithm="de", seed=0)
    >>> res.feasible, bool(res.ratios["body_acceleration"] < 0.97), bool(res.gap < 1e-6)
    (True, True, True)
    """
    certify_result = check_flag("certify_result", certify_result)
    pop_size = check_count("pop_size", pop_size, 2)
    if pop_size > MAX_POPULATION:                 # checked before anything is allocated
        raise ParameterError("pop_size", pop_size, f"must be at most {MAX_POPULATION:,} "
                             "(the paper: 40); a larger population does not fit in memory")
    stall_generations = check_count("stall_generations", stall_generations, 1)
    max_generations = check_count("max_generations", max_generations, 1, MAX_GENERATIONS)
    seed = check_seed("seed", seed, generator=False)
    tol = check_number("tol", tol, low=0.0, low_open=False)
    algorithm = check_choice("algorithm", algorithm, ALGORITHMS)
    goal = UnifiedObjective(layout, check_mapping("params", params), road=road, bounds=bounds,
                            variables=variables, goal=objective, weighting=weighting,
                            limits=limits)
    name = goal.layout.name
    bar = Progress(progress, f"{algorithm.upper()} {name}")
    hist = BestHistory()
    stall = StallTermination(stall_generations, max_generations, tol, bar)
    t0 = time.perf_counter()
    run = _run_ga if algorithm == "ga" else _run_de
    X, n_eval = run(goal, pop_size, stall, seed, hist)
    wall = time.perf_counter() - t0
    bar.update(f"{len(hist.best)} generations, best J {stall.best:.6g}, {wall:.1f} s", final=True)
    X = np.asarray(X, dtype=float)
    space = goal.space
    design = {k: float(v) for k, v in space.params(X).items()}
    judged = goal.assess(X)
    ratios = judged.ratios
    J = float(judged.J)
    rms = h2_rms(goal.layout, {**goal.params, **design}, road, weighting=weighting)
    x = {**design, **{b: float(v) for b, v in space.inertances(X).items()}}
    cert = certify(goal, seed=0 if seed is None else seed) if certify_result else None
    return OptimizationResult(
        layout=name, x=x, objective=J, feasible=bool(judged.feasible), rms=rms,
        ratios=dict(zip(goal.outputs, (float(v) for v in ratios))), history=np.array(hist.best),
        # pymoo increments n_gen once more after the last generation: count the history
        n_generations=len(hist.best), n_evaluations=n_eval,
        equivalent_geometries=_geometry_curve(goal, x), certificate=cert, seed=seed,
        wall_time=wall, params=design, goal=goal.goal.label, algorithm=algorithm)
