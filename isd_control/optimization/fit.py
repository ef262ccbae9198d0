"""Device identification: a passive rational fit of a measured admittance.

The model is Y(s) = k0/s + b s + G(s) with k0 >= 0 (a static spring), b >= 0 (an
inertance at infinity) and G proper positive real of degree n in the port-Hamiltonian form
of :class:`~isd_control.optimization.bound.PositiveRealClass`: every candidate is passive,
so the fit is passive by construction (not enforced afterwards). The relative complex
misfit ``(Y_model(jω) - Y(jω)) / |Y(jω)|`` is minimized by scipy's least squares (trust region,
bounded) from a Sobol sample of starts; :func:`isd_control.realize` then builds a network
of springs, dampers and inerters for the fitted admittance.

Data that no passive device can give (Re Y(jω) below -5 % of ``|Y(jω)|`` somewhere: a passive
admittance has Re Y(jω) >= 0 at every frequency) is refused with the frequency named.
"""

from dataclasses import dataclass, field
import math

import numpy as np

from ..errors import MAX_STARTS, ParameterError, ParameterTypeError, check_count, check_seed
from .bound import B_MAX_LIMIT, PositiveRealClass

__all__ = ["AdmittanceFit", "fit_admittance", "PASSIVITY_TOL"]

#: Data with Re Y(jω) below this fraction of ``|Y(jω)|`` at some frequency is not from a passive
#: device (measurement noise of a few per cent stays above it).
PASSIVITY_TOL = 0.05


@dataclass(frozen=True)
class AdmittanceFit:
    """The result of :func:`fit_admittance`.

    Attributes
    ----------
    admittance : control.TransferFunction
        The fitted Y(s) [N s/m], positive real.
    degree : int
        Degree of its proper part G.
    static_stiffness : float
        k0 = lim s Y(s) [N/m].
    inertance : float
        b = lim Y(s)/s [kg].
    error : float
        RMS over the frequencies of the relative misfit ``|Y_fit - Y| / |Y|``.
    max_error : float
        Its largest value.
    theta : ndarray
        The parameters of the fit (the class's vector, then log k0).

    Examples
    --------
    >>> import numpy as np
    >>> w = np.logspace(0, 2, 20)
    >>> fit = fit_admittance(w, 1000.0 + 2.2e4 / (1j * w), degree=1)   # a spring and a damper
    >>> round(fit.static_stiffness), fit.error < 1e-6
    (22000, True)
    """

    admittance: object
    degree: int
    static_stiffness: float
    inertance: float
    error: float
    max_error: float
    theta: np.ndarray = field(repr=False)


def _data(frequency, response, kind):
    w = np.asarray(frequency, dtype=float)
    if w.ndim != 1 or w.size < 3:
        raise ParameterError("frequency", frequency, "must be a 1-D array of at least 3 frequencies [rad/s]")
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ParameterError("frequency", frequency, "must be finite and > 0 rad/s")
    try:
        y = np.asarray(response, dtype=complex)
    except (TypeError, ValueError):
        raise ParameterTypeError("response", response, "must be complex numbers") from None
    if y.shape != w.shape:
        raise ParameterError("response", response, f"must have the shape of frequency {w.shape}")
    if not np.all(np.isfinite(y)) or np.any(y == 0):
        raise ParameterError("response", response, "must be finite and nonzero")
    if kind == "dynamic_stiffness":               # K(jω) = jω Y(jω) [N/m]
        y = y / (1j * w)
    elif kind != "admittance":
        raise ParameterError("kind", kind, "must be 'admittance' or 'dynamic_stiffness'")
    return w, y


