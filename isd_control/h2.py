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

from dataclasses import dataclass
import math

import numpy as np

from . import _poly
from .errors import ParameterError, ParameterTypeError, check_choice
from .layouts import as_car
from .quarter_car import OUTPUT_UNITS, OUTPUTS
from .road import RoadModel

__all__ = ["RMSResult", "h2_rms", "h2_variance_statespace", "h2_variance_polynomial",
           "variance_from_polynomials"]

_CHUNK = 1 << 16
_DEFAULT_ROAD = RoadModel()
_METHODS = ("fast", "control")


@dataclass(frozen=True)
class RMSResult:
    """RMS responses of a quarter car under a random road.

    Attributes
    ----------
    body_acceleration : float or ndarray
        RMS of the sprung-mass acceleration [m/s²].
    suspension_working_space : float or ndarray
        RMS of z_s - z_u [m].
    dynamic_tire_load : float or ndarray
        RMS of kt (z_u - z_r) [N].
    layout : str
        Name of the layout evaluated.
    method : str
        ``"fast"`` or ``"control"``.

    Examples
    --------
    >>> import isd_control as isd
    >>> r = isd.h2_rms("passive")
    >>> round(r.as_dict()["dynamic_tire_load"], 1), r.as_array().shape
    (915.3, (3,))
    """

    body_acceleration: object
    suspension_working_space: object
    dynamic_tire_load: object
    layout: str = ""
    method: str = ""

    def as_dict(self):
        """The three RMS values keyed by :data:`isd_control.OUTPUTS`."""
        return {name: getattr(self, name) for name in OUTPUTS}

    def as_array(self):
        """The three RMS values stacked on a last axis of size 3."""
        return np.stack([np.asarray(getattr(self, n), dtype=float) for n in OUTPUTS], axis=-1)

    def __repr__(self):
        parts = []
        for name in OUTPUTS:
            v = getattr(self, name)
            txt = f"{v:.6g}" if np.ndim(v) == 0 else f"array{np.shape(v)}"
            parts.append(f"{name}={txt} {OUTPUT_UNITS[name]}")
        return f"RMSResult({self.layout!r}: " + ", ".join(parts) + ")"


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
    """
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
    for mask in (~zero, zero):
        mask = np.broadcast_to(mask, shape)
        if not mask.any():
            continue
        sub_d = [x[mask] for x in full]
        sub_n = [[y[mask] for y in b] for b in fulln]
        res = variance_from_polynomials(tuple(sub_d), [tuple(b) for b in sub_n])
        for o, r in zip(out, res):
            o[mask] = r
    return out


def _drop_lead(den, nums):
    """Leading coefficient zero: lower the degree; a numerator of full degree is unbounded."""
    if len(den) == 1:
        return [_where(b[0] == 0, 0.0, np.inf) for b in nums]
    feed = [b[0] != 0 for b in nums]
    res = variance_from_polynomials(tuple(den[1:]), [tuple(b[1:]) for b in nums])
    return [_where(f, np.inf, r) for f, r in zip(feed, res)]


def _astrom_tuples(a, bs):
    """Åström's recursion; a[0] != 0 everywhere, len(b) == len(a) for each b."""
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _astrom_body(a, bs)


