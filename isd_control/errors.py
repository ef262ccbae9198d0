"""Exceptions raised for bad input: they name the parameter, its value and what is allowed."""

__all__ = ["ParameterError", "ParameterTypeError", "check_positive", "check_nonnegative",
           "check_finite"]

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
    """

    def __init__(self, name, value, allowed):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"parameter {name!r} = {_show(value)}: {allowed}")


class ParameterTypeError(TypeError):
    """A parameter has the wrong type (for example a string where a number is needed)."""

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


def check_finite(name, value):
    """Return `value` as a float array; raise if any entry is NaN or infinite."""
    arr = _as_float_array(name, value)
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].flat[0] if arr.ndim else arr
        raise ParameterError(name, float(bad) if arr.ndim else value,
                             "must be a finite number (not NaN or inf)")
    return arr


def check_positive(name, value, unit=""):
    """Return `value` as a float array; raise unless every entry is finite and > 0."""
    arr = check_finite(name, value)
    if np.any(arr <= 0):
        bad = arr[arr <= 0].flat[0] if arr.ndim else float(arr)
        raise ParameterError(name, float(bad), f"must be > 0{(' ' + unit) if unit else ''}")
    return arr


def check_nonnegative(name, value, unit=""):
    """Return `value` as a float array; raise unless every entry is finite and >= 0."""
    arr = check_finite(name, value)
    if np.any(arr < 0):
        bad = arr[arr < 0].flat[0] if arr.ndim else float(arr)
        raise ParameterError(name, float(bad), f"must be >= 0{(' ' + unit) if unit else ''}")
    return arr
