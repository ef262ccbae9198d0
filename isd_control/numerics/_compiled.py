"""Straight-line evaluators: the model traced once, compiled, cached per car.

The car's polynomials (:meth:`QuarterCar.polynomials`, the model written once) and
Åström's recursion are run a single time on traced values; every arithmetic operation is
recorded, structural zeros vanish as they do in the numeric runs, an operation repeated
on the same operands is recorded once and a product with 1.0 not at all (both exact).
The record is compiled twice over:

* :func:`compile_car`: one design, every value a float: lines of Python arithmetic.
* :func:`compile_batch`: a batch, the values that vary given as arrays: the same
  operations as numpy ufuncs writing into rows of a workspace the caller provides (a row
  is reused once its value is dead, so a call allocates nothing of the batch's size);
  the values common to the batch stay floats.

The arithmetic is that of the general routes, operation for operation: the recursion is
the one definition of :func:`isd_control.numerics.recursion.recursion`, run here on traced
values (:class:`TraceOps`), so the results are equal bit for bit. The traces assume what the
general routes decide at run time: that no strut value is zero (a zero damper or inerter
in series changes the structure) and that the road has a low-cut pole; callers check
those. Where any design leaves the common case (a failing Routh pivot, a vanishing
leading coefficient, feedthrough, overflow) an evaluator returns None and the general
route decides.
"""

import functools
import math
import threading

import numpy as np

from .. import _poly
from .._cache import cache_of
from ..models.inerter import inertance
from ..models.quarter_car import VALUE_RANGE, Step
from .recursion import PIVOT_RTOL, recursion

__all__ = ["compile_car", "compile_lean", "compile_batch", "workspace"]



class _Unsupported(Exception):
    """The traced structure never has the common case (the general route decides)."""


def _never(*args):
    """The evaluator of a structure that never has the common case."""
    return None


def _is_one(o):
    """A factor of exactly 1.0: x * 1.0 is x, bit for bit, and is not recorded."""
    return type(o) is float and o == 1.0


class _Road:
    """The road's pole and noise gain as traced values."""

    def __init__(self, pole, noise_gain):
        self.pole, self.noise_gain = pole, noise_gain


class _Value:
    """A traced value: an array (one entry per design) or a float.

    Examples
    --------
    >>> tape = _Tape()
    >>> x = tape.value(arr=False)
    >>> y = 2.0 * x + x * 1.0
    >>> [(name, len(args)) for _, name, args in tape.ops]
    [('multiply', 2), ('add', 2)]
    """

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

    # no __pow__: a fractional power's last bit differs between libm and numpy's SIMD
    # kernels, so the traced routes use none (see _poly.power_of_two_root)

    # the trace assumes nonzero values (see the module docstring)
    def __eq__(self, o):
        return False

    def __ne__(self, o):
        return True

    __hash__ = object.__hash__


#: Python operators of the scalar lines, by numpy ufunc name.
_INFIX = {"add": "+", "subtract": "-", "multiply": "*", "divide": "/"}


class _Tape:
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


def _names(car):
    return tuple(["ms", "mu", "kt"] + [s for s in car.strut.symbols if s not in ("ms", "mu", "kt")])


def _unsupported():
    f = functools.partial(_never)
    f.n_rows, f.n_coefficients, f.source = 1, 0, ""
    return f


def _trace(car, arrays, weighting, bumped):
    """The car's model and recursion on traced values (see the module docstring)."""
    tape = _Tape()
    names = _names(car)
    inputs = {k: tape.value(k in arrays) for k in names}
    road = _Road(tape.value(False), tape.value(False))
    den, nums = car.polynomials(inputs, road, weighting=weighting)
    fb = []
    if bumped:                                   # every live coefficient times a factor
        def scaled(p):
            out = []
            for x in p:
                if not _poly.is_zero(x):
                    fb.append(tape.value(bool(arrays)))
                    x = x * fb[-1]
                out.append(x)
            return tuple(out)
        den, nums = scaled(den), [scaled(b) for b in nums]
    n_live = sum(1 for p in [den] + list(nums) for x in p if not _poly.is_zero(x))
    results = _recursion(tape, den, nums)
    argnames = {inputs[k].id: "v_" + k for k in names}
    argnames[road.pole.id], argnames[road.noise_gain.id] = "a_", "q_"
    argnames.update({x.id: f"fb{i}" for i, x in enumerate(fb)})
    return tape, names, argnames, results, n_live, len(fb)


