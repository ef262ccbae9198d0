"""RMS responses under the random road as H2 norms, by two independent routes.

For unit-intensity white noise w driving a stable, strictly proper system G,
the stationary output variance is the squared H2 norm
||G||² = (1/2π) ∫ |G(jω)|² dω. Two routes compute it:

* ``method="control"``: the python-control state space of
  :meth:`QuarterCar.system` and the controllability Gramian from
  :func:`control.lyap` (slycot's SB03MD where installed, scipy otherwise,
  selectable with ``lyap_method``): one parameter set at a time.
* ``method="fast"`` (default): the same polynomials evaluated for a whole
  batch of parameter sets at once in numpy, and the integral by Åström's
  recursion over the polynomial coefficients, which also decides Hurwitz
  stability (Routh). It is exact, not an approximation.

An unstable or marginally stable configuration (for example c = 0) or an
output with direct feedthrough has unbounded variance: ``inf``, never NaN.
"""

import functools
import math

import numpy as np

from . import _poly
from .comfort import check_weighting
from .errors import ParameterError, ParameterTypeError, check_choice, check_flag
from .layouts import as_vehicle
from .quarter_car import OUTPUTS, RMSResult
from .road import RoadModel
from ._compiled import evaluator, lean_evaluator, workspace

__all__ = ["RMSResult", "h2_rms", "h2_variance_statespace", "h2_variance_polynomial",
           "variance_from_polynomials", "variances_checked", "variance_exact",
           "variance_exact_polynomials", "EXACT_DIGITS",
           "COND_SAFE", "ERROR_TOL", "MARGIN_TOL", "WIDE_FLOAT"]

#: Designs per chunk of a batch: the compiled evaluator's workspace rows (~30 of them for the
#: paper's layouts) then hold about 7 MB per thread; measured as fast as larger chunks at 10^4
#: and 10^5 designs and faster at 10^6 (benchmarks/run.py).
_CHUNK = 1 << 15
_DEFAULT_ROAD = RoadModel()
_METHODS = ("fast", "control", "exact")
#: Working precision of ``method="exact"`` [decimal digits].
EXACT_DIGITS = 60


def h2_variance_statespace(A, B, C, D=None, *, lyap_method=None):
    """Output variances of a state space driven by unit-intensity white noise.

    Parameters
    ----------
    A, B, C : array_like
        State-space matrices (C has one row per output).
    D : array_like, optional
        Feedthrough; an output with a nonzero row has infinite variance.
    lyap_method : {None, "slycot", "scipy"}
        Lyapunov solver of :func:`control.lyap` (None: slycot if installed).

    Returns
    -------
    ndarray
        One variance per output (inf where unbounded).

    Examples
    --------
    >>> float(h2_variance_statespace([[-2.0]], [[3.0]], [[1.0]])[0])   # 9 / (2 * 2)
    2.25
    >>> h2_variance_statespace([[0.0]], [[1.0]], [[1.0]])             # marginal: unbounded
    array([inf])
    """
    import control
    A, B, C = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (A, B, C))
    out = np.full(C.shape[0], np.inf)
    if A.size:
        lam = np.linalg.eigvals(A)
        # Marginal or unstable: a real part not clearly negative relative to
        # the mode's own magnitude.
        if np.any(lam.real >= -1e-12 * np.maximum(np.abs(lam), 1.0)):
            return out
        X = control.lyap(A, B @ B.T, method=lyap_method)
        var = np.einsum("ij,jk,ik->i", C, X, C)
    else:
        var = np.zeros(C.shape[0])
    if D is not None:
        feed = np.any(np.atleast_2d(D) != 0, axis=1)
        var = np.where(feed, np.inf, var)
    return np.maximum(var, 0.0)


def h2_variance_polynomial(den, nums):
    """Batched (1/2π)∫|B(jω)/A(jω)|² dω for a common denominator, by Åström's recursion.

    Parameters
    ----------
    den : ndarray, shape (..., n+1)
        Denominator coefficients, highest power first; leading zeros allowed.
    nums : ndarray, shape (..., K, m)
        K numerators per batch entry.

    Returns
    -------
    ndarray, shape (..., K)
        The integrals; ``inf`` where the denominator is not Hurwitz or a
        numerator is not of lower degree (unbounded variance).

    Notes
    -----
    For A_k of degree k, α_k = a0/a1 and β_k = b0/a1; subtracting α_k s and
    β_k times the odd part of A_k gives A_{k-1}, B_{k-1} and the integral is
    Σ β_k²/(2 α_k); A is Hurwitz iff every a1 > 0 (Routh). See K. J. Åström,
    *Introduction to Stochastic Control Theory*, 1970, ch. 5.

    Examples
    --------
    >>> float(h2_variance_polynomial(np.array([1.0, 2.0]), np.array([[3.0]]))[0])  # 9/(2*2)
    2.25
    """
    den = np.asarray(den, dtype=float)
    nums = np.asarray(nums, dtype=float)
    batch = np.broadcast_shapes(den.shape[:-1], nums.shape[:-2])
    K = nums.shape[-2]
    cols_d = tuple(np.broadcast_to(den[..., i], batch) for i in range(den.shape[-1]))
    cols_n = [tuple(np.broadcast_to(nums[..., k, i], batch) for i in range(nums.shape[-1]))
              for k in range(K)]
    out = variance_from_polynomials(cols_d, cols_n)
    return np.stack([np.broadcast_to(np.asarray(v, dtype=float), batch) for v in out], axis=-1)


#: Relative size below which a Routh pivot counts as zero: its sign is then
#: not decided by the arithmetic (a marginally stable car, c = 0 say).
_PIVOT_RTOL = 1e-13


