"""The quarter car with an arbitrary strut network, and its road-to-output systems.

Sprung mass ms and unsprung mass mu are joined by a strut of admittance
Y(s) = N(s)/D(s); the tyre is a spring kt to the road z_r. With the dynamic
stiffness K(s) = s Y(s) (force over relative displacement), Newton's law on
each mass gives, with Δ = ms mu s⁴ + kt ms s² + K((ms + mu) s² + kt),

    z_s / z_r = kt K / Δ,      z_u / z_r = kt (ms s² + K) / Δ.

Multiplying through by D, with P = (ms mu s⁴ + kt ms s²) D + s N ((ms+mu) s² + kt):

    body acceleration       s² z_s / z_r        =  kt s³ N / P
    suspension working space (z_s - z_u) / z_r  = -kt ms s² D / P
    dynamic tire load       kt (z_u - z_r) / z_r = -kt s² (ms mu s² D + (ms+mu) s N) / P

These polynomial equations (:func:`car_polynomials`) are the one model every
path of the package uses: the python-control state space, the batched fast
H2 evaluation and the frequency responses. Written in N and D rather than Y,
an improper admittance such as b s + c + k/s (inerter in parallel) poses no
problem: it only raises the degree of N.

Since gcd(N, D) = 1, the only factors common to P and all three numerators are
powers of s (when the strut has a spring path, D has the factor s); they are
cancelled, and the single-input realization over the common denominator is
then minimal.
"""

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import scipy.linalg

from . import _poly
from .errors import ParameterError, ParameterTypeError, check_positive
from .inerter import FLYWHEEL_MASS, FLYWHEEL_RADIUS, inertance
from .network import Network
from .road import RoadModel

__all__ = ["QuarterCar", "car_polynomials", "OUTPUTS", "OUTPUT_UNITS", "TABLE1",
           "PASSIVE_DAMPING", "INERTER_KEYS", "CAR_KEYS"]

#: Names of the three responses, in the order of every array axis of size 3.
OUTPUTS = ("body_acceleration", "suspension_working_space", "dynamic_tire_load")

#: SI unit of each RMS response.
OUTPUT_UNITS = MappingProxyType({"body_acceleration": "m/s^2",
                                 "suspension_working_space": "m",
                                 "dynamic_tire_load": "N"})

#: Table 1 of the paper: ms, mu [kg], k, kt [N/m], flywheel m [kg] and r [m].
TABLE1 = MappingProxyType({"ms": 320.0, "mu": 45.0, "k": 22000.0, "kt": 190000.0,
                           "m": FLYWHEEL_MASS, "r": FLYWHEEL_RADIUS})

#: Passive damping [N s/m]. Not stated in the paper: inferred, since 1000 N s/m
#: reproduces the paper's passive RMS values within 2 %.
PASSIVE_DAMPING = 1000.0

#: Parameters of the vehicle body and tyre.
CAR_KEYS = ("ms", "mu", "kt")
#: Parameters that give the inertance b through eq. (2).
INERTER_KEYS = ("e", "p", "m", "r")

_UNITS = {"ms": "kg", "mu": "kg", "kt": "N/m", "k": "N/m", "c": "N s/m", "b": "kg",
          "e": "m", "p": "m", "m": "kg", "r": "m"}


def car_polynomials(num, den, ms, mu, kt):
    """Road-displacement transfer polynomials of the quarter car.

    Parameters
    ----------
    num, den : tuple
        Strut admittance coefficients (highest power first), as coefficient
        tuples of :mod:`isd_control._poly` (floats or batch arrays).
    ms, mu : float or ndarray
        Sprung and unsprung mass [kg].
    kt : float or ndarray
        Tyre stiffness [N/m].

    Returns
    -------
    P : tuple
        Common denominator.
    nums : list of tuple
        Numerators in the order of :data:`OUTPUTS` (body acceleration
        [m/s² per m], working space [m/m], tyre load [N/m]).

    Examples
    --------
    >>> P, nums = car_polynomials((1000.0, 22000.0), (1.0, 0), 320.0, 45.0, 190000.0)
    >>> len(P) - 1                     # passive car: fourth order
    4
    >>> nums[1]                        # working space: -kt ms s^2
    (-60800000.0, 0, 0)
    """
    Z = _poly.Z
    quartic = (ms * mu, Z, kt * ms, Z, Z)
    tyre = (ms + mu, Z, kt)
    sN = _poly.shift(num, 1)
    P = _poly.polyadd(_poly.polymul(quartic, den), _poly.polymul(sN, tyre))
    n_ba = _poly.polyscale(_poly.shift(num, 3), kt)
    n_sws = _poly.polyscale(_poly.shift(den, 2), -kt * ms)
    inner = _poly.polyadd(_poly.polyscale(_poly.shift(den, 2), ms * mu),
                          _poly.polyscale(sN, ms + mu))
    n_dtl = _poly.polyscale(_poly.shift(inner, 2), -kt)
    return _cancel_s(P, [n_ba, n_sws, n_dtl])


