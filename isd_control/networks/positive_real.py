"""Positive-real admittances: the exact test of passivity for a one-port.

A rational admittance Y(s) = N(s)/D(s) is realizable by springs, dampers and inerters
(Bott-Duffin: without transformers or levers) exactly when it is *positive real* (PR):
analytic with Re Y(s) >= 0 in the open right half-plane. For real coprime N, D this is
equivalent to two conditions that can be decided exactly on the polynomials
(M. Z. Q. Chen and M. C. Smith, "A note on tests for positive-real functions", IEEE
Trans. Automatic Control 54 (2009) 390-393):

1. N + D is strictly Hurwitz (every root in the open left half-plane), and
2. Re Y(jω) >= 0 for every ω: the numerator of the even part,
   P(ω²) = Re[N(jω) D(-jω)], is >= 0 on [0, ∞).

Condition 2 holds iff P is zero, or its leading coefficient is positive and it has no root
of odd multiplicity in (0, ∞) (where it would change sign), which a square-free
factorization and a Sturm sequence count exactly. Both run in rational arithmetic
(:mod:`isd_control._rational`) on the floats as given, so the verdict has no tolerance: a
float admittance is PR or it is not. Condition 1 implies the classical conditions on the
poles (in the closed left half-plane; those on the imaginary axis and at infinity simple
with positive residues); when it fails, the poles are examined (numerically) to say which
of them is violated.
"""

from dataclasses import dataclass
from fractions import Fraction
import functools
import math
import numbers
import re

import numpy as np

from .. import _rational as rq
from ..errors import ParameterError, ParameterTypeError
from .network import Bridge, Damper, Inerter, Network, Parallel, Series, Spring

__all__ = ["PositiveRealTest", "positive_real", "admittance_coefficients", "exact_admittance",
           "minimum_real_part", "parse_admittance", "clean_rounding", "ROUNDING_RTOL", "COEFFICIENT_RTOL",
           "is_control_system", "MAX_PARSED_DEGREE", "MAX_EXPRESSION_LENGTH", "MAX_FLOAT_DEGREE"]

#: The relative tolerance within which the float coefficients of a python-control
#: TransferFunction or StateSpace are taken to mean an exact admittance
#: (:func:`clean_rounding`): python-control's arithmetic and ``ss2tf`` leave roots that
#: should coincide (a pole and a zero of ``1/(1/(b s) + 1/c)`` combined with others, the
#: pole at 0 of a spring, a lossless pair on the imaginary axis) apart by a few ulps of
#: float64, and a double root by about the square root of that (1.5e-8 relative); 1e-7
#: covers both and is far below any element's meaningful precision.
ROUNDING_RTOL = 1e-7
#: For the same systems: a coefficient of the even part's numerator P(ω²) (the real-part
#: condition), and in synthesis a residue or real part, that is below this fraction of the
#: terms it sums is their rounding's residue, a zero (python-control's arithmetic leaves
#: about 1e-14 of an exact cancellation such as Re Y(0) = 0 of ``k ∥ (b — c)``).
COEFFICIENT_RTOL = 1e-10


def is_control_system(Y):
    """Whether `Y` is a python-control LTI system (a TransferFunction or a StateSpace)."""
    import control
    return isinstance(Y, (control.TransferFunction, control.StateSpace))


def _control_coefficients(Y):
    """num, den of a SISO continuous-time TransferFunction or StateSpace (its ``ss2tf``)."""
    import control
    if Y.ninputs != 1 or Y.noutputs != 1:
        raise ParameterError("Y", Y, "must be a single-input single-output system (force over "
                             f"velocity); it has {Y.ninputs} inputs and {Y.noutputs} outputs")
    if Y.dt not in (0, None):
        raise ParameterError("Y", Y, f"must be continuous-time (dt = {Y.dt}); a strut's "
                             "admittance is a function of s")
    if isinstance(Y, control.StateSpace):
        if Y.nstates == 0:
            return _coefficients("num", np.ravel(Y.D)), np.array([1.0])
        Y = control.ss2tf(Y)
    return _coefficients("num", Y.num[0][0]), _coefficients("den", Y.den[0][0])


def _rtol(rtol):
    if isinstance(rtol, bool) or not isinstance(rtol, numbers.Real) or not 0 <= rtol < 1e-2:
        raise ParameterError("rtol", rtol, "must be a number in [0, 0.01)")
    return float(rtol)


#: The highest multiplicity of a root at zero :func:`clean_rounding` reassembles from its
#: split: beyond it COEFFICIENT_RTOL^(1/m) reaches a fair part of the roots' scale (0.44 at
#: m = 28), where genuine roots lie (a positive-real admittance has at most simple roots
#: at zero; 4 leaves room for products of a few).
MAX_ZERO_MULTIPLICITY = 4


