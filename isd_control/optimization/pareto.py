"""The three-way trade-off: NSGA-II (pymoo) over the three RMS ratios to passive."""

from dataclasses import dataclass

import numpy as np
from pymoo.core.callback import Callback

from .._progress import Progress
from ..errors import MAX_GENERATIONS, check_count, check_mapping, check_seed
from ..models.inerter import FLYWHEEL_MASS, FLYWHEEL_RADIUS, inertance
from .ga import MAX_POPULATION
from .objective import UnifiedObjective, pymoo_problem

__all__ = ["ParetoFront", "pareto_front"]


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
    from pymoo.optimize import minimize

    pop_size = check_count("pop_size", pop_size, 4, MAX_POPULATION)
    n_generations = check_count("n_generations", n_generations, 1, MAX_GENERATIONS)
    seed = check_seed("seed", seed, generator=False)
    objective = UnifiedObjective(layout, check_mapping("params", params), road=road, bounds=bounds)
    bar = Progress(progress, f"NSGA-II {objective.layout.name}")

    class _Report(Callback):
        def notify(self, algorithm):
            best = float(np.min(np.sum(algorithm.opt.get("F"), axis=1)))
            bar.update(f"generation {algorithm.n_gen}/{n_generations}, best sum of ratios "
                       f"{best:.6g}, {bar.elapsed:.1f} s", final=algorithm.n_gen >= n_generations)

    res = minimize(pymoo_problem(objective, 3), NSGA2(pop_size=int(pop_size)),
                   ("n_gen", n_generations), seed=seed, callback=_Report(), verbose=False)
    X = np.atleast_2d(res.X)
    F = np.atleast_2d(res.F)
    m = objective.params.get("m", FLYWHEEL_MASS)
    r = objective.params.get("r", FLYWHEEL_RADIUS)
    return ParetoFront(objective.layout.name, X, F, inertance(X[:, 0], X[:, 2], m, r))