def _where(cond, x, y):
    if cond is True or cond is np.True_:
        return x
    if cond is False or cond is np.False_:
        return y
    return np.where(cond, x, y)


def _value(x):
    return 0.0 if type(x) is int else x


def variance_from_polynomials(den, nums):
    """Variances of B_k/A driven by unit white noise, on coefficient tuples.

    Parameters
    ----------
    den : tuple
        Denominator A (highest power first); entries floats, arrays (one value
        per batch entry, broadcasting) or structural zeros.
    nums : list of tuple
        The numerators B_k.

    Returns
    -------
    list
        One variance (float or array) per numerator; ``inf`` where unbounded.

    Examples
    --------
    >>> variance_from_polynomials((1.0, 2.0), [(3.0,)])     # 9 / (2 * 2)
    [2.25]
    """
    return _core(den, nums)[0]


#: Below this cancellation ratio of the Routh pivots (scale / pivot) the float64 recursion
#: was measured accurate to 2e-13 relative (tests/test_accuracy.py); above it, the rounding
#: sensitivity is estimated by a rerun on perturbed coefficients.
COND_SAFE = 100.0
#: Estimated relative error beyond which a design is recomputed exactly.
ERROR_TOL = 1e-11
#: A Routh pivot within this fraction of its scale has an undecided sign in float64.
MARGIN_TOL = 1e-6


def variances_checked(den, nums, *, defer=False):
    """Fast variances and, per entry, whether float64 cannot vouch for them.

    An entry is suspect when float64 finds it unstable (a car whose strut is passive,
    every parameter >= 0, is at worst marginally stable, so an unstable verdict is
    either a marginal design or a nearly undamped one whose pivots float64 got wrong:
    measured at a pivot ratio of -3e-4 for a mode float64 puts on the imaginary axis;
    only the exact route can tell), when a Routh pivot is within :data:`MARGIN_TOL` of zero
    relative to its scale (stability undecided by the arithmetic), or when its
    pivots cancel by more than :data:`COND_SAFE` and a rerun on coefficients
    perturbed at rounding level (8 ulp, alternating signs) moves the result by more
    than :data:`ERROR_TOL`.

    Parameters
    ----------
    den, nums
        As for :func:`variance_from_polynomials`.

    defer : bool
        For a batch, leave the rerun to the caller: return the entries it would check
        as a third value (a boolean array) instead of checking them.

    Returns
    -------
    variances : list
        As :func:`variance_from_polynomials`.
    suspect : bool or ndarray
        Broadcast over the batch.

    Examples
    --------
    >>> v, bad = variances_checked((1.0, 2.0), [(3.0,)])
    >>> v, bool(bad)
    ([2.25], False)
    """
    out, stable, margin = _core(den, nums)
    # margin: the smallest pivot over its scale (for a stable entry the cancellation ratio
    # is 1/margin), or for an unstable entry its first failing pivot
    if np.ndim(margin) == 0:                   # one design
        margin = float(margin)
        if not stable:
            return out, True
        if margin >= MARGIN_TOL and not margin < 1.0 / COND_SAFE:
            return out, False
        return out, bool(not margin >= MARGIN_TOL or _moved(den, nums, out))
    near, check = _triage(stable, margin)
    if defer:
        return out, near, check
    if not np.any(check):
        return out, near
    suspect = np.array(near)
    at = np.nonzero(check)                     # rerun only the entries to check
    suspect[at] = _recheck(den, nums, out, at, np.shape(stable))
    return out, suspect


#: A float wider than float64 where numpy has one (x86's 80-bit long double: 64-bit
#: significand), else None: designs float64 cannot vouch for are first rerun in it.
WIDE_FLOAT = np.longdouble if np.finfo(np.longdouble).eps < 1e-18 else None


def _wide_recheck(car, values, road, weighting):
    """Designs float64 cannot vouch for, rerun in :data:`WIDE_FLOAT` with the same checks.

    `values`: a batch (float64 arrays, one entry per design). The model and the recursion
    are those of the general route in the wider float; a value is accepted where its
    pivots are decided at that precision (:data:`MARGIN_TOL` scaled by the ratio of the
    two epsilons), it is finite, and the rounding check at that precision (8 of its ulp)
    moves it by no more than :data:`ERROR_TOL`. Returns the variances (3, m) as float64
    and which of them are accepted; the others take the exact route.
    """
    m = len(next(iter(values.values())))
    wide = {k: np.asarray(v, dtype=WIDE_FLOAT) for k, v in values.items()}
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        den, nums = car.polynomials(wide, road, weighting=weighting)
        out, stable, margin = _core(den, nums)
        out = [np.broadcast_to(o, (m,)) for o in out]
        var = np.stack(out).astype(float)
        tol = MARGIN_TOL * (float(np.finfo(WIDE_FLOAT).eps) / float(np.finfo(float).eps))
        ok = (np.broadcast_to(stable, (m,)) & (np.broadcast_to(margin, (m,)) >= tol)
              & np.all(np.isfinite(var), axis=0))
        if ok.any():
            at = (np.flatnonzero(ok),)
            ok[at] = ~_recheck(den, nums, out, at, (m,), dtype=WIDE_FLOAT)
    return var, ok


def _triage(stable, margin):
    """Per entry of a batch: the sign of a pivot undecided (near), or pivots cancelling
    enough for the rounding check (check)."""
    with np.errstate(invalid="ignore"):
        # undecided sign (NaN counts as near), or unstable: never vouched for in float64
        near = ~(np.abs(margin) >= MARGIN_TOL) | ~np.asarray(stable, bool)
        check = stable & ~near & (margin < 1.0 / COND_SAFE)
    return near, check


