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

import numpy as np

from .errors import ParameterError, ParameterTypeError
from .layouts import as_car
from .quarter_car import OUTPUT_UNITS, OUTPUTS
from .road import RoadModel

__all__ = ["RMSResult", "h2_rms", "h2_variance_statespace", "h2_variance_polynomial"]

_CHUNK = 1 << 16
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
    n1 = max(den.shape[-1], nums.shape[-1])
    den = np.broadcast_to(_pad(den, n1), batch + (n1,)).reshape(-1, n1)
    K = nums.shape[-2]
    nums = np.broadcast_to(_pad(nums, n1), batch + (K, n1)).reshape(-1, K, n1)
    out = np.full((den.shape[0], K), np.inf)
    nz = den != 0.0
    lead = np.where(nz.any(axis=1), np.argmax(nz, axis=1), n1)
    for L in np.unique(lead):
        idx = np.nonzero(lead == L)[0]
        if L >= n1 - 1:            # zero or constant denominator
            ok = ~np.any(nums[idx] != 0.0, axis=-1)
            out[idx] = np.where(ok & (L == n1 - 1), 0.0, np.inf)
            continue
        a = den[idx, L:]
        b = nums[idx, :, L + 1:]
        improper = np.any(nums[idx, :, :L + 1] != 0.0, axis=-1)
        res = _astrom(a, b)
        out[idx] = np.where(improper, np.inf, res)
    return out.reshape(batch + (K,))


def _pad(p, n):
    extra = n - p.shape[-1]
    if extra <= 0:
        return p
    return np.pad(p, [(0, 0)] * (p.ndim - 1) + [(extra, 0)])


def _astrom(a, b):
    """Åström's recursion for a (M, n+1) with a0 != 0 and b (M, K, n)."""
    n = a.shape[1] - 1
    b = b / a[:, :1, None]
    a = a / a[:, :1]
    # Frequency scaling s = ws s~ brings the root magnitudes near one:
    # a~_i = a_i ws^-i, b~_j = b_j ws^-(j+1), and the integral is ws times that of a~, b~.
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ws = np.abs(a[:, -1]) ** (1.0 / n)
    ws = np.where(np.isfinite(ws) & (ws > 0), ws, 1.0)
    powers = np.arange(n + 1, dtype=float)
    a = a * ws[:, None] ** -powers[None, :]
    b = b * ws[:, None, None] ** -(powers[None, None, :n] + 1.0)
    return _astrom_normalized(a, b, ws)


#: Relative size below which a Routh pivot counts as zero: its sign is then
#: not decided by the arithmetic (a marginally stable car, c = 0 say).
_PIVOT_RTOL = 1e-13


def _astrom_normalized(a, b, ws):
    M, n1 = a.shape
    total = np.zeros(b.shape[:2])
    stable = np.ones(M, dtype=bool)
    # Running bound on the magnitude of the terms each coefficient was formed
    # from, so that a pivot lost to cancellation is recognised as zero.
    scale = np.abs(a)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k in range(n1 - 1, 0, -1):
            a0, a1 = a[:, 0], a[:, 1]
            stable &= a1 > _PIVOT_RTOL * scale[:, 1]
            alpha = a0 / a1
            beta = b[:, :, 0] / a1[:, None]
            total += beta**2 / (2.0 * alpha[:, None])
            if k == 1:
                break
            zeros = np.zeros((M, 1))
            apad = np.concatenate([a, zeros], axis=1)
            spad = np.concatenate([scale, zeros], axis=1)
            cnt = k // 2
            new_a = apad[:, 1:k + 1].copy()
            new_a[:, 1:2 * cnt:2] -= alpha[:, None] * apad[:, 3:3 + 2 * cnt:2]
            new_s = spad[:, 1:k + 1].copy()
            new_s[:, 1:2 * cnt:2] += np.abs(alpha)[:, None] * spad[:, 3:3 + 2 * cnt:2]
            cntb = (k - 1) // 2
            new_b = b[:, :, 1:].copy()
            new_b[:, :, 1:1 + 2 * cntb:2] -= beta[:, :, None] * a[:, None, 3:3 + 2 * cntb:2]
            a, b, scale = new_a, new_b, new_s
    total = total * ws[:, None]
    return np.where(stable[:, None] & np.isfinite(total), total, np.inf)


def _probe(names):
    """Generic positive values: zeros of the coefficients there are structural."""
    return {name: 1.0 + 0.6180339887498949 * (i + 1) for i, name in enumerate(sorted(names))}


def h2_rms(layout, params=None, road=None, *, method="fast", lyap_method=None):
    """RMS body acceleration, working space and tyre load under the random road.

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
    if method not in _METHODS:
        raise ParameterError("method", method, f"must be one of {_METHODS}")
    if road is None:
        road = RoadModel()
    elif not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    values = car.resolve(params)
    shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
    size = int(np.prod(shape))
    flat = {k: np.broadcast_to(v, shape).reshape(-1) for k, v in values.items()}
    var = np.empty((size, len(OUTPUTS)))
    if method == "control":
        for i in range(size):
            A, B, C, D = car._matrices({k: v[i] for k, v in flat.items()}, road, "noise")
            var[i] = h2_variance_statespace(A, B, C, D, lyap_method=lyap_method)
    else:
        probe = _probe(flat)
        for start in range(0, size, _CHUNK):
            stop = min(start + _CHUNK, size)
            chunk = {k: np.append(v[start:stop], probe[k]) for k, v in flat.items()}
            den, nums = car.polynomials(chunk, road, structure=-1)
            var[start:stop] = h2_variance_polynomial(den, nums)[:-1]
    rms = np.sqrt(var).reshape(shape + (len(OUTPUTS),))
    cols = [rms[..., i] if shape else float(rms[i]) for i in range(len(OUTPUTS))]
    return RMSResult(*cols, layout=car.name, method=method)
