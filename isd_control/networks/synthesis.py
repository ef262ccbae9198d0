"""Synthesis: a network of springs, dampers and inerters for a positive-real admittance.

Every positive-real admittance is the admittance of a network of springs, dampers and
inerters (Bott and Duffin 1949: no transformers, no levers). :func:`realize` builds one by
the classical recursion, in the mechanical analogy where admittances add in parallel and
impedances Z = 1/Y in series (spring k/s, damper c, inerter b s):

1. **Foster preamble** — the poles of Y on the imaginary axis are removed as parallel
   branches: at infinity an inerter b = lim Y/s, at zero a spring k = lim s Y, at ±jω0 a
   spring and an inerter in series (k1 = 2r, b1 = k1/ω0², r the residue); the poles of Z
   likewise as series parts: at infinity a spring, at zero an inerter, at ±jω0 a spring and
   an inerter in parallel. Each removal leaves a PR remainder of lower degree.
2. **The minimum real part** — a constant min Re Y(jω) = c > 0 is a damper in parallel
   (and min Re Z(jω) one in series); what remains has Re Y(jω1) = 0 somewhere.
3. **Bott-Duffin** — for such a *minimum* function with Y(jω1) = jX (X > 0; else the same
   on Z), Richards' function R(s) = (k Y(s) - s Y(k)) / (k Y(k) - s Y(s)) with k > 0 chosen
   so that Y(k)/k = X/ω1 is PR, of the same degree (the factor s - k cancels) and vanishes
   at ±jω1, and

       Y = [ (Y(k) R) -- spring k Y(k) ] ∥ [ inerter Y(k)/k -- (Y(k)/R) ]

   (`--` series, `∥` parallel): both Y(k) R and Y(k)/R lose the pair ±jω1 in step 1,
   so the degree drops by two in each branch.
4. **The bridge of one element fewer** — the two branches of step 3 form a *balanced*
   bridge (the node between Y(k) R and the spring moves with the node between the inerter
   and Y(k)/R), and the spring k Y(k) and the spring of Y(k)/R's pole pair can then be merged
   into one, the pair's inerter becoming the bridge's middle arm: the simplification found
   in 1954-55 by Reza, by Pantell and by Fialkow and Gerst (the RPFG networks), 7 elements
   instead of 8 for a biquadratic minimum function. ``realize`` takes it at every
   Bott-Duffin step (``form="bott-duffin"`` keeps the series-parallel step 3); its element
   values are derived in ``_Builder._bridge``.

A Y of the Foster class (only imaginary-axis poles besides a constant: a lossless strut)
comes out as its partial-fraction (Foster) form in step 1, a ladder of removals alone as a
Cauer-type ladder; the element count is reported. For the admittances of springs and
inerters alone, of springs and dampers, or of inerters and dampers (poles and zeros
interlacing on the imaginary or the negative real axis), ``realize(Y, form=...)`` gives the
four canonical forms with the fewest energy-storing elements: Foster I (Y's partial
fractions in parallel: a spring or inerter for the poles at 0 and infinity, a damper for
the constant, two elements per other pole), Foster II (the same of Z, in series), Cauer I and
Cauer II (the continued fractions about infinity and about zero, as ladders).

The recursion runs in 50-digit arithmetic (mpmath), so the roots it removes and the
Bott-Duffin constants lose nothing to rounding however the poles spread; the element values are rounded to floats once, at
the end. Every result is checked: the network's admittance, recomputed by the network
algebra in floats, equals Y (the coefficients of N_net D - N D_net vanish to 1e-10
relative); a realization that would need a negative element value is refused as a bug.
"""

import contextlib
import contextvars
from dataclasses import dataclass
import math

import mpmath
import numpy as np

from ..errors import ParameterError
from .network import Damper, Inerter, Network, Spring, bridge, parallel, series
from .. import _poly
from .positive_real import (COEFFICIENT_RTOL, ROUNDING_RTOL, exact_admittance, is_control_system,
                            positive_real)
from .structures import compact_name, enumerate_networks

__all__ = ["Realization", "realize", "REALIZATION_RTOL", "RESIDUE_RTOL", "StructureMatch",
           "simplest_realization",
           "MATCH_RANGE", "FORMS"]

#: Relative agreement of a realization's admittance with Y (checked on every result).
REALIZATION_RTOL = 1e-10

#: A realized element of a python-control system whose removal moves Y(jω) by less than
#: this, relative, at every frequency is a residue of its float coefficients (or of an
#: optimizer's value at a bound), and is dropped.
RESIDUE_RTOL = 1e-9

#: Working precision of the recursion [decimal digits].
DIGITS = 50

#: In the recursion, a coefficient, residue or real part below this fraction of its scale is
#: a zero (what the 50-digit steps leave of an exact cancellation is ~1e-45).
_ZERO = mpmath.mpf("1e-30")

#: A root within this fraction of its magnitude from the imaginary axis lies on it.
_AXIS = mpmath.mpf("1e-20")

_MAX_ELEMENTS = 400

#: The recursion's (zero, axis) tolerances in force: exact input takes _ZERO and _AXIS; the
#: float coefficients of a python-control system take what their rounding leaves
#: (COEFFICIENT_RTOL, ROUNDING_RTOL), set by :func:`realize` for its call only.
_TOLERANCES = contextvars.ContextVar("isd_control_synthesis_tolerances", default=None)


def _zero():
    t = _TOLERANCES.get()
    return _ZERO if t is None else t[0]


def _axis():
    t = _TOLERANCES.get()
    return _AXIS if t is None else t[1]


@dataclass(frozen=True)
class Realization:
    """A network realizing an admittance, as returned by :func:`realize`.

    Attributes
    ----------
    network : Network
        Springs, dampers and inerters with numeric values (SI units: k [N/m], c [N s/m],
        b [kg]); ``None`` for Y = 0 (no connection).
    n_elements : int
        Its number of elements.
    method : str
        ``"foster"`` (parallel branches of Y's partial fractions only), ``"ladder"``
        (removals from Y and from Z = 1/Y: a Cauer-type ladder), ``"bridge"`` (at least one
        Bott-Duffin step, taken as the bridge of one element fewer) or ``"bott-duffin"``
        (series-parallel Bott-Duffin steps); for a classical form asked of
        :func:`realize`, its name (``"foster1"``, ``"foster2"``, ``"cauer1"``,
        ``"cauer2"``).
    error : float
        How far the network's admittance N_net/D_net is from Y = N/D: the largest
        coefficient of N_net D - N D_net relative to ‖N_net‖ ‖D‖ + ‖N‖ ‖D_net‖ (zero iff
        they are equal, whatever common factors the network algebra leaves uncancelled).
    num, den : tuple of float
        Y's coprime numerator and denominator (highest power first, den monic).
    rounding : float
        For a python-control system, how far its float coefficients were moved to the
        admittance they stand for (``PositiveRealTest.rounding``); 0 for exact input.

    Examples
    --------
    >>> r = realize(([1.0e3, 2.2e4], [1.0, 0.0]))                 # c + k/s
    >>> r.n_elements, r.method
    (2, 'foster')
    """

    network: object
    n_elements: int
    method: str
    error: float
    num: tuple
    den: tuple
    rounding: float = 0.0