def fit_admittance(frequency, response, degree=2, *, kind="admittance", static_stiffness=True,
                   seed=0, starts=8):
    """A positive-real admittance fitted to a measured frequency response.

    Parameters
    ----------
    frequency : array_like
        Angular frequencies [rad/s], at least 3, > 0.
    response : array_like of complex
        The measured admittance Y(jω) [N s/m] (force over relative velocity), or the dynamic
        stiffness K(jω) = jω Y(jω) [N/m] with ``kind="dynamic_stiffness"``.
    degree : int
        Degree of the proper part G (1 to 4).
    kind : {"admittance", "dynamic_stiffness"}
    static_stiffness : bool
        Include a static spring k0/s (default True).
    seed : int
        Seed of the starts' Sobol sample.
    starts : int
        Least-squares starts.

    Returns
    -------
    AdmittanceFit

    Raises
    ------
    ParameterError
        Data no passive device gives (Re Y(jω) < -:data:`~isd_control.optimization.fit.PASSIVITY_TOL` ``|Y(jω)|``), bad
        frequencies or responses.

    Examples
    --------
    >>> import numpy as np, isd_control as isd
    >>> w = np.logspace(-1, 3, 60)
    >>> Y = isd.parallel(isd.Spring(2.2e4), isd.series(isd.Inerter(540.0), isd.Damper(1400.0))).admittance()
    >>> fit = fit_admittance(w, [complex(Y(1j * x)) for x in w], degree=1)
    >>> bool(fit.error < 1e-6)
    True
    """
    import control
    import scipy.optimize
    import scipy.stats
    w, y = _data(frequency, response, kind)
    bad = np.real(y) < -PASSIVITY_TOL * np.abs(y)
    if np.any(bad):
        i = int(np.argmin(np.real(y) / np.abs(y)))
        raise ParameterError("response", f"Re Y = {np.real(y[i]):.4g} N s/m at {w[i]:.4g} rad/s",
                             f"is not the response of a passive device: its real part is below "
                             f"-{PASSIVITY_TOL:g} of its magnitude there (a passive admittance has "
                             "Re Y(jω) >= 0 at every frequency)")
    seed = check_seed("seed", seed, generator=False)
    starts = check_count("starts", starts, 1, MAX_STARTS)
    # the class in units of the data: frequency at the data's geometric middle, admittance at
    # its median magnitude; b at most the data's |Y|/ω at the lowest frequency, times 100
    w_s = float(np.exp(np.mean(np.log(w))))
    y_s = float(np.median(np.abs(y)))
    b_max = min(B_MAX_LIMIT, 100.0 * float(np.max(np.abs(y) / w)))
    space = PositiveRealClass(check_count("degree", degree, 1, 4), b_max=b_max, omega_scale=w_s,
                              admittance_scale=y_s)
    k_scale = y_s * w_s
    lo, hi = (np.array(b, dtype=float) for b in zip(*space.bounds))
    if static_stiffness:
        lo, hi = np.append(lo, -30.0), np.append(hi, 10.0)     # log(k0 / (y_s ω_s))
    s = 1j * w
    weight = 1.0 / np.abs(y)

    def model(theta):
        num, den = space.polynomials(theta[:space.n_parameters])
        v = np.polyval(num, s) / np.polyval(den, s)
        if static_stiffness:
            v = v + k_scale * np.exp(theta[-1]) / s
        return v

    def residual(theta):
        with np.errstate(all="ignore"):
            r = (model(theta) - y) * weight
        r = np.where(np.isfinite(r), r, 1e6)
        return np.concatenate([r.real, r.imag])

    m = max(0, math.ceil(math.log2(starts)))
    sample = scipy.stats.qmc.Sobol(lo.size, seed=seed).random_base2(m)[:starts]
    best = None
    for u in sample:
        x0 = lo + u * (hi - lo)
        res = scipy.optimize.least_squares(residual, x0, bounds=(lo, hi), method="trf",
                                           x_scale="jac", max_nfev=100 * lo.size)
        if best is None or res.cost < best.cost:
            best = res
        if best.cost <= 1e-18 * w.size:           # exact to rounding: no start can do better
            break
    theta = best.x.copy()
    # an inertance at infinity whose share of |Y| stays below 1e-7 over the range is a leftover
    # of the search: set to exactly 0 (the fit's degree then the data's) where the misfit
    # stays within twice its value (or 1e-8)
    ib = space.n_parameters - 1
    if 0 < space.b_max * theta[ib] * np.max(w / np.abs(y)) < 1e-7:
        snapped = theta.copy()
        snapped[ib] = 0.0
        before, after = (float(np.sqrt(np.mean(residual(x) ** 2) * 2)) for x in (theta, snapped))
        if after <= max(2 * before, 1e-8):
            theta = snapped
    num, den = space.polynomials(theta[:space.n_parameters])
    nz = np.flatnonzero(num != 0)
    num = num[nz[0]:] if nz.size else np.zeros(1)
    Y = control.tf(num, den)
    k0 = k_scale * math.exp(theta[-1]) if static_stiffness else 0.0
    if static_stiffness:
        Y = Y + control.tf([k0], [1.0, 0.0])
    r = residual(theta)
    rel = np.abs(r[:w.size] + 1j * r[w.size:])
    return AdmittanceFit(Y, space.degree, float(k0), float(space.b_max * theta[space.n_parameters - 1]),
                         float(np.sqrt(np.mean(rel ** 2))), float(np.max(rel)), np.asarray(theta))
