"""Straight-line evaluators for one design: the model traced once, compiled, cached per car.

The car's polynomials (:meth:`QuarterCar.polynomials`, the model written once) are run a
single time on symbolic values; every arithmetic operation is recorded as one line of
Python, and structural zeros vanish as they do in the numeric runs. The recorded lines
are compiled into a function of plain floats, followed by Åström's recursion unrolled for
the traced degree. The arithmetic is that of the general route, operation for operation.

The trace assumes what the general route decides at run time: that no strut value is
zero (a zero damper or inerter in series changes the structure) and that the road has
a low-cut pole. Callers check those and otherwise take the general route.
"""

import math

from . import _poly

__all__ = ["Sym", "compile_car"]

#: Routh pivots below this fraction of their scale count as zero (as in h2).
_PIVOT_RTOL = 1e-13


class _Tape:
    def __init__(self):
        self.lines, self.n = [], 0

    def emit(self, expr):
        name = f"t{self.n}"
        self.n += 1
        self.lines.append(f"    {name} = {expr}")
        return Sym(self, name)


def _ref(x):
    return x.name if isinstance(x, Sym) else repr(float(x))


class Sym:
    """A traced value: arithmetic on it records a line of code instead of computing.

    Examples
    --------
    >>> tape = _Tape()
    >>> x = Sym(tape, "v_x")
    >>> y = 2.0 * x + x * x
    >>> tape.lines
    ['    t0 = 2.0 * v_x', '    t1 = v_x * v_x', '    t2 = t0 + t1']
    """

    __slots__ = ("tape", "name")

    def __init__(self, tape, name):
        self.tape, self.name = tape, name

    def __add__(self, o):
        return self.tape.emit(f"{self.name} + {_ref(o)}")

    def __radd__(self, o):
        return self.tape.emit(f"{_ref(o)} + {self.name}")

    def __sub__(self, o):
        return self.tape.emit(f"{self.name} - {_ref(o)}")

    def __rsub__(self, o):
        return self.tape.emit(f"{_ref(o)} - {self.name}")

    def __mul__(self, o):
        return self.tape.emit(f"{self.name} * {_ref(o)}")

    def __rmul__(self, o):
        return self.tape.emit(f"{_ref(o)} * {self.name}")

    def __truediv__(self, o):
        return self.tape.emit(f"{self.name} / {_ref(o)}")

    def __neg__(self):
        return self.tape.emit(f"-{self.name}")

    # the trace assumes nonzero values (see the module docstring)
    def __eq__(self, o):
        return False

    def __ne__(self, o):
        return True

    __hash__ = object.__hash__


class _Road:
    def __init__(self, tape):
        self.pole, self.noise_gain = Sym(tape, "a_"), Sym(tape, "q_")


def compile_car(car):
    """The straight-line evaluator of a car: ``f(*values, pole, gain) -> (vars, ok)``.

    Parameters
    ----------
    car : QuarterCar

    Returns
    -------
    names : tuple of str
        The value names, in the order of the arguments (``ms, mu, kt`` and the strut's).
    f : callable
        ``f(*[values[k] for k in names], road.pole, road.noise_gain)`` returns the three
        variances, whether every Routh pivot passed, and ``margin``: the smallest pivot
        over its scale, or the failing one (as :func:`isd_control.h2.variances_checked`
        uses it). The variances are None where a leading coefficient vanishes or a
        coefficient is not finite (the general route handles those). An optional last
        argument ``fb`` multiplies each live coefficient (``f.n_coefficients`` of them,
        the denominator's then the numerators', in order) by a factor, for the rounding
        check of :func:`isd_control.h2.variances_checked`.

    Examples
    --------
    >>> import isd_control as isd
    >>> car = isd.get_layout("passive")
    >>> names, f = compile_car(car)
    >>> names
    ('ms', 'mu', 'kt', 'k', 'c')
    >>> v = car.resolve(scalar=True); road = isd.RoadModel()
    >>> var, stable, margin = f(*[v[k] for k in names], road.pole, road.noise_gain)
    >>> round(var[0] ** 0.5, 6)            # RMS body acceleration [m/s^2]
    1.321747
    """
    tape = _Tape()
    names = tuple(["ms", "mu", "kt"] + [s for s in car.strut.symbols if s not in ("ms", "mu", "kt")])
    values = {k: Sym(tape, f"v_{k}") for k in names}
    den, nums = car.polynomials(values, _Road(tape))
    # every live coefficient times a factor (1.0, exact, unless a check perturbs it)
    count = [0]

    def scaled(p):
        out = []
        for x in p:
            if _poly.is_zero(x):
                out.append(x)
            else:
                out.append(tape.emit(f"{_ref(x)} * fb[{count[0]}]"))
                count[0] += 1
        return tuple(out)

    den, nums = scaled(den), [scaled(b) for b in nums]
    den = list(_poly.trim(den))
    n1 = max([len(den)] + [len(b) for b in nums])
    den = list(_poly.pad_front(den, n1))
    nums = [list(_poly.pad_front(b, n1)) for b in nums]
    body = list(tape.lines)
    body += _recursion(den, nums)
    src = (f"def _evaluate({', '.join('v_' + k for k in names)}, a_, q_, fb=_ONES):\n"
           + "\n".join(body) + "\n")
    scope = {"math": math, "inf": math.inf, "_PIVOT_RTOL": _PIVOT_RTOL,
             "_ONES": (1.0,) * count[0]}
    exec(compile(src, f"<isd_control scalar evaluator of {car.name}>", "exec"), scope)
    f = scope["_evaluate"]
    f.n_coefficients = count[0]
    return names, f


