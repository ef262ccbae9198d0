"""Mechanical networks of springs, dampers and inerters, and their admittances.

The admittance Y(s) of a two-terminal mechanical element maps the relative
velocity across it to the force through it (force-current analogy):

* spring  ``Spring(k)``:  Y = k / s   [N/m]
* damper  ``Damper(c)``:  Y = c       [N s/m]
* inerter ``Inerter(b)``: Y = b s     [kg]

Elements combine with :func:`parallel` (admittances add) and :func:`series`
(the force is shared, so Y = 1 / (1/Y1 + 1/Y2); note this is *not*
:func:`control.series`, which multiplies transfer functions), and five networks
with :func:`bridge` (a Wheatstone bridge: the smallest connection that is neither
series nor parallel, which the transformerless syntheses need).

An element's constant is a number or the name of a parameter (a string such
as ``"c"``) resolved when the admittance is evaluated, so that one network
serves a whole batch of parameter values.
"""

from dataclasses import dataclass
import functools
import numbers

import numpy as np

from .. import _poly
from ..errors import ParameterError, ParameterTypeError, check_nonnegative, check_positive

__all__ = ["Network", "Spring", "Damper", "Inerter", "Series", "Parallel", "Bridge", "series",
           "parallel", "bridge"]


class Network:
    """Base class of every two-terminal mechanical network.

    Examples
    --------
    >>> from isd_control import Spring, Damper, parallel
    >>> net = parallel(Spring(), Damper())
    >>> isinstance(net, Network), net.symbols, net.n_storage
    (True, ('k', 'c'), 1)

    The public surface that the models build on: :meth:`~isd_control.Network.check_values`
    (range-check a parameter mapping once) and :meth:`~isd_control.Network.admittance_polynomials`
    (numerator and denominator of Y(s) as coefficient tuples of
    ``isd_control._poly``, structural zeros kept as such). Subclasses
    implement ``_coefficients(values, exact)`` behind the latter.
    """

    @functools.cached_property
    def symbols(self):
        """tuple of str: the parameter names the network refers to, in order of appearance."""
        seen = []
        for el in self.elements():
            sym = el.symbol
            if sym is not None and sym not in seen:
                seen.append(sym)
        return tuple(seen)

    def elements(self):
        """Iterate over the elementary springs, dampers and inerters."""
        raise NotImplementedError

    @functools.cached_property
    def canonical_key(self):
        """A key equal for networks that differ only in the order and grouping of their
        series and parallel connections (both commutative and associative).

        Examples
        --------
        >>> from isd_control import Spring, Damper, Inerter, parallel, series
        >>> a = parallel(Spring(), series(Inerter(), Damper()))
        >>> b = parallel(series(Damper(), Inerter()), Spring())
        >>> a.canonical_key == b.canonical_key, repr(a) == repr(b)
        (True, False)
        """
        return self._canonical()

    @property
    def n_storage(self):
        """int: number of energy-storing elements (springs and inerters)."""
        return sum(1 for el in self.elements() if not isinstance(el, Damper))

    def coefficients(self, values=None):
        """Admittance numerator and denominator coefficients, batched.

        Parameters
        ----------
        values : mapping of str to array_like, optional
            Values of the network's named parameters (SI units); arrays
            broadcast against each other.

        Returns
        -------
        num, den : ndarray
            Coefficients along the last axis, highest power of s first.
        """
        vals = self.check_values(values or {})
        num, den = self._coefficients(vals, False)
        shape = np.broadcast_shapes(*(np.shape(v) for v in vals.values()))
        return _poly.to_array(num, shape), _poly.to_array(den, shape)

    def admittance(self, params=None):
        """Admittance Y(s) [N s/m] as an exact python-control transfer function.

        Common factors are cancelled at every series/parallel step, where
        they can only arise from the factors two branches share (powers of s
        exactly, other roots matched to 1e-8 relative), so the degree never
        exceeds the number of energy-storing elements.

        Parameters
        ----------
        params : mapping of str to float, optional
            Values of the named parameters (scalars).

        Returns
        -------
        control.TransferFunction
            Y(s) = F(s) / V(s), force [N] over relative velocity [m/s], with a
            monic denominator.

        Examples
        --------
        >>> from isd_control import Spring, Damper, parallel
        >>> Y = parallel(Spring(22000.0), Damper(1000.0)).admittance()
        >>> Y.num[0][0], Y.den[0][0]
        (array([ 1000., 22000.]), array([1., 0.]))
        """
        import control
        vals = self.check_values(params or {}, scalar=True)
        num, den = self._coefficients(vals, True)
        num, den = _poly.to_array(num), _poly.to_array(den)
        lead = den[np.nonzero(den)[0][0]]
        return control.tf(num / lead, den / lead)

    def admittance_polynomials(self, values, *, exact=False):
        """Numerator and denominator of Y(s) as coefficient tuples, from checked values.

        Parameters
        ----------
        values : mapping
            Output of :meth:`~isd_control.Network.check_values` (floats, or arrays that broadcast).
        exact : bool
            Also cancel shared non-structural factors numerically (scalar
            values only); powers of s and identical parts are always
            cancelled structurally.

        Returns
        -------
        num, den : tuple
            Coefficients highest power first; entries are floats, arrays, or the
            structural zero ``0`` of ``isd_control._poly``.

        Examples
        --------
        >>> from isd_control import Spring, Damper, parallel
        >>> parallel(Spring(), Damper()).admittance_polynomials({"k": 2.0, "c": 3.0})
        ((3.0, 2.0), (1.0, 0))
        """
        return self._coefficients(values, exact)

    def element_polynomials(self, values):
        """Admittance N/D and, for every element, its velocity and force as shares of the
        velocity across the network: the network's *internal* outputs.

        For the relative velocity V across the network, the element ``i`` (in the order of
        :meth:`elements`) has velocity ``(a_i / D) V`` and force ``(f_i / D) V``, with
        polynomials a_i, f_i found without any division: a parallel group passes its
        velocity to every part, a series group its force (each part's velocity is its share
        of the impedance). (N, D) are those of :meth:`~isd_control.Network.admittance_polynomials` (the same
        structural cancellations), so the shares belong to the same model.

        Parameters
        ----------
        values : mapping
            Output of :meth:`~isd_control.Network.check_values`; every element nonzero (an element of value 0
            is an open circuit that changes the structure: leave it out of the network).

        Returns
        -------
        num, den : tuple
            As :meth:`~isd_control.Network.admittance_polynomials`.
        shares : list of (tuple, tuple)
            (a_i, f_i) per element.

        Examples
        --------
        >>> from isd_control import Spring, Damper, series
        >>> num, den, shares = series(Spring(), Damper()).element_polynomials({"k": 4.0, "c": 2.0})
        >>> num, den                     # Y = kc / (c s + k)
        ((8.0,), (2.0, 4.0))
        >>> shares[1]                    # the damper: velocity k/(cs+k) V, force kc/(cs+k) V
        ((4.0,), (8.0,))
        """
        for el in self.elements():
            if np.any(np.asarray(el._value(values)) == 0):
                raise ParameterError(el.symbol or type(el).__name__, 0.0,
                                     "an element of value 0 is an open circuit: leave it out "
                                     "of the network to get the loads of the others")
        return self._shares(values)

    def _shares(self, values):
        num, den = self._coefficients(values, False)
        return num, den, [(den, num)]

    @functools.cached_property
    def _symbol_checks(self):
        """Symbol -> range check: > 0 if any spring uses it, else >= 0."""
        checks = {}
        for el in self.elements():
            if el.symbol is not None and checks.get(el.symbol) is not check_positive:
                checks[el.symbol] = check_positive if el._positive else check_nonnegative
        return checks

    def check_values(self, values, *, scalar=False):
        """The network's parameter values, range-checked once (the arithmetic trusts them).

        Parameters
        ----------
        values : mapping of str to array_like
            At least every name in :attr:`symbols` (SI units: k [N/m], c
            [N s/m], b [kg]); other keys are ignored.
        scalar : bool
            Require scalars (a single design).

        Returns
        -------
        dict of str to float or ndarray
            The network's own parameters, checked: > 0 where a spring uses the
            name, >= 0 otherwise.

        Raises
        ------
        ParameterError, ParameterTypeError
            Naming the parameter, its value and what is allowed.

        Examples
        --------
        >>> from isd_control import Spring, Damper, parallel
        >>> parallel(Spring(), Damper()).check_values({"k": 22000.0, "c": 1000.0, "x": 1})
        {'k': 22000.0, 'c': 1000.0}
        """
        out = {}
        for sym, check in self._symbol_checks.items():
            if sym not in values:
                raise ParameterError(sym, None, f"needs a value: the network {self} uses it")
            v = values[sym]
            if scalar and np.ndim(v) != 0:
                raise ParameterTypeError(sym, v, "must be a scalar here")
            out[sym] = check(sym, v)
        return out

    # Combination by operators: a | b in parallel, a + b in series would be
    # ambiguous with transfer-function algebra, so only explicit functions.

    def __str__(self):
        return self._describe()


