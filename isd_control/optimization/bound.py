"""The passive bound: optimization over every positive-real strut of a given degree.

The strut is Y(s) = k/s + Z(s): the car's static spring k kept (as in the atlas) and Z
positive real of McMillan degree <= n with no pole at 0, plus an inertance at infinity,

    Z(s) = b s + G(s),   0 <= b <= b_max,

with G proper. Every such G is searched through a port-Hamiltonian form in normalized
units (frequency ω_s, admittance y_s): G(s) = y_s H(s/ω_s),

    H(p) = (G + P)ᵀ (p I - (J - R))⁻¹ (G - P) + S,     W = [[R, P], [Pᵀ, S]] = L Lᵀ,

with J skew (free entries), L lower triangular (the first n diagonal entries exp(θ) over
the search box, continued below it by exp's tangent line down to 0; the rest free) and G
free. With the storage ½|x|², the supplied power minus the stored one's rate is
[x; u]ᵀ W [x; u] >= 0, so every parameter vector gives a passive, hence PR, G. Conversely
every proper PR G of degree <= n has such a form, and
:meth:`~isd_control.PositiveRealClass.parameters` constructs it: the positive-real lemma gives
a storage X > 0 (the mean of the Lur'e solutions of G's spectral factors), the coordinates
X^(1/2) x make it ½|x|², and L is W's Cholesky factor; imaginary-axis poles (lossless parts)
are rotations in J with R = 0. R may have to be singular: a network whose Re Z(jω) vanishes
at two frequencies (k ∥ (b — c — k1): at 0 and at infinity) dissipates nothing along a
direction of every storage, which is why the diagonal reaches 0 at a finite θ. The optimum
over the class is therefore a lower bound for every strut network k ∥ X whose X has degree
<= n within the bounds.

:func:`optimize_positive_real` searches it globally (scipy's differential evolution,
vectorized over its population on the exact polynomial H2 route), then descends (SLSQP) from
the series layout, from every atlas structure the class holds (each structure's optimum
mapped into the parametrization by :meth:`~isd_control.PositiveRealClass.parameters`) and
from a Sobol sample. The result is the best found, never above any of those starts (the
atlas's optima included); no finite set of starts proves it global, so its spread is
reported, not a certificate.
"""

from dataclasses import dataclass, field
import math
import time

import numpy as np

from .. import _poly
from .. import _rational as rq
from .._progress import Progress
from ..errors import (MAX_GENERATIONS, MAX_STARTS, ParameterError, ParameterTypeError, check_choice,
                      check_count, check_flag, check_mapping, check_number, check_positive, check_seed)
from ..models.comfort import check_weighting
from ..models.layouts import as_car
from ..models.quarter_car import DEFAULT_VEHICLE, OUTPUTS, PASSIVE_DAMPING, road_polynomials
from ..models.road import RoadModel
from ..numerics.h2 import h2_rms
from ..numerics.exact import variance_exact_polynomials
from ..numerics.recursion import variances_checked
from .atlas import DEFAULT_ATLAS_BOUNDS
from .ga import MAX_POPULATION
from .objective import Goal

__all__ = ["PositiveRealClass", "PositiveRealBound", "optimize_positive_real", "MAX_DEGREE",
           "B_MAX_LIMIT"]

#: The largest degree searched (17 variables at 3, 26 at 4).
MAX_DEGREE = 4

#: The largest inertance at infinity a search may allow [kg] (a hundred times the atlas's).
B_MAX_LIMIT = 1e6

#: Two atlas starts whose strut admittances' coefficients (normalized) agree to this are one
#: start: the descent runs from the first only (the atlas's optima agree to about 1e-10 in
#: J where structures coincide; their admittances to 1e-5 in flat directions).
_SAME_START = 1e-4

#: The search box of the log-diagonal of R's factor. Below it the diagonal continues as the
#: tangent line of exp, zero one unit below the box, so that a singular dissipation R (a
#: network whose Re Z(jω) vanishes where no storage can dissipate, or a lossless part) is a
#: finite θ of the class too; the search inside the box sees exp(θ) alone.
_LOG_DIAG = (-7.0, 4.0)


def _diagonal(theta):
    lo = _LOG_DIAG[0]
    return np.where(theta >= lo, np.exp(np.maximum(theta, lo)), math.exp(lo) * (theta - lo + 1.0))


def _diagonal_inverse(value):
    lo = _LOG_DIAG[0]
    return math.log(value) if value >= math.exp(lo) else value / math.exp(lo) + lo - 1.0

def _default_b_max():
    from ..models.inerter import inertance
    return float(inertance(DEFAULT_ATLAS_BOUNDS["e"][1], DEFAULT_ATLAS_BOUNDS["p"][0]))