#: Highest degree of an admittance given by fractional float coefficients (a python-control
#: system or coefficient arrays; integer coefficients, an expression or a Network are short
#: rationals and may reach MAX_PARSED_DEGREE).
#: The exact test takes each float as the rational it is (53-bit mantissas): its Sturm and
#: Routh chains grow with the degree squared in digits (measured: degree 30 in 10 s, 40 in
#: 48 s, 50 in 236 s), and at such degrees the roots of float coefficients are not what was
#: meant anyway (the floats' rounding moves them by up to 1e-8 relative at degree 40).
MAX_FLOAT_DEGREE = 30


def _check_float_degree(Y, num, den):
    num, den = (np.trim_zeros(np.asarray(p, dtype=float), "f") for p in (num, den))
    degree = max(len(num), len(den)) - 1
    # integer coefficients are short rationals (the exact route is as fast as for an
    # expression's): only fractional floats are held to the limit
    integral = all(float(c).is_integer() for c in np.concatenate([num, den]))
    if degree > MAX_FLOAT_DEGREE and not integral:
        raise ParameterError("Y", f"float coefficients of degree {degree}",
                             f"must be of degree at most MAX_FLOAT_DEGREE = {MAX_FLOAT_DEGREE}: "
                             "beyond it their rounding decides as much as Y does; give Y as an "
                             "expression (its decimals are exact) or a Network")


def clean_rounding(num, den, rtol=ROUNDING_RTOL):
    """The admittance that float coefficients stand for, their rounding undone.

    The roots of N and D are compared: the m smallest roots of N (or of D) within
    ``COEFFICIENT_RTOL ** (1/m)`` of zero (relative to the largest root), of one size
    (within a factor 10) and m at most ``MAX_ZERO_MULTIPLICITY``, are an m-fold
    root at zero (a multiple root is split by the m-th root of its coefficients' error,
    so at that precision they cannot be told apart from it); a zero and a pole within
    ``rtol`` (relative to their size) are one common factor and cancel; a root within
    ``rtol`` of the imaginary axis (relative to its size) is put on it, one within
    ``rtol`` of zero (relative to the largest root) at zero, an imaginary part within
    ``rtol`` of zero dropped. N and D are rebuilt from the roots kept (D monic, N with Y's gain). Exact
    input is left alone: this is for coefficients formed in floats, such as
    python-control's arithmetic on transfer functions.

    Parameters
    ----------
    num, den : array_like
        Coefficients, highest power first.
    rtol : float
        The tolerance (:data:`ROUNDING_RTOL`).

    Returns
    -------
    num, den : ndarray
        The cleaned coefficients (coprime at the tolerance).
    moved : float
        The largest move of a root, relative to its size (or to the largest root, for a
        root moved to zero): 0 when nothing was within the tolerance.

    Examples
    --------
    >>> import control
    >>> s = control.tf("s")
    >>> Y = 22000 / s + 1 / (1 / (540 * s) + 1 / 1400)      # k ∥ (b — c) in python-control
    >>> num, den, moved = clean_rounding(Y.num[0][0], Y.den[0][0])
    >>> len(num), len(den), moved <= ROUNDING_RTOL
    (3, 3, True)
    """
    num = np.trim_zeros(_coefficients("num", num), "f")
    den = np.trim_zeros(_coefficients("den", den), "f")
    rtol = _rtol(rtol)
    if den.size == 0:
        raise ParameterError("den", den.tolist(), "must not be zero")
    if num.size == 0:
        return np.zeros(1), den, 0.0
    gain = num[0] / den[0]
    zeros, poles = list(np.roots(num)), list(np.roots(den))
    size = max([abs(r) for r in zeros + poles] + [0.0])
    moved = 0.0

    def at_zero(roots):
        # a root of multiplicity m at 0 is split by a relative coefficient error δ into m
        # roots of size δ^(1/m) (times the roots' scale): the m smallest roots within
        # COEFFICIENT_RTOL^(1/m) of zero cannot be told from an m-fold root there
        nonlocal moved
        order = sorted(range(len(roots)), key=lambda i: abs(roots[i]))
        m = 0
        for j in range(1, min(len(order), MAX_ZERO_MULTIPLICITY) + 1):
            near = [abs(roots[i]) for i in order[:j]]
            # split from one root, they lie on a circle: of one size (within a factor 10;
            # distinct roots 1, 1.4, 1.7 of thirty were taken for a 3-fold zero before)
            if max(near) <= COEFFICIENT_RTOL ** (1.0 / j) * size and \
                    (j == 1 or max(near) <= 10 * min(near)):
                m = j
        for i in order[:m]:
            moved = max(moved, abs(roots[i]) / size)
            roots[i] = 0j
        return roots

    if size > 0:
        zeros, poles = at_zero(zeros), at_zero(poles)
    kept = []
    for z in zeros:                        # a zero and a pole within rtol: one common factor
        if poles:
            d = [abs(z - p) / max(abs(z), abs(p), rtol * size, 1e-300) for p in poles]
            j = int(np.argmin(d))
            if d[j] <= rtol:
                moved = max(moved, d[j])
                poles.pop(j)
                continue
        kept.append(z)

    def snapped(r):
        nonlocal moved
        if abs(r) <= rtol * size:                            # at zero
            moved = max(moved, abs(r) / size if size else 0.0)
            return 0j
        re, im = r.real, r.imag
        if im != 0 and abs(re) <= rtol * abs(r):             # on the imaginary axis
            moved, re = max(moved, abs(re) / abs(r)), 0.0
        if im != 0 and abs(im) <= rtol * abs(r):             # real
            moved, im = max(moved, abs(im) / abs(r)), 0.0
        return complex(re, im)

    def rebuilt(roots, lead):
        roots = [snapped(r) for r in roots]
        c = np.array([1.0 + 0j])
        # pair each root with its conjugate (the coefficients are real): a pair (s - r)(s - r*)
        # is s² - 2 Re r s + |r|², exactly 0 in the middle for a root on the axis
        rest = sorted(roots, key=lambda r: (r.real, abs(r.imag)))
        while rest:
            r = rest.pop(0)
            if r.imag == 0:
                c = np.polymul(c, [1.0, -r.real])
                continue
            k = int(np.argmin([abs(q - r.conjugate()) for q in rest]))
            rest.pop(k)
            c = np.polymul(c, [1.0, -2.0 * r.real, r.real * r.real + r.imag * r.imag])
        return lead * np.real(c)

    return rebuilt(kept, gain), rebuilt(poles, 1.0), float(moved)