def _astrom_body(a, bs):
    n = len(a) - 1
    inf = float("inf")
    # A numerator of the denominator's degree: direct feedthrough, unbounded.
    feed = [b[0] != 0 for b in bs]
    bs = [b[1:] for b in bs]
    if n == 0:
        return [_where(f, inf, 0.0) for f in feed]
    a0 = a[0]
    a = [x / a0 for x in a]
    bs = [[y / a0 for y in b] for b in bs]
    # Frequency scaling s = ws s~ brings the root magnitudes near one:
    # a~_i = a_i ws^-i, b~_j = b_j ws^-(j+1); the integral is ws times that of a~, b~.
    ws = abs(a[-1]) ** (1.0 / n)
    ws = _where(ws > 0, ws, 1.0)
    inv = 1.0 / ws
    f = 1.0
    for i in range(n + 1):
        a[i] = a[i] * f
        if i < n:
            for b in bs:
                b[i] = b[i] * f * inv
        f = f * inv
    scale = [abs(x) for x in a]
    stable = True
    totals = [0.0] * len(bs)
    for k in range(n, 0, -1):
        a1 = a[1]
        stable = stable & (a1 > _PIVOT_RTOL * scale[1])
        # Once unstable, an entry's values no longer matter: keep them finite.
        a1 = _where(stable, a1, 1.0)
        alpha = _where(stable, a[0], 1.0) / a1
        half_inv_alpha = 0.5 / alpha
        betas = [b[0] / a1 for b in bs]
        for i, beta in enumerate(betas):
            totals[i] = totals[i] + beta * beta * half_inv_alpha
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
        new_bs = []
        for b, beta in zip(bs, betas):
            nb = []
            for i in range(k - 1):
                nb.append(b[i + 1] - beta * a[i + 2] if i % 2 else b[i + 1])
            new_bs.append(nb)
        a, scale, bs = new_a, new_s, new_bs
    return [_where(f, inf, _where(stable, t * ws, inf)) for t, f in zip(totals, feed)]


def h2_rms(layout, params=None, road=None, *, method="fast", lyap_method=None):
    """RMS body acceleration, working space and tire load under the random road.

    Parameters
    ----------
    layout : str, Network or QuarterCar
        A registered layout name (``"passive"``, ``"series"``, ``"parallel"``
        or one added by :func:`register_layout`), a strut network, or a car.
    params : mapping, optional
        The paper's symbols: ``ms``, ``mu`` [kg], ``k``, ``kt`` [N/m],
        ``c`` [N s/m], and the inerter either as ``b`` [kg] or as its
        geometry ``e``, ``p`` [m], ``m`` [kg], ``r`` [m]; scalars or arrays
        that broadcast (the result then has the broadcast shape). Missing
        keys take the layout's defaults (Tables 2-3 for the ISD layouts,
        c = 1000 N s/m for the passive one, inferred) and Table 1.
    road : RoadModel, optional
        Road model; default ISO 8608 class C at 20 m/s with the ISO gain.
    method : {"fast", "control"}
        ``"fast"``: batched numpy evaluation (Åström's recursion).
        ``"control"``: python-control state space and Lyapunov Gramian, one
        parameter set at a time (the reference).
    lyap_method : {None, "slycot", "scipy"}
        Lyapunov solver for ``method="control"``.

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
    car = as_car(layout)
    check_choice("method", method, _METHODS)
    check_choice("lyap_method", lyap_method, (None, "slycot", "scipy"))
    if road is None:
        road = _DEFAULT_ROAD
    elif not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    values = car.resolve(params)
    if method == "fast" and all(type(v) is float for v in values.values()):
        den, nums = car.polynomials(values, road)
        var = variance_from_polynomials(den, nums)
        return RMSResult(*[math.sqrt(v) for v in var], layout=car.name, method=method)
    if all(type(v) is float for v in values.values()):
        shape, size, flat = (), 1, {k: [v] for k, v in values.items()}
    else:
        shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
        size = int(np.prod(shape))
        flat = {k: np.broadcast_to(v, shape).reshape(-1) for k, v in values.items()}
    var = np.empty((size, len(OUTPUTS)))
    if method == "control":
        for i in range(size):
            A, B, C, D = car.statespace_matrices({k: v[i] for k, v in flat.items()}, road)
            var[i] = h2_variance_statespace(A, B, C, D, lyap_method=lyap_method)
    else:
        for start in range(0, size, _CHUNK):
            stop = min(start + _CHUNK, size)
            chunk = {k: v[start:stop] for k, v in flat.items()}
            den, nums = car.polynomials(chunk, road)
            for i, v in enumerate(variance_from_polynomials(den, nums)):
                var[start:stop, i] = v
    rms = np.sqrt(var).reshape(shape + (len(OUTPUTS),))
    cols = [rms[..., i] if shape else float(rms[i]) for i in range(len(OUTPUTS))]
    return RMSResult(*cols, layout=car.name, method=method)