def _check_value(cls_name, attr, value, positive):
    if isinstance(value, str):
        if not value.isidentifier():
            raise ParameterError(attr, value, "a parameter name must be a Python identifier")
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterTypeError(attr, value, f"{cls_name} takes a real number or a parameter name")
    check = check_positive if positive else check_nonnegative
    return float(check(attr, value))


class _Element(Network):
    _attr = ""
    _positive = False

    def __post_init__(self):
        object.__setattr__(self, self._attr,
                           _check_value(type(self).__name__, self._attr,
                                        getattr(self, self._attr), self._positive))

    @property
    def symbol(self):
        """str or None: the parameter name, if the element's constant is symbolic."""
        v = getattr(self, self._attr)
        return v if isinstance(v, str) else None

    def elements(self):
        yield self

    def _value(self, values):
        v = getattr(self, self._attr)
        return values[v] if isinstance(v, str) else v

    def _describe(self):
        return f"{type(self).__name__}({getattr(self, self._attr)!r})"

    def _canonical(self):
        v = getattr(self, self._attr)
        return (type(self).__name__, ("sym", v) if isinstance(v, str) else ("num", float(v)))


@dataclass(frozen=True, repr=False)
class Spring(_Element):
    """Linear spring, admittance k/s.

    Parameters
    ----------
    k : float or str
        Stiffness [N/m] (> 0), or the name of the parameter holding it.

    Examples
    --------
    >>> Y = Spring(22000.0).admittance()      # 22000 / s
    >>> Y.num[0][0], Y.den[0][0]
    (array([22000.]), array([1., 0.]))
    """

    k: object = "k"
    _attr = "k"
    _positive = True

    def __repr__(self):
        return self._describe()

    def _coefficients(self, values, exact):
        return (self._value(values),), (1.0, _poly.Z)