@dataclass(frozen=True)
class PositiveRealTest:
    """The verdict of :func:`positive_real`, decided exactly; why not, explained on demand.

    Attributes
    ----------
    positive_real : bool
        Whether Y is positive real (also the truth value of the test).
    num, den : tuple of float
        The coprime numerator and denominator tested (highest power first, den monic).
    rounding : float
        For a python-control system, the largest relative move of a root made to undo
        the floats' rounding (:func:`clean_rounding`; at most its ``rtol``): the verdict
        is on the admittance the coefficients stand for. 0 for exact input (a network, a
        string, coefficient sequences), which is tested exactly as given.

    Examples
    --------
    >>> t = positive_real(([1.0, 0.0], [1.0, 0.0, 1.0]))      # s / (s² + 1): lossless
    >>> bool(t), t.margin, t.condition
    (True, 0.0, '')
    """

    positive_real: bool
    num: tuple
    den: tuple
    rounding: float = 0.0

    def __bool__(self):
        return self.positive_real

    @property
    def exact_polynomials(self):
        """(N, D): the coprime numerator and denominator tested, exactly (lists of
        ``fractions.Fraction``, highest power first, D monic)."""
        return self._exact()

    def _exact(self):
        # the exact polynomials tested (set by positive_real), else the floats' rationals
        return self.__dict__.get("exact") or (rq.poly(self.num), rq.poly(self.den))

    @functools.cached_property
    def _explained(self):
        N, D = self._exact()
        P = _even_numerator(N, D)
        margin, w_min = _margin(P, D)
        if self.positive_real:
            return "", math.nan, "N + D is strictly Hurwitz and Re Y(jω) >= 0 for all ω", max(margin, 0.0)
        num, den = self.num, self.den
        found = _diagnose(np.array(num), np.array(den))
        if found is None and not _real_part_ok(P):
            detail = f"Re Y(jω) = {margin:.6g} N s/m < 0 at ω = {w_min:.6g} rad/s"
            size = abs(complex(np.polyval(num, 1j * w_min) / np.polyval(den, 1j * w_min))) \
                if math.isfinite(w_min) and w_min > 0 else 0.0
            if size and -margin <= 1e-12 * size:
                detail += (" (at the level of the coefficients' rounding: a network's admittance "
                           "is tested exactly when the Network itself is given)")
            found = ("negative real part", w_min, detail)
        elif found is None:
            found = ("not Hurwitz", math.nan, "N(s) + D(s) has a root in the closed right half-plane")
        return found + (margin,)

    @property
    def condition(self):
        """str: ``""`` when PR; otherwise the condition that fails: ``"right-half-plane
        pole"``, ``"imaginary-axis pole"`` (multiple, or with a residue that is not
        positive), ``"pole at infinity"`` / ``"zero at infinity"`` (of order above one),
        ``"negative real part"`` (Re Y(jω) < 0 at :attr:`frequency`) or ``"not Hurwitz"``
        (N + D has a root in the closed right half-plane and no single pole explains it)."""
        return self._explained[0]

    @property
    def frequency(self):
        """float: where it fails [rad/s]: the frequency with the most negative Re Y(jω), or
        the imaginary part's magnitude of the offending pole; NaN when PR."""
        return self._explained[1]

    @property
    def detail(self):
        """str: a sentence saying why."""
        return self._explained[2]

    @property
    def margin(self):
        """float: the minimum of Re Y(jω) over ω >= 0 [N s/m], negative when the real-part
        condition fails, 0 for a lossless admittance (in floats)."""
        return self._explained[3]