#: Sign patterns of the rounding-level perturbations (fixed, so results are reproducible):
#: one row per pattern, one column per coefficient of the denominator then the numerators.
_SIGNS = np.random.default_rng(20261214).choice([-1.0, 1.0], size=(4, 64))
_SIGN_LISTS = _SIGNS.tolist()                  # plain floats, for the one-design route
#: Size of each perturbation: 8 units in the last place.
_ULP8 = 8 * 2.220446049250313e-16


#: Up to this many cancelling designs in a chunk are re-checked one by one (compiled);
#: more are re-checked together in one stacked pass.
_FEW = 16
#: Batches up to this size are evaluated design by design (compiled float code): below it,
#: numpy's fixed cost per operation outweighs the work (benchmarks/run.py, batch of 100).
_SMALL = 32


def _recheck(den, nums, out, at, shape, dtype=None):
    """The rounding check for the entries `at` (an index tuple) of a batch of `shape`."""
    def sub(p):
        return tuple(x if _poly.is_zero(x) or np.ndim(x) == 0 else np.broadcast_to(x, shape)[at]
                     for x in p)
    return _moved(sub(den), [sub(n) for n in nums], [np.broadcast_to(v, shape)[at] for v in out],
                  dtype)


def _moved(den, nums, out, dtype=None):
    """Whether reruns on coefficients perturbed by 8 ulp move a variance beyond ERROR_TOL.

    Four fixed pseudo-random sign patterns over all coefficients. One design (plain floats)
    reruns the scalar recursion per pattern; a batch stacks the four perturbed copies along
    its axis and reruns once. `dtype`: a batch in a wider float (its own 8 ulp).
    """
    polys = [tuple(den)] + [tuple(n) for n in nums]
    n_pat = _SIGNS.shape[0]
    if np.ndim(out[0]) == 0:
        n_live = sum(1 for p in polys for x in p if not _poly.is_zero(x))
        for factors in _bump_factors(n_live):
            f = iter(factors)
            alt_polys = [tuple(x if _poly.is_zero(x) else float(x) * next(f) for x in p)
                         for p in polys]
            alt = _core(alt_polys[0], alt_polys[1:])[0]
            for v, w in zip(out, alt):
                if not ((math.isinf(v) and math.isinf(w)) or abs(w / v - 1.0) <= ERROR_TOL):
                    return True
        return False
    size = int(np.size(out[0]))
    live = [(i, j) for i, p in enumerate(polys) for j, x in enumerate(p) if not _poly.is_zero(x)]
    flat = np.stack([np.broadcast_to(polys[i][j], (size,)) for i, j in live])   # (coeffs, size)
    if dtype is None:
        factors = np.array(_bump_factors(len(live)))           # (patterns, coeffs)
    else:
        signs = np.asarray(_SIGNS[:, np.arange(len(live)) % _SIGNS.shape[1]], dtype=dtype)
        factors = 1 + signs * (8 * np.finfo(dtype).eps)
    bumped = (factors[:, :, None] * flat[None]).transpose(1, 0, 2).reshape(len(live), -1)
    rows = iter(bumped)
    alt_polys = [tuple(x if _poly.is_zero(x) else next(rows) for x in p) for p in polys]
    alt = _core(alt_polys[0], alt_polys[1:])[0]
    ref = np.stack([np.broadcast_to(v, (size,)) for v in out])[:, None, :]       # (K, 1, size)
    got = np.stack([np.broadcast_to(w, (n_pat * size,)) for w in alt]).reshape(len(out), n_pat, size)
    with np.errstate(invalid="ignore", divide="ignore"):
        same_inf = np.isinf(ref) & np.isinf(got)
        rel = np.where(same_inf, 0.0, np.abs(got / ref - 1.0))
    return np.any(~(rel <= ERROR_TOL), axis=(0, 1))


def _core(den, nums):
    """Variances, Routh stability and the smallest pivot over its scale (see variances_checked)."""
    den = list(_poly.trim(den))
    n1 = max([len(den)] + [len(b) for b in nums])
    den = [_value(x) for x in _poly.pad_front(den, n1)]
    nums = [[_value(x) for x in _poly.pad_front(b, n1)] for b in nums]
    lead = den[0]
    if np.ndim(lead) == 0:
        if lead == 0:
            return _drop_lead(den, nums)
        return _astrom_tuples(den, nums)
    zero = lead == 0
    if not zero.any():
        return _astrom_tuples(den, nums)
    if zero.all():
        return _drop_lead(den, nums)
    # Entries whose leading coefficient vanishes (a parameter at zero) have a
    # lower degree: evaluate them separately, then merge.
    shape = np.broadcast_shapes(*(np.shape(x) for x in den + [y for b in nums for y in b]))
    full = [np.broadcast_to(x, shape) for x in den]
    fulln = [[np.broadcast_to(y, shape) for y in b] for b in nums]
    out = [np.empty(shape) for _ in nums]
    stable, margin = np.empty(shape, bool), np.empty(shape)
    for mask in (~zero, zero):
        mask = np.broadcast_to(mask, shape)
        if not mask.any():
            continue
        sub_d = [x[mask] for x in full]
        sub_n = [[y[mask] for y in b] for b in fulln]
        res, st, m = _core(tuple(sub_d), [tuple(b) for b in sub_n])
        for o, r in zip(out, res):
            o[mask] = r
        stable[mask], margin[mask] = st, m
    return out, stable, margin


def _drop_lead(den, nums):
    """Leading coefficient zero: lower the degree; a numerator of full degree is unbounded."""
    if len(den) == 1:
        return [_where(b[0] == 0, 0.0, np.inf) for b in nums], True, np.inf
    feed = [b[0] != 0 for b in nums]
    res, stable, margin = _core(tuple(den[1:]), [tuple(b[1:]) for b in nums])
    return [_where(f, np.inf, r) for f, r in zip(feed, res)], stable, margin