@dataclass(frozen=True, repr=False)
class Damper(_Element):
    """Linear viscous damper, admittance c.

    Parameters
    ----------
    c : float or str
        Damping coefficient [N s/m] (>= 0), or the name of the parameter.

    Examples
    --------
    >>> Y = Damper(1000.0).admittance()
    >>> Y.num[0][0], Y.den[0][0]
    (array([1000.]), array([1.]))
    """

    c: object = "c"
    _attr = "c"

    def __repr__(self):
        return self._describe()

    def _coefficients(self, values, exact):
        return (self._value(values),), (1.0,)


@dataclass(frozen=True, repr=False)
class Inerter(_Element):
    """Ideal inerter, admittance b s.

    Parameters
    ----------
    b : float or str
        Inertance [kg] (>= 0), or the name of the parameter. For the
        paper's eccentric ball-screw inerter see :func:`isd_control.inertance`.

    Examples
    --------
    >>> Y = Inerter(500.0).admittance()       # 500 s, improper on its own
    >>> Y.num[0][0], Y.den[0][0]
    (array([500.,   0.]), array([1.]))
    """

    b: object = "b"
    _attr = "b"

    def __repr__(self):
        return self._describe()

    def _coefficients(self, values, exact):
        return (self._value(values), _poly.Z), (1.0,)


