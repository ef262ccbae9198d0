"""The package's exceptions and warnings, by kind, and the checks every public keyword goes through.

Three kinds of failure, each a class a caller can catch on its own:

* the user's value: :class:`ParameterError` (a ``ValueError``) and
  :class:`ParameterTypeError` (a ``TypeError``) name the parameter, its value and what is
  allowed;
* a combination the toolbox does not offer (a method or option a vehicle does not have):
  :class:`UnsupportedError`, a :class:`ParameterError` (the user chose it);
* a numerical refusal (no route could vouch for a number): :class:`AccuracyError`, an
  ``ArithmeticError`` and *not* a ``ValueError``, so catching one's own mistakes never
  hides it.

All derive from :class:`IsdError`. Where a route can answer less accurately than asked,
it warns with :class:`AccuracyWarning` instead.
"""

__all__ = ["IsdError", "ParameterError", "ParameterTypeError", "UnsupportedError", "AccuracyError",
           "AccuracyWarning", "check_positive", "check_nonnegative",
           "check_finite", "check_count", "check_seed", "check_choice", "check_path", "check_flag",
           "check_mapping", "check_number",
           "check_memory", "check_batch", "MAX_IN_MEMORY_BYTES", "MAX_STARTS", "MAX_GENERATIONS"]

from collections.abc import Mapping
import math
import numbers
import os

import numpy as np


class IsdError(Exception):
    """The base of every exception the toolbox raises on purpose.

    Parameters
    ----------
    message : str
        What failed and why.

    Examples
    --------
    >>> all(issubclass(e, IsdError) for e in (ParameterError, ParameterTypeError,
    ...                                        UnsupportedError, AccuracyError))
    True
    """

    def __init__(self, message):
        super().__init__(message)


class ParameterError(IsdError, ValueError):
    """A parameter has a value outside what the model allows.

    Attributes
    ----------
    name : str
        The parameter's name (the paper's symbol where there is one).
    value : object
        The offending value.
    allowed : str
        What would have been accepted.

    Examples
    --------
    >>> import isd_control as isd
    >>> try:
    ...     isd.h2_rms("series", {"p": 0.0})
    ... except isd.ParameterError as err:
    ...     print(err.name, "|", err)
    p | parameter 'p' = 0.0: must be > 0 m
    """

    def __init__(self, name, value, allowed):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"parameter {name!r} = {_show(value)}: {allowed}")


class ParameterTypeError(IsdError, TypeError):
    """A parameter has the wrong type (for example a string where a number is needed).

    Attributes
    ----------
    name : str
        The parameter's name.
    value : object
        The offending value.
    allowed : str
        What would have been accepted.

    Examples
    --------
    >>> import isd_control as isd
    >>> try:
    ...     isd.h2_rms("passive", {"c": "abc"})
    ... except isd.ParameterTypeError as err:
    ...     print(err)
    parameter 'c' = 'abc': must be a real number or an array of them
    """

    def __init__(self, name, value, allowed):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"parameter {name!r} = {_show(value)}: {allowed}")


class UnsupportedError(ParameterError):
    """A combination the toolbox does not offer: a method, weighting or option that the
    vehicle or strut given does not have. A :class:`ParameterError` (the parameter, its
    value and what is allowed for this vehicle).

    Parameters
    ----------
    name : str
        The option's name.
    value : object
        The value given.
    allowed : str
        What this vehicle or strut takes.

    Examples
    --------
    >>> import isd_control as isd
    >>> try:
    ...     isd.h2_rms(isd.HalfCar("passive", "passive"), method="exact")
    ... except isd.UnsupportedError as err:
    ...     print(err.name)
    method
    """


class AccuracyError(IsdError, ArithmeticError):
    """No route could vouch for a number: float64 and the wider routes disagree or fail.
    An ``ArithmeticError``, not a ``ValueError``: a caller catching its own bad values does
    not catch this.

    Parameters
    ----------
    quantity : str
        What could not be computed.
    reason : str
        Why.

    Examples
    --------
    >>> issubclass(AccuracyError, ValueError)
    False
    """

    def __init__(self, quantity, reason):
        self.quantity, self.reason = quantity, reason
        super().__init__(f"{quantity}: {reason}")