def _astrom_tuples(a, bs):
    """Åström's recursion; a[0] != 0 everywhere, len(b) == len(a) for each b."""
    if all(type(x) is float for x in a) and all(type(y) is float for b in bs for y in b):
        return _astrom_scalar(a, bs)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _astrom_array(a, bs)


def _astrom_scalar(a, bs):
    """The recursion for one design in plain floats; stops at the first failing pivot
    (whose ratio to its scale is then returned as the margin)."""
    inf = math.inf
    n = len(a) - 1
    feed = [b[0] != 0 for b in bs]
    if n == 0:
        return [inf if f else 0.0 for f in feed], True, inf
    # the same factors as the batch route (one per power: 1/a0 ws^-i)
    a0inv = 1.0 / a[0]
    ws = _poly.power_of_two_root(abs(a[-1] * a0inv), n)     # exact, 1.0 for 0 or inf
    inv = 1.0 / ws
    fac = [a0inv]
    for i in range(n):
        fac.append(fac[-1] * inv)
    a = [1.0] + [x * f for x, f in zip(a[1:], fac[1:])]
    bs = [[y * f for y, f in zip(b[1:], fac[1:])] for b in bs]
    scale = [1.0] + [abs(x) for x in a[1:]]
    margin = inf
    totals = [0.0] * len(bs)
    for k in range(n, 0, -1):
        a1, s1 = a[1], scale[1]
        ratio = a1 / s1 if s1 > 0 else (0.0 if a1 == 0 else math.copysign(inf, a1))
        if ratio < margin:
            margin = ratio
        if not a1 > _PIVOT_RTOL * s1 or not math.isfinite(a1):
            return [inf] * len(bs), False, ratio
        alpha = a[0] / a1
        h = 0.5 / alpha
        betas = [b[0] / a1 for b in bs]
        for i, beta in enumerate(betas):
            totals[i] += beta * (beta * h)
        if k == 1:
            break
        aa = abs(alpha)
        for i in range(1, k - 1, 2):
            a[i + 1] -= alpha * a[i + 2]
            scale[i + 1] += aa * scale[i + 2]
        for b, beta in zip(bs, betas):
            for i in range(1, k - 1, 2):
                b[i + 1] -= beta * a[i + 2]
        a, scale = a[1:k + 1], scale[1:k + 1]
        bs = [b[1:k] for b in bs]
    return [inf if fd else t * ws for t, fd in zip(totals, feed)], True, margin


def _astrom_array(a, bs):
    n = len(a) - 1
    inf = float("inf")
    # A numerator of the denominator's degree: direct feedthrough, unbounded.
    feed = [b[0] != 0 for b in bs]
    bs = [b[1:] for b in bs]
    if n == 0:
        return [_where(f, inf, 0.0) for f in feed], True, inf
    # Normalization by a0 and frequency scaling s = ws s~ (root magnitudes near one) in one
    # factor per power: a~_i = a_i/a0 ws^-i, b~_j = b_j/a0 ws^-(j+1); the integral is ws
    # times that of a~, b~.
    # ws is a power of two (exact scaling, the same bits on every CPU; see
    # _poly.power_of_two_root), 1.0 where the ratio is 0 or not finite.
    a0inv = 1.0 / a[0]
    ws = _poly.power_of_two_root(abs(a[-1] * a0inv), n)
    inv = 1.0 / ws
    fac = [a0inv]
    for i in range(n):
        fac.append(fac[-1] * inv)
    a = [1.0] + [x * f for x, f in zip(a[1:], fac[1:])]
    bs = [[y * f for y, f in zip(b, fac[1:])] for b in bs]
    scale = [1.0] + [abs(x) for x in a[1:]]
    stable = True
    margin = inf
    totals = [0.0] * len(bs)
    for k in range(n, 0, -1):
        a1 = a[1]
        ratio = a1 / scale[1]
        ok = a1 > _PIVOT_RTOL * scale[1]
        if stable is True and np.all(ok):       # the common case: no entry has failed
            margin = np.minimum(margin, ratio)
            alpha = a[0] / a1
        else:
            # the smallest pivot over its scale, frozen at the first failing one
            margin = _where(stable, np.minimum(margin, ratio), margin)
            stable = stable & ok
            # once unstable, an entry's values no longer matter: keep them finite
            a1 = _where(stable, a1, 1.0)
            alpha = _where(stable, a[0], 1.0) / a1
        half_inv_alpha = 0.5 / alpha
        betas = [b[0] / a1 for b in bs]
        for i, beta in enumerate(betas):
            totals[i] = totals[i] + beta * (beta * half_inv_alpha)
        if k == 1:
            break
        abs_alpha = abs(alpha)
        new_a, new_s = [], []
        for i in range(k):
            if i % 2 and i + 2 <= k:
                new_a.append(a[i + 1] - alpha * a[i + 2])
                new_s.append(scale[i + 1] + abs_alpha * scale[i + 2])
            else:
                new_a.append(a[i + 1])
                new_s.append(scale[i + 1])
        new_bs = []
        for b, beta in zip(bs, betas):
            nb = []
            for i in range(k - 1):
                nb.append(b[i + 1] - beta * a[i + 2] if i % 2 else b[i + 1])
            new_bs.append(nb)
        a, scale, bs = new_a, new_s, new_bs
    if stable is True:
        stable = np.ones(np.shape(margin), bool) if np.ndim(margin) else True
    return [_where(f, inf, _where(stable, t * ws, inf)) for t, f in zip(totals, feed)], stable, margin


