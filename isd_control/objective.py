"""The unified objective of the paper's eq. (11), vectorized over designs.

J(X) = BA/BA_p + SWS/SWS_p + DTL/DTL_p + punishment, X = [e, c, p], with the
punishment (100) when any RMS value is worse than the passive car's. Every RMS
value is proportional to the road's noise gain q, so J does not depend on
the road roughness Gq or on the gain convention (only on the speed, through
the filter pole 0.111 v).

Only the inertance b(e, p) enters the dynamics: designs with the same b and c
are the same car, so an optimum is a curve in the (e, p) plane
(:func:`equivalent_geometries`).
"""

from dataclasses import dataclass, field

import numpy as np

from .errors import ParameterError, ParameterTypeError
from .h2 import RMSResult, h2_rms
from .inerter import FLYWHEEL_MASS, FLYWHEEL_RADIUS, inertance
from .layouts import as_car
from .paper_data import PAPER_BOUNDS, PUNISHMENT
from .quarter_car import PASSIVE_DAMPING

__all__ = ["UnifiedObjective", "equivalent_geometries", "check_bounds", "pymoo_problem",
           "VARIABLES"]

#: The design variables of the paper's layouts, in the order of X.
VARIABLES = ("e", "c", "p")


def check_bounds(bounds):
    """Checked bounds (lb, ub) of X = [e, c, p] as float arrays; default the paper's.

    Examples
    --------
    >>> lb, ub = check_bounds(None)
    >>> lb.tolist(), ub.tolist()
    ([0.0, 0.0, 0.005], [0.1, 4000.0, 0.03])
    """
    if bounds is None:
        return np.array(PAPER_BOUNDS[0], dtype=float), np.array(PAPER_BOUNDS[1], dtype=float)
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
        car = as_car(self.layout)
        if "c" not in car.strut.symbols or "b" not in car.eccentric:
            raise ParameterError("layout", car.name,
                                 "the paper's objective optimizes [e, c, p]: the layout needs a "
                                 "damper c and an eccentric inerter b (eccentric='b'); layout "
                                 f"{car.name!r} has parameters {', '.join(car.strut.symbols)}")
        object.__setattr__(self, "layout", car)
        params = dict(self.params or {})
        for key in VARIABLES + ("b",):
            if key in params:
                raise ParameterError(key, params[key], "is a design variable; give only fixed "
                                     "vehicle and flywheel parameters")
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "bounds", check_bounds(self.bounds))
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
    m, r : float
        Flywheel mass [kg] and radius [m] (Table 1 by default).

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
    lb, ub = check_bounds(bounds)
    e = np.linspace(lb[0], ub[0], int(n))
    p = 2 * np.pi * np.sqrt((0.5 * m * r**2 + m * e**2) / float(b))
    keep = (p >= lb[2]) & (p <= ub[2])
    return np.column_stack([e[keep], p[keep]])



def pymoo_problem(objective, n_obj=1):
    """A pymoo ``Problem`` over X = [e, c, p] evaluating a :class:`UnifiedObjective`.

    The whole population is evaluated in one vectorized call per generation
    (pymoo's ``Problem._evaluate``).

    Parameters
    ----------
    objective : UnifiedObjective
    n_obj : {1, 3}
        1: J of eq. (11); 3: the three RMS ratios to passive (for NSGA-II).

    Returns
    -------
    pymoo.core.problem.Problem

    Examples
    --------
    >>> prob = pymoo_problem(UnifiedObjective("series"))
    >>> prob.n_var, prob.n_obj
    (3, 1)
    """
    from pymoo.core.problem import Problem
    if n_obj not in (1, 3):
        raise ParameterError("n_obj", n_obj, "must be 1 (J) or 3 (the RMS ratios)")
    lb, ub = objective.bounds

    class _UnifiedProblem(Problem):
        def __init__(self):
            super().__init__(n_var=3, n_obj=n_obj, xl=lb, xu=ub)

        def _evaluate(self, X, out, *args, **kwargs):
            R = objective.ratios(X)
            out["F"] = objective.combine(R)[:, None] if n_obj == 1 else R

    return _UnifiedProblem()