@dataclass(frozen=True)
class PositiveRealClass:
    """The struts k/s + b s + G(s), G proper positive real of degree <= `degree`.

    Parameters
    ----------
    degree : int
        McMillan degree n of G (>= 1).
    b_max : float, optional
        Largest inertance at infinity [kg], 0 to :data:`~isd_control.optimization.bound.B_MAX_LIMIT`; default the atlas's
        (eq. 2 at e = 0.1 m, p = 5 mm, about 9475 kg). 0 excludes it.
    omega_scale : float
        Frequency unit of the normalized form [rad/s].
    admittance_scale : float
        Admittance unit [N s/m].

    Examples
    --------
    >>> PositiveRealClass(2).n_parameters             # L: 6, J: 1, G: 2, b: 1
    10
    """

    degree: int
    b_max: float = None
    omega_scale: float = 10.0
    admittance_scale: float = 1000.0

    def __post_init__(self):
        check_count("degree", self.degree, 1, MAX_DEGREE)
        b_max = _default_b_max() if self.b_max is None else check_number("b_max", self.b_max, low=0.0,
                                                                        low_open=False, unit="kg")
        if b_max > B_MAX_LIMIT:
            raise ParameterError("b_max", self.b_max, f"must be at most {B_MAX_LIMIT:g} kg")
        object.__setattr__(self, "b_max", b_max)
        check_positive("omega_scale", self.omega_scale, "rad/s")
        check_positive("admittance_scale", self.admittance_scale, "N s/m")

    @property
    def n_parameters(self):
        """int: the length of a parameter vector θ."""
        n = self.degree
        return (n + 1) * (n + 2) // 2 + n * (n - 1) // 2 + n + 1

    @property
    def bounds(self):
        """list of (float, float): the search box of θ (log-diagonal of R's factor, the
        other entries of L, J's, G's, then b as a fraction of `b_max`)."""
        n = self.degree
        out = []
        for i in range(n + 1):
            for j in range(i + 1):
                out.append(_LOG_DIAG if (i == j and i < n) else (-10.0, 10.0))
        out += [(-10.0, 10.0)] * (n * (n - 1) // 2)
        out += [(-10.0, 10.0)] * n
        out.append((0.0, 1.0))
        return out

    def matrices(self, theta):
        """The normalized (A, B, C, D) of H and b [kg], batched over θ's leading axes."""
        theta = np.asarray(theta, dtype=float)
        n = self.degree
        shape = theta.shape[:-1]
        L = np.zeros(shape + (n + 1, n + 1))
        i = 0
        for r in range(n + 1):
            for c in range(r + 1):
                L[..., r, c] = _diagonal(theta[..., i]) if (r == c and r < n) else theta[..., i]
                i += 1
        J = np.zeros(shape + (n, n))
        for r in range(n):
            for c in range(r):
                J[..., r, c] = theta[..., i]
                J[..., c, r] = -theta[..., i]
                i += 1
        g = theta[..., i:i + n]
        i += n
        b = self.b_max * theta[..., i]
        W = L @ np.swapaxes(L, -1, -2)
        R, P, S = W[..., :n, :n], W[..., :n, n], W[..., n, n]
        A = J - R
        B = g - P
        C = g + P
        return A, B, C, S, b

    def polynomials(self, theta):
        """Z = b s + G(s) as numerator (..., n+2) and monic denominator (..., n+1)
        coefficient arrays [N s/m], highest power first."""
        A, B, C, S, b = self.matrices(theta)
        dH, adj = _charpoly(A)
        # C adj(pI - A) B, coefficient by coefficient (no difference of two determinants)
        cab = np.stack([np.einsum("...i,...ij,...j->...", C, M, B) for M in adj], axis=-1)
        nH = S[..., None] * dH
        nH[..., 1:] += cab
        n = self.degree
        w, y = self.omega_scale, self.admittance_scale
        # p = s / ω: coefficient of s^k is that of p^k times ω^-k; then make monic
        pw = w ** -np.arange(n, -1, -1.0)
        den = dH * pw
        num = y * nH * pw
        lead = den[..., :1]
        den, num = den / lead, num / lead
        numZ = np.concatenate([np.zeros(num.shape[:-1] + (1,)), num], axis=-1)
        numZ[..., :-1] += b[..., None] * den                         # + b s D
        return numZ, den

    def admittance(self, theta):
        """Z(s) [N s/m] as a python-control transfer function (one θ)."""
        import control
        num, den = self.polynomials(theta)
        return control.tf(_trim_leading(num), den)

    def parameters(self, Z, values=None):
        """A parameter vector θ of `Z`: the inverse of :meth:`polynomials`, constructed.

        Z = b s + G(s) is split into its inertance at infinity b and a proper G; G's
        normalized H gets a storage X > 0 from the positive-real lemma: every spectral factor
        W of H(p) + H(-p) = W(-p) W(p) with H's poles (one per choice of the half-plane of
        each pair of roots of the even part) gives a solution X_W of the Lur'e equations
        Aᵀ X + X A = -l lᵀ, X B = Cᵀ - l W(∞), and their mean is a storage whose
        dissipation R is as large as the Lur'e solutions allow (singular where every storage's
        is). In the coordinates X^(1/2) x the realization is the class's form; L is the
        (semidefinite) Cholesky factor of its W; imaginary-axis poles are rotations in J
        with R = 0, and a G of lower degree gets decoupled states (R = 1, no input or
        output). The floats of the construction (balanced companion coordinates, the roots of
        the even part) are polished by Gauss-Newton, and the result is checked: the class's
        polynomials of θ are Z (the coefficients of N_θ D - N D_θ vanish to 1e-10 relative).

        Parameters
        ----------
        Z : Network, control.TransferFunction or (num, den)
            A positive-real admittance [N s/m] with no pole at 0 (the static spring is not
            part of the class), degree of G <= `degree`, b <= `b_max`.
        values : mapping, optional
            Parameter values when `Z` is a network with named elements.

        Returns
        -------
        ndarray
            θ, of length :attr:`n_parameters` (it may lie outside the search box
            :attr:`bounds`, which bounds the search, not the class).

        Raises
        ------
        ParameterError
            Z is not in the class (the error says which condition fails).

        Examples
        --------
        >>> from isd_control import Damper, Inerter, series
        >>> cls = PositiveRealClass(1)
        >>> theta = cls.parameters(series(Inerter(500.0), Damper(1000.0)))   # 1000 s/(s + 2)
        >>> num, den = cls.polynomials(theta)
        >>> np.round(num, 9).tolist(), np.round(den, 9).tolist()
        ([0.0, 1000.0, 0.0], [1.0, 2.0])
        """
        import scipy.linalg
        from ..networks.positive_real import positive_real
        test = positive_real(Z, values)
        if not test:
            raise ParameterError("Z", (test.num, test.den), f"must be positive real: {test.detail}")
        from fractions import Fraction
        from ..networks.network import Network
        from ..networks.positive_real import exact_admittance
        # exactly (rationals): a network's own zeros (a series spring's Z(∞) = 0) stay zeros
        if isinstance(Z, Network):
            N, D = exact_admittance(Z, values)
        else:
            N, D = [Fraction(float(c)) for c in test.num], [Fraction(float(c)) for c in test.den]
        N, D = [c / D[0] for c in N], [c / D[0] for c in D]
        if len(D) > 1 and D[-1] == 0:
            raise ParameterError("Z", (test.num, test.den), "has a pole at s = 0: a spring "
                                 "path belongs to the static stiffness k, outside the class")
        b = Fraction(0)
        if len(N) == len(D) + 1:                   # an inertance at infinity
            b = N[0]
            N = [x - b * d for x, d in zip(N[1:], D[1:] + [Fraction(0)])]
        b = float(b)
        if b > self.b_max * (1 + 1e-12):
            raise ParameterError("Z", (test.num, test.den), f"has the inertance at infinity "
                                 f"{b:.6g} kg, above the class's b_max = {self.b_max:g} kg")
        num, den = np.array([float(x) for x in N]), np.array([float(x) for x in D])
        # the even part's numerator N(s) D(-s) + N(-s) D(s), exactly: its order at 0 and its
        # degree are the rest's (the lossless parts' (s² + ω0²)² factors aside), kept exact
        E = rq.trim(rq.add(rq.mul(N, rq.compose_neg(D)), rq.mul(rq.compose_neg(N), D)))
        low = next((i for i, x in enumerate(reversed(E)) if x != 0), 0)
        m, n = len(den) - 1, self.degree
        if m > n:
            raise ParameterError("Z", (test.num, test.den), f"has degree {m} (without its "
                                 f"inertance at infinity), above the class's degree {n}")
        w, y = self.omega_scale, self.admittance_scale
        # H(p) = G(ω p) / y, den monic in p
        k = np.arange(m, -1, -1.0)
        hd = den * w ** k / (den[0] * w ** m)
        hn = np.zeros(m + 1)
        hn[m + 1 - len(num):] = num
        hn = hn * w ** k / (y * den[0] * w ** m)
        blocks = []
        pairs, hn, hd = _split_lossless(hn, hd)
        for w0, two_r in pairs:                # 2r p/(p² + ω0²): J rotates, R = 0, S = 0
            blocks.append((np.zeros((2, 2)), np.array([[0.0, w0], [-w0, 0.0]]),
                           np.array([math.sqrt(two_r), 0.0]), np.zeros(2), 0.0))
        blocks.append(_port_hamiltonian(hn, hd, low, len(E) - 1 - 4 * len(pairs)))
        # decoupled states up to the class's degree: dissipation 1, no input, no output
        R = scipy.linalg.block_diag(*[bl[0] for bl in blocks], np.eye(n - m))
        J = scipy.linalg.block_diag(*[bl[1] for bl in blocks], np.zeros((n - m, n - m)))
        g = np.concatenate([bl[2] for bl in blocks] + [np.zeros(n - m)])
        P = np.concatenate([bl[3] for bl in blocks] + [np.zeros(n - m)])
        S = sum(bl[4] for bl in blocks)
        W = np.block([[R, P[:, None]], [P[None, :], np.array([[S]])]])
        L = _psd_cholesky(W)
        theta = [_diagonal_inverse(L[r, c]) if (r == c and r < n) else L[r, c]
                 for r in range(n + 1) for c in range(r + 1)]
        theta += [J[r, c] for r in range(n) for c in range(r)]
        theta += list(g)
        theta.append(b / self.b_max if self.b_max > 0 else 0.0)
        theta = np.array(theta)
        want_n = np.zeros(n + 2)
        want_n[n + 2 - len(test.num):] = test.num
        want_d = np.asarray(test.den, float)

        def mismatch(th):            # N_θ D - N D_θ relative: zero iff the functions are equal
            got_n, got_d = self.polynomials(th)
            cross = np.polysub(np.polymul(got_n, want_d), np.polymul(want_n, got_d))
            scale = (np.linalg.norm(got_n) * np.linalg.norm(want_d)
                     + np.linalg.norm(want_n) * np.linalg.norm(got_d))
            return cross / scale

        error = np.max(np.abs(mismatch(theta)))
        if error > 1e-13:
            # the construction's rounding (companion coordinates, the even part's roots)
            # polished by Gauss-Newton from it, b held
            import scipy.optimize
            free = np.arange(len(theta) - 1)

            def fun(x):
                th = theta.copy()
                th[free] = x
                return mismatch(th)
            sol = scipy.optimize.least_squares(fun, theta[free], method="trf", xtol=1e-15,
                                               ftol=1e-15, gtol=1e-15, max_nfev=200)
            if np.max(np.abs(sol.fun)) < error:
                theta[free] = sol.x
                error = np.max(np.abs(sol.fun))
        if not error <= 1e-10:
            raise RuntimeError("parameters: the class's polynomials of the constructed θ differ "
                               f"from Z by {error:.3g} relative")
        return theta


def _port_hamiltonian(hn, hd, low, high):
    """(R, J, g, P, S) of the proper PR H = hn/hd (hd monic, Hurwitz, degree m): the
    class's form in the coordinates of the mean of the Lur'e solutions. The even part's
    numerator has its nonzero coefficients from power `low` to `high` (known exactly)."""
    import scipy.linalg
    m = len(hd) - 1
    S = float(hn[0])
    if m == 0:
        z = np.zeros(0)
        return np.zeros((0, 0)), np.zeros((0, 0)), z, z, S
    # controllable companion form: (sI - A)^-1 B = [1, s, ..., s^(m-1)] / hd(s)
    A = np.zeros((m, m))
    A[:-1, 1:] = np.eye(m - 1)
    A[-1, :] = -hd[:0:-1]
    B = np.zeros(m)
    B[-1] = 1.0
    C = np.polysub(hn, S * hd)[1:][::-1]                 # strictly proper part, low power first
    # balanced coordinates x = T x_b (a diagonal T: the companion form's conditioning)
    A, T = scipy.linalg.matrix_balance(A, permute=False)
    t = np.diag(T)
    B, C = B / t, C * t
    # the even part H(p) + H(-p) = E(p) / (hd(p) hd(-p)), E = hn(p) hd(-p) + hn(-p) hd(p)
    flip = (-1.0) ** np.arange(m, -1, -1)
    E = np.convolve(hn, hd * flip) + np.convolve(hn * flip, hd)      # 2m + 1 coefficients
    power = np.arange(2 * m, -1, -1)
    E[(power % 2 == 1) | (power < low) | (power > high)] = 0.0     # exact zeros, exactly
    E = np.trim_zeros(E, "f")
    c, fixed, groups = _spectral_roots(E)
    X = np.zeros((m, m))
    choices = list(_sign_choices(len(groups)))
    for signs in choices:
        zeros = fixed + [s * z for s, grp in zip(signs, groups) for z in grp]
        wpoly = c * np.atleast_1d(np.real(np.poly(zeros)))
        wfull = np.zeros(m + 1)
        wfull[m + 1 - len(wpoly):] = wpoly
        ell = np.polysub(wfull, wfull[0] * hd)[1:][::-1] * t
        X += scipy.linalg.solve_continuous_lyapunov(A.T, -np.outer(ell, ell))
    X /= len(choices)
    X = (X + X.T) / 2
    lam, U = np.linalg.eigh(X)
    if not lam.min() > 0:
        raise RuntimeError("the positive-real lemma's mean storage is not positive definite")
    T, Ti = (U * np.sqrt(lam)) @ U.T, (U / np.sqrt(lam)) @ U.T
    At, Bt, Ct = T @ A @ Ti, T @ B, C @ Ti
    R, J = -(At + At.T) / 2, (At - At.T) / 2
    return R, J, (Bt + Ct) / 2, (Ct - Bt) / 2, S


def _split_lossless(hn, hd):
    """The imaginary-axis pole pairs of H = hn/hd as (ω0, 2r) (H ∋ 2r p/(p² + ω0²)) and the
    rest of H."""
    pairs = []
    while len(hd) > 2:
        roots = np.roots(hd)
        on = [r for r in roots if r.imag > 0 and abs(r.real) <= 1e-9 * abs(r)]
        if not on:
            break
        w0 = float(on[0].imag)
        quad = np.array([1.0, 0.0, w0 * w0])
        hd0 = np.polydiv(hd, quad)[0]
        jw = 1j * w0
        two_r = float((np.polyval(hn, jw) / (np.polyval(hd0, jw) * jw)).real)
        rest = np.polysub(hn, np.polymul([two_r, 0.0], hd0))
        hn = np.polydiv(rest, quad)[0][-len(hd0):]
        hn = np.concatenate([np.zeros(len(hd0) - len(hn)), hn])
        hd = hd0
        pairs.append((w0, two_r))
    return pairs, hn, hd


def _psd_cholesky(W):
    """Lower-triangular L, nonnegative diagonal, with L Lᵀ = W for a positive semidefinite
    W (a pivot at rounding level, of either sign, is a zero: its column is zero)."""
    W = (np.array(W, float) + np.array(W, float).T) / 2
    size = len(W)
    L = np.zeros_like(W)
    tol = 1e-9 * max(np.trace(W), 1e-300)
    for j in range(size):
        d = W[j, j] - L[j, :j] @ L[j, :j]
        if d <= tol:                      # rounding of a singular W (the result is checked)
            continue
        L[j, j] = math.sqrt(d)
        L[j + 1:, j] = (W[j + 1:, j] - L[j + 1:, :j] @ L[j, :j]) / L[j, j]
    return L


def _spectral_roots(E):
    """The spectral factors w of the even polynomial E = w(p) w(-p) >= 0 on the imaginary
    axis: (c, fixed, groups) with w = c Π(p - z) over `fixed` and one of ±(each group),
    `fixed` the roots on the axis (E's double roots there, taken once), a group a real root
    or a conjugate pair of the left half-plane."""
    roots = np.roots(E) if len(E) > 1 else np.zeros(0, complex)
    scale = max(np.abs(roots).max(initial=0.0), 1.0)
    zero = np.abs(roots) <= 1e-9 * scale
    axis = ~zero & (np.abs(roots.real) <= 1e-7 * np.abs(roots))
    fixed = [0.0] * (int(zero.sum()) // 2)
    up = np.sort(roots[axis & (roots.imag > 0)].imag)
    for w in (up[0::2] + up[1::2]) / 2:                  # double roots ±jω: (p² + ω²) once
        fixed += [1j * w, -1j * w]
    groups = []
    left = roots[~zero & ~axis & (roots.real < 0)]
    for r in left:
        if abs(r.imag) <= 1e-9 * abs(r):
            groups.append([r.real])
        elif r.imag > 0:
            groups.append([r, r.conjugate()])
    q = len(fixed) + sum(len(g) for g in groups)
    lead = E[0] * (-1.0) ** q                             # w(p) w(-p) = E: c² (-1)^q = lead
    return math.sqrt(max(lead, 0.0)), fixed, groups


def _sign_choices(count):
    for bits in range(2 ** count):
        yield [(-1.0 if bits >> i & 1 else 1.0) for i in range(count)]


def _trim_leading(p):
    p = np.asarray(p, dtype=float)
    nz = np.flatnonzero(p != 0)
    return p[nz[0]:] if nz.size else np.zeros(1)


def _charpoly(A):
    """det(pI - A), monic (..., n+1), and adj(pI - A) = Σ M_k p^(n-k) as [M_1, ..., M_n], for
    a batch of n x n matrices (Faddeev-LeVerrier: exact algebra, for the small n here)."""
    n = A.shape[-1]
    I = np.broadcast_to(np.eye(n), A.shape)
    c = [np.ones(A.shape[:-2])]
    M = np.zeros_like(A)
    adj = []
    for k in range(1, n + 1):
        M = A @ M + c[-1][..., None, None] * I
        adj.append(M)
        c.append(-np.trace(A @ M, axis1=-2, axis2=-1) / k)
    return np.stack(c, axis=-1), adj


@dataclass(frozen=True)
class PositiveRealBound:
    """The result of :func:`optimize_positive_real`.

    Attributes
    ----------
    degree : int
    objective : float
        J of the goal at the optimum (eq. (11) by default): the bound.
    feasible : bool
        Whether the optimum meets the goal's constraints.
    ratios : dict
        Output -> RMS ratio to the passive car.
    rms : dict
        Output -> RMS value (SI units).
    admittance : control.TransferFunction
        The optimal strut Y(s) = k/s + Z(s) [N s/m].
    Z : control.TransferFunction
        Its part beyond the static spring [N s/m].
    poles, zeros : ndarray
        Of Y [rad/s].
    inertance : float
        The inertance at infinity lim Z(s)/s [kg].
    theta : ndarray
        The optimal parameter vector of the class.
    space : PositiveRealClass
    gap : float
        The global search's J (with its polish) minus the best J of every other start
        (the series layout, the atlas structures, the Sobol sample): negative where the
        global search won. A spread of the starts, not a certificate: no number of local
        starts proves a global optimum, and `objective` is the best found.
    starts : int
        Local starts from the Sobol sample.
    evaluations : int
    wall_time : float
        Seconds.
    start : str
        Which start the optimum descends from: ``"global search"``, ``"series layout"``,
        ``"atlas <structure>"`` or ``"local start <i>"``.
    outcomes : tuple of (str, float)
        Every start's best J (the goal's penalized J where infeasible), best first: the
        optimum is at most each of them, the atlas structures' optima included.
    skipped : tuple of (str, str)
        Atlas structures the class cannot hold (a larger degree, an inertance at infinity
        above `b_max`), with why: the bound says nothing about them.

    Examples
    --------
    >>> res = optimize_positive_real(degree=1, b_max=0.0, maxiter=40, starts=1)
    >>> res.degree, res.feasible, res.inertance, len(res.poles)
    (1, True, 0.0, 2)
    """

    degree: int
    objective: float
    feasible: bool
    ratios: dict
    rms: dict
    admittance: object
    Z: object
    poles: np.ndarray
    zeros: np.ndarray
    inertance: float
    theta: np.ndarray = field(repr=False)
    space: PositiveRealClass = field(repr=False)
    gap: float = math.nan
    starts: int = 0
    evaluations: int = 0
    wall_time: float = 0.0
    start: str = ""
    outcomes: tuple = ()
    skipped: tuple = ()


def _entry(den, nums, i):
    """Design `i` of batched coefficient tuples as mpmath numbers (each float exactly; the
    structural zeros kept)."""
    import mpmath

    def one(c):
        if _poly.is_zero(c):
            return c
        a = np.asarray(c, dtype=float)
        return mpmath.mpf(float(a if a.ndim == 0 else a[i]))
    return [one(c) for c in den], [[one(c) for c in b] for b in nums]


class _Problem:
    """RMS values and J of the class's struts, batched."""

    def __init__(self, space, vehicle, road, goal, weighting):
        self.space, self.vehicle, self.road, self.goal = space, vehicle, road, goal
        self.weighting = weighting
        passive = h2_rms("passive", {**vehicle, "c": PASSIVE_DAMPING}, road, weighting=weighting)
        self.passive = passive.as_array()
        if not np.all(np.isfinite(self.passive) & (self.passive > 0)):
            # every ratio would be 0 (or undefined): a strut "infinitely better" than passive
            raise ParameterError("params", dict(vehicle), "the passive reference's RMS values "
                                 f"are {dict(zip(OUTPUTS, self.passive.tolist()))}: a bound "
                                 "relative to an unbounded or vanishing reference means nothing")
        self.evaluations = 0

    def rms(self, theta):
        theta = np.atleast_2d(theta)
        numZ, den = self.space.polynomials(theta)
        k = self.vehicle["k"]
        # Y = k/s + Z = (k D + s numZ) / (s D)
        sN = np.concatenate([numZ, np.zeros(numZ.shape[:-1] + (1,))], axis=-1)
        kD = np.concatenate([np.zeros(den.shape[:-1] + (2,)), k * den], axis=-1)
        N = sN + kD
        D = np.concatenate([den, np.zeros(den.shape[:-1] + (1,))], axis=-1)
        numt = tuple(N[:, i] for i in range(N.shape[1]))
        dent = tuple(D[:, i] for i in range(D.shape[1] - 1)) + (_poly.Z,)
        values = {key: self.vehicle[key] for key in ("ms", "mu", "kt")}
        P, nums = road_polynomials(numt, dent, values, self.road, weighting=self.weighting)
        m = theta.shape[0]
        # the quarter car's accuracy rule: float64 where its rounding check vouches, else the
        # same polynomials (their float coefficients, exactly) on the high-precision route
        with np.errstate(all="ignore"):
            out, suspect = variances_checked(P, nums)
        var = np.stack([np.broadcast_to(np.asarray(v, dtype=float), (m,)) for v in out], axis=-1)
        for i in np.flatnonzero(np.broadcast_to(suspect, (m,))):
            var[i] = [float(v) for v in variance_exact_polynomials(
                lambda i=i: _entry(P, nums, i))]
        self.evaluations += m
        return np.sqrt(np.where(var >= 0, var, np.inf))

    def ratios(self, theta):
        return self.rms(theta) / self.passive

    def penalized(self, theta):
        """J where feasible, J plus a steep penalty per unit of violation otherwise (smooth
        enough for the search; equal to the goal's J on the feasible set)."""
        R = self.ratios(theta)
        with np.errstate(invalid="ignore"):           # inf x a zero weight: masked below
            return self._penalized(R)

    def _penalized(self, R):
        J = self.goal.value(np.where(np.isfinite(R), R, 1e6))
        viol = self.goal.violation(np.where(np.isfinite(R), R, 1e6))
        base = np.where(self.goal.feasible(R), J, (R * self.goal.smooth_weights).sum(-1) + 1e3 * viol)
        return np.where(np.all(np.isfinite(R), axis=-1), base, 1e9)


def _series_start(space, vehicle):
    """The parameters of the series layout's X = b — c (its default values) in `space`,
    clipped to its bounds; None where the class cannot hold it."""
    from ..networks.network import Damper, Inerter, series
    try:
        values = as_car("series").resolve({})
        theta = space.parameters(series(Inerter(float(values["b"])), Damper(float(values["c"]))))
    except (ParameterError, ValueError, ArithmeticError, KeyError, TypeError):
        return None                    # (a series layout registered anew without b and c)
    lo, hi = np.array(space.bounds).T
    return np.clip(theta, lo, hi)


def _atlas_starts(space, atlas, max_elements, objective, vehicle, road, seed, weighting, bar):
    """(label, θ) of every atlas structure in `space`, at its optimum: from the given entries
    (an :class:`~isd_control.Atlas` or AtlasEntry iterable), or each structure of up to
    `max_elements` elements optimized here as :func:`~isd_control.atlas` would (its seed,
    bounds and goal); and the labels of those the class cannot hold, with why."""
    from ..networks.structures import enumerate_networks
    from .atlas import optimize_structure
    held, skipped = [], []

    def fits(structure, values, at_bounds=()):
        try:
            return space.parameters(structure.network, values), ""
        except ParameterError as exc:
            return None, exc.allowed
        except RuntimeError as exc:
            # an element at a zero bound to rounding (c2 = 7.8e-13 beside k1 = 8.4e5 on the
            # paper car) leaves a nearly cancelled pole-zero pair the construction cannot
            # resolve: the element removed exactly, as the atlas's reduction reads it
            zero = {a.name for a in at_bounds if a.bound == "0"} & set(values)
            if zero:
                return fits(structure, {k: (0.0 if k in zero else v) for k, v in values.items()})
            return None, str(exc).split(": ", 1)[-1]
    if atlas is None:
        rng = np.random.default_rng(0)
        structures = [s for m in range(1, max_elements + 1) for s in enumerate_networks(m)]
        for i, s in enumerate(structures):
            # generic values (an inertance at infinity within b_max), to skip a structure
            # the class cannot hold before optimizing it
            generic = {k: float(10 ** rng.uniform(1, 3)) * (
                min(1.0, space.b_max / 1e4) if kind == "b" and space.b_max > 0 else 1.0)
                       for k, kind in s.kinds.items()}
            if fits(s, generic)[0] is None:
                continue                              # a DC spring path, or too large
            e = optimize_structure(s, objective=objective, params=vehicle, road=road, seed=seed,
                                   weighting=weighting)
            theta, why = fits(s, e.params, e.at_bounds)
            (held.append((f"atlas {e.name}", theta)) if theta is not None
             else skipped.append((e.name, why)))
            bar.update(f"atlas start {i + 1}/{len(structures)}: {e.name}, J {e.objective:.6g}, "
                       f"{bar.elapsed:.0f} s")
        return held, skipped
    entries = getattr(atlas, "entries", atlas)
    if isinstance(entries, (str, bytes)) or not hasattr(entries, "__iter__"):
        raise ParameterTypeError("atlas", atlas, "must be 'auto', None, an Atlas or "
                                 "AtlasEntry values")
    entries = list(entries)
    for e in entries:
        if not hasattr(e, "structure") or not hasattr(e, "params"):
            raise ParameterTypeError("atlas", atlas, "must be 'auto', None, an Atlas or "
                                     "AtlasEntry values")
        theta, why = fits(e.structure, e.params, getattr(e, "at_bounds", ()))
        held.append((f"atlas {e.name}", theta)) if theta is not None else skipped.append(
            (e.name, why))
    return held, skipped


def optimize_positive_real(layout_or_car="passive", degree=1, *, objective="eq11", params=None,
                           road=None, b_max=None, seed=0, maxiter=150, popsize=20, starts=32,
                           progress=False, weighting=None, limits=None, atlas="auto"):
    """The best strut of all positive-real admittances of a degree: a bound no network of
    that degree beats.

    Parameters
    ----------
    layout_or_car : str, Network or QuarterCar
        Whose vehicle (``ms, mu, k, kt``) carries the strut; its own strut is replaced by
        k/s + Z(s).
    degree : int
        McMillan degree of Z's proper part (1 to :data:`~isd_control.optimization.bound.MAX_DEGREE`).
    objective : str or mapping
        As for :func:`isd_control.optimize`: ``"eq11"``, a weight mapping or one output.
    params : mapping, optional
        Vehicle parameters (``ms, mu, k, kt``); default Table 1.
    road : RoadModel, optional
    b_max : float, optional
        Largest inertance at infinity [kg] (:class:`PositiveRealClass`).
    seed : int
        Seed of the global search, of the Sobol sample and of the atlas structures.
    maxiter, popsize : int
        Differential evolution's generations and population (times the dimension).
    starts : int
        Local starts (SLSQP) from a Sobol sample of the search box, besides those from the
        global search's best point, the series layout and the atlas.
    progress : bool
        A line on stderr per 50 generations.
    weighting : {None, "Wk", "Wd", "We"}
    limits : mapping, optional
        Load limits as in :func:`isd_control.optimize` name strut elements (``"c.force"``)
        or the eccentric inerter's flywheel; a positive-real strut has neither, so none
        applies (its working space is an output: constrain it through `objective`). Given
        non-empty, a named error.
    atlas : "auto", Atlas, iterable of AtlasEntry or None
        Structures whose optima are starts, so that the result is never above any of them:
        ``"auto"`` optimizes every structure X of up to ``degree + 1`` elements that the
        class holds as :func:`isd_control.atlas` would (the same goal, car, road, seed and
        default bounds; seconds per structure), an :class:`isd_control.Atlas` gives its
        entries (those the class holds: ``skipped`` says which not), None none.

    Returns
    -------
    PositiveRealBound

    Examples
    --------
    >>> res = optimize_positive_real(degree=1, maxiter=60, starts=2)
    >>> res.feasible, bool(res.objective < 2.7884)          # below the series layout's optimum
    (True, True)
    """
    import control
    import scipy.optimize
    import scipy.stats
    t0 = time.perf_counter()
    # the sizes of the work, before any of it: DE's population is popsize x the class's
    # parameters, each start a local search
    maxiter = check_count("maxiter", maxiter, 1, MAX_GENERATIONS)
    popsize = check_count("popsize", popsize, 5, MAX_POPULATION // 5)
    starts = check_count("starts", starts, 0, MAX_STARTS)
    as_car(layout_or_car)                 # a quarter car (a half car is refused by name)
    vehicle = dict(DEFAULT_VEHICLE)
    for key, v in check_mapping("params", params).items():
        if key not in vehicle:
            raise ParameterError(key, v, f"unknown vehicle parameter; allowed: {', '.join(vehicle)}")
        vehicle[key] = check_number(key, v, low=0.0)
    road = road if road is not None else RoadModel()
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel (e.g. RoadModel.iso8608('C'))")
    seed = check_seed("seed", seed, generator=False)
    progress = check_flag("progress", progress)
    if check_mapping("limits", limits):
        raise ParameterError("limits", limits, "do not apply to a positive-real strut: they name "
                             "strut elements or the flywheel, which it does not have (constrain the "
                             "working space through objective=)")
    weighting = check_weighting(weighting)
    space = PositiveRealClass(check_count("degree", degree, 1, MAX_DEGREE), b_max=b_max)
    goal = Goal.parse(objective, OUTPUTS)
    problem = _Problem(space, vehicle, road, goal, weighting)
    bounds = space.bounds
    if isinstance(atlas, str):
        check_choice("atlas", atlas, ("auto",))
    bar = Progress(progress, f"bound degree {degree}")
    held, skipped = ([], []) if atlas is None else _atlas_starts(
        space, None if isinstance(atlas, str) else atlas, degree + 1, objective, vehicle,
        road, seed, weighting, bar)

    def report(xk, convergence=None):
        report.gen += 1
        if progress and report.gen % 50 == 0:
            bar.update(f"global search, generation {report.gen}, J "
                       f"{problem.penalized(xk)[0]:.6g}, {bar.elapsed:.0f} s")
    report.gen = 0
    de = scipy.optimize.differential_evolution(
        lambda X: problem.penalized(X.T), bounds, maxiter=maxiter, popsize=popsize, seed=seed, vectorized=True, polish=False,
        tol=1e-10, updating="deferred", callback=report)
    best_x, best_f = de.x, float(de.fun)

    def local(x0):
        """SLSQP on the smooth form: the goal's weighted sum, the constrained ratios <= 1;
        the ratios and their forward-difference Jacobian in one batch per point."""
        w = goal.smooth_weights
        mask = np.asarray(goal.constrained)
        cache = {}

        def at(x):
            key = x.tobytes()
            if key not in cache:
                cache.clear()
                h = 1e-7 * np.maximum(1.0, np.abs(x))
                X = np.vstack([x, x + np.diag(h)])
                r = problem.ratios(X)
                r = np.where(np.isfinite(r), r, 1e6)
                cache[key] = (r[0], (r[1:] - r[0]).T / h)          # ratios, d ratios / dx
            return cache[key]
        cons = []
        if mask.any():      # a margin of 1e-10 inside: SLSQP ends within its tolerance of them
            cons = [{"type": "ineq", "fun": lambda x: (1.0 - 1e-10 - at(x)[0])[mask],
                     "jac": lambda x: -at(x)[1][mask]}]
        with np.errstate(all="ignore"):
            res = scipy.optimize.minimize(lambda x: float(at(x)[0] @ w), x0, method="SLSQP",
                                          jac=lambda x: w @ at(x)[1], bounds=bounds,
                                          constraints=cons, options={"maxiter": 300, "ftol": 1e-12})
        x = restore(np.clip(res.x, *np.array(bounds).T), x0)
        return x, float(problem.penalized(x)[0])

    def restore(x, x0):
        """A point that misses the constraints by SLSQP's tolerance, moved toward a feasible
        start `x0` (bisection on the segment) until it meets them; else `x` as it is."""
        if goal.feasible(problem.ratios(x))[0] or not goal.feasible(problem.ratios(x0))[0]:
            return x
        lo_t, hi_t = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo_t + hi_t)
            if goal.feasible(problem.ratios(x + mid * (x0 - x)))[0]:
                hi_t = mid
            else:
                lo_t = mid
        return x + hi_t * (x0 - x)

    def onto_constraints(x):
        """`x` moved onto its violated constraints by Gauss-Newton steps of least norm
        (ratio = 1 - 1e-10): SLSQP's tolerance on them can exceed FEASIBILITY_TOL (the
        README's degree-1 bound ended 1.7e-8 above a ratio of 1, reported infeasible, J
        punished to 102.8); the step is of the size of the miss, and so is J's change."""
        mask = np.asarray(goal.constrained)
        lo_b, hi_b = np.array(bounds).T
        for _ in range(8):
            R = problem.ratios(x)[0]
            if goal.feasible(R) or not np.all(np.isfinite(R)):
                return x
            over = mask & (R > 1.0 - 1e-10)
            h = 1e-7 * np.maximum(1.0, np.abs(x))
            Jac = ((problem.ratios(x + np.diag(h)) - R) / h[:, None]).T[over]
            step = np.linalg.lstsq(Jac, (1.0 - 1e-10) - R[over], rcond=None)[0]
            x = np.clip(x + step, lo_b, hi_b)
        return x

    # every start's descent; the best kept, with which start it came from
    outcomes = {"global search": best_f}
    best = {"x": best_x, "f": best_f, "start": "global search"}

    def keep(label, x, f):
        outcomes[label] = min(f, outcomes.get(label, math.inf))
        if f < best["f"]:
            best.update(x=x, f=f, start=label)

    polished, f_pol = local(best_x)
    keep("global search", polished, f_pol)
    # a start at the class's image of the series strut's X = b — c (the registered series
    # layout's defaults): the global search can stall in a local minimum above the plain
    # inerter-damper (it did on some CPUs at small budgets); a descent from it cannot
    x_series = _series_start(space, vehicle)
    if x_series is not None:
        keep("series layout", *local(x_series))
    # every atlas structure the class holds, at its optimum: the start itself (it may lie
    # outside the search box, inside the class) and the descent from it, so the result is
    # never above any of them (the global search alone stalled above a three-element
    # structure on the literature's car)
    # structures whose optima are one admittance (a reduction, an equivalent network: the
    # atlas groups them) descend once, from the first; each is a start all the same (its
    # own J among the outcomes)
    seen = []
    for label, theta in held:
        keep(label, theta, float(problem.penalized(theta)[0]))
        num, den = space.polynomials(theta)
        z = np.concatenate([num, den])
        z = z / np.linalg.norm(z)
        twin = next((lab for lab, other in seen if np.max(np.abs(other - z)) < _SAME_START), None)
        if twin is None:
            seen.append((label, z))
            keep(label, *local(theta))
    # local searches from a Sobol sample of the box
    lo, hi = np.array(bounds).T
    m = max(0, math.ceil(math.log2(max(starts, 1))))
    sample = scipy.stats.qmc.Sobol(len(bounds), seed=seed).random_base2(m)[:starts]
    for i, u in enumerate(sample):
        keep(f"local start {i + 1}", *local(lo + u * (hi - lo)))
        bar.update(f"local start {i + 1}/{len(sample)}, best J {best['f']:.6g}, "
                   f"{bar.elapsed:.0f} s", final=i + 1 == len(sample))
    best_x = best["x"]
    local_best = min((f for k, f in outcomes.items() if k != "global search"), default=math.inf)
    f_pol = outcomes["global search"]
    best_x = onto_constraints(best_x)
    R = problem.ratios(best_x)[0]
    rms = R * problem.passive
    numZ, den = space.polynomials(best_x)
    Z = control.tf(_trim_leading(numZ), den)
    k = vehicle["k"]
    Y = Z + control.tf([k], [1.0, 0.0])
    return PositiveRealBound(
        degree=degree, objective=float(goal.value(R)), feasible=bool(goal.feasible(R)),
        ratios=dict(zip(OUTPUTS, map(float, R))), rms=dict(zip(OUTPUTS, map(float, rms))),
        admittance=Y, Z=Z, poles=np.asarray(control.poles(Y)), zeros=np.asarray(control.zeros(Y)),
        inertance=float(space.b_max * best_x[-1]), theta=np.asarray(best_x), space=space,
        gap=float(f_pol - local_best) if math.isfinite(local_best) else math.nan,
        starts=len(sample), evaluations=problem.evaluations,
        wall_time=time.perf_counter() - t0, start=best["start"],
        outcomes=tuple(sorted(outcomes.items(), key=lambda kv: (kv[1], kv[0]))),
        skipped=tuple(skipped))