def variance_exact(car, values, road=None, digits=EXACT_DIGITS, *, cancel=False, weighting=None):
    """Output variances of one resolved design in high-precision arithmetic (the reference).

    The same model polynomials (:meth:`QuarterCar.polynomials`) are formed from the
    parameter values converted exactly to mpmath numbers, and Åström's recursion runs
    at `digits` decimal digits (with the same frequency scaling), so the result is exact
    to far beyond float64 for the float inputs given (a pivot below 10^-(digits - 10) of
    its scale counts as zero: marginal stability).

    Parameters
    ----------
    car : QuarterCar
    values : mapping
        Scalar output of :meth:`QuarterCar.resolve`.
    road : RoadModel, optional
    digits : int
        Working precision [decimal digits].
    cancel : bool
        Form the polynomials in float64 with the shared factors of parallel and
        series branches cancelled numerically (as the control path does), then run
        the recursion at `digits`: for a design whose uncancelled model has a
        common factor on the imaginary axis.
    weighting : {None, "Wk", "Wd", "We"}
        ISO 2631-1 weighting of the body acceleration (its float64 coefficients).

    Returns
    -------
    list of mpmath.mpf
        One variance per output of :data:`OUTPUTS` (``mpmath.inf`` where unbounded).

    Examples
    --------
    >>> import isd_control as isd
    >>> car = isd.get_layout("passive")
    >>> v = variance_exact(car, car.resolve(scalar=True))
    >>> float(v[0]) ** 0.5                   # RMS body acceleration [m/s^2]
    1.3217472...
    """
    cancel = check_flag("cancel", cancel)
    import mpmath
    road = road if road is not None else _DEFAULT_ROAD

    def build():
        if cancel:
            den, nums = car.polynomials({k: float(v) for k, v in values.items()}, road, exact=True,
                                        weighting=weighting)
            den = [x if _poly.is_zero(x) else mpmath.mpf(float(x)) for x in den]
            nums = [[x if _poly.is_zero(x) else mpmath.mpf(float(x)) for x in b] for b in nums]
            return den, nums
        mv = {k: mpmath.mpf(float(v)) for k, v in values.items()}
        return car.polynomials(mv, road, weighting=weighting)
    return variance_exact_polynomials(build, digits)


def variance_exact_polynomials(build, digits=EXACT_DIGITS):
    """Variances of polynomials built in high-precision arithmetic (the exact route's core).

    Parameters
    ----------
    build : callable
        ``build()`` returns (den, nums), formed from mpmath numbers; it is called inside
        the working precision, and again at three times the precision where a failing
        pivot is tiny but not zero.
    digits : int
        Working precision [decimal digits].

    Returns
    -------
    list of mpmath.mpf
        One variance per numerator (``mpmath.inf`` where unbounded).

    Examples
    --------
    >>> import mpmath
    >>> v = variance_exact_polynomials(lambda: ((mpmath.mpf(1), mpmath.mpf(2)), [(mpmath.mpf(3),)]))
    >>> float(v[0])                          # 9 / (2 * 2): 3/(s + 2) under unit white noise
    2.25
    """
    import mpmath
    with mpmath.workdps(int(digits)):
        den, nums = build()
        den = [mpmath.mpf(0) if _poly.is_zero(x) else x for x in den]
        nums = [[mpmath.mpf(0) if _poly.is_zero(x) else x for x in b] for b in nums]
        n1 = max([len(den)] + [len(b) for b in nums])
        den = [mpmath.mpf(0)] * (n1 - len(den)) + den
        nums = [[mpmath.mpf(0)] * (n1 - len(b)) + b for b in nums]
        tiny = mpmath.mpf(10) ** (10 - int(digits))
        out, pivot = _astrom_exact(den, nums, tiny)
    if pivot is not None and pivot != 0 and digits < 3 * EXACT_DIGITS:
        # a failing pivot that is tiny but not zero: decide it at three times the precision
        # (a structural zero, such as c = 0, is exactly 0 and stays unbounded)
        return variance_exact_polynomials(build, 3 * int(digits))
    return [+v for v in out]


def _astrom_exact(a, bs, tiny):
    """Åström's recursion on scalar high-precision numbers; inf where unbounded.

    Returns the variances and the failing pivot over its scale (None if all passed).
    """
    import mpmath
    while len(a) > 1 and a[0] == 0:          # a parameter at zero lowers the degree
        if any(b[0] != 0 for b in bs):
            feed = [b[0] != 0 for b in bs]
            rest, pivot = _astrom_exact(a[1:], [b[1:] for b in bs], tiny)
            return [mpmath.inf if f else r for f, r in zip(feed, rest)], pivot
        a, bs = a[1:], [b[1:] for b in bs]
    n = len(a) - 1
    feed = [b[0] != 0 for b in bs]
    if n == 0:
        return [mpmath.inf if f else mpmath.mpf(0) for f in feed], None
    a0 = a[0]
    a = [x / a0 for x in a]
    bs = [[y / a0 for y in b[1:]] for b in bs]
    # frequency scaling s = ws s~ (root magnitudes near one), as on the fast path
    ws = abs(a[-1]) ** (mpmath.mpf(1) / n) if a[-1] != 0 else mpmath.mpf(1)
    a = [x / ws ** i for i, x in enumerate(a)]
    bs = [[y / ws ** (j + 1) for j, y in enumerate(b)] for b in bs]
    scale = [abs(x) for x in a]
    totals = [mpmath.mpf(0)] * len(bs)
    for k in range(n, 0, -1):
        a1 = a[1]
        if not a1 > tiny * max(scale[1], tiny):
            return [mpmath.inf] * len(bs), (a1 / scale[1] if scale[1] else a1)
        alpha = a[0] / a1
        betas = [b[0] / a1 for b in bs]
        for i, beta in enumerate(betas):
            totals[i] += beta * beta / (2 * alpha)
        if k == 1:
            break
        new_a, new_s = [], []
        for i in range(k):
            if i % 2 and i + 2 <= k:
                new_a.append(a[i + 1] - alpha * a[i + 2])
                new_s.append(scale[i + 1] + abs(alpha) * scale[i + 2])
            else:
                new_a.append(a[i + 1])
                new_s.append(scale[i + 1])
        bs = [[b[i + 1] - beta * a[i + 2] if i % 2 else b[i + 1] for i in range(k - 1)]
              for b, beta in zip(bs, betas)]
        a, scale = new_a, new_s
    return [mpmath.inf if f else t * ws for f, t in zip(feed, totals)], None