class _Group(Network):
    """A network of parts (series, parallel, bridge): the parts checked, their elements."""

    def _set_parts(self, count_ok, count_rule):
        parts = tuple(self.parts)
        if not count_ok(len(parts)):
            raise ParameterError("parts", parts, count_rule)
        for p in parts:
            if not isinstance(p, Network):
                raise ParameterTypeError("parts", p, "each part must be a Spring, Damper, "
                                         "Inerter or a network of them")
        object.__setattr__(self, "parts", parts)

    def elements(self):
        for p in self.parts:
            yield from p.elements()


class _Composite(_Group):
    _joiner = ""

    def _shares(self, values):
        return _composite_shares(self, values)

    def __post_init__(self):
        self._set_parts(lambda n: n >= 2, f"{type(self).__name__} needs at least two networks")

    def _describe(self):
        return f"{self._joiner}(" + ", ".join(p._describe() for p in self.parts) + ")"

    def _canonical(self):
        keys = []
        for p in self.parts:
            k = p.canonical_key
            if k[0] == type(self).__name__:          # nested same kind: associativity
                keys.extend(k[1])
            else:
                keys.append(k)
        return (type(self).__name__, tuple(sorted(keys, key=repr)))

    def __repr__(self):
        return self._describe()

    def _coefficients(self, values, exact):
        # Identical parts are combined structurally: m equal admittances in
        # parallel are m Y, in series Y/m. This keeps the degree down without
        # relying on numerical cancellation of their (repeated) factors.
        # Parts are compared in canonical form: identical up to the order and grouping of
        # their own series and parallel connections.
        groups = []
        for part in self.parts:
            for g in groups:
                if g[0].canonical_key == part.canonical_key:
                    g[1] += 1
                    break
            else:
                groups.append([part, 1])
        num = den = None
        for part, count in groups:
            n2, d2 = part._coefficients(values, exact)
            if count > 1:
                n2, d2 = self._repeat(n2, d2, float(count))
            if num is None:
                num, den = n2, d2
            else:
                num, den = self._combine(num, den, n2, d2, exact)
        return num, den


def _composite_shares(self, values):
    """(num, den, shares) of a series or parallel network, combined exactly as
    ``_coefficients`` combines (num, den): identical parts grouped, then pairwise."""
    groups = []                                  # [part, indices of its identical copies]
    for i, part in enumerate(self.parts):
        for g in groups:
            if g[0].canonical_key == part.canonical_key:
                g[1].append(i)
                break
        else:
            groups.append([part, [i]])
    num = den = None
    by_part = {}
    for part, idx in groups:
        n2, d2, s2 = part._shares(values)
        if len(idx) > 1:
            # m equal parts: (m N, D) in parallel, (N, m D) in series; each copy's share of
            # the group's velocity is then unchanged (the same velocity, or V/m over m D)
            n2, d2 = self._repeat(n2, d2, float(len(idx)))
        if num is None:
            num, den = n2, d2
            for i in idx:
                by_part[i] = list(s2)
            continue
        m1, m2 = self._share_factors(num, den, n2, d2)
        num, den = self._combine(num, den, n2, d2, False)
        for i in by_part:
            by_part[i] = [(_poly.polymul(a, m1), _poly.polymul(f, m1)) for a, f in by_part[i]]
        for i in idx:
            by_part[i] = [(_poly.polymul(a, m2), _poly.polymul(f, m2)) for a, f in s2]
    return num, den, [sh for i in range(len(self.parts)) for sh in by_part[i]]