class AccuracyWarning(UserWarning):
    """A computation route was not accurate for a design, and a more accurate route was used
    (or none could vouch for the value returned: the message says which).

    Parameters
    ----------
    message : str
        The design, the route and how far the value may be off.

    Examples
    --------
    >>> issubclass(AccuracyWarning, UserWarning)
    True
    """

    def __init__(self, message):
        super().__init__(message)


def _show(value):
    """The value as given, shortened for large arrays (never fails on odd input)."""
    if isinstance(value, np.ndarray) and value.size > 6:
        return f"array of shape {value.shape}"
    if isinstance(value, (list, tuple)) and len(value) > 6:
        return f"{type(value).__name__} of length {len(value)}"
    text = repr(value)
    return text if len(text) <= 200 else text[:197] + "..."


_REAL = "must be a real number or an array of them"


def _as_float_array(name, value):
    """`value` as a float array; booleans, complex numbers, strings and ragged lists refused."""
    if isinstance(value, (str, bytes)) or value is None:
        raise ParameterTypeError(name, value, _REAL)
    if isinstance(value, (bool, np.bool_)):
        raise ParameterTypeError(name, value, _REAL + " (not a boolean)")
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.dtype == object:
        raise ParameterTypeError(name, value, _REAL + " (a ragged or mixed list was given)")
    kind = arr.dtype.kind
    if kind == "b":
        raise ParameterTypeError(name, value, _REAL + " (not booleans)")
    if kind == "c":
        raise ParameterTypeError(name, value, _REAL + " (not complex)")
    if kind not in "iuf":
        raise ParameterTypeError(name, value, _REAL)
    return arr.astype(float, copy=False)


def _checked(name, value, test, allowed):
    """`value` as a float (scalar) or float array, every entry passing `test`."""
    if type(value) is float or type(value) is int:
        v = float(value)
        if not math.isfinite(v):
            raise ParameterError(name, value, "must be a finite number (not NaN or inf)")
        if test is not None and not test(v):
            raise ParameterError(name, v, allowed)
        return v
    arr = _as_float_array(name, value)
    finite = np.isfinite(arr)
    if not finite.all():
        raise ParameterError(name, float(arr[~finite].flat[0]) if arr.ndim else float(arr),
                             "must be a finite number (not NaN or inf)")
    if test is not None:
        ok = test(arr)
        if not np.all(ok):
            raise ParameterError(name, float(arr[~ok].flat[0]) if arr.ndim else float(arr),
                                 allowed)
    return arr if arr.ndim else float(arr)


def check_finite(name, value):
    """Return `value` as a float or float array; raise if any entry is NaN or infinite."""
    return _checked(name, value, None, "")


def check_positive(name, value, unit=""):
    """Return `value` as a float or float array; raise unless every entry is finite and > 0."""
    if type(value) is float and 0.0 < value < math.inf:      # the common case, fast
        return value
    return _checked(name, value, lambda v: v > 0, f"must be > 0{(' ' + unit) if unit else ''}")


def check_nonnegative(name, value, unit=""):
    """Return `value` as a float or float array; raise unless every entry is finite and >= 0."""
    if type(value) is float and 0.0 <= value < math.inf:     # the common case, fast
        return value
    return _checked(name, value, lambda v: v >= 0, f"must be >= 0{(' ' + unit) if unit else ''}")


#: Largest array a call allocates for its result [bytes] (a sweep beyond it needs a store).
MAX_IN_MEMORY_BYTES = 2 * 1024**3

#: Most local searches one call starts (the bound's certificate, a fit, the simplest
#: realization): each is a full SLSQP or least-squares run, about 0.1-1 s; 10^4 of them is
#: hours, beyond is a typing slip.
MAX_STARTS = 10**4

