"""Polynomial arithmetic on coefficient tuples whose entries are scalars or arrays.

A polynomial is a tuple of coefficients, highest power first (the
convention of :func:`numpy.polyval` and python-control). Each coefficient is
a float (one parameter set), a numpy array (a batch of parameter sets, all
coefficients broadcasting together), or the int ``0``, which marks a
*structural* zero: a coefficient that is zero whatever the parameter values
(from the 1/s of a spring, say). Structural zeros are folded away by the
arithmetic, so common factors of s can be cancelled exactly and the same
code runs at Python-float speed for one parameter set and at numpy speed for
a million. This is the single arithmetic engine behind every admittance and
every quarter-car transfer function of the package.
"""

import math

import numpy as np

__all__ = ["Z", "is_zero", "polyadd", "polymul", "polyscale", "shift", "trailing_zeros",
           "drop_trailing", "trim", "to_array", "common_root_factor",
           "exact_divide", "pad_front", "power_of_two_root", "array_add", "array_mul"]

#: The structural zero coefficient.
Z = 0


def is_zero(x):
    """True for the structural zero (an int 0), False for any value, even 0.0."""
    return type(x) is int


def _add(x, y):
    if type(x) is int:
        return y
    if type(y) is int:
        return x
    return x + y


def _mul(x, y):
    if type(x) is int or type(y) is int:
        return Z
    return x * y


def pad_front(p, n):
    """Prepend structural zeros to length `n`."""
    return (Z,) * (n - len(p)) + tuple(p)


def polyadd(p, q):
    """Sum of two polynomials (aligned at the constant term)."""
    if len(p) < len(q):
        p, q = q, p
    d = len(p) - len(q)
    return tuple(p[:d]) + tuple(_add(x, y) for x, y in zip(p[d:], q))


def polymul(p, q):
    """Product of two polynomials."""
    out = [Z] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        if type(x) is int:
            continue
        for j, y in enumerate(q):
            if type(y) is not int:
                out[i + j] = _add(out[i + j], x * y)
    return tuple(out)


def polyscale(p, factor):
    """Multiply every coefficient by `factor` (a scalar or a batch array)."""
    return tuple(x if type(x) is int else x * factor for x in p)


def shift(p, power):
    """Multiply by s**power."""
    return tuple(p) + (Z,) * power


def trim(p):
    """Drop leading structural zeros (keeping at least one coefficient)."""
    i = 0
    while i < len(p) - 1 and type(p[i]) is int:
        i += 1
    return tuple(p[i:])


def trailing_zeros(polys):
    """Number of trailing structural zeros common to all `polys` (at least one
    coefficient of each is kept)."""
    j = 0
    while all(len(p) > j + 1 and type(p[len(p) - 1 - j]) is int for p in polys):
        j += 1
    return j


def drop_trailing(p, j):
    """Divide by s**j, given that the last `j` coefficients are structural zeros."""
    return tuple(p) if j == 0 else tuple(p[:len(p) - j])


def to_array(p, batch_shape=None):
    """Coefficients as an ndarray with the coefficient axis last."""
    cols = [np.asarray(0.0 if type(x) is int else x, dtype=float) for x in p]
    shape = np.broadcast_shapes(*(c.shape for c in cols)) if batch_shape is None else batch_shape
    return np.stack([np.broadcast_to(c, shape) for c in cols], axis=-1)


def common_root_factor(p, q, rtol=1e-8):
    """Monic polynomial of the roots two scalar polynomials share (zero roots excluded).

    Roots are paired when they agree within `rtol` relative to their
    magnitude; each polynomial is assumed to have simple roots there, so that
    its roots are accurate to about machine precision.

    Returns
    -------
    ndarray
        Coefficients of the common factor (``[1.0]`` when there is none).
    """
    p = np.trim_zeros(to_array(p), "f")
    q = np.trim_zeros(to_array(q), "f")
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
    """Quotient of the scalar polynomial `p` by its factor `g` (remainder discarded)."""
    if g.size == 1:
        return tuple(p)
    return tuple(float(x) for x in np.atleast_1d(np.polydiv(to_array(p), g)[0]))


def power_of_two_root(r, n):
    """The power of two nearest ``r ** (1/n)`` on a log scale, exactly and on every CPU.

    The frequency scale of Åström's recursion: the integral is scaled by it, so a power of
    two makes the scaling itself exact. It is computed from the binary exponent alone
    (:func:`math.frexp` / :func:`numpy.frexp`, integer arithmetic, then ``ldexp``): no
    fractional power, whose last bit differs between libm and numpy's SIMD kernels (and
    between numpy's kernels on CPUs with and without AVX-512). Within a factor
    ``2 ** (1/2 + 1/n)`` of ``r ** (1/n)``; 1.0 where `r` is 0, infinite or NaN.

    Parameters
    ----------
    r : float or ndarray
        A positive ratio (``|a_n / a_0|`` of a denominator of degree `n`).
    n : int
        The root's degree, >= 1.

    Returns
    -------
    float or ndarray
        ``2 ** k`` with ``k = floor((2 e - 1 + n) / (2 n))``, ``e`` the exponent of
        ``r = m 2**e`` (``0.5 <= m < 1``); of `r`'s type (and dtype).

    Examples
    --------
    >>> power_of_two_root(4096.0, 6), power_of_two_root(0.001, 3), power_of_two_root(0.0, 4)
    (4.0, 0.125, 1.0)
    >>> power_of_two_root(np.array([4096.0, np.inf]), 6)
    array([4., 1.])
    """
    if type(r) is float:
        return math.ldexp(1.0, (2 * math.frexp(r)[1] - 1 + n) // (2 * n))
    r = np.asarray(r)
    k = (2 * np.frexp(r)[1] - 1 + n) // (2 * n)
    return np.ldexp(np.ones_like(r), k)


# -- float coefficient arrays (the assembled vehicles of isd_control.models.vehicle) ---------------

def array_add(p, q):
    """Sum of two coefficient arrays (highest power first), aligned at the constant term.

    Examples
    --------
    >>> array_add(np.array([1.0, 2.0, 3.0]), np.array([10.0]))
    array([ 1.,  2., 13.])
    """
    if len(p) < len(q):
        p, q = q, p
    out = p.copy()
    out[len(p) - len(q):] += q
    return out


def array_mul(*ps):
    """Product of coefficient arrays (``[1.0]`` for none), by :func:`numpy.convolve` in order.

    Examples
    --------
    >>> array_mul(np.array([1.0, 1.0]), np.array([1.0, -1.0]))
    array([ 1.,  0., -1.])
    """
    out = np.array([1.0])
    for p in ps:
        out = np.convolve(out, p)
    return out
