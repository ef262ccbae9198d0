"""The exact route: the same model polynomials and Åström's recursion in mpmath.

The parameter values are converted exactly to mpmath numbers and the recursion runs at
:data:`EXACT_DIGITS` decimal digits (60; three times that where a failing pivot is tiny
but not zero): the reference every float route is checked against, written apart from
the float recursion of :mod:`isd_control.numerics.recursion` so that it is an independent route.
"""

import numpy as np

from .. import _poly
from ..errors import check_flag
from ..models.road import RoadModel

__all__ = ["EXACT_DIGITS", "REALIZATION_DIGITS", "variance_exact", "variance_exact_polynomials",
           "astrom_exact", "exact_fallback", "statespace_variances_exact"]

_DEFAULT_ROAD = RoadModel()


#: Working precision of ``method="exact"`` [decimal digits].
EXACT_DIGITS = 60


def variance_exact(car, values, road=None, digits=EXACT_DIGITS, *, cancel=False, weighting=None):
    """Output variances of one resolved design in high-precision arithmetic (the reference).

    The same model polynomials (:meth:`~isd_control.QuarterCar.polynomials`) are formed from the
    parameter values converted exactly to mpmath numbers, and Åström's recursion runs
    at `digits` decimal digits (with the same frequency scaling), so the result is exact
    to far beyond float64 for the float inputs given (a pivot below 10^-(digits - 10) of
    its scale counts as zero: marginal stability).

    Parameters
    ----------
    car : QuarterCar
    values : mapping
        Scalar output of :meth:`~isd_control.QuarterCar.resolve`.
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
        One variance per output of :data:`~isd_control.OUTPUTS` (``mpmath.inf`` where unbounded).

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
    return variance_exact_polynomials(build, digits + _spread_digits(values))


def _spread_digits(values):
    """Extra digits for parameters spanning many decades: their products are summed in the
    model's coefficients, so a damper of 1e-60 N s/m beside a tire of 2e5 N/m needs 65 more
    digits than the working precision for its terms not to vanish (c = 1e-60 was unbounded
    at 60 digits, where the variance is finite)."""
    mags = [abs(float(v)) for v in values.values() if np.ndim(v) == 0 and float(v) != 0.0]
    if len(mags) < 2:
        return 0
    return int(np.ceil(np.log10(max(mags)) - np.log10(min(mags))))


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
        out, pivot = astrom_exact(den, nums, tiny)
    if pivot is not None and pivot != 0 and digits < 3 * EXACT_DIGITS:
        # a failing pivot that is tiny but not zero: decide it at three times the precision
        # (a structural zero, such as c = 0, is exactly 0 and stays unbounded)
        return variance_exact_polynomials(build, 3 * int(digits))
    return [+v for v in out]


def astrom_exact(a, bs, tiny):
    """Åström's recursion on scalar high-precision numbers; inf where unbounded.

    Returns the variances and the failing pivot over its scale (None if all passed).
    """
    import mpmath
    while len(a) > 1 and a[0] == 0:          # a parameter at zero lowers the degree
        if any(b[0] != 0 for b in bs):
            feed = [b[0] != 0 for b in bs]
            rest, pivot = astrom_exact(a[1:], [b[1:] for b in bs], tiny)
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


def exact_fallback(car, values, road, weighting=None):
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


#: Working precision of :func:`statespace_variances_exact` [decimal digits]: the rounding of
#: its eigendecomposition, amplified by the cancellation of the variance's terms (up to
#: 1e13 for the stiffest designs float64 refuses) and by cond(V), stays far below float64's.
REALIZATION_DIGITS = 40


def statespace_variances_exact(A, B, Cs, delays, digits=REALIZATION_DIGITS):
    """Var of Σ_j C_j x(t - τ_j) per output row, x' = A x + B w, in high precision: the
    route a delayed-road vehicle's design takes where float64 cannot vouch for the
    balanced Lyapunov solution (its terms cancel).

    The entries are taken exactly as the floats given; A = V Λ V⁻¹ in `digits`-digit
    arithmetic (mpmath's eig), the Lyapunov solution X = V X̃ Vᴴ with
    X̃_ij = -(V⁻¹B Bᴴ V⁻ᴴ)_ij / (λ_i + conj λ_j), and the delay exact,
    e^{Aτ} X = V e^{Λτ} X̃ Vᴴ:

        Var = Σ_j C_j X C_jᵀ + 2 Σ_{j<m} C_j e^{A(τ_m - τ_j)} X C_mᵀ.

    Parameters
    ----------
    A, B : ndarray
        The realization (B one column per independent unit white noise).
    Cs : list of ndarray
        One output matrix per delay (the same rows).
    delays : sequence of float
        τ_j [s], nondecreasing.
    digits : int
        Working precision [decimal digits].

    Returns
    -------
    ndarray
        One variance per row (float64); ``inf`` where A is not stable.

    Examples
    --------
    >>> import numpy as np
    >>> A, B = np.array([[-2.0]]), np.array([[1.0]])
    >>> float(statespace_variances_exact(A, B, [np.array([[1.0]])], [0.0])[0])  # 1/(2·2)
    0.25
    """
    import mpmath
    k = Cs[0].shape[0]
    with mpmath.workdps(digits):
        lam, V = mpmath.eig(mpmath.matrix(np.asarray(A, dtype=float).tolist()))
        n = len(lam)
        if not all(x.real < 0 for x in lam):
            return np.full(k, np.inf)
        Vi = mpmath.inverse(V)
        Bt = Vi * mpmath.matrix(np.asarray(B, dtype=float).tolist())
        Q = Bt * Bt.transpose_conj()
        Xt = mpmath.matrix(n, n)
        for i in range(n):
            for j in range(n):
                Xt[i, j] = -Q[i, j] / (lam[i] + mpmath.conj(lam[j]))
        Ct = [mpmath.matrix(np.asarray(C, dtype=float).tolist()) * V for C in Cs]
        out = np.empty(k)
        for r in range(k):
            total = mpmath.mpf(0)
            for j in range(len(Cs)):
                for m in range(j, len(Cs)):
                    grow = [mpmath.exp(x * (delays[m] - delays[j])) for x in lam]
                    left = [Ct[j][r, a] * grow[a] for a in range(n)]
                    right = [mpmath.conj(Ct[m][r, b]) for b in range(n)]
                    term = mpmath.fsum(left[a] * Xt[a, b] * right[b]
                                       for a in range(n) for b in range(n)).real
                    total += term if m == j else 2 * term
            out[r] = float(total)
    return out

