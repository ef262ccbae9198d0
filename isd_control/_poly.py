"""Batched polynomial arithmetic on numpy coefficient arrays.

A polynomial is an array whose last axis holds its coefficients, highest
power first (the convention of :func:`numpy.polyval` and python-control);
leading axes are batch axes and broadcast like any numpy operation. This
module is the single arithmetic engine behind every admittance and every
quarter-car transfer function of the package, scalar or batched.
"""

import numpy as np

__all__ = ["as_poly", "polyadd", "polymul", "polyscale", "shift", "trailing_zeros",
           "drop_trailing", "strip_common_trailing_zeros", "common_root_factor",
           "exact_divide", "effective_degree"]


def as_poly(coefficients):
    """Return `coefficients` as a float array with at least one axis."""
    return np.atleast_1d(np.asarray(coefficients, dtype=float))


def _pad_front(p, n):
    """Left-pad the coefficient axis of `p` with zeros to length `n`."""
    extra = n - p.shape[-1]
    if extra <= 0:
        return p
    width = [(0, 0)] * (p.ndim - 1) + [(extra, 0)]
    return np.pad(p, width)


def polyadd(p, q):
    """Sum of two batched polynomials (coefficients aligned at the constant)."""
    p, q = as_poly(p), as_poly(q)
    n = max(p.shape[-1], q.shape[-1])
    return _pad_front(p, n) + _pad_front(q, n)


def polymul(p, q):
    """Product of two batched polynomials (a convolution along the last axis)."""
    p, q = as_poly(p), as_poly(q)
    n, m = p.shape[-1], q.shape[-1]
    batch = np.broadcast_shapes(p.shape[:-1], q.shape[:-1])
    out = np.zeros(batch + (n + m - 1,))
    # Loop over the shorter factor: orders here are small (below ~10), the
    # batch axes are large, so each step is one vectorized multiply-add.
    if n < m:
        p, q, n, m = q, p, m, n
    for j in range(m):
        out[..., j:j + n] += p * q[..., j:j + 1]
    return out


def polyscale(p, factor):
    """Multiply a batched polynomial by a batched scalar `factor`."""
    return as_poly(p) * np.asarray(factor, dtype=float)[..., None]


def shift(p, power):
    """Multiply by s**power (append `power` zero coefficients)."""
    p = as_poly(p)
    width = [(0, 0)] * (p.ndim - 1) + [(0, power)]
    return np.pad(p, width)


def strip_common_trailing_zeros(polys, structure=None):
    """Cancel the factor s**j common to several batched polynomials.

    Parameters
    ----------
    polys : sequence of ndarray
        Polynomials sharing the cancellation (numerator(s) and denominator).
    structure : int or None
        Flattened batch index of the entry that decides which trailing zeros
        are structural (an entry with generic parameter values). ``None``
        cancels the zeros common to every entry of the batch.

    Returns
    -------
    list of ndarray
        The polynomials divided by s**j.
    """
    j = trailing_zeros(polys, structure)
    return [drop_trailing(p, j) for p in polys]


def effective_degree(p):
    """Degree of each polynomial of a batch, ignoring leading zeros (-1 for 0)."""
    p = as_poly(p)
    nonzero = p != 0.0
    n = p.shape[-1]
    first = np.argmax(nonzero, axis=-1)
    return np.where(nonzero.any(axis=-1), n - 1 - first, -1)


def trailing_zeros(polys, structure=None):
    """Number of trailing zero coefficients common to `polys` (a factor s**j).

    `structure` is as for :func:`strip_common_trailing_zeros`; at least one
    coefficient of each polynomial is always kept.
    """
    polys = [as_poly(p) for p in polys]
    j = 0
    while all(p.shape[-1] > j + 1 for p in polys):
        cols = [p[..., p.shape[-1] - 1 - j] for p in polys]
        if structure is None:
            zero = all(bool(np.all(c == 0.0)) for c in cols)
        else:
            zero = all(bool(np.reshape(c, -1)[structure] == 0.0) for c in cols)
        if not zero:
            break
        j += 1
    return j


def drop_trailing(p, j):
    """Divide by s**j, given that the last `j` coefficients are zero."""
    p = as_poly(p)
    return p if j == 0 else p[..., :p.shape[-1] - j]


def common_root_factor(p, q, rtol=1e-8):
    """Monic polynomial of the roots that two 1-D polynomials share (roots at 0 excluded).

    Roots are paired when they agree within `rtol` relative to their
    magnitude; each polynomial is assumed to have simple roots there, so
    that its roots are accurate to about machine precision.

    Returns
    -------
    ndarray
        Coefficients of the common factor (``[1.0]`` when there is none).
    """
    p, q = np.trim_zeros(as_poly(p), "f"), np.trim_zeros(as_poly(q), "f")
    if p.size < 2 or q.size < 2:
        return np.ones(1)
    zp, zq = np.roots(p), np.roots(q)
    free = np.ones(zq.size, bool)
    shared = []
    for z in zp:
        if z == 0:
            continue
        dist = np.where(free, np.abs(zq - z), np.inf)
        j = int(np.argmin(dist))
        if dist[j] <= rtol * abs(z):
            free[j] = False
            shared.append(0.5 * (z + zq[j]))
    if not shared:
        return np.ones(1)
    return np.real(np.poly(shared))


def exact_divide(p, g):
    """Quotient of the 1-D polynomial `p` by its factor `g` (remainder discarded)."""
    if g.size == 1:
        return as_poly(p)
    return np.atleast_1d(np.polydiv(as_poly(p), g)[0])
