"""The paper's eccentric ball-screw inerter, eq. (1)-(2).

A flywheel of mass m and radius r, mounted with eccentricity e, is spun by a
ball screw of pitch p. Its moment of inertia about the screw axis is
I = m r²/2 + m e² (eq. 1, parallel-axis theorem) and the screw turns a
relative velocity v into an angular velocity 2π v / p, so the inertance is
b = I (2π/p)² (eq. 2).
"""

from dataclasses import dataclass
import math

import numpy as np

from ..errors import ParameterError, check_nonnegative, check_positive
from ..paper_data import TABLE1

__all__ = ["EccentricInerter", "inertance", "FLYWHEEL_MASS", "FLYWHEEL_RADIUS"]

#: Flywheel mass m [kg], Table 1 of the paper.
FLYWHEEL_MASS = TABLE1["m"]
#: Flywheel radius r [m], Table 1 of the paper.
FLYWHEEL_RADIUS = TABLE1["r"]


def inertance(e, p, m=FLYWHEEL_MASS, r=FLYWHEEL_RADIUS):
    """Inertance of the eccentric ball-screw inerter, eq. (2) of the paper.

    Parameters
    ----------
    e : float or array_like
        Flywheel eccentricity [m], >= 0.
    p : float or array_like
        Ball-screw pitch [m per revolution], > 0.
    m : float or array_like
        Flywheel mass [kg], > 0 (Table 1: 0.4 kg).
    r : float or array_like
        Flywheel radius [m], > 0 (Table 1: 0.1 m).

    Returns
    -------
    float or ndarray
        b = (m r²/2 + m e²)(2π/p)² [kg], broadcast over the inputs.

    Examples
    --------
    >>> round(float(inertance(0.046, 0.015)), 2)   # paper's Table 2 prints 492
    499.43
    >>> round(float(inertance(0.0, 0.01)), 2)      # a centred flywheel
    789.57
    """
    e = check_nonnegative("e", e, "m")
    p = check_positive("p", p, "m")
    m = check_positive("m", m, "kg")
    r = check_positive("r", r, "m")
    if type(e) is float and type(p) is float and type(m) is float and type(r) is float:
        try:
            # the array route's operations in its order (bit for bit), squares as
            # products: libm's pow need not round x ** 2 as numpy's square does
            w = 2.0 * math.pi / p
            b = (0.5 * m * (r * r) + m * (e * e)) * (w * w)
        except OverflowError:
            b = math.inf
        if math.isfinite(b):
            return b
    try:
        np.broadcast_shapes(*(np.shape(x) for x in (e, p, m, r)))
    except ValueError:
        raise ParameterError("params", {k: np.shape(x) for k, x in zip("epmr", (e, p, m, r))},
                             "arrays of e, p, m, r do not broadcast together (numpy rules: "
                             "trailing axes equal or 1)") from None
    with np.errstate(over="ignore", invalid="ignore"):
        e2, r2 = np.square(np.float64(e) if np.ndim(e) == 0 else e), np.square(r)
        b = (0.5 * m * r2 + m * e2) * np.square(2.0 * np.pi / np.asarray(p, dtype=float))
    if not np.all(np.isfinite(b)):
        bad = ~np.isfinite(np.broadcast_to(b, np.shape(b)))
        name, value = ("e", e) if not np.all(np.isfinite(m * e2)) else ("p", p)
        raise ParameterError(name, value, "gives an inertance b by eq. (2) that overflows "
                             f"float64 ({int(np.sum(bad))} value(s)); b must stay below ~1e308 kg")
    return b if np.ndim(b) else float(b)


@dataclass(frozen=True)
class EccentricInerter:
    """An eccentric ball-screw inerter (the paper's Figure 1).

    Parameters
    ----------
    e : float
        Flywheel eccentricity [m].
    p : float
        Screw pitch [m].
    m : float
        Flywheel mass [kg].
    r : float
        Flywheel radius [m].

    Examples
    --------
    >>> EccentricInerter(e=0.0064, p=0.026).inertance   # Table 3 prints 117
    117.75687811056905
    """

    e: float
    p: float
    m: float = FLYWHEEL_MASS
    r: float = FLYWHEEL_RADIUS

    def __post_init__(self):
        inertance(self.e, self.p, self.m, self.r)  # validates every field

    @property
    def moment_of_inertia(self):
        """float: I = m r²/2 + m e² [kg m²], eq. (1)."""
        return 0.5 * self.m * self.r**2 + self.m * self.e**2

    @property
    def inertance(self):
        """float: b = I (2π/p)² [kg], eq. (2)."""
        return inertance(self.e, self.p, self.m, self.r)