def _coefficients(name, c):
    arr = np.atleast_1d(np.asarray(c))
    if arr.ndim != 1 or arr.size == 0:
        raise ParameterError(name, c, "must be a non-empty 1-D sequence of coefficients, "
                                      "highest power first")
    if arr.dtype == bool or not (np.issubdtype(arr.dtype, np.integer)
                                 or np.issubdtype(arr.dtype, np.floating)):
        raise ParameterTypeError(name, c, "must hold real numbers")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ParameterError(name, c, "coefficients must be finite")
    return arr


_EXPRESSION = ("a rational expression in s: numbers, s, + - * /, ^ or ** with an integer "
               "exponent, and parentheses, e.g. '1000 + 22000/s + 1/(s/5e4 + 1/1100)'")


#: Largest degree of a parsed admittance's numerator or denominator (the exact tests and the
#: synthesis take time that grows fast with the degree; the atlas's struts have degree <= 6).
MAX_PARSED_DEGREE = 60
#: Longest expression parsed [characters].
MAX_EXPRESSION_LENGTH = 10_000


def parse_admittance(text):
    """An admittance written as a rational expression in s, as (num, den) coefficients.

    The expression is multiplied out exactly: every number is the decimal (or integer) as
    typed, a rational, so ``"300 + 1/(1/(0.3*s) + s/15000)"`` is the admittance it says,
    not its float rounding (:func:`isd_control.positive_real` and :func:`isd_control.realize` take the
    string and use these exact coefficients).

    Parameters
    ----------
    text : str
        For example ``"1000 + 22000/s"`` or ``"(s^2 + s + 1)/(s^2 + s + 4)"`` [N s/m].

    Returns
    -------
    num, den : ndarray
        Highest power first (not reduced), the exact coefficients rounded to float.

    Raises
    ------
    ParameterError
        Anything else: names, calls, attributes, a non-integer exponent, division by zero,
        a degree above ``MAX_PARSED_DEGREE``, a text longer than
        ``MAX_EXPRESSION_LENGTH``.

    Examples
    --------
    >>> num, den = parse_admittance("1000 + 22000/s")
    >>> num.tolist(), den.tolist()
    ([1000.0, 22000.0], [1.0, 0.0])
    >>> num, den = parse_admittance("1400 s^2")       # a number before s multiplies it
    >>> num.tolist(), den.tolist()
    ([1400.0, 0.0, 0.0], [1.0])
    """
    N, D = _parse_exact(text)
    return (np.array([float(c) for c in N]) if N else np.zeros(1)), np.array([float(c) for c in D])


#: A number written before s multiplies it ("1400 s^2", "2s"), as realize prints Y.
_IMPLICIT = re.compile(r"(\d|\.)\s*(?=s\b)")


def _parse_exact(text):
    """(N, D) of exact Fractions (highest power first; N trimmed, [] for zero) of `text`."""
    import ast
    if not isinstance(text, str):
        raise ParameterTypeError("admittance", text, "must be a string: " + _EXPRESSION)
    if len(text) > MAX_EXPRESSION_LENGTH:
        raise ParameterError("admittance", text[:60] + "...", f"is {len(text)} characters "
                             f"long; at most {MAX_EXPRESSION_LENGTH} are parsed")
    source = _IMPLICIT.sub(lambda m: m.group(1) + "*", text.replace("^", "**"))
    try:
        tree = ast.parse(source, mode="eval")
    except (SyntaxError, ValueError, MemoryError, RecursionError):
        raise ParameterError("admittance", text, "must be " + _EXPRESSION) from None
    one, zero = Fraction(1), Fraction(0)

    def number(node):
        if type(node.value) is int:
            return Fraction(node.value)
        piece = ast.get_source_segment(source, node)       # the decimal as typed, exactly
        try:
            return Fraction(piece.replace("_", "")) if piece else Fraction(node.value)
        except (ValueError, ZeroDivisionError):
            return Fraction(node.value)

    def checked(n, d):
        if max(len(n), len(d)) - 1 > MAX_PARSED_DEGREE:
            raise ParameterError("admittance", text, f"multiplies out to degree "
                                 f"{max(len(n), len(d)) - 1}; at most {MAX_PARSED_DEGREE}")
        return n, d

    def walk(node):                                   # a rational function as (N, D)
        if isinstance(node, ast.Expression):
            return walk(node.body)
        if isinstance(node, ast.Constant) and type(node.value) in (int, float):
            if type(node.value) is float and not math.isfinite(node.value):
                raise ParameterError("admittance", text, "numbers must be finite")
            return rq.poly([number(node)]), [one]
        if isinstance(node, ast.Name) and node.id == "s":
            return [one, zero], [one]
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
            n, d = walk(node.operand)
            return (n if isinstance(node.op, ast.UAdd) else rq.scale(n, -1)), d
        if isinstance(node, ast.BinOp):
            (an, ad) = walk(node.left)
            if isinstance(node.op, ast.Pow):
                r = node.right
                neg = isinstance(r, ast.UnaryOp) and isinstance(r.op, ast.USub)
                r = r.operand if neg else r
                if not (isinstance(r, ast.Constant) and type(r.value) is int and r.value <= 20):
                    raise ParameterError("admittance", text, "exponents must be integers (at most "
                                         "20 in size): " + _EXPRESSION)
                e = -r.value if neg else r.value
                if max(len(an), len(ad)) - 1 > 0 and \
                        (max(len(an), len(ad)) - 1) * abs(e) > MAX_PARSED_DEGREE:
                    raise ParameterError("admittance", text, "multiplies out to a degree "
                                         f"above {MAX_PARSED_DEGREE}")
                n, d = [one], [one]
                for _ in range(abs(e)):
                    n, d = rq.mul(n, an), rq.mul(d, ad)
                if e < 0 and not n:
                    raise ParameterError("admittance", text, "divides by zero")
                return checked(*((n, d) if e >= 0 else (d, n)))
            (bn, bd) = walk(node.right)
            if isinstance(node.op, (ast.Add, ast.Sub)):
                right = rq.mul(bn, ad) if isinstance(node.op, ast.Add) else \
                    rq.scale(rq.mul(bn, ad), -1)
                return checked(rq.add(rq.mul(an, bd), right), rq.mul(ad, bd))
            if isinstance(node.op, ast.Mult):
                return checked(rq.mul(an, bn), rq.mul(ad, bd))
            if isinstance(node.op, ast.Div):
                if not bn:
                    raise ParameterError("admittance", text, "divides by zero")
                return checked(rq.mul(an, bd), rq.mul(ad, bn))
        raise ParameterError("admittance", text, "must be " + _EXPRESSION)
    try:
        N, D = walk(tree)
    except RecursionError:
        raise ParameterError("admittance", text[:60] + ("..." if len(text) > 60 else ""),
                             "is nested too deeply to parse") from None
    if not D:
        raise ParameterError("admittance", text, "divides by zero")
    return rq.trim(N), rq.trim(D)


