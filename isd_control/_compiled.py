"""Straight-line evaluators: the model traced once, compiled, cached per car.

The car's polynomials (:meth:`QuarterCar.polynomials`, the model written once) are run a
single time on symbolic values; every arithmetic operation is recorded, and structural
zeros vanish as they do in the numeric runs. Two compilers read the record:

* :func:`compile_car`: one design. The recorded operations become lines of Python on
  plain floats, followed by Åström's recursion unrolled for the traced degree.
* :func:`compile_batch`: a batch. The same operations on numpy arrays, each written into
  a row of a workspace the caller provides (rows reused once a value is dead, so a call
  allocates nothing of the batch's size), followed by the recursion in the form of the
  general array route. Parameters that are one value for the whole batch stay floats.

The arithmetic is that of the general route, operation for operation (the results are
equal bit for bit). The traces assume what the general route decides at run time: that
no strut value is zero (a zero damper or inerter in series changes the structure) and
that the road has a low-cut pole. Callers check those and otherwise take the general
route; the batch evaluator also returns None where any entry leaves the common case
(a failing Routh pivot, a vanishing leading coefficient, feedthrough, overflow).
"""

import math
import threading

import numpy as np

from . import _poly

__all__ = ["Sym", "compile_car", "compile_lean", "compile_batch", "workspace"]

#: Routh pivots below this fraction of their scale count as zero (as in h2).
_PIVOT_RTOL = 1e-13


class _Tape:
    def __init__(self):
        self.lines, self.n, self.seen = [], 0, {}

    def emit(self, expr):
        # the same operation on the same operands gives the same bits: computed once
        hit = self.seen.get(expr)
        if hit is not None:
            return hit
        name = f"t{self.n}"
        self.n += 1
        self.lines.append(f"    {name} = {expr}")
        self.seen[expr] = out = Sym(self, name)
        return out


def _is_one(o):
    """A factor of exactly 1.0: x * 1.0 is x, bit for bit, and is not recorded."""
    return type(o) is float and o == 1.0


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
        return self if _is_one(o) else self.tape.emit(f"{self.name} * {_ref(o)}")

    def __rmul__(self, o):
        return self if _is_one(o) else self.tape.emit(f"{_ref(o)} * {self.name}")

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