def compile_car(car, weighting=None, bumped=False):
    """The straight-line evaluator of one design: ``f(*values, pole, gain) -> (vars, margin)``.

    Parameters
    ----------
    car : QuarterCar
    weighting : {None, "Wk", "Wd", "We"}
        ISO 2631-1 weighting of the body acceleration, as in :meth:`QuarterCar.polynomials`.
    bumped : bool
        The evaluator takes a last argument ``fb``: one factor per live coefficient (the
        denominator's, then the numerators', in order) multiplying it, for the rounding
        check of :func:`isd_control.numerics.recursion.variances_checked`.

    Returns
    -------
    names : tuple of str
        The value names, in the order of the arguments (``ms, mu, kt`` and the strut's).
    f : callable
        ``f(*[values[k] for k in names], road.pole, road.noise_gain)`` returns the three
        variances and ``margin``, the smallest Routh pivot over its scale (as
        :func:`isd_control.numerics.recursion.variances_checked` uses it), or None where the design leaves
        the common case (the general route decides). ``f.n_coefficients`` counts the live
        coefficients.

    Examples
    --------
    >>> import isd_control as isd
    >>> car = isd.get_layout("passive")
    >>> names, f = compile_car(car)
    >>> names
    ('ms', 'mu', 'kt', 'k', 'c')
    >>> v = car.resolve(scalar=True); road = isd.RoadModel()
    >>> var, margin = f(*[v[k] for k in names], road.pole, road.noise_gain)
    >>> round(var[0] ** 0.5, 6)            # RMS body acceleration [m/s^2]
    1.321747
    >>> f(*[0.0 if k == "c" else v[k] for k in names], road.pole, road.noise_gain) is None
    True
    """
    try:
        tape, names, argnames, results, n_live, n_fb = _trace(car, frozenset(), weighting,
                                                              bumped)
    except _Unsupported:
        return _names(car), _unsupported()
    lines, _ = _emit(tape, argnames, results, scalar=True)
    header = ", ".join(["v_" + k for k in names] + ["a_", "q_"] + (["fb_"] if bumped else []))
    unpack = [f"    {', '.join(f'fb{i}' for i in range(n_fb))}, = fb_"] if n_fb else []
    # Python floats raise where numpy gives inf or NaN (a quotient underflowing to zero in
    # an extreme design): such a design leaves the common case too
    body = ["    try:"] + ["    " + x for x in unpack + lines] + [
        "    except (ZeroDivisionError, OverflowError):", "        return None"]
    src = f"def _evaluate({header}):\n" + "\n".join(body) + "\n"
    scope = {"inf": math.inf, "_pow2root": _poly.power_of_two_root}
    exec(compile(src, f"<isd_control scalar evaluator of {car.name}>", "exec"), scope)
    f = scope["_evaluate"]
    f.n_coefficients, f.source = n_live, src
    return names, f