# -- polynomials of mpf, highest power first ------------------------------------------

def _trim(p):
    p = list(p)
    if not p:
        return []
    scale = max(abs(c) for c in p)
    if scale == 0:
        return []
    i = 0
    while abs(p[i]) <= _zero() * scale:
        i += 1
    return p[i:]


def _pad(p, n):
    return [mpmath.mpf(0)] * (n - len(p)) + list(p)


def _sub(p, q, trim=True):
    n = max(len(p), len(q))
    out = [a - b for a, b in zip(_pad(p, n), _pad(q, n))]
    return _trim(out) if trim else out


def _scale(p, c):
    return [a * c for a in p]


def _mul(p, q):
    if not p or not q:
        return []
    out = [mpmath.mpf(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


def _div(p, q):
    """The quotient of p / q (the remainder, a rounding leftover, dropped)."""
    p = list(p)
    if len(p) < len(q):
        return []
    quot = []
    for i in range(len(p) - len(q) + 1):
        c = p[i] / q[0]
        quot.append(c)
        for j, b in enumerate(q):
            p[i + j] -= c * b
    return _trim(quot)


def _val(p, s):
    v = mpmath.mpf(0)
    for c in p:
        v = v * s + c
    return v


def _roots(p):
    if len(p) < 2:
        return []
    for steps in (100, 400, 2000):
        try:
            return mpmath.polyroots(p, maxsteps=steps, extraprec=2 * DIGITS)
        except mpmath.libmp.NoConvergence:
            continue
    raise RuntimeError("realization: the roots of a remainder did not converge")


def _big(p):
    return max(abs(c) for c in p) if p else mpmath.mpf(0)


def _neg_s(p):
    n = len(p) - 1
    return [c if (n - i) % 2 == 0 else -c for i, c in enumerate(p)]


def _minimum_real_part(N, D):
    """(min over ω >= 0 of Re F(jω), the ω attaining it; inf for the limit) for F = N/D
    without imaginary-axis poles, at the critical points of P(x)/Q(x), x = ω²."""
    E = _sub(_mul(N, _neg_s(D)), _scale(_mul(_neg_s(N), D), -1))       # N D* + N* D
    Q2 = _mul(D, _neg_s(D))

    def to_x(e, half):
        n = len(e) - 1
        out = [(c if ((n - i) // 2) % 2 == 0 else -c) * half for i, c in enumerate(e) if (n - i) % 2 == 0]
        return _trim(out)
    P, Q = to_x(E, mpmath.mpf(1) / 2), to_x(Q2, mpmath.mpf(1))
    if not P:
        return mpmath.mpf(0), mpmath.mpf(0)
    dP = [c * (len(P) - 1 - i) for i, c in enumerate(P[:-1])]
    dQ = [c * (len(Q) - 1 - i) for i, c in enumerate(Q[:-1])]
    crit = _sub(_mul(dP, Q), _mul(P, dQ))
    xs = [mpmath.mpf(0)] + _positive_real_roots(crit)
    pairs = [(_val(P, x) / _val(Q, x), x) for x in xs]
    if len(P) < len(Q):
        pairs.append((mpmath.mpf(0), mpmath.inf))
    elif len(P) == len(Q):
        pairs.append((P[0] / Q[0], mpmath.inf))
    m, x = min(pairs, key=lambda t: t[0])
    return m, mpmath.sqrt(x) if x != mpmath.inf else mpmath.inf


def _positive_real_roots(p):
    """The real roots x > 0 of `p` to the working precision: located in floats, polished by
    Newton's method in mp (a root that does not polish sends the whole to mp's polyroots)."""
    if len(p) < 2:
        return []
    dp = [c * (len(p) - 1 - i) for i, c in enumerate(p[:-1])]
    out = []
    for r in _float_roots(p):
        if not (r.real > 0 and abs(r.imag) <= 1e-6 * abs(r)):
            continue
        x = mpmath.mpf(float(r.real))
        for _ in range(60):
            d = _val(dp, x)
            if d == 0:
                break
            step = _val(p, x) / d
            x -= step
            if abs(step) <= mpmath.mpf(10) ** (-DIGITS + 5) * abs(x):
                break
        else:
            x = None
        if x is None or not x > 0:
            return [mpmath.re(z) for z in _roots(p)
                    if abs(mpmath.im(z)) <= mpmath.mpf("1e-20") * max(1, abs(z)) and mpmath.re(z) > 0]
        out.append(x)
    return out


def _derivative(p):
    n = len(p) - 1
    return [c * (n - i) for i, c in enumerate(p[:-1])]


def _float_roots(p):
    return list(np.roots([float(c) for c in p])) if len(p) > 1 else []


def _scale_of(N, D):
    """A representative size of |F(jω)|: its largest value at ω = 0, ∞ and the magnitudes
    of the roots of N and D (located in floats: a scale)."""
    ws = [mpmath.mpf(float(abs(r))) for r in _float_roots(N) + _float_roots(D) if abs(r) > 0]
    vals = [abs(_val(N, mpmath.mpc(0, w)) / _val(D, mpmath.mpc(0, w))) for w in ws]
    if D[-1] != 0:
        vals.append(abs(N[-1] / D[-1]))
    if len(N) == len(D):
        vals.append(abs(N[0] / D[0]))
    return max(vals) if vals else mpmath.mpf(1)


def _axis_pair(D):
    """ω0 > 0 of a root pair ±jω0 of D on the imaginary axis, or None."""
    if len(D) < 3:
        return None
    # a root far from the axis in floats is far from it: only candidates are located in mp
    candidates = [r for r in _float_roots(D) if r.imag > 0 and abs(r.real) <= 1e-6 * abs(r)]
    if not candidates:
        return None
    # each candidate polished by Newton's method in mp (O(deg) a step, where locating every
    # root again costs O(deg^2) an iteration: 26 Foster branches took 36 s), accepted where
    # it converges to a root on the axis; else every root located
    D1 = _derivative(D)
    absD = [abs(c) for c in D]
    for r in candidates:
        try:
            z = mpmath.findroot(lambda x: _val(D, x), mpmath.mpc(r.real, r.imag),
                                df=lambda x: _val(D1, x), solver="newton", maxsteps=100,
                                verify=False)
        except (ValueError, ZeroDivisionError):
            continue
        # a root to the working precision: |D(z)| at rounding level of its terms' size
        if abs(_val(D, z)) > mpmath.mpf(10) ** (10 - DIGITS) * _val(absD, abs(z)):
            continue
        if mpmath.im(z) > 0 and abs(mpmath.re(z)) <= _axis() * abs(z):
            return abs(mpmath.im(z))
    for r in _roots(D):
        if mpmath.im(r) > 0 and abs(mpmath.re(r)) <= _axis() * abs(r):
            return abs(mpmath.im(r))
    return None


def _pole_at_infinity(N, D):
    """(a, N', D) with N/D = a s + N'/D, for F with a pole at infinity (deg N = deg D + 1)."""
    a = N[0] / D[0]
    return a, _trim(_sub(N, _scale(D + [mpmath.mpf(0)], a), trim=False)[1:]), D


def _pole_at_zero(N, D):
    """(a, N', D') with N/D = a/s + N'/D', for F with a pole at 0 (D's constant term zero)."""
    D0 = D[:-1]
    a = N[-1] / D0[-1]
    return a, _trim(_sub(N, _scale(D0, a), trim=False)[:-1]), D0


class _Builder:
    """The recursion, counting its steps and elements."""

    def __init__(self, bridges=True, sigma=1):
        self.bott_duffin = 0
        self.bridges = bridges
        self.bridge_steps = 0
        self.dual = 0
        self.elements = 0
        # the recursion runs on Y(σ s) (frequency scaled: _frequency_scale); its elements
        # are Y's with springs times σ and inerters over σ (k/(σs) and bσs), dampers as they
        # are: exact, σ being a power of two
        self.sigma = sigma

    def element(self, kind, value):
        if not value > 0 or not mpmath.isfinite(value):
            raise RuntimeError(f"realization bug: {kind.__name__} of value {value}")
        self.elements += 1
        if self.elements > _MAX_ELEMENTS:
            raise ParameterError("Y", None, f"needs more than {_MAX_ELEMENTS} elements to realize")
        if self.sigma != 1:
            value = value * self.sigma if kind is Spring else (
                value / self.sigma if kind is Inerter else value)
        return kind(float(value))

    def admittance(self, N, D, pair=None):
        """A network of admittance N/D: the removed parts in parallel (`pair`: ω0 of a pole
        pair ±jω0 to remove first, found by the caller)."""
        parts = []
        N, D = self._remove_poles(_trim(N), _trim(D), parts, side="Y", pair=pair)
        if N:
            parts.append(self._rest(N, D, side="Y"))
        return _join(parallel, parts)

    def impedance(self, P, Q, pair=None):
        """A network of impedance P/Q (admittance Q/P): the removed parts in series."""
        self.dual += 1
        parts = []
        P, Q = self._remove_poles(_trim(P), _trim(Q), parts, side="Z", pair=pair)
        if P:
            parts.append(self._rest(P, Q, side="Z"))
        return _join(series, parts)

    def _remove_poles(self, N, D, parts, side, pair=None):
        """Remove the imaginary-axis poles of F = N/D (F = Y or Z); returns the remainder."""
        inf_el, zero_el = (Inerter, Spring) if side == "Y" else (Spring, Inerter)
        while N:
            if len(N) == len(D) + 1:                         # pole at infinity: F ~ a s
                a, N, D = _pole_at_infinity(N, D)
                parts.append(self.element(inf_el, a if side == "Y" else 1 / a))
                continue
            if len(D) > 1 and abs(D[-1]) <= _zero() * _big(D):  # pole at zero: F ~ a/s
                if abs(N[-1]) <= _zero() * _big(N):            # s over s: cancel
                    N, D = _trim(N[:-1]), D[:-1]
                    continue
                a, N, D = _pole_at_zero(N, D)
                parts.append(self.element(zero_el, a if side == "Y" else 1 / a))
                continue
            w0, pair = (pair, None) if pair is not None else (_axis_pair(D), None)
            if w0 is None:
                break
            quad = [mpmath.mpf(1), mpmath.mpf(0), w0 * w0]
            D0 = _div(D, quad)
            jw = mpmath.mpc(0, w0)
            two_r = mpmath.re(_val(N, jw) / (_val(D0, jw) * jw))
            if side == "Y":          # 2r s/(s² + ω0²): spring 2r in series with an inerter 2r/ω0²
                parts.append(series(self.element(Spring, two_r), self.element(Inerter, two_r / (w0 * w0))))
            else:                    # impedance (1/b) s/(s² + ω0²): spring ∥ inerter, b = 1/(2r)
                b1 = 1 / two_r
                parts.append(parallel(self.element(Spring, b1 * w0 * w0), self.element(Inerter, b1)))
            N = _div(_sub(N, _scale(D0 + [mpmath.mpf(0)], two_r)), quad)
            D = D0
        return N, D

    def _rest(self, N, D, side):
        """F = N/D without imaginary-axis poles: the other side's poles, the constant, or a
        Bott-Duffin step."""
        other = self.impedance if side == "Y" else self.admittance
        if len(N) == 1 and len(D) == 1:                     # a constant: one damper
            c = N[0] / D[0]
            return self.element(Damper, c if side == "Y" else 1 / c)
        if (len(D) == len(N) + 1 or (len(N) > 1 and abs(N[-1]) <= _zero() * _big(N))
                or _axis_pair(N) is not None):               # 1/F has imaginary-axis poles
            return other(D, N)
        m, w1 = _minimum_real_part(N, D)
        scale = _scale_of(N, D)
        if w1 != mpmath.inf and w1 > 0:
            jw = mpmath.mpc(0, w1)
            if abs(_val(N, jw) / _val(D, jw)) <= _axis() * scale:
                # F vanishes at jω1 to the working precision: a zero pair on the axis (its
                # roots off by rounding only), removed as 1/F's pole pair
                return other(D, N, pair=w1)
        if m > _zero() * max(scale, abs(m)):
            damper = self.element(Damper, m if side == "Y" else 1 / m)
            rest = _sub(N, _scale(D, m))
            if not rest:
                return damper
            if side == "Y":
                return parallel(damper, self.admittance(rest, D))
            return series(damper, self.impedance(rest, D))
        if w1 == 0 and len(N) > 1:
            # Re F is least at ω = 0 and there F(0) = N(0)/D(0) vanishes to the working
            # tolerance: F's zero at s = 0 (split from it by its coefficients' rounding) is
            # 1/F's pole there
            return other(D, N[:-1] + [mpmath.mpf(0)])
        jw = mpmath.mpc(0, w1)
        X = mpmath.im(_val(N, jw) / _val(D, jw))             # a minimum function: F(jω1) = jX
        if X < 0:                                            # 1/F(jω1) = j(-1/X), -1/X > 0:
            self.dual += 1                                   # the step on 1/F, at the same ω1
            return self._bott_duffin(D, N, w1, -1 / X, "Z" if side == "Y" else "Y")
        return self._bott_duffin(N, D, w1, X, side)

    def _bott_duffin(self, N, D, w1, X, side):
        self.bott_duffin += 1
        target = X / w1

        def g(logk):                        # F(k)/k falls from +inf at 0 to 0 at infinity
            k = mpmath.exp(logk)
            return mpmath.log(_val(N, k) / _val(D, k) / k) - mpmath.log(target)

        lo, hi = mpmath.log(w1) - 1, mpmath.log(w1) + 1
        while g(lo) < 0:
            lo -= 2
        while g(hi) > 0:
            hi += 2
        try:                                  # a bracketing solver to the working precision
            logk = mpmath.findroot(g, (lo, hi), solver="anderson")
            if not lo <= logk <= hi or abs(g(logk)) > mpmath.mpf(10) ** (-DIGITS + 10):
                raise ValueError
        except (ValueError, ZeroDivisionError):
            for _ in range(400):                           # bisection, slow and sure
                mid = (lo + hi) / 2
                if g(mid) > 0:
                    lo = mid
                else:
                    hi = mid
                if hi - lo < mpmath.mpf(10) ** (-DIGITS + 5):
                    break
            logk = (lo + hi) / 2
        k = mpmath.exp(logk)
        y0 = _val(N, k) / _val(D, k)
        # R = (k N - s y0 D) / (k y0 D - s N), both divisible by (s - k)
        rn = _div(_sub(_scale(N, k), _scale(D + [mpmath.mpf(0)], y0)), [mpmath.mpf(1), -k])
        rd = _div(_sub(_scale(D, k * y0), N + [mpmath.mpf(0)]), [mpmath.mpf(1), -k])
        if self.bridges:
            return self._bridge(rn, rd, k, y0, w1, side)
        # F = [ (y0 R) -- (k y0 / s) ] ∥ [ (s y0 / k) -- (y0 / R) ] for F = Y; on the
        # impedance side the same sums are of impedances (series and parallel swapped)
        if side == "Y":
            a = series(self.admittance(_scale(rn, y0), rd), self.element(Spring, k * y0))
            b = series(self.element(Inerter, y0 / k), self.admittance(_scale(rd, y0), rn))
            return parallel(a, b)
        a = parallel(self.impedance(_scale(rn, y0), rd), self.element(Inerter, 1 / (k * y0)))
        b = parallel(self.element(Spring, k / y0), self.impedance(_scale(rd, y0), rn))
        return series(a, b)

    def _bridge(self, rn, rd, k, y0, w1, side):
        """The Bott-Duffin step as a bridge of one element fewer (Reza, Pantell, Fialkow and
        Gerst).

        With R = rn/rd, the Bott-Duffin branch y0/R has the pole pair ±jω1,
        y0/R = kC s/(s² + ω1²) + C' (kC = 2 × residue), and y0 R = 1/(Z_pair + y0²/C')
        with the pair's impedance (kC/y0²) s/(s² + ω1²). Writing β = kC/y0, the balanced
        Bott-Duffin bridge is equivalent to the bridge (1-a, a-2, 1-b, b-2, a-b)::

            spring K1 = y0 (k + β),   [spring ∥ inerter b', resonant at ω1] — (y0²/C'),
            C',                       inerter y0/k,        inerter K1/ω1²

        with b' = y0 k (k + β) / (β (k (k + β) + ω1²)): the spring k y0 and the pair's
        spring kC merge into K1, the pair's inerter becomes the middle arm (K1 and K1/ω1²
        resonate at ω1 like the pair they replace). These values were found for this
        toolbox by solving the bridge's equations against Bott-Duffin's on biquadratics and
        hold at every degree: every realization is checked against Y, and the tests check
        the bridges against the node equations. On the impedance side the same bridge is
        built of the dual elements, its arms a-2 and 1-b exchanged (the planar dual of a
        bridge is a bridge).
        """
        quad = [mpmath.mpf(1), mpmath.mpf(0), w1 * w1]
        C_num, C_den = _scale(rd, y0), rn                    # y0/R
        C0 = _div(C_den, quad)                              # R vanishes at ±jω1: exact
        jw = mpmath.mpc(0, w1)
        kC = mpmath.re(_val(C_num, jw) / (_val(C0, jw) * jw))
        rest = _div(_sub(C_num, _scale(C0 + [mpmath.mpf(0)], kC), trim=False), quad)  # C' = rest/C0
        if not kC > 0 or not rest or max(abs(c) for c in rest) <= _zero() * _big(C_num):
            # y0/R is PR with the pole pair, and not lossless (else Y would be): a bug
            raise RuntimeError(f"realization bug: Bott-Duffin branch residue {kC}")
        beta = kC / y0
        K1 = y0 * (k + beta)
        b1 = y0 * k * (k + beta) / (beta * (k * (k + beta) + w1 * w1))
        self.bridge_steps += 1
        if side == "Y":
            tank = parallel(self.element(Spring, b1 * w1 * w1), self.element(Inerter, b1))
            arms = (self.element(Spring, K1),
                    series(tank, self.admittance(_scale(C0, y0 * y0), rest)),
                    self.admittance(rest, C0),
                    self.element(Inerter, y0 / k),
                    self.element(Inerter, K1 / (w1 * w1)))
            return bridge(*arms)
        tank = series(self.element(Inerter, 1 / (b1 * w1 * w1)), self.element(Spring, 1 / b1))
        return bridge(self.element(Inerter, 1 / K1),
                      self.impedance(rest, C0),
                      parallel(tank, self.impedance(_scale(C0, y0 * y0), rest)),
                      self.element(Spring, k / y0),
                      self.element(Spring, w1 * w1 / K1))


#: The classical forms of :func:`realize` and the classes they apply to.
FORMS = ("auto", "bott-duffin", "foster1", "foster2", "cauer1", "cauer2")


def _one_reactance_class(N, D):
    """'lossless' (springs and inerters), 's' (Y = a∞ s + a0 + Σ r s/(s + σ): inerters and
    dampers), '1/s' (Y = a0/s + a∞ + Σ r/(s + σ): springs and dampers), or None."""
    roots = _roots(N) + _roots(D)
    if abs(len(N) - len(D)) == 1 and all(abs(mpmath.re(r)) <= _axis() * abs(r) for r in roots):
        return "lossless"                  # a reactance function: odd, degrees one apart
    if not all(abs(mpmath.im(r)) <= _axis() * abs(r) and mpmath.re(r) <= 0 for r in roots):
        return None
    for shape in ("s", "1/s"):
        try:
            _real_fractions(N, D, shape)
            return shape
        except ValueError:
            continue
    return None


def _real_fractions(N, D, shape):
    """(a∞, a0, [(r, σ)]) of F = N/D in the given shape, every coefficient >= 0 and every
    residue > 0 (ValueError if not: F is not of that class). The shape 's' is the shape
    '1/s' of F/s."""
    if shape == "s":
        if abs(D[-1]) <= _zero() * _big(D):
            raise ValueError
        D = D + [mpmath.mpf(0)]
    if len(N) > len(D):
        raise ValueError
    a_inf = N[0] / D[0] if len(N) == len(D) else mpmath.mpf(0)
    zero_pole = abs(D[-1]) <= _zero() * _big(D)
    D0 = D[:-1] if zero_pole else D
    a0 = N[-1] / D0[-1] if zero_pole else mpmath.mpf(0)
    dD = [c * (len(D) - 1 - i) for i, c in enumerate(D[:-1])]
    terms = []
    for p in _roots(D0):
        p = mpmath.re(p)
        if not p < 0:
            raise ValueError
        terms.append((_val(N, p) / _val(dD, p), -p))
    if a_inf < 0 or a0 < 0 or any(not r > 0 for r, _ in terms):
        raise ValueError
    return a_inf, a0, terms


def _foster(builder, N, D, side, shape):
    """The parallel (side 'Y') or series (side 'Z') connection of F's partial fractions."""
    if shape == "lossless":
        parts = []
        N, D = builder._remove_poles(_trim(N), _trim(D), parts, side=side)
        if N:
            raise RuntimeError("realization bug: a lossless remainder")
        return _join(parallel if side == "Y" else series, parts)
    a_inf, a0, terms = _real_fractions(N, D, shape)
    el = builder.element
    parts = []
    if side == "Y" and shape == "1/s":          # springs and dampers
        parts += [el(Spring, a0)] if a0 > 0 else []
        parts += [el(Damper, a_inf)] if a_inf > 0 else []
        parts += [series(el(Spring, r), el(Damper, r / sg)) for r, sg in terms]
    elif side == "Y":                           # inerters and dampers
        parts += [el(Inerter, a_inf)] if a_inf > 0 else []
        parts += [el(Damper, a0)] if a0 > 0 else []
        parts += [series(el(Damper, r), el(Inerter, r / sg)) for r, sg in terms]
    elif shape == "1/s":                        # the impedance of inerters and dampers
        parts += [el(Inerter, 1 / a0)] if a0 > 0 else []
        parts += [el(Damper, 1 / a_inf)] if a_inf > 0 else []
        parts += [parallel(el(Damper, sg / r), el(Inerter, 1 / r)) for r, sg in terms]
    else:                                       # the impedance of springs and dampers
        parts += [el(Spring, 1 / a_inf)] if a_inf > 0 else []
        parts += [el(Damper, 1 / a0)] if a0 > 0 else []
        parts += [parallel(el(Spring, sg / r), el(Damper, 1 / r)) for r, sg in terms]
    return _join(parallel if side == "Y" else series, parts)


def _cauer(builder, N, D, side, shape, at):
    """The ladder of F = N/D by continued fraction about `at` (inf: Cauer I, 0: Cauer II):
    the pole at that point removed, or the constant there where it is F's minimum real part
    (about infinity for the shape '1/s', about zero for 's'), then the rest inverted."""
    N, D = _trim(N), _trim(D)
    el = builder.element
    parts = []
    inf_el, zero_el = (Inerter, Spring) if side == "Y" else (Spring, Inerter)
    one = (lambda v: v) if side == "Y" else (lambda v: 1 / v)
    if at == "inf" and len(N) == len(D) + 1:               # pole at infinity: F ~ a s
        a, N, D = _pole_at_infinity(N, D)
        parts.append(el(inf_el, one(a)))
    elif at == "0" and len(D) > 1 and abs(D[-1]) <= _zero() * _big(D):   # pole at zero: F ~ a/s
        a, N, D = _pole_at_zero(N, D)
        parts.append(el(zero_el, one(a)))
    elif shape != "lossless" and ((at == "inf") == (shape == "1/s")):
        c = (N[0] / D[0] if len(N) == len(D) else mpmath.mpf(0)) if at == "inf" else N[-1] / D[-1]
        if c > 0:
            parts.append(el(Damper, one(c)))
            rest = _sub(N, _scale(D, c), trim=False)
            rest[-1 if at == "0" else 0] = mpmath.mpf(0)       # F - F(point) vanishes there
            N = [] if _big(rest) <= _zero() * _big(N) else _trim(rest)
    if N:
        flipped = {"s": "1/s", "1/s": "s", "lossless": "lossless"}[shape]
        parts.append(_cauer(builder, D, N, "Z" if side == "Y" else "Y", flipped, at))
    if not parts:
        raise RuntimeError("realization bug: a Cauer step removed nothing")
    return _join(parallel if side == "Y" else series, parts)


def _describe(num, den):
    return f"({' '.join(f'{c:.6g}' for c in num)}) / ({' '.join(f'{c:.6g}' for c in den)})"


def _join(op, parts):
    parts = [p for p in parts if p is not None]
    if not parts:
        return None
    return parts[0] if len(parts) == 1 else op(*parts)


def _count(net):
    return 0 if net is None else sum(1 for _ in net.elements())


#: Coefficient spread (largest over smallest nonzero) beyond which the recursion runs on
#: Y(σ s), frequency scaled: the zero tests compare a coefficient with the largest, so a
#: spread near 1/_ZERO took a leading 1 for a zero (30 Foster branches: the middle
#: coefficients of Π(s² + i) reach 1e31 beside s^60's 1; "realization bug: Spring of value
#: -3"). Below it no scaling (the values as before, bit for bit).
SCALE_SPREAD = 1e15


def _frequency_scale(N, D):
    """σ, a power of two near the geometric mean of D's root magnitudes (|lowest / leading
    coefficient|^(1/gap)), where N's and D's coefficients spread beyond SCALE_SPREAD; else 1."""
    mags = [abs(c) for c in N + D if c != 0]
    if len(D) < 2 or not mags or max(mags) <= SCALE_SPREAD * min(mags):
        return 1
    low = max(i for i, c in enumerate(D) if c != 0)
    if low == 0 or D[0] == 0:
        return 1
    root = (abs(D[low]) / abs(D[0])) ** (mpmath.mpf(1) / low)
    return mpmath.mpf(2) ** int(mpmath.nint(mpmath.log(root, 2)))


def _at_scaled_s(p, sigma):
    """The coefficients of p(σ s) (highest power first)."""
    n = len(p) - 1
    return [c * sigma ** (n - i) for i, c in enumerate(p)]


def _error(net, num, den):
    """Relative size of N_net D - N D_net: zero iff the network's admittance is N/D, whatever
    common factors the network algebra could not cancel (a Bott-Duffin network's admittance
    has some: its element count exceeds the degree)."""
    if net is None:
        return 0.0 if not np.any(num) else math.inf
    Y = net.admittance()
    n, d = np.asarray(Y.num[0][0], float), np.asarray(Y.den[0][0], float)
    cross = np.polysub(np.polymul(n, den), np.polymul(num, d))
    scale = (np.linalg.norm(n) * np.linalg.norm(den) + np.linalg.norm(num) * np.linalg.norm(d))
    return float(np.max(np.abs(cross)) / scale)


def realize(Y, values=None, *, form="auto", rtol=None):
    """A network of springs, dampers and inerters whose admittance is Y.

    Parameters
    ----------
    Y : Network, control.TransferFunction or (num, den)
        A positive-real admittance [N s/m] (see :func:`isd_control.positive_real`); a
        network's admittance is formed exactly from its values.
    values : mapping, optional
        Parameter values when `Y` is a network with named elements.
    form : {"auto", "bott-duffin", "foster1", "foster2", "cauer1", "cauer2"}
        ``"auto"``: the recursion above, for any PR Y, with its Bott-Duffin steps as
        bridges (step 4); ``"bott-duffin"``: the same with series-parallel Bott-Duffin
        steps (one element more per step, no bridge). The classical canonical forms, for
        the admittances of one kind of energy storage with dampers, or of springs and
        inerters alone (lossless): ``"foster1"`` the parallel connection of Y's partial
        fractions, ``"foster2"`` the series connection of Z's, ``"cauer1"`` and
        ``"cauer2"`` the ladders of Y's continued fractions about infinity and about zero.
        Each has the fewest energy-storing elements, n for Y of degree n, and at most
        2n + 1 elements in all.

    rtol : float, optional
        For a python-control TransferFunction or StateSpace: the tolerance of
        :func:`~isd_control.clean_rounding` (default
        :data:`~isd_control.ROUNDING_RTOL`); in the recursion a
        coefficient, residue or real part below
        :data:`~isd_control.COEFFICIENT_RTOL` of its scale is then a
        zero (their rounding's level) instead of 1e-30 (exact input).

    Returns
    -------
    Realization
        The network (numeric element values), its element count, the method (the form
        for a classical one), the checked agreement of its admittance with Y and, for a
        python-control system, the rounding undone.

    Raises
    ------
    ParameterError
        Y is not positive real (the error names the failing condition), its
        realization needs more elements than the recursion allows, or a classical `form`
        was asked of a Y outside its classes.

    Examples
    --------
    >>> r = realize(([1.0, 1.0, 1.0], [1.0, 1.0, 4.0]))   # a biquadratic: one Bott-Duffin step
    >>> r.method, r.n_elements, r.error < 1e-10
    ('bridge', 7, True)
    >>> compact_name(r.network)           # path 1-a-2; path 1-b-2; the arm a-b
    'bridge(k=2, c=0.25 — (b=0.111111 ∥ k=0.222222); c=1, b=0.5; b=1)'
    >>> realize(([1.0, 1.0, 1.0], [1.0, 1.0, 4.0]), form="bott-duffin").n_elements
    8

    A spring-damper admittance of degree 3 in its four canonical forms, three springs each:

    >>> Y = parallel(Spring(2000.0), series(Spring(5000.0), Damper(300.0)),
    ...              series(Spring(800.0), Damper(50.0)))
    >>> [realize(Y, form=f).n_elements for f in ("foster1", "foster2", "cauer1", "cauer2")]
    [5, 5, 5, 5]
    >>> print(realize(Y, form="cauer1").network)          # doctest: +ELLIPSIS
    series(Spring(7800.0), parallel(Damper(632.87...), series(Spring(2691.67...), ...
    """
    if form not in FORMS:
        raise ParameterError("form", form, f"must be one of {', '.join(FORMS)}")
    floats = is_control_system(Y)
    test = positive_real(Y, values, rtol=rtol)
    if not test:
        raise ParameterError("Y", _shown(Y, test), f"must be positive real: {test.detail}")
    num, den = np.array(test.num), np.array(test.den)

    def build(scope):
        with mpmath.workdps(DIGITS), scope:
            if isinstance(Y, Network):
                N, D = exact_admittance(Y, values)
                g = D[0]
                N, D = [mpmath.mpf(c.numerator) / c.denominator / g for c in N], \
                    [mpmath.mpf(c.numerator) / c.denominator / g for c in D]
                # the exact N/D may share a factor exact_admittance cancelled: it is coprime
            elif isinstance(Y, str):
                # the expression multiplied out exactly (the decimals as typed), reduced
                N, D = (_mpf_poly(p) for p in test.exact_polynomials)
            else:
                N, D = [mpmath.mpf(float(c)) for c in num], [mpmath.mpf(float(c)) for c in den]
            sigma = _frequency_scale(N, D)
            if sigma != 1:
                N, D = _at_scaled_s(N, sigma), _at_scaled_s(D, sigma)
            builder = _Builder(bridges=form != "bott-duffin", sigma=sigma)
            if form in ("auto", "bott-duffin") or not N:
                net = builder.admittance(N, D) if N else None
            else:
                shape = _one_reactance_class(N, D)
                if shape is None:
                    raise ParameterError("form", form, "applies to the admittances of springs "
                                         "and inerters, springs and dampers, or inerters and "
                                         f"dampers alone; Y = {_describe(num, den)} is none of "
                                         "them (form='auto' realizes any positive-real Y)")
                dual = {"s": "1/s", "1/s": "s", "lossless": "lossless"}[shape]
                net = {"foster1": lambda: _foster(builder, N, D, "Y", shape),
                       "foster2": lambda: _foster(builder, D, N, "Z", dual),
                       "cauer1": lambda: _cauer(builder, N, D, "Y", shape, "inf"),
                       "cauer2": lambda: _cauer(builder, N, D, "Y", shape, "0")}[form]()
        return net, builder, _error(net, num, den)

    net = None
    if floats:
        # float coefficients: a residue or real part at their rounding's level is a zero.
        # Coefficients that carry more than rounding (a least-squares fit's 1e-8) can make
        # that step meet a degenerate case; the exact recursion on the floats as given,
        # which never takes a residue for a zero, is then the route
        try:
            net, builder, error = build(_tolerances(COEFFICIENT_RTOL,
                                                    ROUNDING_RTOL if rtol is None else rtol))
            if not error <= REALIZATION_RTOL:
                net = None
        except (ArithmeticError, RuntimeError, ValueError):
            net = None
    if net is None:
        try:
            net, builder, error = build(contextlib.nullcontext())
        except (ArithmeticError, RecursionError) as err:
            if not floats:
                raise
            raise ParameterError("Y", _shown(Y, test), "is positive real, but its float "
                                 "coefficients carry more than rounding for the synthesis to "
                                 f"realize it ({type(err).__name__} in a Bott-Duffin step); "
                                 "give it as exact coefficients, an expression or a Network"
                                 ) from None
    if floats and net is not None:
        # float coefficients leave residue elements (a damper of 3e-7 N s/m beside 3000):
        # each whose removal moves Y(jω) by less than RESIDUE_RTOL at every frequency is
        # dropped (checked on a grid two decades past Y's poles and zeros either side)
        w = _grid(num, den)
        target = np.polyval(num, 1j * w) / np.polyval(den, 1j * w)

        def keeps(n):
            Yn = n.admittance()
            got = np.polyval(Yn.num[0][0], 1j * w) / np.polyval(Yn.den[0][0], 1j * w)
            return bool(np.all(np.abs(got - target) <= RESIDUE_RTOL * np.abs(target)))
        net = _without_residue(net, keeps)
        error = _error(net, num, den)
    if floats and not error <= REALIZATION_RTOL:
        raise ParameterError("Y", _shown(Y, test), f"is positive real, but its network's "
                             f"admittance differs from Y by {error:.3g} relative (more than "
                             f"{REALIZATION_RTOL:g}): its coefficients carry more than rounding")
    if not error <= REALIZATION_RTOL:
        raise RuntimeError(f"realization bug: the network's admittance differs from Y by {error:.3g} "
                           "relative")
    if form not in ("auto", "bott-duffin"):
        method = form
    elif builder.bridge_steps:
        method = "bridge"
    else:
        method = "bott-duffin" if builder.bott_duffin else ("ladder" if builder.dual else "foster")
    return Realization(net, _count(net), method, error, test.num, test.den, test.rounding)


def _grid(num, den):
    """Frequencies [rad/s] two decades below and above Y's nonzero poles and zeros."""
    r = np.abs(np.concatenate([np.roots(num) if len(num) > 1 else [],
                               np.roots(den) if len(den) > 1 else []]))
    r = r[r > 0]
    lo, hi = (r.min(), r.max()) if r.size else (1.0, 1.0)
    return np.geomspace(lo / 100, hi * 100, 400)


def _without_residue(net, keeps):
    """`net` with every element of a series or parallel connection removed whose removal
    `keeps` the whole network acceptable (an element in parallel opened, one in series
    shorted), one at a time, largest savings first; bridges are kept whole."""
    from .network import Parallel, Series

    def candidates(n, rebuild):
        if isinstance(n, (Parallel, Series)):
            join = parallel if isinstance(n, Parallel) else series
            for i, part in enumerate(n.parts):
                rest = n.parts[:i] + n.parts[i + 1:]
                yield rebuild(rest[0] if len(rest) == 1 else join(*rest))
                yield from candidates(part, lambda q, i=i: rebuild(
                    join(*(n.parts[:i] + (q,) + n.parts[i + 1:]))))

    changed = True
    while changed:
        changed = False
        for smaller in candidates(net, lambda q: q):
            if keeps(smaller):
                net, changed = smaller, True
                break
    return net


def _mpf_poly(p):
    return [mpmath.mpf(c.numerator) / c.denominator for c in p]


@contextlib.contextmanager
def _tolerances(zero, axis):
    token = _TOLERANCES.set((mpmath.mpf(zero), mpmath.mpf(axis)))
    try:
        yield
    finally:
        _TOLERANCES.reset(token)


def _shown(Y, test):
    """Y as the user gave it, for an error message: the text typed, a system's repr, else
    the coefficients tested."""
    if isinstance(Y, str):
        return Y
    if is_control_system(Y) or isinstance(Y, Network):
        return str(Y).strip()
    return (test.num, test.den)


@dataclass(frozen=True)
class StructureMatch:
    """A small structure whose admittance family contains Y (:func:`simplest_realization`).

    Attributes
    ----------
    name : str
        The structure's compact name (the atlas's, ``k ∥ (b — c)``; without ``k ∥`` for a
        structure X on its own).
    network : Network
        The structure with the element values that give Y (SI units).
    n_elements : int
    error : float
        As ``Realization.error``: how far its admittance is from Y (within the search's
        `rtol`).

    Examples
    --------
    >>> m = simplest_realization("22000/s + 1/(1/(540*s) + 1/1400)", max_elements=3)[0]
    >>> m.name, m.n_elements, round(m.network.parts[1].parts[0].b)
    ('k ∥ (b — c)', 3, 540)
    """

    name: str
    network: object
    n_elements: int
    error: float


def _pattern(net):
    """Which coefficients of a family's N and D are structurally zero (generic values)."""
    rng = np.random.default_rng(0)
    values = {k: float(10 ** rng.uniform(1, 3)) for k in net.symbols}
    n, d = net.admittance_polynomials(values)
    n = [not _poly.is_zero(c) for c in n]
    d = [not _poly.is_zero(c) for c in d]
    while n and not n[0]:
        n.pop(0)
    return tuple(n), tuple(d)


#: Element values of a structure match lie within this factor of the scales of Y (spring
#: ``|Y|`` ω, damper ``|Y|``, inerter ``|Y|`` / ω at the geometric mean ω of its roots): beyond it an
#: element is effectively rigid or absent and a smaller structure is the match.
MATCH_RANGE = 1e6


def _solve_values(net, num, den, seed, starts):
    """Element values making the network's admittance N/D (None if no start reaches it)."""
    import scipy.optimize
    names = net.symbols
    roots = np.concatenate([np.roots(den) if len(den) > 1 else [], np.roots(num) if len(num) > 1 else []])
    roots = np.abs(roots[np.abs(roots) > 0])
    w = float(np.exp(np.mean(np.log(roots)))) if roots.size else 1.0
    y = abs(complex(np.polyval(num, 1j * w) / np.polyval(den, 1j * w)))
    kind_scale = {"k": y * w, "c": y, "b": y / w}
    base = np.array([math.log(kind_scale[name[0]]) for name in names])
    span = math.log(MATCH_RANGE)
    lo, hi = base - span, base + span
    rng = np.random.default_rng(seed)
    n_den, n_num = np.linalg.norm(den), np.linalg.norm(num)

    def batch(X):                                  # the cross residual of many points at once
        vals = {name: np.exp(X[:, i]) for i, name in enumerate(names)}
        n, d = net.admittance_polynomials(vals)
        n, d = _poly.to_array(n, (X.shape[0],)), _poly.to_array(d, (X.shape[0],))
        out = []
        for nr, dr in zip(n, d):
            cross = np.polysub(np.polymul(nr, den), np.polymul(num, dr))
            out.append(cross / (np.linalg.norm(nr) * n_den + n_num * np.linalg.norm(dr)))
        width = max(len(o) for o in out)
        return np.array([np.pad(o, (width - len(o), 0)) for o in out])

    def fun(x):
        return batch(x[None])[0]

    def jac(x):
        h = 1e-7 * np.maximum(1.0, np.abs(x))
        R = batch(np.vstack([x, x + np.diag(h)]))
        return ((R[1:] - R[0]) / h[:, None]).T

    best = None
    with np.errstate(all="ignore"):
        for _ in range(starts):
            x0 = base + rng.uniform(-3, 3, base.size)
            res = scipy.optimize.least_squares(fun, x0, jac=jac, bounds=(lo, hi), method="trf",
                                               xtol=1e-15, ftol=1e-15, gtol=1e-15,
                                               max_nfev=100 * base.size)
            if best is None or res.cost < best.cost:
                best = res
            if best.cost < 1e-26:
                break
    if best is None or not np.all(np.isfinite(best.x)):
        return None
    # at the range's edge an element is rigid or absent: the smaller structure is the match
    if np.any(best.x <= lo + 1e-6) or np.any(best.x >= hi - 1e-6):
        return None
    return dict(zip(names, np.exp(best.x)))


def simplest_realization(Y, values=None, *, max_elements=5, max_inerters=1, seed=0, starts=4,
                         rtol=REALIZATION_RTOL):
    """The atlas's structures whose admittance family contains Y exactly, smallest first.

    Parameters
    ----------
    Y : Network, control.TransferFunction, (num, den) or str
        A positive-real admittance [N s/m].
    values : mapping, optional
        Parameter values when `Y` is a network with named elements.
    max_elements : int
        Largest structure searched: the atlas's struts k ∥ X with up to ``max_elements``
        elements in all (X of up to one fewer), and the networks X on their own.
    max_inerters : int
        At most this many inerters (default 1, as in the atlas).
    seed : int
        Seed of the least-squares starts.
    starts : int
        Starts per structure (element values in log coordinates around the scales of Y).
    rtol : float
        How closely a structure's admittance must equal Y (the measure of
        ``Realization.error``): by default :data:`~isd_control.networks.synthesis.REALIZATION_RTOL`, exactly to rounding;
        a fitted admittance, itself accurate to its fit, needs a looser one.

    Returns
    -------
    list of StructureMatch
        Every structure, with its values, whose admittance equals Y to `rtol`; empty when
        none of them holds Y.

    Examples
    --------
    >>> [m.name for m in simplest_realization("22000/s + 1/(1/(540*s) + 1/1400)", max_elements=3)]
    ['k ∥ (b — c)']
    """
    from ..errors import MAX_STARTS, check_count, check_seed
    seed = check_seed("seed", seed, generator=False)
    starts = check_count("starts", starts, 1, MAX_STARTS)
    max_inerters = check_count("max_inerters", max_inerters, 0)
    from ..errors import check_number
    rtol = check_number("rtol", rtol, low=0.0)
    if rtol >= 1:
        raise ParameterError("rtol", rtol, "must be below 1")
    test = positive_real(Y, values)
    if not test:
        raise ParameterError("Y", (test.num, test.den), f"must be positive real: {test.detail}")
    max_elements = check_count("max_elements", max_elements, 1, 6)
    num, den = np.array(test.num), np.array(test.den)
    # a family can hold Y only with Y's pattern of zero coefficients (a spring path's pole at
    # 0, an inerter's at infinity, ...): the generic structural zeros of its polynomials
    want = (tuple(bool(c != 0) for c in num), tuple(bool(c != 0) for c in den))
    found = []
    seen = set()
    for n in range(1, max_elements + 1):
        families = []
        for s in enumerate_networks(n, max_inerters=max_inerters):
            families.append((compact_name(s.network), s.network, n))
        if n >= 2:
            for s in enumerate_networks(n - 1, max_inerters=max_inerters):
                families.append((s.name, s.strut, n))
        for name, net, count in families:
            if name in seen or _pattern(net) != want:
                continue
            seen.add(name)
            vals = _solve_values(net, num, den, seed, starts)
            if vals is None:
                continue
            numeric = _numeric(net, vals)
            err = _error(numeric, num, den)
            if err <= rtol:
                found.append(StructureMatch(name, numeric, count, err))
    found.sort(key=lambda m: (m.n_elements, m.name))
    return found


def _numeric(net, values):
    """The network with its named values put in."""
    from .network import Bridge, Parallel
    if isinstance(net, Spring):
        return Spring(float(values[net.k]) if isinstance(net.k, str) else net.k)
    if isinstance(net, Damper):
        return Damper(float(values[net.c]) if isinstance(net.c, str) else net.c)
    if isinstance(net, Inerter):
        return Inerter(float(values[net.b]) if isinstance(net.b, str) else net.b)
    parts = [_numeric(p, values) for p in net.parts]
    if isinstance(net, Bridge):
        return Bridge(tuple(parts))
    return (parallel if isinstance(net, Parallel) else series)(*parts) if len(parts) > 1 else parts[0]