def _split_common(p, q, exact):
    """Write p = g p1 and q = g q1 for their common factor g; return p1, q1.

    Powers of s are split off exactly (structural zero coefficients); with
    `exact` (scalar evaluation), other shared roots are matched numerically.
    """
    j = _poly.trailing_zeros([p, q])
    p, q = _poly.drop_trailing(p, j), _poly.drop_trailing(q, j)
    if exact:
        g = _poly.common_root_factor(p, q)
        p, q = _poly.exact_divide(p, g), _poly.exact_divide(q, g)
    return p, q


@dataclass(frozen=True, repr=False)
class Parallel(_Composite):
    """Networks sharing both terminals: the admittances add.

    Use :func:`parallel` to build one.

    Parameters
    ----------
    parts : tuple of Network
        Two or more networks.

    Examples
    --------
    >>> Parallel((Spring(1.0), Damper(2.0))).admittance().num[0][0]
    array([2., 1.])
    """

    parts: tuple
    _joiner = "parallel"

    @staticmethod
    def _repeat(num, den, count):
        return _poly.polyscale(num, count), den

    @staticmethod
    def _share_factors(n1, d1, n2, d2):
        # the combined denominator is D1 D2r = D2 D1r: shares over D1 (D2) take D2r (D1r)
        d1r, d2r = _split_common(d1, d2, False)
        return d2r, d1r

    @staticmethod
    def _combine(n1, d1, n2, d2, exact):
        # N1/D1 + N2/D2 over the least common denominator: only the factors
        # shared by D1 and D2 can be common to the sum's numerator and
        # denominator (each N_i/D_i being coprime).
        d1r, d2r = _split_common(d1, d2, exact)
        return (_poly.polyadd(_poly.polymul(n1, d2r), _poly.polymul(n2, d1r)),
                _poly.polymul(d1, d2r))


@dataclass(frozen=True, repr=False)
class Series(_Composite):
    """Networks carrying the same force: Y = 1 / (1/Y1 + 1/Y2).

    Use :func:`series` to build one.

    Parameters
    ----------
    parts : tuple of Network
        Two or more networks.

    Examples
    --------
    >>> Series((Spring(2.0), Spring(2.0))).admittance().num[0][0]   # 1 N/m over s
    array([1.])
    """

    parts: tuple
    _joiner = "series"

    @staticmethod
    def _repeat(num, den, count):
        return num, _poly.polyscale(den, count)

    @staticmethod
    def _share_factors(n1, d1, n2, d2):
        # one force: part j's velocity is (D_j N_other_r / D) V, so shares over D1 (D2)
        # take N2r (N1r)
        n1r, n2r = _split_common(n1, n2, False)
        return n2r, n1r

    @staticmethod
    def _combine(n1, d1, n2, d2, exact):
        # Y1 Y2 / (Y1 + Y2) = N1 N2 / (N1 D2 + N2 D1): no division by an
        # element of zero admittance. Only factors shared by N1 and N2 can be
        # common to numerator and denominator: they are taken out first.
        n1r, n2r = _split_common(n1, n2, exact)
        num = _poly.polymul(n1, n2r)
        den = _poly.trim(_poly.polyadd(_poly.polymul(n1r, d2), _poly.polymul(n2r, d1)))
        # Two open circuits (zero admittance values) in series are open too:
        # where the denominator vanishes identically, 0/0 becomes 0/1*s^m.
        values = [x for x in den if not _poly.is_zero(x)]
        dead = values[0] == 0
        for x in values[1:]:
            dead = dead & (x == 0)
        if np.any(dead):
            den = (np.where(dead, 1.0, den[0]),) + den[1:]
        # A branch with an open circuit in series (a zero damper or inerter) carries no
        # force: Y = 0 exactly. Its denominator becomes 1 where it can, so that no
        # spurious factor (a pole at s = 0, say) is left for the car to share.
        nvals = [x for x in num if not _poly.is_zero(x)]
        if nvals and not _poly.is_zero(den[-1]):
            zero = nvals[0] == 0
            for x in nvals[1:]:
                zero = zero & (x == 0)
            if np.any(zero):
                new = []
                for i, x in enumerate(den):
                    if _poly.is_zero(x):
                        new.append(x)
                        continue
                    y = np.where(zero, 1.0 if i == len(den) - 1 else 0.0, x)
                    new.append(float(y) if np.ndim(y) == 0 else y)
                den = tuple(new)
        return num, den