def _recursion(den, nums):
    """Lines of Åström's recursion for these coefficient references, unrolled."""
    n = len(den) - 1
    K = len(nums)
    ref = [_ref(x) if not _poly.is_zero(x) else None for x in den]
    if ref[0] is None:
        return ["    return None, False, 0.0"]
    every = [r for r in ref if r] + [_ref(x) for b in nums for x in b if not _poly.is_zero(x)]
    L = [f"    chk = {' + '.join(every)}",
         "    if not -inf < chk < inf:",            # an overflowing coefficient (or NaN)
         "        return None, False, 0.0",
         f"    lead = {ref[0]}",
         "    if lead == 0.0:",
         "        return None, False, 0.0"]
    # feedthrough: a numerator of full degree is unbounded
    feed = []
    for k, b in enumerate(nums):
        if not _poly.is_zero(b[0]):
            feed.append(k)
            L.append(f"    f{k} = {_ref(b[0])} != 0.0")
    a = [f"a{i}" for i in range(n + 1)]
    if n == 0:
        res = ", ".join(f"(inf if f{k} else 0.0)" if k in feed else "0.0" for k in range(K))
        return L + [f"    return [{res}], True, inf"]
    # normalization and frequency scaling in one factor per power, as in h2: 1/a0 ws^-i
    last = ref[n] if ref[n] else "0.0"
    L += ["    p0 = 1.0 / lead",
          f"    ws = abs({last} * p0) ** {1.0 / n!r}",
          "    if not 0.0 < ws < inf:",
          "        ws = 1.0",
          "    iv = 1.0 / ws",
          "    a0 = 1.0"]
    for i in range(1, n + 1):
        L.append(f"    p{i} = p{i - 1} * iv")
        L.append(f"    {a[i]} = {(ref[i] + ' * p' + str(i)) if ref[i] else '0.0'}")
    bs = []
    for k, b in enumerate(nums):
        row = []
        for j in range(n):                       # b_j (after the feedthrough term)
            x = b[j + 1]
            if _poly.is_zero(x):
                row.append(None)
            else:
                nm = f"b{k}_{j}"
                L.append(f"    {nm} = {_ref(x)} * p{j + 1}")
                row.append(nm)
        bs.append(row)
    s = [f"s{i}" for i in range(n + 1)]
    L.append("    s0 = 1.0")
    for i in range(1, n + 1):
        L.append(f"    {s[i]} = abs({a[i]})")
    L.append("    margin = inf")
    for k in range(K):
        L.append(f"    T{k} = 0.0")
    # the recursion, with names rebound per step (a[i] -> a[i+1] shift as in h2)
    a_cur, s_cur, b_cur = list(a), list(s), [list(r) for r in bs]
    for step, k in enumerate(range(n, 0, -1)):
        L += [f"    r = {a_cur[1]} / {s_cur[1]} if {s_cur[1]} > 0.0 else (0.0 if {a_cur[1]} == 0.0 "
              f"else math.copysign(inf, {a_cur[1]}))",
              "    if r < margin:",
              "        margin = r",
              f"    if not {a_cur[1]} > _PIVOT_RTOL * {s_cur[1]}:",
              f"        return [inf] * {K}, False, r",
              f"    al = {a_cur[0]} / {a_cur[1]}",
              "    h = 0.5 / al"]
        for kk in range(K):
            if b_cur[kk][0] is not None:
                L.append(f"    be{kk} = {b_cur[kk][0]} / {a_cur[1]}")
                L.append(f"    T{kk} = T{kk} + be{kk} * (be{kk} * h)")
        if k == 1:
            break
        L.append("    aa = abs(al)")
        new_a, new_s = [], []
        for i in range(k):
            if i % 2 and i + 2 <= k:
                na, ns = f"a_{step}_{i}", f"s_{step}_{i}"
                L.append(f"    {na} = {a_cur[i + 1]} - al * {a_cur[i + 2]}")
                L.append(f"    {ns} = {s_cur[i + 1]} + aa * {s_cur[i + 2]}")
                new_a.append(na)
                new_s.append(ns)
            else:
                new_a.append(a_cur[i + 1])
                new_s.append(s_cur[i + 1])
        new_b = []
        for kk in range(K):
            row = []
            for i in range(k - 1):
                bi = b_cur[kk][i + 1]
                if i % 2 and b_cur[kk][0] is not None:
                    nb = f"b_{step}_{kk}_{i}"
                    L.append(f"    {nb} = {bi if bi is not None else '0.0'} - be{kk} * {a_cur[i + 2]}")
                    row.append(nb)
                else:
                    row.append(bi)
            new_b.append(row)
        a_cur, s_cur, b_cur = new_a, new_s, new_b
    res = ", ".join((f"(inf if f{kk} else T{kk} * ws)" if kk in feed else f"T{kk} * ws")
                    for kk in range(K))
    L.append(f"    return [{res}], True, margin")
    return L