def compile_car(car, weighting=None, bumped=False):
    """The straight-line evaluator of a car: ``f(*values, pole, gain) -> (vars, ok)``.

    Parameters
    ----------
    car : QuarterCar
    weighting : {None, "Wk", "Wd", "We"}
        ISO 2631-1 weighting of the body acceleration, as in :meth:`QuarterCar.polynomials`.
    bumped : bool
        The evaluator takes a last argument ``fb``: one factor per live coefficient (the
        denominator's, then the numerators', in order) multiplying it, for the rounding
        check of :func:`isd_control.h2.variances_checked`.

    Returns
    -------
    names : tuple of str
        The value names, in the order of the arguments (``ms, mu, kt`` and the strut's).
    f : callable
        ``f(*[values[k] for k in names], road.pole, road.noise_gain)`` returns the three
        variances, whether every Routh pivot passed, and ``margin``: the smallest pivot
        over its scale, or the failing one (as :func:`isd_control.h2.variances_checked`
        uses it). The variances are None where a leading coefficient vanishes or a
        coefficient is not finite (the general route handles those). ``f.n_coefficients``
        counts the live coefficients.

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
    den, nums = car.polynomials(values, _Road(tape), weighting=weighting)
    # every live coefficient times a factor (1.0, exact, unless a check perturbs it)
    count = [0]

    def scaled(p):
        out = []
        for x in p:
            if _poly.is_zero(x):
                out.append(x)
            else:
                out.append(tape.emit(f"{_ref(x)} * fb[{count[0]}]") if bumped else x)
                count[0] += 1
        return tuple(out)

    den, nums = scaled(den), [scaled(b) for b in nums]
    den = list(_poly.trim(den))
    n1 = max([len(den)] + [len(b) for b in nums])
    den = list(_poly.pad_front(den, n1))
    nums = [list(_poly.pad_front(b, n1)) for b in nums]
    body = list(tape.lines)
    body += _recursion(den, nums)
    src = (f"def _evaluate({', '.join('v_' + k for k in names)}, a_, q_"
           + (", fb" if bumped else "") + "):\n" + "\n".join(body) + "\n")
    scope = {"math": math, "inf": math.inf, "_PIVOT_RTOL": _PIVOT_RTOL}
    exec(compile(src, f"<isd_control scalar evaluator of {car.name}>", "exec"), scope)
    f = scope["_evaluate"]
    f.n_coefficients = count[0]
    return names, f


def compile_lean(plan, names, f, inertance, value_range):
    """One design from a parameter dict with given keys: the checks of
    :meth:`QuarterCar.resolve_floats` and the evaluator `f`, in one prepared function.

    Parameters
    ----------
    plan : tuple
        The plan of :meth:`QuarterCar.resolve_floats` for these keys: per resolved value
        (key, how, arg), how = 0 a checked default, 1 a given value in `value_range`,
        2 a given strut value, 3 an eccentric inertance from its geometry's sources.
    names, f
        The evaluator of :func:`compile_car`.
    inertance : callable
        Eq. (2), :func:`isd_control.inerter.inertance`.
    value_range : (float, float)
        The range of nonzero values [SI units].

    Returns
    -------
    callable
        ``g(params, pole, gain)``: the evaluator's (variances, stable, margin), or None where
        a value is not a float, fails a check or is zero (the general route then decides,
        and names any error).
    """
    lo, hi = value_range
    keys, lines = [], []
    for key, how, arg in plan:
        if how == 0:
            if arg == 0.0:                     # a zero default: never the lean route
                lines.append("    return None")
            lines.append(f"    v_{key} = {arg!r}")
            continue
        if how == 3:
            refs = []
            for given, x in arg:
                if given:
                    keys.append(x)
                    refs.append(f"g_{x}")
                else:
                    refs.append(repr(x))
            e, p, m, r = refs
            lines += [f"    if not (0.0 <= {e} < inf and 0.0 < {p} < inf and 0.0 < {m} < inf "
                      f"and 0.0 < {r} < inf):",
                      "        return None",
                      f"    v_{key} = _inertance({e}, {p}, {m}, {r})"]
        else:
            keys.append(key)
            lines.append(f"    v_{key} = g_{key}")
        # a zero strut value changes the structure: the general route (as for resolve)
        lines += [f"    if not {lo!r} <= v_{key} <= {hi!r}:", "        return None"]
    head = [f"    g_{k} = params[{k!r}]" for k in keys]
    if keys:
        head += ["    if not (" + " and ".join(f"type(g_{k}) is float" for k in keys) + "):",
                 "        return None"]
    call = ", ".join(f"v_{k}" for k in names)
    src = ("def _lean(params, a_, q_):\n" + "\n".join(head + lines)
           + f"\n    return _f({call}, a_, q_)\n")
    scope = {"inf": math.inf, "_inertance": inertance, "_f": f}
    exec(compile(src, "<isd_control lean evaluator>", "exec"), scope)
    return scope["_lean"]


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


# --- batches ------------------------------------------------------------------------------

class _Value:
    """A traced value of the batch tape: an array (one entry per design) or a float."""

    __slots__ = ("tape", "id", "arr")

    def __init__(self, tape, id, arr):
        self.tape, self.id, self.arr = tape, id, arr

    def __add__(self, o):
        return self.tape.op("add", self, o)

    def __radd__(self, o):
        return self.tape.op("add", o, self)

    def __sub__(self, o):
        return self.tape.op("subtract", self, o)

    def __rsub__(self, o):
        return self.tape.op("subtract", o, self)

    def __mul__(self, o):
        return self if _is_one(o) else self.tape.op("multiply", self, o)

    def __rmul__(self, o):
        return self if _is_one(o) else self.tape.op("multiply", o, self)

    def __truediv__(self, o):
        return self.tape.op("divide", self, o)

    def __rtruediv__(self, o):
        return self.tape.op("divide", o, self)

    def __neg__(self):
        return self.tape.op("negative", self)

    def __abs__(self):
        return self.tape.op("absolute", self)

    def __pow__(self, o):
        return self.tape.op("power", self, o)

    # the trace assumes nonzero values (see the module docstring)
    def __eq__(self, o):
        return False

    def __ne__(self, o):
        return True

    __hash__ = object.__hash__


#: Python operators of the scalar lines, by numpy ufunc name.
_INFIX = {"add": "+", "subtract": "-", "multiply": "*", "divide": "/", "power": "**"}


class _BatchTape:
    """Operations in order: (result, ufunc name, operands); guards as (None, kind, operands)."""

    def __init__(self):
        self.ops, self.n, self.seen = [], 0, {}

    def value(self, arr):
        self.n += 1
        return _Value(self, self.n, arr)

    def op(self, name, *args):
        # the same operation on the same operands gives the same bits: computed once
        key = (name,) + tuple(a.id if isinstance(a, _Value) else ("c", float(a)) for a in args)
        hit = self.seen.get(key)
        if hit is not None:
            return hit
        arr = any(isinstance(a, _Value) and a.arr for a in args)
        out = self.value(arr)
        self.ops.append((out, name, args))
        self.seen[key] = out
        return out

    def guard(self, kind, *args):
        """Return None from the evaluator unless the condition holds for every entry."""
        self.ops.append((None, kind, args))


_GUARDS = {  # kind: (array condition, float condition), with {0}, {1} the operands
    "finite": ("np.isfinite({0}).all()", "-inf < {0} < inf"),
    "nonzero": ("{0}.all()", "{0} != 0.0"),
    "zero": ("not {0}.any()", "{0} == 0.0"),
    "positive": ("({0} > 0.0).all()", "{0} > 0.0"),
    "greater": ("({0} > {1}).all()", "{0} > {1}"),
}


def compile_batch(car, arrays, weighting=None, bumped=False):
    """The batch evaluator of a car for designs that vary in the parameters `arrays`.

    Parameters
    ----------
    car : QuarterCar
    arrays : tuple of str
        Names of the values given as arrays (one entry per design, all of one length);
        the others are floats.
    weighting : {None, "Wk", "Wd", "We"}
        As in :meth:`QuarterCar.polynomials`.
    bumped : bool
        Take one factor array per live coefficient (the rounding check of
        :func:`isd_control.h2.variances_checked`) as a further argument ``fb``.

    Returns
    -------
    names : tuple of str
        The value names in the order of the arguments.
    f : callable
        ``f(*values, pole, gain, out, margin, work[, fb])``: writes the variances into the
        rows of `out` (shape (3, n)) and the smallest Routh pivot over its scale into
        `margin` (shape (n,)), using the rows of `work` (shape (``f.n_rows``, n)); returns
        True, or None where an entry leaves the common case (nothing is then vouched for).

    Examples
    --------
    >>> import numpy as np, isd_control as isd
    >>> car = isd.get_layout("passive")
    >>> names, f = compile_batch(car, ("c",))
    >>> v = car.resolve(); v["c"] = np.array([800.0, 1000.0]); road = isd.RoadModel()
    >>> out, margin = np.empty((3, 2)), np.empty(2)
    >>> f(*[v[k] for k in names], road.pole, road.noise_gain, out, margin,
    ...   np.empty((f.n_rows, 2)))
    True
    >>> np.sqrt(out[2]).round(1)            # RMS tire load [N]
    array([995.7, 915.3])
    """
    tape = _BatchTape()
    names = tuple(["ms", "mu", "kt"] + [s for s in car.strut.symbols if s not in ("ms", "mu", "kt")])
    arrays = frozenset(arrays)
    inputs = {k: tape.value(k in arrays) for k in names}
    road = _Road.__new__(_Road)
    road.pole, road.noise_gain = tape.value(False), tape.value(False)
    den, nums = car.polynomials(inputs, road, weighting=weighting)
    fb = []
    if bumped:
        def scaled(p):
            out = []
            for x in p:
                if _poly.is_zero(x):
                    out.append(x)
                else:
                    fb.append(tape.value(True))
                    out.append(x * fb[-1])
            return tuple(out)
        den, nums = scaled(den), [scaled(b) for b in nums]
    results = _batch_recursion(tape, den, nums)
    argnames = {inputs[k].id: "v_" + k for k in names}
    argnames[road.pole.id], argnames[road.noise_gain.id] = "a_", "q_"
    argnames.update({x.id: f"fb{i}" for i, x in enumerate(fb)})
    src, n_rows = _emit(tape, argnames, results)
    header = ", ".join(["v_" + k for k in names] + ["a_", "q_", "out_", "margin_", "work_"]
                       + (["fb_"] if bumped else []))
    unpack = [f"    {', '.join(f'fb{i}' for i in range(len(fb)))}, = fb_"] if fb else []
    rows = [f"    {', '.join(f'w{i}' for i in range(n_rows))}, = work_"] if n_rows else []
    src = f"def _evaluate({header}):\n" + "\n".join(unpack + rows + src) + "\n"
    scope = {"np": np, "inf": math.inf, "_PIVOT_RTOL": _PIVOT_RTOL}
    exec(compile(src, f"<isd_control batch evaluator of {car.name}>", "exec"), scope)
    f = scope["_evaluate"]
    f.n_rows, f.n_coefficients, f.source = max(n_rows, 1), len(fb), src
    return names, f


def _batch_recursion(tape, den, nums):
    """Åström's recursion on traced values, in the form of the general array route.

    Returns the variance values (one per numerator) and the margin, or guards that make
    the evaluator hand over (see :func:`compile_batch`).
    """
    # overflowing coefficients (or NaN): the general route names the error
    every = [x for x in den if not _poly.is_zero(x)] + [x for b in nums for x in b
                                                           if not _poly.is_zero(x)]
    chk = every[0]
    for x in every[1:]:
        chk = chk + x
    tape.guard("finite", chk)
    den = list(_poly.trim(den))
    n1 = max([len(den)] + [len(b) for b in nums])
    a = list(_poly.pad_front(den, n1))
    bs = [list(_poly.pad_front(b, n1)) for b in nums]
    if _poly.is_zero(a[0]):
        raise ValueError("the traced denominator has no leading coefficient")
    tape.guard("nonzero", a[0])                 # a parameter product underflowing to zero
    for b in bs:                                # feedthrough: the general route gives inf
        if not _poly.is_zero(b[0]):
            tape.guard("zero", b[0])
    bs = [b[1:] for b in bs]
    n = len(a) - 1
    if n == 0:
        raise ValueError("the traced car has no dynamics")

    def mul(x, y):
        return 0 if _poly.is_zero(x) or _poly.is_zero(y) else x * y

    a0inv = 1.0 / a[0]
    if _poly.is_zero(a[-1]):
        ws = 1.0
    else:
        ws = abs(a[-1] * a0inv) ** (1.0 / n)
        tape.guard("positive", ws)              # zero or inf: the general route decides
        tape.guard("finite", ws)
    inv = 1.0 / ws
    fac = [a0inv]
    for i in range(n):
        fac.append(fac[-1] * inv)
    a = [1.0] + [mul(x, f) for x, f in zip(a[1:], fac[1:])]
    bs = [[mul(y, f) for y, f in zip(b, fac[1:])] for b in bs]
    scale = [1.0] + [0 if _poly.is_zero(x) else abs(x) for x in a[1:]]
    margin = math.inf
    totals = [0] * len(bs)
    for k in range(n, 0, -1):
        a1, s1 = a[1], scale[1]
        if _poly.is_zero(a1):
            raise ValueError("a structurally zero Routh pivot")   # never stable
        ratio = a1 / s1
        tape.guard("greater", a1, _PIVOT_RTOL * s1)
        margin = tape.op("minimum", margin, ratio)
        alpha = a[0] / a1
        half_inv_alpha = 0.5 / alpha
        betas = [0 if _poly.is_zero(b[0]) else b[0] / a1 for b in bs]
        for i, beta in enumerate(betas):
            if not _poly.is_zero(beta):
                term = beta * (beta * half_inv_alpha)
                totals[i] = term if _poly.is_zero(totals[i]) else totals[i] + term
        if k == 1:
            break
        abs_alpha = abs(alpha)
        new_a, new_s = [], []
        for i in range(k):
            if i % 2 and i + 2 <= k and not _poly.is_zero(a[i + 2]):
                new_a.append(a[i + 1] - alpha * a[i + 2] if not _poly.is_zero(a[i + 1])
                             else -(alpha * a[i + 2]))
                new_s.append(scale[i + 1] + abs_alpha * scale[i + 2]
                             if not _poly.is_zero(scale[i + 1]) else abs_alpha * scale[i + 2])
            else:
                new_a.append(a[i + 1])
                new_s.append(scale[i + 1])
        new_bs = []
        for b, beta in zip(bs, betas):
            nb = []
            for i in range(k - 1):
                if i % 2 and not _poly.is_zero(beta) and not _poly.is_zero(a[i + 2]):
                    nb.append(b[i + 1] - beta * a[i + 2] if not _poly.is_zero(b[i + 1])
                              else -(beta * a[i + 2]))
                else:
                    nb.append(b[i + 1])
            new_bs.append(nb)
        a, scale, bs = new_a, new_s, new_bs
    return [0.0 if _poly.is_zero(t) else t * ws for t in totals], margin


def _bref(x, names):
    if isinstance(x, _Value):
        return names[x.id]
    return repr(float(x))


def _emit(tape, argnames, results):
    """Lines of the batch evaluator: dead operations dropped, array results in reused rows."""
    variances, margin = results
    # liveness: an operation is needed if a guard, a result or a needed operation reads it
    needed = {v.id for v in list(variances) + [margin] if isinstance(v, _Value)}
    for out, _, args in reversed(tape.ops):
        if out is None or out.id in needed:
            needed.update(a.id for a in args if isinstance(a, _Value))
    ops = [(o, name, args) for o, name, args in tape.ops if o is None or o.id in needed]
    last = {}
    for i, (_, _, args) in enumerate(ops):
        for x in args:
            if isinstance(x, _Value):
                last[x.id] = i
    for v in list(variances) + [margin]:
        if isinstance(v, _Value):
            last[v.id] = len(ops)               # read at the end
    names = dict(argnames)
    free, n_rows, lines = [], 0, []
    for i, (out, name, args) in enumerate(ops):
        refs = [_bref(x, names) for x in args]
        if out is None:
            cond = _GUARDS[name][0 if any(isinstance(x, _Value) and x.arr for x in args) else 1]
            lines += [f"    if not ({cond.format(*refs)}):", "        return None"]
            continue
        # rows whose value is read for the last time here can take the result
        for x in args:
            if (isinstance(x, _Value) and x.arr and last.get(x.id) == i and x.id not in argnames
                    and names[x.id] not in free):
                free.append(names[x.id])
        if not out.arr:
            names[out.id] = f"t{out.id}"
            if name in _INFIX:
                expr = f"{refs[0]} {_INFIX[name]} {refs[1]}"
            elif name == "negative":
                expr = f"-{refs[0]}"
            elif name == "absolute":
                expr = f"abs({refs[0]})"
            else:                                 # minimum
                expr = f"min({refs[0]}, {refs[1]})"
            lines.append(f"    {names[out.id]} = {expr}")
            continue
        if free:
            row = free.pop()
        else:
            row, n_rows = f"w{n_rows}", n_rows + 1
        names[out.id] = row
        lines.append(f"    np.{name}({', '.join(refs)}, out={row})")
    for k, v in enumerate(variances):
        lines.append(f"    out_[{k}] = {_bref(v, names)}")
    lines.append(f"    margin_[...] = {_bref(margin, names)}")
    lines.append("    return True")
    return lines, n_rows


_LOCAL = threading.local()


def workspace(rows, n):
    """Rows of scratch space for a batch evaluator, kept per thread and reused.

    Reusing it avoids allocating (and the operating system zeroing) fresh memory for
    every intermediate array of every call; each thread has its own, so concurrent
    calls never share rows.

    Parameters
    ----------
    rows, n : int
        Rows needed and entries per row.

    Returns
    -------
    ndarray
        A (rows, n) view of the thread's workspace, grown when too small.
    """
    w = getattr(_LOCAL, "work", None)
    if w is None or w.shape[0] < rows or w.shape[1] < n:
        old = (0, 0) if w is None else w.shape
        w = np.empty((max(rows, old[0]), max(n, old[1])))
        _LOCAL.work = w
    return w[:rows, :n]