def _flatten(cls, parts):
    out = []
    for p in parts:
        if isinstance(p, cls):
            out.extend(p.parts)
        else:
            out.append(p)
    return tuple(out)


def parallel(*parts):
    """Connect networks in parallel (admittances add).

    Parameters
    ----------
    *parts : Network
        Two or more springs, dampers, inerters or networks of them.

    Returns
    -------
    Parallel

    Examples
    --------
    >>> from isd_control import Spring, Damper, Inerter, parallel
    >>> parallel(Spring(), Damper(), Inerter()).symbols
    ('k', 'c', 'b')
    """
    return Parallel(_flatten(Parallel, parts))


def series(*parts):
    """Connect networks in series (the same force through each).

    The admittance is 1 / (1/Y1 + 1/Y2 + ...): mechanical series, not the
    cascade of :func:`control.series`.

    Parameters
    ----------
    *parts : Network
        Two or more springs, dampers, inerters or networks of them.

    Returns
    -------
    Series

    Examples
    --------
    >>> from isd_control import Inerter, Damper, series
    >>> Y = series(Inerter(500.0), Damper(1000.0)).admittance()
    >>> Y.poles()
    array([-2.+0.j])
    """
    return Series(_flatten(Series, parts))


#: The bridge's symmetries fixing its terminals as a pair: the identity, the two terminals
#: swapped (arms 1<->2, 3<->4), the two inner nodes swapped (1<->3, 2<->4), and both.
_BRIDGE_SYMMETRIES = ((0, 1, 2, 3, 4), (1, 0, 3, 2, 4), (2, 3, 0, 1, 4), (3, 2, 1, 0, 4))