def compile_lean(plan, names, f, inertance, value_range):
    """One design from a parameter dict with given keys: the checks of
    :meth:`QuarterCar.resolve_floats` and the evaluator `f`, in one prepared function.

    Parameters
    ----------
    plan : tuple of PlanStep
        :meth:`QuarterCar.float_plan` for these keys (the steps are
        :class:`isd_control.models.quarter_car.Step`).
    names, f
        The evaluator of :func:`compile_car`.
    inertance : callable
        Eq. (2), :func:`isd_control.models.inerter.inertance`.
    value_range : (float, float)
        The range of nonzero values [SI units].

    Returns
    -------
    callable
        ``g(params, pole, gain)``: the evaluator's (variances, margin), or None where
        a value is not a float, fails a check or is zero (the general route then decides,
        and names any error).
    """
    lo, hi = value_range
    keys, lines = [], []
    for key, how, arg in plan:
        if how is Step.DEFAULT:
            if arg == 0.0:                     # a zero default: never the lean route
                lines.append("    return None")
            lines.append(f"    v_{key} = {arg!r}")
            continue
        if how is Step.INERTANCE:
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
        :func:`isd_control.numerics.recursion.variances_checked`) as a further argument ``fb``.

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
    try:
        tape, names, argnames, results, n_live, n_fb = _trace(car, frozenset(arrays), weighting,
                                                              bumped)
    except _Unsupported:
        return _names(car), _unsupported()
    src, n_rows = _emit(tape, argnames, results)
    header = ", ".join(["v_" + k for k in names] + ["a_", "q_", "out_", "margin_", "work_"]
                       + (["fb_"] if bumped else []))
    unpack = [f"    {', '.join(f'fb{i}' for i in range(n_fb))}, = fb_"] if n_fb else []
    rows = [f"    {', '.join(f'w{i}' for i in range(n_rows))}, = work_"] if n_rows else []
    src = f"def _evaluate({header}):\n" + "\n".join(unpack + rows + src) + "\n"
    scope = {"np": np, "inf": math.inf, "_PIVOT_RTOL": PIVOT_RTOL,
             "_pow2root": _poly.power_of_two_root}
    exec(compile(src, f"<isd_control batch evaluator of {car.name}>", "exec"), scope)
    f = scope["_evaluate"]
    f.n_rows, f.n_coefficients, f.source = max(n_rows, 1), n_live, src
    return names, f