#: Relative agreement below which a control-path variance is accepted without the exact route.
CONTROL_TOL = 1e-8


def _disagree(x, y, tol):
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if np.any(np.isinf(x) != np.isinf(y)) or np.any(np.isnan(x)):
        return True
    fin = np.isfinite(y)
    scale = np.maximum(np.abs(y[fin]), 1e-300)
    return bool(np.any(np.abs(x[fin] - y[fin]) > tol * scale))


def _control_checked(car, values, road, lyap_method, weighting=None):
    """The python-control variance of one design, never silently wrong.

    The state space and Lyapunov Gramian give the value; it is accepted when it agrees
    with the checked fast value to :data:`CONTROL_TOL`, else compared with the exact
    route: if it is off (or the Lyapunov solver failed), the exact value is returned with
    an :class:`isd_control.errors.AccuracyWarning`.
    """
    import warnings
    from .errors import AccuracyWarning
    try:
        A, B, C, D = car.statespace_matrices(values, road, weighting=weighting)
        v = h2_variance_statespace(A, B, C, D, lyap_method=lyap_method)
        failure = None
    except (ParameterError, ParameterTypeError):
        raise
    except Exception as exc:                # slycot's SlycotError, LinAlgError, ...
        v, failure = None, f"the Lyapunov solver failed ({type(exc).__name__}: {exc})"
    if v is not None:
        den, nums = car.polynomials(values, road, weighting=weighting)
        ref, suspect = variances_checked(den, nums)
        if not suspect and not _disagree(v, ref, CONTROL_TOL):
            return v
    exact = _exact_fallback(car, values, road, weighting)
    if v is not None and not _disagree(v, exact, CONTROL_TOL):
        return v
    if failure is None:
        with np.errstate(invalid="ignore", divide="ignore"):
            err = np.nanmax(np.abs(np.asarray(v) / exact - 1.0))
        failure = f"relative error {err:.1e} against the exact route"
    warnings.warn(f"method='control' is ill-conditioned for this design of {car.name!r} "
                  f"({failure}); returning the exact value", AccuracyWarning, stacklevel=3)
    return exact


def _exact_fallback(car, values, road, weighting=None):
    """The exact route for one design; where it finds the uncancelled model unbounded, the
    same with shared branch factors cancelled (finite there only if they were common)."""
    v = np.array([float(x) for x in variance_exact(car, values, road, weighting=weighting)])
    if np.any(np.isinf(v)):
        # only if cancelling shared branch factors really removes one (the degree drops)
        plain = len(_poly.trim(car.polynomials(values, road, weighting=weighting)[0]))
        cancelled = len(_poly.trim(car.polynomials(values, road, exact=True,
                                                   weighting=weighting)[0]))
        if cancelled < plain:
            w = np.array([float(x) for x in variance_exact(car, values, road, cancel=True,
                                                           weighting=weighting)])
            v = np.where(np.isinf(v) & np.isfinite(w), w, v)
    return v


#: A stable design whose smallest pivot over its scale is at least this needs no check.
_LEAN_SAFE = max(MARGIN_TOL, 1.0 / COND_SAFE)


def _lean_scalar(car, values, road, weighting=None):
    """The variances of one design on the car's compiled evaluator, where it applies and
    float64 vouches for them (else None: the general route decides)."""
    if not road.pole > 0.0:
        return None
    names, f = evaluator(car, weighting=weighting)
    args = [values[k] for k in names]
    if 0.0 in args:                       # a zero element changes the structure
        return None
    got = f(*args, road.pole, road.noise_gain)
    if got is None:                        # outside the common case (an unstable design, ...)
        return None
    var, margin = got
    if not margin >= MARGIN_TOL:           # sign of a pivot not decided in float64
        return None
    if margin < 1.0 / COND_SAFE:           # cancelling pivots: the rounding check, compiled
        bumped = evaluator(car, weighting=weighting, bumped=True)[1]
        for fb in _bump_factors(f.n_coefficients):
            alt = bumped(*args, road.pole, road.noise_gain, fb)
            if alt is None:
                return None
            for v, w in zip(var, alt[0]):
                if not (w == v or (v != 0.0 and abs(w / v - 1.0) <= ERROR_TOL)):
                    return None
    return var


def _vouched(car, fixed, varying, road, weighting):
    """Variances (3, m) of designs float64 cannot vouch for: the wider float where it can
    (:func:`_wide_recheck`), else the exact route, design by design."""
    m = len(next(iter(varying.values()))) if varying else 1
    if m == 0:
        return np.empty((len(OUTPUTS), 0))
    var = np.empty((len(OUTPUTS), m))
    todo = np.arange(m)
    if WIDE_FLOAT is not None:
        batch = {k: np.broadcast_to(x, (m,)) for k, x in fixed.items()}
        batch.update(varying)
        var, ok = _wide_recheck(car, batch, road, weighting)
        todo = todo[~ok]
    for j in todo:
        one = dict(fixed)
        one.update({k: float(v[j]) for k, v in varying.items()})
        var[:, j] = _exact_fallback(car, one, road, weighting)
    return var


