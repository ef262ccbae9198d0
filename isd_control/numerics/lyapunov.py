"""The python-control route: the state space and its Lyapunov Gramian (``method="control"``).

The quarter car's state space (:meth:`QuarterCar.statespace_matrices`) and the
controllability Gramian from :func:`control.lyap` (slycot's SB03MD where installed, scipy
otherwise): one design at a time, each value cross-checked against the checked fast value
and, where they disagree, the exact route (never trusted blindly).
"""

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from .exact import exact_fallback
from .recursion import variances_checked

__all__ = ["h2_variance_statespace", "CONTROL_TOL", "control_checked", "disagree"]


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


#: Relative agreement below which a control-path variance is accepted without the exact route.
CONTROL_TOL = 1e-8


def disagree(x, y, tol):
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if np.any(np.isinf(x) != np.isinf(y)) or np.any(np.isnan(x)):
        return True
    fin = np.isfinite(y)
    scale = np.maximum(np.abs(y[fin]), 1e-300)
    return bool(np.any(np.abs(x[fin] - y[fin]) > tol * scale))


def control_checked(car, values, road, lyap_method, weighting=None):
    """The python-control variance of one design, never silently wrong.

    The state space and Lyapunov Gramian give the value; it is accepted when it agrees
    with the checked fast value to :data:`CONTROL_TOL`, else compared with the exact
    route: if it is off (or the Lyapunov solver failed), the exact value is returned with
    an :class:`isd_control.errors.AccuracyWarning`.
    """
    import warnings

    from ..errors import AccuracyWarning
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
        if not suspect and not disagree(v, ref, CONTROL_TOL):
            return v
    exact = exact_fallback(car, values, road, weighting)
    if v is not None and not disagree(v, exact, CONTROL_TOL):
        return v
    if failure is None:
        with np.errstate(invalid="ignore", divide="ignore"):
            err = np.nanmax(np.abs(np.asarray(v) / exact - 1.0))
        failure = f"relative error {err:.1e} against the exact route"
    warnings.warn(f"method='control' is ill-conditioned for this design of {car.name!r} "
                  f"({failure}); returning the exact value", AccuracyWarning, stacklevel=3)
    return exact