def _recursion(tape, den, nums):
    """Åström's recursion on traced values: :func:`isd_control.numerics.recursion.recursion` itself,
    its pivots and frequency scale recorded as guards and operations (:class:`TraceOps`).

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
        raise _Unsupported("the traced denominator has no leading coefficient")
    tape.guard("nonzero", a[0])                 # a parameter product underflowing to zero
    return recursion(TraceOps(tape), a, bs)


class TraceOps:
    """:func:`isd_control.numerics.recursion.recursion` on traced values: what the float route
    decides at a pivot becomes a guard (the compiled evaluator hands the design to the
    general route where it fails)."""

    def __init__(self, tape):
        self.tape = tape

    def feed(self, b0):
        if not _poly.is_zero(b0):               # feedthrough: the general route gives inf
            self.tape.guard("zero", b0)
        return False

    def no_dynamics(self, feed):
        raise _Unsupported("the traced car has no dynamics")

    def frequency_scale(self, a_last, a0inv, n):
        if _poly.is_zero(a_last):
            return 1.0
        r = abs(a_last * a0inv)
        self.tape.guard("positive", r)          # zero or inf: the general route decides
        self.tape.guard("finite", r)
        return self.tape.op("power_of_two_root", r, n)

    def start(self):
        return [math.inf]

    def pivot(self, state, a0, a1, s1):
        if _poly.is_zero(a1):
            raise _Unsupported("a structurally zero Routh pivot")   # never stable
        self.tape.guard("greater", a1, PIVOT_RTOL * s1)
        state[0] = self.tape.op("minimum", state[0], a1 / s1)
        return a1, a0 / a1

    def finish(self, state, totals, ws, feed):
        return [0.0 if _poly.is_zero(t) else t * ws for t in totals], state[0]


def _bref(x, names):
    if isinstance(x, _Value):
        return names[x.id]
    return repr(float(x))


def _emit(tape, argnames, results, scalar=False):
    """Lines of an evaluator: dead operations dropped, array results in reused rows; the
    results written into ``out_`` and ``margin_`` (batch) or returned (`scalar`)."""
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
    # a float value read once (and not by a minimum, whose operands are read twice) is
    # written into its reader's expression: the same operations, fewer names
    uses = {}
    for out, name, args in ops:
        for x in args:
            if isinstance(x, _Value):
                uses[x.id] = uses.get(x.id, 0) + (2 if name == "minimum" else 1)
    for v in list(variances) + [margin]:
        if isinstance(v, _Value):
            uses[v.id] = uses.get(v.id, 0) + 1
    depth = {}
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
            if name in _INFIX:
                expr = f"{refs[0]} {_INFIX[name]} {refs[1]}"
            elif name == "negative":
                expr = f"-{refs[0]}"
            elif name == "absolute":
                expr = f"abs({refs[0]})"
            elif name == "power_of_two_root":
                expr = f"_pow2root({refs[0]}, {int(args[1])})"
            else:                                 # minimum (no NaN passes the guards)
                expr = f"{refs[1]} if {refs[1]} < {refs[0]} else {refs[0]}"
            d = 1 + max([depth.get(x.id, 0) for x in args if isinstance(x, _Value)] + [0])
            if uses.get(out.id, 0) == 1 and d < 40 and name != "minimum":
                names[out.id], depth[out.id] = f"({expr})", d
            else:
                names[out.id] = f"t{out.id}"
                lines.append(f"    {names[out.id]} = {expr}")
            continue
        if free:
            row = free.pop()
        else:
            row, n_rows = f"w{n_rows}", n_rows + 1
        names[out.id] = row
        if name == "power_of_two_root":
            lines.append(f"    {row}[...] = _pow2root({refs[0]}, {int(args[1])})")
        else:
            lines.append(f"    np.{name}({', '.join(refs)}, out={row})")
    if scalar:
        lines.append(f"    return [{', '.join(_bref(v, names) for v in variances)}], "
                     f"{_bref(margin, names)}")
        return lines, n_rows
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


def evaluator(car, arrays=None, *, weighting=None, bumped=False):
    """The car's model compiled to straight-line code, traced once per form and kept beside
    the car (:func:`isd_control._cache.cache_of`).

    Parameters
    ----------
    car : QuarterCar
    arrays : iterable of str, optional
        None: the evaluator of one design in plain floats (:func:`compile_car`). Else the
        names of the values that vary over a batch: the batch evaluator
        (:func:`compile_batch`) for that pattern.
    weighting : {None, "Wk", "Wd", "We"}
        As in :meth:`QuarterCar.polynomials`.
    bumped : bool
        Take one factor per live coefficient as a last argument (the rounding check).

    Returns
    -------
    (names, f)
        Value names in argument order, and the evaluator: ``f(*[values[k] for k in names],
        road.pole, road.noise_gain)`` gives (variances, margin) bit for bit as the general
        route, or None outside the common case.

    Examples
    --------
    >>> import isd_control as isd
    >>> names, f = evaluator(isd.get_layout("series"))
    >>> names
    ('ms', 'mu', 'kt', 'k', 'b', 'c')
    """
    key = ("compiled", None if arrays is None else frozenset(arrays), weighting, bool(bumped))
    cache = cache_of(car)
    hit = cache.get(key)
    if hit is None:
        if arrays is None:
            hit = compile_car(car, weighting, bumped)
        else:
            hit = compile_batch(car, key[1], weighting, bumped)
        cache[key] = hit
    return hit


def lean_evaluator(car, keys=(), weighting=None):
    """One design from a dict of plain floats with these keys, prepared once and cached.

    Parameters
    ----------
    car : QuarterCar
    keys : tuple of str
        The keys of the parameter dict, in its order.
    weighting : {None, "Wk", "Wd", "We"}

    Returns
    -------
    callable or None
        ``g(params, road.pole, road.noise_gain)`` -> the evaluator's (variances, margin)
        for values :meth:`QuarterCar.resolve_floats` accepts and no strut value zero, else
        None (:func:`compile_lean`); None where these keys need the general route (an
        unknown key, an inertance and its geometry).

    Examples
    --------
    >>> import isd_control as isd
    >>> g = lean_evaluator(isd.get_layout("series"), ("c",))
    >>> var, margin = g({"c": 1317.0}, 0.111 * 20, 1.0)
    >>> margin > 0.01, g({"c": 1317}, 0.111 * 20, 1.0)    # an int: the general route
    (True, None)
    """
    key = ("lean", keys, weighting)
    cache = cache_of(car)
    hit = cache.get(key, False)
    if hit is False:
        plan = car.float_plan(keys)
        if plan is False:
            hit = None
        else:
            names, f = evaluator(car, weighting=weighting)
            hit = compile_lean(plan, names, f, inertance, VALUE_RANGE)
        n = cache["lean evaluators"] = cache.get("lean evaluators", 0) + 1
        if n <= 256:                        # a bounded cache (key tuples are the user's)
            cache[key] = hit
    return hit