def _one_design(car, values, road, weighting):
    """The fast method's variances of one design (floats): compiled where it applies, else
    the general route, each value vouched for (the wider float, then the exact route)."""
    var = _lean_scalar(car, values, road, weighting)
    if var is not None:
        return var
    den, nums = car.polynomials(values, road, weighting=weighting)
    var, suspect = variances_checked(den, nums)
    if suspect:
        var = [float(x) for x in _vouched(car, values, {}, road, weighting)[:, 0]]
    return var


def _compiled_chunk(car, fixed, varying, road, weighting):
    """A chunk of designs on the car's compiled batch evaluator.

    `fixed`: the values common to the chunk (floats); `varying`: the others (arrays of
    the chunk's length). Returns the variances (3, n), whether an entry's pivots are
    undecided and whether it needs the rounding check; None where the evaluator does not
    apply (a zero value, no low-cut road pole, an entry outside the common case).
    """
    if not varying or not road.pole > 0.0 or 0.0 in fixed.values():
        return None
    for v in varying.values():
        if not v.all():                        # a zero element changes the structure
            return None
    names, f = evaluator(car, varying, weighting=weighting)
    n = len(next(iter(varying.values())))
    out, margin = np.empty((len(OUTPUTS), n)), np.empty(n)
    args = [varying[k] if k in varying else fixed[k] for k in names]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        if f(*args, road.pole, road.noise_gain, out, margin, workspace(f.n_rows, n)) is None:
            return None
    near, check = _triage(True, margin)
    return out, near, check


