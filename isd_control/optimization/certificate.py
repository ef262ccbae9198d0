"""A certificate for any optimization: batched multi-start local search beside the global one.

:func:`certify` searches the objective's *dynamic* design space
(:meth:`isd_control.optimization.design.DesignSpace.dynamic`: an eccentric inerter's geometry
replaced by its inertance, the same cars in fewer variables). It evaluates a
scrambled Sobol sample of the space in one batch, then runs a pattern search from
the best distinct points, all starts advancing together so that every iteration
is one batched evaluation (:func:`pattern_search`); the best end points are
polished by SLSQP on the smooth form of the goal (the constrained ratios as
constraints, their gradients by one batch of central differences per step),
since an optimum of eq. (11) typically sits on the boundary where one ratio
equals 1, where a pattern search slows down. A global optimizer's result
is then judged by its gap to the certified value.

The pattern search polls, from each current point, the 2n coordinate
directions and a random direction and its opposite at the current step; a
better point is taken (and the step doubled), otherwise the step is halved
(compass search with a random extra direction; Kolda, Lewis and Torczon, SIAM
Review 45 (2003) 385). It needs no derivative, follows the bounds by
projection and is not misled by the punishment's jump.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import MAX_STARTS, check_count, check_seed

__all__ = ["Certificate", "certify", "pattern_search", "CERTIFY_XTOL", "CERTIFY_FATOL"]

#: Final step of the pattern search, in the unit cube of the internal coordinates (the SLSQP
#: polish takes the best end points further where the goal is smooth).
CERTIFY_XTOL = 1e-7
#: J is quadratic at a smooth optimum: a step of CERTIFY_XTOL leaves J within about its
#: square times the curvature; 1e-12 bounds what the search can miss in J there.
CERTIFY_FATOL = 1e-12


def pattern_search(f, U0, *, step=0.125, xtol=CERTIFY_XTOL, max_iter=4000, seed=0):
    """Minimize `f` over the unit cube from several starts at once (batched compass search).

    Parameters
    ----------
    f : callable
        ``f(U)`` for ``U`` of shape ``(N, n)`` in [0, 1]^n returns ``(N,)`` values
        (inf allowed, never NaN).
    U0 : array_like, shape (S, n)
        Starting points.
    step : float
        Initial (and largest) step.
    xtol : float
        A start stops when its step falls below `xtol`.
    max_iter : int
        Most iterations.
    seed : int
        Seed of the random directions.

    Returns
    -------
    U : ndarray, shape (S, n)
        Final points.
    F : ndarray, shape (S,)
        Their values.
    n_evaluations : int

    Examples
    --------
    >>> f = lambda U: np.sum((U - 0.3) ** 2, axis=1)
    >>> U, F, n = pattern_search(f, [[0.9, 0.9], [0.1, 0.5]])
    >>> bool(np.allclose(U, 0.3, atol=1e-6)), bool(F.max() < 1e-12)
    (True, True)
    """
    U = np.array(U0, dtype=float, ndmin=2)
    S, n = U.shape
    rng = np.random.default_rng(seed)
    F = np.asarray(f(U), dtype=float)
    h = np.full(S, float(step))
    n_eval = S
    eye = np.eye(n)
    for _ in range(int(max_iter)):
        idx = np.flatnonzero(h >= xtol)
        if idx.size == 0:
            break
        r = rng.standard_normal((idx.size, 1, n))
        r /= np.linalg.norm(r, axis=-1, keepdims=True)
        D = np.concatenate([np.broadcast_to(eye, (idx.size, n, n)), r], axis=1)
        D = np.concatenate([D, -D], axis=1)                          # (m, 2n + 2, n)
        cand = np.clip(U[idx, None, :] + h[idx, None, None] * D, 0.0, 1.0)
        Fc = np.asarray(f(cand.reshape(-1, n)), dtype=float).reshape(idx.size, -1)
        n_eval += Fc.size
        j = np.argmin(Fc, axis=1)
        best = Fc[np.arange(idx.size), j]
        better = best < F[idx]
        moved = idx[better]
        U[moved] = cand[better, j[better]]
        F[moved] = best[better]
        h[moved] = np.minimum(2.0 * h[moved], step)
        h[idx[~better]] *= 0.5
    return U, F, n_eval


#: Weight of the constraint violation in the certificate's search (J alone is flat outside
#: the feasible set); feasible designs are unaffected.
VIOLATION_WEIGHT = 1000.0
#: The best end points of the pattern search polished by SLSQP.
POLISHED = 3
#: Step of the central differences of the polish (unit cube): error ~ h^2 f''' ~ 1e-12.
FD_STEP = 1e-6


def _polish(obj, space, u0, f0, score, constrained=True):
    """SLSQP from one end point on the smooth form of the goal (the constrained ratios as
    constraints <= 1, no punishment), with the gradients of each step from one batch of
    central differences; kept only if it improves the true J."""
    import scipy.optimize
    n = u0.size
    w = obj.goal.smooth_weights
    mask = obj.goal.constrained & constrained
    if not np.isfinite(f0):
        return u0, f0, 0
    cache = {}
    used = [0]

    def at(u):
        key = u.tobytes()
        if key not in cache:
            steps = np.concatenate([np.zeros((1, n)), FD_STEP * np.eye(n), -FD_STEP * np.eye(n)])
            P = np.clip(u + steps, 0.0, 1.0)
            X = space.from_unit(P)
            # the ratios, then the load limits (load / limit) where the goal has them
            R = np.concatenate([obj.ratios(X), obj.limit_ratios(X)], axis=-1)
            used[0] += len(P)
            if not np.all(np.isfinite(R)):
                raise ValueError("an unbounded design beside the path: no gradient")
            dx = np.diag(P[1:n + 1] - P[n + 1:])
            G = (R[1:n + 1] - R[n + 1:]) / np.where(dx > 0, dx, 1.0)[:, None]
            cache.clear()
            cache[key] = (R[0], G.T)                  # values (3 + L,), jacobian (3 + L, n)
        return cache[key]

    # constraints: the goal's constrained ratios and every load limit, each <= 1
    full = np.concatenate([mask, np.full(len(obj.limits), bool(constrained))])
    w = np.concatenate([w, np.zeros(len(obj.limits))])
    cons = []
    if full.any():
        # the polish keeps every constrained ratio <= 1 itself, FEASIBILITY_TOL inside the
        # bound that judges feasibility: at the edge, where an optimum sits, another route's
        # last digits (1e-12) then cannot tell it infeasible
        cons = [{"type": "ineq", "fun": lambda u: 1.0 - at(u)[0][full],
                 "jac": lambda u: -at(u)[1][full]}]
    try:
        res = scipy.optimize.minimize(lambda u: float(w @ at(u)[0]), u0, jac=lambda u: w @ at(u)[1],
                                      method="SLSQP", bounds=[(0.0, 1.0)] * n, constraints=cons,
                                      options={"maxiter": 200, "ftol": 1e-12})
        u = np.clip(res.x, 0.0, 1.0)
    except (ValueError, np.linalg.LinAlgError):    # an unbounded design met on the way
        return u0, f0, used[0]
    # SLSQP may end a rounding error outside an active constraint, where the punishment
    # applies: the best of the points u0 + t (u - u0), t = 1 - 2^-j, in one batch
    t = 1.0 - 0.5 ** np.arange(0, 50)
    t[0] = 1.0
    P = u0 + t[:, None] * (u - u0)
    F = score(P)
    used[0] += len(P)
    j = int(np.argmin(F))
    return (P[j], float(F[j]), used[0]) if F[j] < f0 else (u0, f0, used[0])


@dataclass(frozen=True)
class Certificate:
    """An independent optimum: Sobol sample and batched multi-start pattern search.

    Attributes
    ----------
    params : dict
        The certified optimum in the dynamic space (variables -> values, SI
        units; an eccentric inerter as its inertance b [kg]).
    objective : float
        Its J.
    feasible : bool
        Whether the certified optimum meets the goal's constraints.
    max_ratio_min : float
        The smallest, over every design evaluated, of the worst constrained RMS ratio
        to passive (> 1 means no design found meets the constraints).
    n_evaluations : int
        Designs evaluated (sample and search).
    n_starts : int
        Starts of the local search.
    n_agree : int
        Starts that ended within 1e-9 (relative) of the best J: more than one is
        evidence that the optimum is not a lucky find.

    Examples
    --------
    >>> from isd_control import UnifiedObjective
    >>> certify(UnifiedObjective("parallel"), n_starts=4).feasible
    False
    """

    params: dict
    objective: float
    feasible: bool
    max_ratio_min: float
    n_evaluations: int
    n_starts: int
    n_agree: int


def certify(objective, *, n_starts=8, n_samples=None, seed=0):
    """Certify the optimum of a :class:`UnifiedObjective` by multi-start local search.

    Parameters
    ----------
    objective : UnifiedObjective
    n_starts : int
        Starts of the pattern search: the best distinct points of the sample.
    n_samples : int, optional
        Sobol points evaluated first (rounded up to a power of two); default
        ``max(256, 128 n)`` for n variables.
    seed : int
        Seed of the sample's scrambling and of the search directions.

    Returns
    -------
    Certificate

    Examples
    --------
    >>> from isd_control import UnifiedObjective
    >>> cert = certify(UnifiedObjective("series"))
    >>> cert.feasible, bool(2.78 < cert.objective < 2.80), sorted(cert.params)
    (True, True, ['b', 'c'])
    """
    from scipy.stats import qmc
    n_starts = check_count("n_starts", n_starts, 1, MAX_STARTS)
    seed = check_seed("seed", seed, generator=False)
    seed = 0 if seed is None else seed
    from ..numerics.loads import FLYWHEEL_QUANTITIES
    flywheel = any(q in FLYWHEEL_QUANTITIES for _, q in objective.limits)
    # the same cars in fewer variables, unless a flywheel limit needs the geometry itself
    space = objective.space if flywheel else objective.space.dynamic()
    obj = objective.with_space(space)
    n = len(space.variables)
    n_samples = check_count("n_samples", max(256, 128 * n) if n_samples is None else n_samples, 1,
                            2**24)
    m = int(np.ceil(np.log2(max(n_samples, n_starts))))
    U = qmc.Sobol(n, scramble=True, seed=seed).random_base2(m)
    worst_min = [np.inf]
    seen = [np.inf, None]                      # J and unit point of the best feasible evaluation

    def f(U):
        # J, and where a constraint is broken also its violation: a search started outside
        # the feasible set is led into it (J alone is flat there, the punishment plus a sum
        # of ratios), and no infeasible point ranks above a feasible one
        a = obj.assess(space.from_unit(U))
        worst_min[0] = min(worst_min[0], float(np.min(a.worst, initial=np.inf)))
        Jf = np.where(np.reshape(a.feasible, np.shape(a.J)), a.J, np.inf).reshape(-1)
        if Jf.size and np.min(Jf) < seen[0]:      # the best feasible point evaluated
            i = int(np.argmin(Jf))
            seen[0], seen[1] = float(Jf[i]), np.array(np.reshape(U, (-1, U.shape[-1]))[i])
        return a.J + VIOLATION_WEIGHT * np.where(np.isfinite(a.violation), a.violation, 0.0)

    F = f(U)
    starts = _distinct(U, np.argsort(F, kind="stable"), n_starts)
    Uf, Ff, n_eval = pattern_search(f, U[starts], seed=seed)
    for i in np.argsort(Ff, kind="stable")[:POLISHED]:
        u, fu, used = _polish(obj, space, Uf[i], Ff[i], f)
        Uf[i], Ff[i], n_eval = u, fu, n_eval + used
    # every design judged on the route the searches used (a batch: at a constraint's edge,
    # where an optimum sits, two routes' last digits could tell feasible from punished)
    def judge(X):
        return obj.assess(np.asarray(X)[None])

    k = int(np.argmin(Ff))
    X = space.from_unit(Uf[k])
    feasible = bool(judge(X).feasible[0])
    if seen[1] is not None and (not feasible or seen[0] < float(judge(X).J[0])):
        # the searches ended above a feasible point they evaluated (a punished J is not
        # smooth): the certificate is never worse than a design it has seen
        X, feasible = space.from_unit(seen[1]), True
        Ff = np.append(Ff, seen[0])
        k = Ff.size - 1
    if not feasible:
        # nothing feasible: the certified value is then the least J itself (punished), as the
        # global search minimizes it; a second search on J from the sample's best J
        def g(U):
            return obj(space.from_unit(U))
        G = g(U)
        picks = _distinct(U, np.argsort(G, kind="stable"), n_starts)
        Ug, Fg, used = pattern_search(g, U[picks], seed=seed + 1)
        n_eval += U.shape[0] + used
        for i in np.argsort(Fg, kind="stable")[:POLISHED]:   # the punishment is constant here
            u, fu, used = _polish(obj, space, Ug[i], Fg[i], g, constrained=False)
            Ug[i], Fg[i], n_eval = u, fu, n_eval + used
        Uf, Ff, k = Ug, Fg, int(np.argmin(Fg))
        X = space.from_unit(Uf[k])
    best = float(judge(X).J[0])                # the goal's J (Ff may hold violations)
    agree = int(np.sum(np.abs(Ff - Ff[k]) <= 1e-9 * max(abs(Ff[k]), 1.0))) if np.isfinite(
        Ff[k]) else 0
    return Certificate(space.params(X), best, feasible, float(worst_min[0]),
                       int(U.shape[0] + n_eval), len(starts), agree)


def _distinct(U, order, n):
    """The first `n` points of `order` at least 1e-3 apart (max norm, unit cube)."""
    picks = []
    for i in order:
        if len(picks) == n:
            break
        if all(np.max(np.abs(U[i] - U[j])) > 1e-3 for j in picks):
            picks.append(i)
    return picks
