"""Exceptions raised for bad input: they name the parameter, its value and what is allowed."""

__all__ = ["ParameterError", "ParameterTypeError", "check_positive", "check_nonnegative",
           "check_finite"]

import math

import numpy as np


class ParameterError(ValueError):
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


class ParameterTypeError(TypeError):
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


def _show(value):
    arr = np.asarray(value) if not isinstance(value, str) else None
    if arr is not None and arr.ndim > 0 and arr.size > 6:
        return f"array of shape {arr.shape}"
    return repr(value)


def _as_float_array(name, value):
    if isinstance(value, (str, bytes)) or value is None:
        raise ParameterTypeError(name, value, "must be a real number or an array of them")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterTypeError(name, value, "must be a real number or an array of them") from None
    return arr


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
    return _checked(name, value, lambda v: v > 0, f"must be > 0{(' ' + unit) if unit else ''}")


def check_nonnegative(name, value, unit=""):
    """Return `value` as a float or float array; raise unless every entry is finite and >= 0."""
    return _checked(name, value, lambda v: v >= 0, f"must be >= 0{(' ' + unit) if unit else ''}")