def _recheck_compiled(car, fixed, varying, idx, out, road, weighting):
    """The rounding check of the entries `idx` on the compiled evaluator with perturbed
    coefficients (the same reruns as _moved, stacked); None where it does not apply."""
    n_pat = _SIGNS.shape[0]
    block = max(1, _CHUNK // n_pat)              # stacked reruns no longer than a chunk
    if idx.size > block:
        parts = [_recheck_compiled(car, fixed, varying, idx[i:i + block], out, road, weighting)
                 for i in range(0, idx.size, block)]
        return None if any(p is None for p in parts) else np.concatenate(parts)
    names, f = evaluator(car, varying, weighting=weighting, bumped=True)
    m = idx.size
    args = [np.tile(varying[k][idx], n_pat) if k in varying else fixed[k] for k in names]
    fb = np.repeat(np.array(_bump_factors(f.n_coefficients)).T, m, axis=1)   # (coeffs, n_pat m)
    alt, margin = np.empty((len(OUTPUTS), n_pat * m)), np.empty(n_pat * m)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        if f(*args, road.pole, road.noise_gain, alt, margin, workspace(f.n_rows, n_pat * m),
             fb) is None:
            return None
        ref = out[:, idx][:, None, :]
        got = alt.reshape(len(OUTPUTS), n_pat, m)
        rel = np.where(np.isinf(ref) & np.isinf(got), 0.0, np.abs(got / ref - 1.0))
    return np.any(~(rel <= ERROR_TOL), axis=(0, 1))


@functools.lru_cache(maxsize=64)
def _bump_factors(n):
    """The factors of the rounding check for n live coefficients (as in _moved)."""
    width = _SIGNS.shape[1]
    return [tuple(1.0 + signs[j % width] * _ULP8 for j in range(n)) for signs in _SIGN_LISTS]


def h2_rms(layout, params=None, road=None, *, method="fast", lyap_method=None, weighting=None):
    """RMS body acceleration, working space and tire load under the random road.

    Parameters
    ----------
    layout : str, Network, QuarterCar or HalfCar
        A registered layout name (``"passive"``, ``"series"``, ``"parallel"``
        or one added by :func:`register_layout`), a strut network, or a car; a
        :class:`isd_control.HalfCar` gives a :class:`isd_control.HalfCarRMS`
        (:func:`isd_control.halfcar.half_car_h2`, the wheelbase delay exact).
    params : mapping, optional
        The paper's symbols: ``ms``, ``mu`` [kg], ``k``, ``kt`` [N/m],
        ``c`` [N s/m], and the inerter either as ``b`` [kg] or as its
        geometry ``e``, ``p`` [m], ``m`` [kg], ``r`` [m]; scalars or arrays
        that broadcast (the result then has the broadcast shape). Missing
        keys take the layout's defaults (Tables 2-3 for the ISD layouts,
        c = 1000 N s/m for the passive one, inferred) and Table 1.
    road : RoadModel, optional
        Road model; default ISO 8608 class C at 20 m/s with the ISO gain.
    method : {"fast", "control", "exact"}
        ``"fast"``: batched numpy evaluation (Åström's recursion, the model compiled
        to straight-line code); a design for which float64 cannot vouch
        (:func:`variances_checked`) is recomputed in a wider float with the same
        checks (:data:`WIDE_FLOAT`, where numpy has one) or else on the exact route.
        ``"control"``: python-control state space and Lyapunov Gramian, one parameter
        set at a time, cross-checked (an ill-conditioned design gives the exact value
        and an ``AccuracyWarning``). ``"exact"``:
        the same polynomials in 60-digit arithmetic (:func:`variance_exact`),
        one design at a time, slow.
    lyap_method : {None, "slycot", "scipy"}
        Lyapunov solver for ``method="control"``.
    weighting : {None, "Wk", "Wd", "We"}
        Report the body acceleration frequency-weighted by ISO 2631-1
        (:func:`isd_control.weighting_filter`; Wk for vertical comfort), exactly: the
        filter appended to the model, on every method. The weighted acceleration is
        the body's at the strut (no seat model). The other outputs are unchanged.

    Returns
    -------
    RMSResult
        ``body_acceleration`` [m/s²], ``suspension_working_space`` [m],
        ``dynamic_tire_load`` [N]; ``inf`` where the variance is unbounded.

    Examples
    --------
    >>> import isd_control as isd
    >>> r = isd.h2_rms("series", {"e": 0.046, "c": 1317, "p": 0.015})
    >>> round(r.body_acceleration, 4), round(r.suspension_working_space, 5)
    (1.3067, 0.01199)
    >>> isd.h2_rms("passive", {"c": [500.0, 1000.0, 0.0]}).dynamic_tire_load.round(1)
    array([1220.4,  915.3,    inf])
    """
    car = as_vehicle(layout)
    if len(car.road_inputs) > 1:
        # one road, delayed at the later wheels: the exact Lyapunov + e^{Aτ} route
        from .delayed import delayed_h2
        if lyap_method is not None:
            raise ParameterError("lyap_method", lyap_method, f"the {car.kind} has fast (scipy) "
                                 "and control (control.lyap) methods only")
        car.check_weighting(weighting)
        return delayed_h2(car, params, road, method=method, weighting=weighting)
    if type(method) is not str or method not in _METHODS:
        check_choice("method", method, _METHODS)
    if lyap_method is not None:
        check_choice("lyap_method", lyap_method, (None, "slycot", "scipy"))
    if road is None:
        road = _DEFAULT_ROAD
    elif not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    w = check_weighting(weighting)
    if method == "fast" and road.pole > 0.0 and (params is None or type(params) is dict):
        # one design of plain floats, the common case: checks and model in one prepared call
        lean = lean_evaluator(car, tuple(params) if params else (), w)
        got = lean(params, road.pole, road.noise_gain) if lean is not None else None
        if got is not None and got[1] >= _LEAN_SAFE:
            var = got[0]
            return RMSResult.of_floats(math.sqrt(var[0]), math.sqrt(var[1]), math.sqrt(var[2]),
                                        car.name, w)
    values = car.resolve_floats(params) if params is None or type(params) is dict else None
    if values is None:
        values = car.resolve(params)
    if method == "fast" and all(type(v) is float for v in values.values()):
        var = _one_design(car, values, road, w)
        return RMSResult.of_floats(math.sqrt(var[0]), math.sqrt(var[1]), math.sqrt(var[2]),
                                    car.name, w)
    shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
    size = int(np.prod(shape))
    # values common to the batch stay floats (on the compiled route, in one-design dicts)
    fixed = {k: float(v) for k, v in values.items() if np.ndim(v) == 0}
    varying = {k: np.broadcast_to(v, shape).reshape(-1) for k, v in values.items()
               if k not in fixed}

    def design(i):
        one = dict(fixed)
        one.update({k: float(v[i]) for k, v in varying.items()})
        return one

    var = np.empty((len(OUTPUTS), size))
    if method == "exact":
        for i in range(size):
            var[:, i] = [float(x) for x in variance_exact(car, design(i), road, weighting=w)]
    elif method == "control":
        for i in range(size):
            var[:, i] = _control_checked(car, design(i), road, lyap_method, w)
    elif size <= _SMALL:
        # a few designs: one by one (numpy's cost per operation would outweigh the work)
        for i in range(size):
            var[:, i] = _one_design(car, design(i), road, w)
    else:
        for start in range(0, size, _CHUNK):
            stop = min(start + _CHUNK, size)
            n = stop - start
            chunk = {k: v[start:stop] for k, v in varying.items()}
            done = _compiled_chunk(car, fixed, chunk, road, w)
            if done is None:
                full = {k: np.broadcast_to(x, (n,)) for k, x in fixed.items()}
                full.update(chunk)
                den, nums = car.polynomials(full, road, weighting=w)
                out, suspect, check = variances_checked(den, nums, defer=True)
            else:
                out, suspect, check = done
            for i, v in enumerate(out):
                var[i, start:stop] = v
            suspect = np.array(np.broadcast_to(suspect, (n,)))
            idx = np.flatnonzero(np.broadcast_to(check, (n,)))
            if 0 < idx.size <= _FEW and road.pole > 0.0:
                # a few cancelling designs: the compiled one-design check, each
                for j in idx:
                    lean = _lean_scalar(car, design(start + j), road, w)
                    if lean is None:
                        suspect[j] = True
                    else:
                        var[:, start + j] = lean
            elif idx.size:
                if done is None:                   # the chunk's polynomials are at hand
                    moved = _recheck(den, nums, out, (idx,), (n,))
                else:
                    moved = _recheck_compiled(car, fixed, chunk, idx, var[:, start:stop], road, w)
                if moved is None:                  # the compiled reruns left the common case
                    sub = {k: np.broadcast_to(x, (idx.size,)) for k, x in fixed.items()}
                    sub.update({k: v[idx] for k, v in chunk.items()})
                    den, nums = car.polynomials(sub, road, weighting=w)
                    moved = _moved(den, nums, [v[idx] for v in var[:, start:stop]])
                suspect[idx] = moved
            bad = np.flatnonzero(suspect)
            var[:, start + bad] = _vouched(car, fixed, {k: v[bad] for k, v in chunk.items()},
                                           road, w)
    rms = np.sqrt(var)
    cols = [rms[i].reshape(shape) if shape else float(rms[i, 0]) for i in range(len(OUTPUTS))]
    return RMSResult(*cols, layout=car.name, method=method, weighting=w)
