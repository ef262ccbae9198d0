"""The paper's GA (pymoo) on the unified objective, and an independent certified optimum.

The GA runs in the paper's design space X = [e, c, p]; the certificate, since only
b(e, p) enters the dynamics, searches the (b, c) plane: a dense grid, then a
local polish. The stall termination and the history of the best J are plain
pymoo pieces at module level (:class:`StallTermination`, :class:`BestHistory`).
"""

from dataclasses import dataclass
import time

import numpy as np
from pymoo.core.callback import Callback
from pymoo.core.termination import Termination
import scipy.optimize

from ._progress import Progress
from .errors import ParameterTypeError, check_count, check_seed
from .h2 import RMSResult, h2_rms
from .inerter import FLYWHEEL_MASS, FLYWHEEL_RADIUS, inertance
from .objective import UnifiedObjective, equivalent_geometries, pymoo_problem
from .paper_data import GA_POPULATION, GA_STALL_GENERATIONS
from .quarter_car import OUTPUTS

__all__ = ["Certificate", "certify", "OptimizationResult", "optimize", "StallTermination",
           "BestHistory", "CERTIFY_XATOL", "CERTIFY_FATOL"]

#: Polish tolerance of the certificate in (log b, c): Nelder-Mead ``xatol``.
CERTIFY_XATOL = 1e-10
#: Polish tolerance of the certificate in J: Nelder-Mead ``fatol``.
CERTIFY_FATOL = 1e-12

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

    Parameters
    ----------
    objective : UnifiedObjective
    n_b, n_c : int
        Grid points in b (log-spaced over :attr:`UnifiedObjective.b_range`) and in c.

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
                                  options={"xatol": CERTIFY_XATOL, "fatol": CERTIFY_FATOL, "maxiter": 4000,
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
        self.tol, self.progress = float(tol), progress
        self.best, self.last = np.inf, 0

    def _update(self, algorithm):
        f = float(np.min(algorithm.opt.get("F")))
        gen = algorithm.n_gen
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


def _flag(name, value):
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterTypeError(name, value, "must be True or False")
    return bool(value)


def optimize(layout, *, params=None, bounds=None, road=None, pop_size=GA_POPULATION,
             stall_generations=GA_STALL_GENERATIONS, max_generations=5000, tol=1e-12, seed=None, certify_result=True, progress=False):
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
        Bounds of [e, c, p]; default the paper's (:data:`isd_control.paper.PAPER_BOUNDS`).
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
    from pymoo.optimize import minimize

    pop_size = check_count("pop_size", pop_size, 2)
    stall_generations = check_count("stall_generations", stall_generations, 1)
    max_generations = check_count("max_generations", max_generations, 1)
    seed = check_seed("seed", seed, generator=False)
    certify_result = _flag("certify_result", certify_result)
    objective = UnifiedObjective(layout, params or {}, None, road, bounds)
    name = objective.layout.name
    bar = Progress(progress, f"GA {name}")
    hist = BestHistory()
    stall = StallTermination(stall_generations, max_generations, tol, bar)
    t0 = time.perf_counter()
    res = minimize(pymoo_problem(objective, 1), GA(pop_size=pop_size, eliminate_duplicates=True),
                   stall, seed=seed, callback=hist, verbose=False, copy_termination=False)
    wall = time.perf_counter() - t0
    bar.update(f"{len(hist.best)} generations, best J {stall.best:.6g}, {wall:.1f} s", final=True)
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