@dataclass(frozen=True, repr=False)
class Bridge(_Group):
    """Five networks in a bridge: neither series nor parallel.

    Terminal 1 is joined to an inner node a by ``parts[0]`` and to an inner node b by
    ``parts[2]``; a is joined to terminal 2 by ``parts[1]``, b by ``parts[3]``; ``parts[4]``
    joins a and b. Use :func:`bridge` to build one.

    Parameters
    ----------
    parts : tuple of Network
        Exactly five networks (the arms 1-a, a-2, 1-b, b-2, a-b).

    Notes
    -----
    The admittance comes from the node equations over the common denominator of the arms
    (no division; the formula is :meth:`node_polynomials`); powers of s common to its
    numerator and denominator are cancelled structurally, other common factors (a bridge
    realizing a low-degree function keeps many) numerically in
    :meth:`~isd_control.Network.admittance`. A *balanced* bridge (Y1 Y4 = Y2 Y3) carries
    no force in its middle arm and has the admittance of the two paths alone.

    Examples
    --------
    >>> from isd_control import Damper, bridge
    >>> net = bridge(Damper(1.0), Damper(2.0), Damper(3.0), Damper(4.0), Damper(5.0))
    >>> round(float(net.admittance().num[0][0][0]), 6)      # dampers of 1..5 N s/m
    2.394366
    """

    parts: tuple

    def __post_init__(self):
        self._set_parts(lambda n: n == 5, "a bridge has exactly five arms (1-a, a-2, 1-b, b-2, a-b)")

    @staticmethod
    def node_polynomials(arms, add, sub, mul):
        """Admittance numerator, denominator and arm velocity numerators of a bridge.

        For arms i = 1..5 with admittances Y_i = N_i/D_i (1: terminal 1 to node a, 2: a to
        terminal 2, 3: terminal 1 to node b, 4: b to terminal 2, 5: a to b), the node
        equations for a unit velocity across the terminals give, over the common
        denominator D1 D2 D3 D4 D5 (S_ij = N_i D_j + N_j D_i, the numerator of Y_i + Y_j)::

            num = N1 N2 S34 D5 + N3 N4 S12 D5 + N5 S13 S24
            den = S12 S34 D5 + N5 (S12 D3 D4 + S34 D1 D2)

        and arm i's relative velocity is D_i U_i / den, with U1 = N2 S34 D5 + N5 D3 S24,
        U2 = N1 S34 D5 + N5 D4 S13, U3 = N4 S12 D5 + N5 D1 S24, U4 = N3 S12 D5 + N5 D2 S13
        and U5 = N1 N4 D2 D3 - N2 N3 D1 D4 (zero for a balanced bridge): arm i's own shares
        (over D_i) times U_i are its elements' shares over den, with no division anywhere.

        Parameters
        ----------
        arms : sequence of (N, D)
            The five arms' numerators and denominators, in the arithmetic's representation.
        add, sub, mul : callable
            That arithmetic's sum, difference and product of two polynomials (the network
            algebra's floats with structural zeros, or exact rationals).

        Returns
        -------
        num, den : polynomial
        U : list of polynomial
            One per arm.
        """
        (N1, D1), (N2, D2), (N3, D3), (N4, D4), (N5, D5) = arms
        m = mul
        S12, S34 = add(m(N1, D2), m(N2, D1)), add(m(N3, D4), m(N4, D3))
        S13, S24 = add(m(N1, D3), m(N3, D1)), add(m(N2, D4), m(N4, D2))
        num = add(add(m(m(m(N1, N2), S34), D5), m(m(m(N3, N4), S12), D5)), m(m(N5, S13), S24))
        den = add(m(m(S12, S34), D5), m(N5, add(m(S12, m(D3, D4)), m(S34, m(D1, D2)))))
        U = [add(m(m(N2, S34), D5), m(m(N5, D3), S24)),
             add(m(m(N1, S34), D5), m(m(N5, D4), S13)),
             add(m(m(N4, S12), D5), m(m(N5, D1), S24)),
             add(m(m(N3, S12), D5), m(m(N5, D2), S13)),
             sub(m(m(N1, N4), m(D2, D3)), m(m(N2, N3), m(D1, D4)))]
        return num, den, U

    def _describe(self):
        return "bridge(" + ", ".join(p._describe() for p in self.parts) + ")"

    def __repr__(self):
        return self._describe()

    def _canonical(self):
        keys = [p.canonical_key for p in self.parts]
        return ("Bridge", min((tuple(keys[i] for i in perm) for perm in _BRIDGE_SYMMETRIES),
                              key=repr))

    def _coefficients(self, values, exact):
        num, den, _ = self._node_polynomials([p._coefficients(values, exact) for p in self.parts])
        num, den = _bridge_cancel(num, den)
        if exact:
            num, den = _verified_cancel(num, den)
        return num, den

    def _node_polynomials(self, arms):
        num, den, U = self.node_polynomials(
            arms, _poly.polyadd, lambda p, q: _poly.polyadd(p, _poly.polyscale(q, -1.0)),
            _poly.polymul)
        return _poly.trim(num), _poly.trim(den), U

    def _shares(self, values):
        inner = [p._shares(values) for p in self.parts]
        num, den, U = self._node_polynomials([(n, d) for n, d, _ in inner])
        j = _poly.trailing_zeros([num, den])
        shares = [(_poly.polymul(a, u), _poly.polymul(f, u))
                  for (_, _, sh), u in zip(inner, U) for a, f in sh]
        num, den = _bridge_cancel(num, den)
        out = []
        for a, f in shares:
            # an element's velocity and force shares are bounded wherever Y is (at real
            # s > 0 every arm is a positive conductance): they hold the same power of s
            a, f = _poly.trim(a), _poly.trim(f)
            out.append((_drop_power(a, j), _drop_power(f, j)))
        return num, den, out