def admittance_coefficients(Y, values=None):
    """Numerator and denominator coefficients (float arrays) of an admittance.

    Parameters
    ----------
    Y : Network, control.TransferFunction, control.StateSpace, (num, den) or str
        A strut network (its parameters from `values` or its own numeric elements), a
        SISO system (a state space through ``ss2tf``; as given, not cleaned), two coefficient sequences (highest power first) or a
        rational expression in s (:func:`~isd_control.networks.positive_real.parse_admittance`) [N s/m].
    values : mapping, optional
        Parameter values of a network.

    Returns
    -------
    num, den : ndarray
    """
    import control
    if isinstance(Y, Network):
        tf = Y.admittance(values)
        return _coefficients("num", tf.num[0][0]), _coefficients("den", tf.den[0][0])
    if isinstance(Y, (control.TransferFunction, control.StateSpace)):
        return _control_coefficients(Y)
    if isinstance(Y, (tuple, list)) and len(Y) == 2:
        num, den = _coefficients("num", Y[0]), _coefficients("den", Y[1])
        if not np.any(den != 0):
            raise ParameterError("den", Y[1], "must not be zero")
        return num, den
    if isinstance(Y, str):
        return admittance_coefficients(parse_admittance(Y))
    if isinstance(Y, numbers.Number):
        raise ParameterTypeError("Y", Y, "must be a Network, a control.TransferFunction or "
                                         "(num, den) coefficient sequences")
    raise ParameterTypeError("Y", Y, "must be a Network, a control.TransferFunction or "
                                     "StateSpace, (num, den) coefficient sequences or a "
                                     "rational expression in s")


def _reduced(N, D):
    """N/D over their exact gcd, D monic; Y = 0 as ([], [1])."""
    if not N:
        return [], [Fraction(1)]
    g = rq.gcd(N, D)
    if len(g) > 1:
        N, D = rq.divmod_(N, g)[0], rq.divmod_(D, g)[0]
    return [c / D[0] for c in N], [c / D[0] for c in D]