def _cancel_s(P, nums):
    """Cancel the power of s common to the denominator and every numerator."""
    j = _poly.trailing_zeros([P] + nums)
    return _poly.drop_trailing(P, j), [_poly.drop_trailing(n, j) for n in nums]


def _with_road(P, nums, road):
    """Append the shaping filter q/(s + a): white noise in, outputs out."""
    a = road.pole
    P = _poly.polymul(P, (1.0, _poly.Z if a == 0 else a))
    q = road.noise_gain
    return _cancel_s(P, [_poly.polyscale(n, q) for n in nums])


def simo_statespace(den, nums):
    """Minimal-form realization (A, B, C, D) of one input to several outputs.

    Controllable canonical form over the common denominator, then diagonal
    balancing (an exact similarity transform by powers of two). It is minimal
    when no root of `den` is a root of every numerator.

    Parameters
    ----------
    den : array_like
        1-D denominator coefficients, highest power first.
    nums : array_like
        2-D, one numerator per row, degree <= that of `den`.

    Returns
    -------
    A, B, C, D : ndarray
    """
    den = np.trim_zeros(np.asarray(den, dtype=float), "f")
    nums = np.asarray(nums, dtype=float)
    nums = nums.reshape(-1, nums.shape[-1])
    n = den.size - 1
    if nums.shape[1] > n + 1:
        extra = nums[:, : nums.shape[1] - n - 1]
        if np.any(extra != 0):
            raise ValueError("a numerator has a higher degree than the denominator (improper)")
        nums = nums[:, nums.shape[1] - n - 1:]
    nums = np.concatenate([np.zeros((nums.shape[0], n + 1 - nums.shape[1])), nums], axis=1) / den[0]
    p = den / den[0]
    D = nums[:, :1].copy()
    C = nums[:, 1:] - D * p[1:]
    A = np.zeros((n, n))
    A[0, :] = -p[1:]
    A[1:, :-1] = np.eye(n - 1)
    B = np.zeros((n, 1))
    B[0, 0] = 1.0
    if n > 1:
        A, (scale, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
        B = B / scale[:, None]
        C = C * scale[None, :]
    return A, B, C, D


@dataclass(frozen=True)
class QuarterCar:
    """Quarter-car model with any strut network between the two masses.

    Parameters
    ----------
    strut : Network
        The suspension between sprung and unsprung mass (its admittance uses
        parameter names such as ``"k"``, ``"c"``, ``"b"``).
    defaults : mapping, optional
        Parameter values used when a call does not give them, on top of the
        package defaults (Table 1 and the inferred passive damping).
    name : str
        Name for display.
    description : str
        One line on what the layout is.

    Examples
    --------
    >>> from isd_control import QuarterCar, Spring, Damper, parallel
    >>> car = QuarterCar(parallel(Spring(), Damper()), name="passive")
    >>> car.system({"c": 1000.0}).nstates       # 4 car states + 1 road filter
    5
    """

    strut: Network
    defaults: object = ()
    name: str = "custom"
    description: str = ""

    def __post_init__(self):
        if not isinstance(self.strut, Network):
            raise ParameterTypeError("strut", self.strut, "must be a Network (springs, dampers, "
                                     "inerters combined with series/parallel)")
        items = dict(self.defaults).items() if self.defaults else ()
        object.__setattr__(self, "defaults", tuple(sorted(items)))

    # -- parameters ---------------------------------------------------------
    @property
    def uses_inerter_geometry(self):
        """bool: whether b may be given through the eccentric inerter's e, p, m, r."""
        return "b" in self.strut.symbols

    @property
    def parameter_names(self):
        """tuple of str: every key :meth:`resolve` accepts."""
        names = list(CAR_KEYS) + [s for s in self.strut.symbols if s not in CAR_KEYS]
        if self.uses_inerter_geometry:
            names += list(INERTER_KEYS)
        return tuple(names)

    def resolve(self, params=None):
        """Complete and check a parameter mapping.

        Parameters
        ----------
        params : mapping, optional
            Paper symbols to values (SI units; scalars or arrays that
            broadcast). Missing keys take the layout's defaults, then Table 1
            (and c = 1000 N s/m, the inferred passive damping). For an inerter
            named ``b``, give either ``b`` [kg] or its geometry ``e``, ``p``
            [m] (and optionally ``m`` [kg], ``r`` [m]), not both.

        Returns
        -------
        dict of str to ndarray
            ``ms``, ``mu``, ``kt`` and every strut parameter (with ``b``
            computed by eq. (2) where needed).

        Raises
        ------
        ParameterError
            For an unknown key, a value out of range, NaN, or b together with e/p.
        """
        params = dict(params or {})
        allowed = self.parameter_names
        for key in params:
            if key not in allowed:
                raise ParameterError(key, params[key],
                                     f"unknown parameter for layout {self.name!r}; "
                                     f"allowed: {', '.join(allowed)}")
        if "b" in params and self.uses_inerter_geometry:
            given = [k for k in INERTER_KEYS if k in params]
            if given:
                raise ParameterError("b", params["b"],
                                     f"give either b or the inerter geometry "
                                     f"({', '.join(given)}), not both")
        merged = dict(TABLE1)
        merged["c"] = PASSIVE_DAMPING
        merged.update(dict(self.defaults))
        if "b" in params:
            for key in INERTER_KEYS:
                merged.pop(key, None)
        merged.update(params)
        values = {}
        for key in CAR_KEYS:
            values[key] = check_positive(key, merged[key], _UNITS[key])
        for sym in self.strut.symbols:
            if sym in CAR_KEYS:
                continue
            if sym == "b" and "b" not in merged:
                missing = [k for k in ("e", "p") if k not in merged]
                if missing:
                    raise ParameterError(missing[0], None,
                                         "needed to compute the inertance b by eq. (2); "
                                         "give e and p, or b directly")
                values["b"] = inertance(merged["e"], merged["p"],
                                        merged["m"], merged["r"])
            elif sym in merged:
                values[sym] = merged[sym]
            else:
                raise ParameterError(sym, None, f"needs a value (layout {self.name!r} "
                                     "has no default for it)")
        values.update(self.strut._check_values(values))
        return values

    # -- model --------------------------------------------------------------
    def polynomials(self, values, road=None, *, input="noise", exact=False):
        """Common denominator and the three numerators, from resolved values.

        Parameters
        ----------
        values : mapping
            Output of :meth:`resolve` (floats, or arrays that broadcast as a batch).
        road : RoadModel, optional
            Used when ``input="noise"`` (default: class C at 20 m/s).
        input : {"noise", "displacement"}
            Unit-intensity white noise through the road filter, or the road
            displacement z_r [m] itself.
        exact : bool
            Also cancel non-structural common factors of the admittance
            (identical branches), numerically (scalar values only).

        Returns
        -------
        den : tuple
        nums : list of tuple
            Coefficient tuples of :mod:`isd_control._poly`, in the order of
            :data:`OUTPUTS`.
        """
        if input not in ("noise", "displacement"):
            raise ParameterError("input", input, "must be 'noise' or 'displacement'")
        num, den = self.strut._coefficients(values, exact)
        P, nums = car_polynomials(num, den, values["ms"], values["mu"], values["kt"])
        if input == "noise":
            P, nums = _with_road(P, nums, road if road is not None else RoadModel())
        return P, nums

    def _scalar_values(self, params):
        values = self.resolve(params)
        for key, v in values.items():
            if np.ndim(v) != 0:
                raise ParameterTypeError(key, v, "must be a scalar for a python-control system "
                                         "(use h2_rms for batches)")
        return values

    def system(self, params=None, road=None, *, input="noise"):
        """The car as a python-control state space with three outputs.

        Parameters
        ----------
        params : mapping, optional
            Scalar parameters, see :meth:`resolve`.
        road : RoadModel, optional
            Road model for ``input="noise"`` (default: class C, 20 m/s).
        input : {"noise", "displacement"}
            ``"noise"``: unit-intensity white noise w through the road filter
            (the H2 norms are then the RMS values); ``"displacement"``: the
            road displacement z_r [m].

        Returns
        -------
        control.StateSpace
            Outputs body acceleration [m/s²], suspension working space [m],
            dynamic tire load [N], of minimal order.

        Examples
        --------
        >>> import isd_control as isd
        >>> isd.get_layout("series").system().nstates
        6
        >>> isd.get_layout("parallel").system(input="displacement").nstates
        4
        """
        import control
        A, B, C, D = self._matrices(self._scalar_values(params), road, input)
        return control.ss(A, B, C, D, inputs=["w" if input == "noise" else "zr"],
                          outputs=list(OUTPUTS), name=self.name)

    def _matrices(self, values, road, input):
        den, nums = self.polynomials(values, road, input=input, exact=True)
        n = len(den)
        return simo_statespace(_poly.to_array(den), [_poly.to_array(_poly.pad_front(x, n))
                                                     for x in nums])

    def transfer_functions(self, params=None, road=None, *, input="displacement"):
        """Each output as a coprime python-control transfer function.

        Parameters
        ----------
        params, road, input
            As for :meth:`system` (default input: road displacement z_r [m]).

        Returns
        -------
        dict of str to control.TransferFunction
            Keyed by :data:`OUTPUTS`; gains in (m/s²)/m, m/m and N/m per unit
            road displacement.

        Examples
        --------
        >>> import isd_control as isd
        >>> G = isd.get_layout("passive").transfer_functions()
        >>> G["suspension_working_space"].den[0][0].size - 1   # fourth order
        4
        """
        import control
        values = self._scalar_values(params)
        den, nums = self.polynomials(values, road, input=input, exact=True)
        out = {}
        for name, num in zip(OUTPUTS, nums):
            j = _poly.trailing_zeros([num, den])
            n, d = _poly.drop_trailing(_poly.trim(num), j), _poly.drop_trailing(den, j)
            out[name] = control.tf(_poly.to_array(n), _poly.to_array(d),
                                   inputs="w" if input == "noise" else "zr", outputs=name)
        return out