def _bridge_cancel(num, den):
    """Cancel the powers of s common to a bridge's numerator and denominator (structural
    zeros); a denominator identically zero (every path open) is an open circuit, 0/1."""
    num, den = list(num), list(den)
    if all(_poly.is_zero(x) or np.all(np.asarray(x) == 0) for x in den):
        return (0.0,), (1.0,)
    j = _poly.trailing_zeros([tuple(num), tuple(den)])
    return _poly.drop_trailing(tuple(num), j), _poly.drop_trailing(tuple(den), j)


def _verified_cancel(num, den):
    """Cancel the roots a scalar bridge's numerator and denominator share, where that is safe.

    A bridge realizing a low-degree function shares many roots, some of them multiple (a
    Bott-Duffin bridge's Richards factor, say), which rounding splits by ~sqrt(eps): pairing
    the roots then cancels some of a cluster and leaves the rest, and the quotient is far from
    N/D. The cancellation is kept only where the reduced ratio equals N/D at the roots'
    magnitudes on the imaginary axis (1e-10 relative); otherwise N/D is returned whole, which
    is exact to rounding (its shared roots are stable internal modes, harmless to the H2
    route)."""
    g = _poly.common_root_factor(num, den)
    if g.size == 1:
        return num, den
    n2, d2 = _poly.exact_divide(num, g), _poly.exact_divide(den, g)
    p, q, p2, q2 = (_poly.to_array(x) for x in (num, den, n2, d2))
    mags = np.abs(np.concatenate([np.roots(p), np.roots(q)])) if p.size > 1 else np.ones(1)
    s = 1j * np.concatenate([mags[mags > 0], [1.0]])
    with np.errstate(all="ignore"):
        full, reduced = np.polyval(p, s) / np.polyval(q, s), np.polyval(p2, s) / np.polyval(q2, s)
    ok = np.all(np.abs(reduced - full) <= 1e-10 * np.maximum(np.abs(full), 1e-300))
    return (n2, d2) if ok else (num, den)


def _drop_power(p, j):
    if j == 0:
        return p
    if len(p) <= j or not all(_poly.is_zero(x) for x in p[len(p) - j:]):
        # the shares' s-powers are structural like the network's: a share that does not
        # carry them would be unbounded where the network is not
        if all(_poly.is_zero(x) for x in p):
            return (_poly.Z,)
        raise RuntimeError("bridge shares: a share without the network's power of s")
    return tuple(p[:len(p) - j])


def bridge(a1, a2, b1, b2, middle):
    """Connect five networks as a bridge (Wheatstone): neither series nor parallel.

    Parameters
    ----------
    a1, a2 : Network
        The path through inner node a: terminal 1 to a, a to terminal 2.
    b1, b2 : Network
        The path through inner node b: terminal 1 to b, b to terminal 2.
    middle : Network
        The arm joining a and b.

    Returns
    -------
    Bridge

    Examples
    --------
    >>> from isd_control import Spring, Damper, Inerter, bridge
    >>> bridge(Spring("k1"), Damper("c1"), Inerter("b"), Spring("k2"), Damper("c2")).symbols
    ('k1', 'c1', 'b', 'k2', 'c2')
    """
    return Bridge((a1, a2, b1, b2, middle))