#: Most generations (iterations) of one evolutionary search (the GA, NSGA-II, differential
#: evolution): the paper's GA stalls within 100; 10^6 is days.
MAX_GENERATIONS = 10**6


def check_memory(name, value, need, hint=""):
    """Refuse, before allocating, a result of `need` bytes beyond :data:`MAX_IN_MEMORY_BYTES`,
    naming the parameter that makes it so large.

    Examples
    --------
    >>> try:
    ...     check_memory("n_grid", 10**9, 8 * 10**9)
    ... except ParameterError as err:
    ...     print(err.name)
    n_grid
    """
    if need > MAX_IN_MEMORY_BYTES:
        raise ParameterError(name, value, f"needs {need / 1024**3:.3g} GiB in memory, more than "
                             f"the limit of {MAX_IN_MEMORY_BYTES / 1024**3:g} GiB"
                             + (f"; {hint}" if hint else ""))


def check_count(name, value, least=0, most=None):
    """`value` as an int >= `least` (and <= `most`); booleans, floats and strings refused.

    Examples
    --------
    >>> check_count("n_replicates", 20, 2)
    20
    >>> try:
    ...     check_count("n_replicates", 2.5, 2)
    ... except ParameterTypeError as err:
    ...     print(err)
    parameter 'n_replicates' = 2.5: must be an integer >= 2
    """
    allowed = f"must be an integer >= {least}" if most is None else \
        f"must be an integer in [{least}, {most:,}]"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral,)):
        raise ParameterTypeError(name, value, allowed)
    if value < least or (most is not None and value > most):
        raise ParameterError(name, value, allowed)
    return int(value)


def check_seed(name, seed, *, generator=True):
    """A seed for :func:`numpy.random.default_rng`: None, an integer in [0, 2**32), or
    (with `generator`) a ``numpy.random.Generator`` / ``SeedSequence``.

    Examples
    --------
    >>> check_seed("seed", 3)
    3
    >>> try:
    ...     check_seed("seed", -1)
    ... except ParameterError as err:
    ...     print(err)
    parameter 'seed' = -1: must be None or an integer in [0, 2**32)
    """
    if seed is None:
        return None
    if generator and isinstance(seed, (np.random.Generator, np.random.SeedSequence)):
        return seed
    allowed = "must be None or an integer in [0, 2**32)" + \
        (" or a numpy.random.Generator" if generator else "")
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, numbers.Integral):
        raise ParameterTypeError(name, seed, allowed)
    if not 0 <= seed < 2**32:
        raise ParameterError(name, seed, allowed.replace(" or a numpy.random.Generator", ""))
    return int(seed)


def check_mapping(name, value, *, pairs=False):
    """`value` as a dict: None is empty, a mapping is copied; anything else (a number, a
    string, a list of pairs) is a named error. With `pairs`, a tuple of (key, value) pairs
    is a mapping too (the form frozen dataclasses keep their defaults in).

    Examples
    --------
    >>> check_mapping("params", None), check_mapping("params", {"c": 1.0})
    ({}, {'c': 1.0})
    >>> try:
    ...     check_mapping("params", "c=1")
    ... except ParameterTypeError as err:
    ...     print(err)
    parameter 'params' = 'c=1': must be a mapping (a dict of names to values) or None
    """
    if value is None:
        return {}
    if pairs and isinstance(value, tuple) and all(
            isinstance(x, tuple) and len(x) == 2 for x in value):
        return dict(value)
    if not isinstance(value, Mapping):
        raise ParameterTypeError(name, value, "must be a mapping (a dict of names to values) "
                                 "or None")
    return dict(value)