def exact_admittance(net, values=None):
    """A network's admittance N/D in rational arithmetic on its values (coprime, D monic).

    The element values (floats) are rationals, and so is every step of the series and
    parallel algebra: a lossless part (a spring's pole at 0, an inerter's at infinity)
    contributes exactly nothing to Re Y(jω), where float coefficients would leave a rounding
    residue of either sign.

    Parameters
    ----------
    net : Network
    values : mapping, optional
        Values of its named parameters (k [N/m], c [N s/m], b [kg]), checked as by
        :meth:`isd_control.Network.check_values`.

    Returns
    -------
    N, D : list of fractions.Fraction
        Highest power first.
    """
    checked = net.check_values(values or {}, scalar=True) if net.symbols else {}

    def value(el):
        v = getattr(el, {Spring: "k", Damper: "c", Inerter: "b"}[type(el)])
        return Fraction(float(checked[v] if isinstance(v, str) else v))

    def walk(n):
        if isinstance(n, Spring):
            return [value(n)], [Fraction(1), Fraction(0)]
        if isinstance(n, Damper):
            return rq.trim([value(n)]), [Fraction(1)]
        if isinstance(n, Inerter):
            v = value(n)
            return ([v, Fraction(0)] if v else []), [Fraction(1)]
        parts = [walk(p) for p in n.parts]
        if isinstance(n, Parallel):
            N, D = [], [Fraction(1)]
            for pn, pd in parts:
                N, D = rq.add(rq.mul(N, pd), rq.mul(pn, D)), rq.mul(D, pd)
                N, D = _reduced(N, D)
            return N, D
        if isinstance(n, Series):
            if any(not pn for pn, _ in parts):             # an open part opens the series
                return [], [Fraction(1)]
            inv_n, inv_d = [], [Fraction(1)]                # 1/Y = sum of D_i / N_i
            for pn, pd in parts:
                inv_n, inv_d = rq.add(rq.mul(inv_n, pn), rq.mul(pd, inv_d)), rq.mul(inv_d, pn)
                inv_n, inv_d = _reduced(inv_n, inv_d)
            return _reduced(inv_d, inv_n)
        if isinstance(n, Bridge):
            num, den, _ = Bridge.node_polynomials(parts, rq.add, rq.sub, rq.mul)
            return _reduced(num, den) if den else ([], [Fraction(1)])   # den 0: all open
        raise ParameterTypeError("net", n, "must be built of Spring, Damper, Inerter, Series, "
                                           "Parallel and Bridge")
    return walk(net)


def _floats(p):
    return tuple(float(c) for c in p)


def _floats_shown(c):
    return [float(x) for x in c]


def _real_part(num, den, x):
    """Re Y(j√x) for x >= 0 (floats)."""
    s = 1j * np.sqrt(x)
    return np.real(np.polyval(num, s) / np.polyval(den, s))


def _even_numerator(N, D):
    """P with P(ω²) = Re[N(jω) D(-jω)] = Re Y(jω) |D(jω)|², exactly."""
    E = rq.add(rq.mul(N, rq.compose_neg(D)), rq.mul(rq.compose_neg(N), D))
    return rq.scale(rq.even_to_x(E), Fraction(1, 2))


