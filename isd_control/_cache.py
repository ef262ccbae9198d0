"""Caches kept beside immutable objects, not inside them (private helper).

A frozen dataclass (a :class:`isd_control.QuarterCar`) derives prepared plans and compiled
evaluators from its fields; keeping them in its ``__dict__`` made it carry unpicklable
functions (hence a ``__getstate__``) and mixed state into a value object. Here each object's
cache is a dict held in a module table under the object's id, dropped when the object is
collected (:func:`weakref.finalize`), so an id is never reused while its entry lives.
"""

import threading
import weakref

__all__ = ["cache_of"]

_TABLE = {}
_LOCK = threading.Lock()


def cache_of(obj):
    """The cache dict of `obj` (created empty on first use).

    Parameters
    ----------
    obj : object
        Any weakly referenceable object.

    Returns
    -------
    dict

    Examples
    --------
    >>> class Thing:
    ...     pass
    >>> t = Thing()
    >>> cache_of(t)["x"] = 1
    >>> cache_of(t)
    {'x': 1}
    >>> key = id(t); del t
    >>> key in _TABLE
    False
    """
    hit = _TABLE.get(id(obj))
    if hit is None:
        with _LOCK:
            hit = _TABLE.get(id(obj))
            if hit is None:
                hit = _TABLE[id(obj)] = {}
                weakref.finalize(obj, _TABLE.pop, id(obj), None)
    return hit