def check_number(name, value, *, low=None, low_open=True, unit=""):
    """`value` as one finite float (not an array), above `low` (or at least it, with
    ``low_open=False``) when given.

    Examples
    --------
    >>> check_number("duration", 60, low=0.0, unit="s")
    60.0
    >>> try:
    ...     check_number("duration", [1.0, 2.0], low=0.0)
    ... except ParameterTypeError as err:
    ...     print(err)
    parameter 'duration' = [1.0, 2.0]: must be a single number, not an array
    """
    v = check_finite(name, value)
    if np.ndim(v):
        raise ParameterTypeError(name, value, "must be a single number, not an array")
    if low is not None and not (v > low if low_open else v >= low):
        raise ParameterError(name, v, f"must be {'>' if low_open else '>='} {low:g}"
                             + (f" {unit}" if unit else ""))
    return float(v)


def check_flag(name, value):
    """`value` as a bool if it is one (``True``/``False`` or a numpy boolean), else a named
    error: a string such as ``"no"`` or a number is never taken for a flag.

    Examples
    --------
    >>> check_flag("hz", True)
    True
    >>> try:
    ...     check_flag("hz", "no")
    ... except ParameterTypeError as err:
    ...     print(err)
    parameter 'hz' = 'no': must be True or False
    """
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterTypeError(name, value, "must be True or False")
    return bool(value)


def check_choice(name, value, choices):
    """`value` if it is one of `choices` (compared by equality), else a named error.

    Examples
    --------
    >>> check_choice("method", "fast", ("fast", "control"))
    'fast'
    """
    try:
        ok = any(value == c and type(value) is type(c) for c in choices)
    except Exception:                      # an array compared with a string, say
        ok = False
    if not ok:
        raise ParameterError(name, value, f"must be one of {', '.join(map(repr, choices))}")
    return value


def check_path(name, value):
    """`value` as a path string (str or os.PathLike), else a named error.

    Examples
    --------
    >>> check_path("store", "sweep_store")
    'sweep_store'
    """
    if not isinstance(value, (str, os.PathLike)) or isinstance(value, bytes):
        raise ParameterTypeError(name, value, "must be a folder path (str or os.PathLike)")
    path = os.fspath(value)
    if not path:
        raise ParameterError(name, value, "must be a non-empty path")
    if any(ord(ch) < 32 for ch in path):       # a newline, a tab, a NUL: a slip, never meant
        raise ParameterError(name, value, "must not contain control characters (a newline, "
                             "a tab, a NUL byte)")
    return path


def check_batch(params, per_design, what="the results"):
    """Refuse, before any work, a batch of designs whose arrays would need more than
    :data:`MAX_IN_MEMORY_BYTES`: the parameters' broadcast size times `per_design` bytes (the
    sweep's rule), naming ``params`` with the shapes given.

    Parameters
    ----------
    params : mapping or None
        The parameters as given (scalars or arrays that broadcast); anything else is left to
        the caller's own checks.
    per_design : int
        Bytes one design needs [bytes].
    what : str
        What the memory is for (in the message).

    Returns
    -------
    int
        The number of designs.

    Examples
    --------
    >>> import numpy as np
    >>> check_batch({"c": np.ones((10, 1)), "e": np.ones(20)}, 64)
    200
    >>> try:
    ...     check_batch({"c": np.ones((10**4, 1)), "e": np.ones(10**4)}, 64)
    ... except ParameterError as err:
    ...     print(err.name)
    params
    """
    if not isinstance(params, Mapping) or not params:
        return 1
    if all(type(v) in (int, float) for v in params.values()):
        return 1                              # one design of plain numbers: no batch
    try:
        shape = np.broadcast_shapes(*(np.shape(v) for v in params.values()))
    except Exception:                  # ragged, or shapes that do not broadcast: the caller's
        return 1
    size = math.prod(shape)
    if size * per_design > MAX_IN_MEMORY_BYTES:
        raise ParameterError("params", {k: np.shape(v) for k, v in params.items()},
                             f"a batch of {size:,} designs needs {size * per_design / 1024**3:.3g} "
                             f"GiB for {what}, more than the limit of "
                             f"{MAX_IN_MEMORY_BYTES / 1024**3:g} GiB (MAX_IN_MEMORY_BYTES); split "
                             "it, or sweep it with a store")
    return size