def _rounding_cleared(P, N, D):
    """P with each coefficient that is below COEFFICIENT_RTOL of the terms it sums set to
    zero, and the largest such fraction. P(ω²)'s coefficient of x^k is a signed sum of
    n_i d_j over i + j = 2k; the same sum of |n_i| |d_j| is its scale."""
    M = rq.mul([abs(c) for c in N], [abs(c) for c in D])
    top = len(M) - 1
    scale = {(top - i) // 2: c for i, c in enumerate(M) if (top - i) % 2 == 0}
    out, worst = [], 0.0
    deg = len(P) - 1
    for i, p in enumerate(P):
        a = scale.get(deg - i, Fraction(0))
        if p and a and abs(p) <= Fraction(COEFFICIENT_RTOL) * a:
            worst = max(worst, float(abs(p) / a))
            p = Fraction(0)
        out.append(p)
    S = [scale.get(k, Fraction(0)) for k in range(max(scale), -1, -1)] if scale else []
    return rq.trim(out), worst, S


def _relative_dip(P, S):
    """The largest -P(x)/S(x) over x >= 0 (0 if P >= 0 there), in floats: S(x) > 0 is the
    sum of P's terms taken with their magnitudes, the size of P's rounding's reach. Checked
    at P's and P''s positive roots, between them, at 0 and far out."""
    p = np.array([float(c) for c in P]) if P else np.zeros(1)
    q = np.array([float(c) for c in S]) if S else np.ones(1)
    if p.size == 1:
        return max(0.0, -p[0] / max(q[-1], 1e-300))
    cand = [0.0]
    for poly in (p, np.polyder(p)):
        if poly.size > 1:
            r = np.roots(poly)
            cand += [x.real for x in r if abs(x.imag) <= 1e-6 * abs(x) and x.real > 0]
    cand = sorted(set(cand))
    cand += [(a + b) / 2 for a, b in zip(cand, cand[1:])] + [2 * cand[-1] + 1.0]
    worst = 0.0
    for x in cand:
        sx = np.polyval(q, x)
        if sx > 0:
            worst = max(worst, -np.polyval(p, x) / sx)
    return float(worst)


def _margin(P, D):
    """min over ω >= 0 of Re Y(jω) = P(x)/Q(x), Q(x) = |D(j√x)|², x = ω², in floats: at the
    critical points of P/Q, between the roots of P, at 0 and in the limit ω -> ∞. Returns
    (margin [N s/m], ω [rad/s] where it is attained)."""
    if not P:
        return 0.0, math.nan
    Q = rq.even_to_x(rq.mul(D, rq.compose_neg(D)))
    Pf, Qf = np.array(_floats(P)), np.array(_floats(Q))
    crit = np.polysub(np.polymul(np.polyder(Pf), Qf), np.polymul(Pf, np.polyder(Qf)))

    def positive_roots(p):
        p = np.trim_zeros(p, "f")
        if len(p) <= 1:
            return []
        r = np.roots(p)
        out = []
        for z in r:
            if abs(z.imag) <= 1e-9 * max(1.0, abs(z)) and z.real > 0:
                x = float(z.real)
                for _ in range(3):                    # Newton polish of the real root
                    d = np.polyval(np.polyder(p), x)
                    if d == 0:
                        break
                    nx = x - np.polyval(p, x) / d
                    if not abs(np.polyval(p, nx)) < abs(np.polyval(p, x)):
                        break
                    x = float(nx)
                out.append(x)
        return sorted(out)

    xs = [0.0] + positive_roots(crit)
    sign_roots = positive_roots(Pf)                  # and between the roots of P: a witness
    if sign_roots:
        xs += [0.5 * (a + b) for a, b in zip([0.0] + sign_roots, sign_roots + [2 * sign_roots[-1]])]
    with np.errstate(divide="ignore", invalid="ignore"):
        vals = [float(np.polyval(Pf, x) / np.polyval(Qf, x)) for x in xs]
    pairs = [(v, x) for v, x in zip(vals, xs) if not math.isnan(v)]   # 0/0 at a jω pole
    if len(P) < len(Q):                               # the limit as ω -> ∞
        pairs.append((0.0, math.inf))
    elif len(P) == len(Q):
        pairs.append((float(P[0] / Q[0]), math.inf))
    v, x = min(pairs)
    return v, math.sqrt(x)


def minimum_real_part(num, den):
    """The minimum of Re Y(jω) over ω >= 0 and where it is attained, Y = num/den.

    Parameters
    ----------
    num, den : sequence of float
        Coefficients, highest power first.

    Returns
    -------
    (float, float)
        The minimum [N s/m] and its ω [rad/s] (``inf`` for the limit ω -> ∞): evaluated at
        the critical points of Re Y(jω) as a rational function of ω², between the roots of
        its numerator, at 0 and at infinity.

    Examples
    --------
    >>> minimum_real_part([1.0, 2.0, 3.0], [1.0, 1.0, 1.0])[0] > 0
    True
    """
    N, D = rq.poly(num), rq.poly(den)
    return _margin(_even_numerator(N, D), D)


def _real_part_ok(P):
    """Condition 2, exactly, on the even part's numerator P(x), x = ω²."""
    if not P:
        return True
    _, P1 = rq.strip_x(P)
    if P1[0] < 0:
        return False
    if len(P1) <= 2:                 # a constant, or a root at -c/a: must not be positive
        return len(P1) == 1 or P1[1] / P1[0] >= 0
    if len(P1) == 3:                 # a x² + b x + c, a > 0, c != 0: the same, in closed form
        a, b, c = P1
        if b * b - 4 * a * c <= 0:
            return True              # no real root, or a double one (no sign change)
        return c > 0 and b > 0       # both roots negative (their product c/a, sum -b/a)
    odd = rq.squarefree_odd_part(P1)
    return rq.sturm_count(odd, 0) == 0


def _diagnose(num, den):
    """Which classical pole condition Y violates (numerically), or None."""
    scale = max(1.0, float(np.max(np.abs(np.roots(den))))) if len(den) > 1 else 1.0
    poles = np.roots(den) if len(den) > 1 else np.array([])
    tol = 1e-9 * scale
    for p in poles:
        if p.real > tol:
            return ("right-half-plane pole", abs(p.imag),
                    f"Y has a pole at s = {complex(p):.6g}, in the right half-plane")
    for p in poles:
        if abs(p.real) <= tol:
            close = np.sum(np.abs(poles - p) <= 1e-6 * scale)
            if close > 1:
                return ("imaginary-axis pole", abs(p.imag),
                        f"Y has a multiple pole at s = {complex(p):.6g} on the imaginary axis")
            dprime = np.polyval(np.polyder(den), p)
            res = np.polyval(num, p) / dprime
            if not (res.real > 0):
                return ("imaginary-axis pole", abs(p.imag),
                        f"Y's pole at s = {complex(p):.6g} on the imaginary axis has residue "
                        f"{complex(res):.6g}, not positive")
    if len(num) - len(den) > 1:
        return "pole at infinity", math.inf, (f"Y has a pole of order {len(num) - len(den)} at "
                                              "infinity (at most a simple one, an inerter's, is passive)")
    if len(den) - len(num) > 1:
        return "zero at infinity", math.inf, (f"Y has a zero of order {len(den) - len(num)} at "
                                              "infinity (at most a simple one is passive)")
    if len(num) - len(den) == 1 and not num[0] / den[0] > 0:
        return "pole at infinity", math.inf, "Y's pole at infinity has a negative residue"
    return None


def positive_real(Y, values=None, *, rtol=None):
    """Whether an admittance is positive real, decided exactly, and why not.

    Parameters
    ----------
    Y : Network, control.TransferFunction, (num, den) or str
        The admittance [N s/m]: a strut network (with `values`, or numeric elements; its
        admittance formed in rational arithmetic, :func:`~isd_control.networks.positive_real.exact_admittance`), a
        python-control SISO TransferFunction or StateSpace (its float rounding undone
        within `rtol`), or numerator and denominator coefficients
        (highest power first), taken as the exact rationals the floats are, or a
        rational expression in s (:func:`~isd_control.networks.positive_real.parse_admittance`).
    values : mapping, optional
        Parameter values of a network.
    rtol : float, optional
        For a python-control TransferFunction or StateSpace (SISO, continuous), whose
        coefficients were formed in floats: the tolerance within which roots are taken to
        coincide, lie on the imaginary axis or at zero (:func:`clean_rounding`; default
        :data:`ROUNDING_RTOL`); the move made is reported as ``.rounding``. Other input
        is exact and takes no tolerance.

    Returns
    -------
    PositiveRealTest
        True-valued when Y is PR; ``.condition``, ``.frequency`` and ``.detail`` say why
        not, ``.margin`` is the minimum of Re Y(jω) [N s/m].

    Raises
    ------
    ParameterError, ParameterTypeError
        Coefficients that are not finite real numbers, a zero denominator, input of
        another kind.

    Notes
    -----
    After cancelling the exact greatest common divisor of N and D, Y is PR iff N + D is
    strictly Hurwitz (exact Routh array) and the even part's numerator P(ω²) has no root
    of odd multiplicity at ω² > 0 with a positive leading coefficient (square-free
    factorization and a Sturm count), all in rational arithmetic on the given floats.
    See the module's docstring for the source.

    Examples
    --------
    >>> import isd_control as isd
    >>> bool(positive_real(isd.parallel(isd.Spring(2.0e4), isd.Damper(1.0e3))))
    True
    >>> t = positive_real(([1.0, -1.0], [1.0, 2.0]))        # (s - 1) / (s + 2)
    >>> t.positive_real, t.condition, round(t.margin, 3)
    (False, 'negative real part', -0.5)
    >>> positive_real(([1.0], [1.0, -1.0])).condition        # 1 / (s - 1)
    'right-half-plane pole'
    """
    moved = 0.0
    if rtol is not None and not is_control_system(Y):
        raise ParameterError("rtol", rtol, "applies to a python-control TransferFunction or "
                             "StateSpace only (other input is tested exactly as given)")
    if isinstance(Y, Network):
        N, D = exact_admittance(Y, values)
    elif isinstance(Y, str):
        N, D = _parse_exact(Y)
    elif is_control_system(Y):
        rtol = _rtol(ROUNDING_RTOL if rtol is None else rtol)
        num_f, den_f, moved = clean_rounding(*_control_coefficients(Y), rtol)
        if not np.any(den_f):
            raise ParameterError("Y", Y, "has a zero denominator")
        _check_float_degree(Y, num_f, den_f)
        N, D = rq.poly(num_f), rq.poly(den_f)
    else:
        num_f, den_f = admittance_coefficients(Y, values)
        _check_float_degree(Y, num_f, den_f)
        N, D = rq.poly(num_f), rq.poly(den_f)
        if not D:
            raise ParameterError("den", _floats(den_f), "must not be zero")
    if not N:                                       # Y = 0: the open circuit, passive
        return PositiveRealTest(True, (0.0,), (1.0,), moved)
    g = rq.gcd(N, D)
    if len(g) > 1:
        N, D = rq.divmod_(N, g)[0], rq.divmod_(D, g)[0]
    lead = D[0]
    N, D = [c / lead for c in N], [c / lead for c in D]
    P = _even_numerator(N, D)
    if is_control_system(Y):
        P, residue, S = _rounding_cleared(P, N, D)
        moved = max(moved, residue)
        real_ok = _real_part_ok(P)
        if not real_ok:
            # a touching zero of Re Y(jω) (a double root of P, where a lossless pair meets
            # the real part) split by the floats' rounding: P dips below zero by its
            # rounding's size only
            dip = _relative_dip(P, S)
            if dip <= COEFFICIENT_RTOL:
                real_ok, moved = True, max(moved, dip)
        verdict = rq.strictly_hurwitz(rq.add(N, D)) and real_ok
    else:
        verdict = rq.strictly_hurwitz(rq.add(N, D)) and _real_part_ok(P)
    try:
        result = PositiveRealTest(verdict, _floats(N), _floats(D), moved)
    except OverflowError:
        # decided exactly all the same, but the coprime N/D (D monic) is not representable
        raise ParameterError("Y", ((_floats_shown(num_f), _floats_shown(den_f))
                                   if not isinstance(Y, (Network, str)) else Y),
                             "has coefficients whose ratio exceeds float64's range once the "
                             "denominator is made monic (beyond 1.8e308): scale s or Y") from None
    result.__dict__["exact"] = (N, D)               # for the explanation, computed on demand
    return result
