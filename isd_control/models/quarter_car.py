"""The quarter car with an arbitrary strut network, and its road-to-output systems.

Sprung mass ms and unsprung mass mu are joined by a strut of admittance
Y(s) = N(s)/D(s); the tire is a spring kt to the road z_r. With the dynamic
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
import enum
import math
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from .. import _poly
from .._cache import cache_of
from ..errors import ParameterError, ParameterTypeError, check_mapping, check_positive
from ..paper_data import PASSIVE_DAMPING, TABLE1
from .comfort import WEIGHTINGS
from .realization import simo_statespace
from .inerter import FLYWHEEL_MASS, FLYWHEEL_RADIUS, inertance
from ..networks.network import Inerter, Network, Spring
from .road import RoadModel
from .vehicle import Description, Output, Strut, Tire, Vehicle

__all__ = ["RMSResult", "QuarterCar", "car_polynomials", "road_polynomials", "OUTPUTS", "OUTPUT_UNITS",
           "DEFAULT_VEHICLE", "PASSIVE_DAMPING", "INERTER_KEYS", "CAR_KEYS", "geometry_keys",
           "VALUE_RANGE", "PARAMETER_UNITS", "parameter_unit", "Step", "PlanStep"]

#: Names of the three responses, in the order of every array axis of size 3.
OUTPUTS = ("body_acceleration", "suspension_working_space", "dynamic_tire_load")

#: SI unit of each RMS response.
OUTPUT_UNITS = MappingProxyType({"body_acceleration": "m/s^2",
                                 "suspension_working_space": "m",
                                 "dynamic_tire_load": "N"})

#: Default vehicle: ms, mu [kg], k, kt [N/m] of the paper's Table 1.
DEFAULT_VEHICLE = MappingProxyType({key: TABLE1[key] for key in ("ms", "mu", "k", "kt")})

#: Supported magnitude of every nonzero parameter value (SI units): outside it the model's
#: polynomial coefficients under- or overflow float64.
VALUE_RANGE = (1e-100, 1e100)

#: Parameters of the vehicle body and tire.
CAR_KEYS = ("ms", "mu", "kt")
#: Geometry of one eccentric inerter: eccentricity e, pitch p [m], flywheel m [kg], r [m].
INERTER_KEYS = ("e", "p", "m", "r")

_UNITS = {"ms": "kg", "mu": "kg", "kt": "N/m", "k": "N/m", "c": "N s/m", "b": "kg",
          "e": "m", "p": "m", "m": "kg", "r": "m"}
#: SI units of the parameters by kind (a spring k, a damper c, an inerter b, ...), the road
#: speed v and the half car's body (iy pitch inertia, lf/lr axle distances, per-axle masses
#: and tire stiffnesses).
PARAMETER_UNITS = MappingProxyType({**_UNITS, "v": "m/s", "iy": "kg m²", "lf": "m", "lr": "m",
                                    "muf": "kg", "mur": "kg", "ktf": "N/m", "ktr": "N/m"})


def parameter_unit(name):
    """The SI unit of a parameter by its name, '' where the name has none.

    A numbered element takes its kind's unit (``k1`` a spring), an axle prefix is dropped
    (``front_c``), an eccentric inerter's geometry keeps its quantity's (``e_b1``).

    Examples
    --------
    >>> parameter_unit("k1"), parameter_unit("front_c"), parameter_unit("e_b1"), parameter_unit("x")
    ('N/m', 'N s/m', 'm', '')
    """
    name = str(name)
    for prefix in ("front_", "rear_"):
        if name.startswith(prefix):
            name = name[len(prefix):]
    if name in PARAMETER_UNITS:
        return PARAMETER_UNITS[name]
    head = name.split("_", 1)[0].rstrip("0123456789")
    return PARAMETER_UNITS.get(head, "")


def geometry_keys(inerter, n_eccentric=1):
    """Parameter names of the geometry that gives an eccentric inerter's inertance.

    The rule: a layout with a single eccentric inerter takes its geometry as
    ``e, p, m, r`` (the paper's symbols); with several, each inerter named
    ``<b>`` has its own ``e_<b>, p_<b>, m_<b>, r_<b>``.

    Parameters
    ----------
    inerter : str
        The inerter's parameter name (for example ``"b"`` or ``"b1"``).
    n_eccentric : int
        How many eccentric inerters the layout declares.

    Returns
    -------
    tuple of str
        Names of (e [m], p [m], m [kg], r [m]).

    Examples
    --------
    >>> geometry_keys("b")
    ('e', 'p', 'm', 'r')
    >>> geometry_keys("b1", 2)
    ('e_b1', 'p_b1', 'm_b1', 'r_b1')
    """
    if n_eccentric == 1:
        return INERTER_KEYS
    return tuple(f"{k}_{inerter}" for k in INERTER_KEYS)


def car_polynomials(num, den, ms, mu, kt, shares=None):
    """Road-displacement transfer polynomials of the quarter car.

    Parameters
    ----------
    num, den : tuple
        Strut admittance coefficients (highest power first), as coefficient
        tuples of ``isd_control._poly`` (floats or batch arrays).
    ms, mu : float or ndarray
        Sprung and unsprung mass [kg].
    kt : float or ndarray
        Tire stiffness [N/m].
    shares : list of (tuple, tuple), optional
        The strut's internal outputs (:meth:`isd_control.Network.element_polynomials`): each
        element's velocity and force as (a/D) and (f/D) times the velocity across
        the strut, which is s (z_s - z_u). Given, they are returned as further
        numerators over the same P: velocity -kt ms s³ a, force -kt ms s³ f.

    Returns
    -------
    P : tuple
        Common denominator.
    nums : list of tuple
        Numerators in the order of :data:`OUTPUTS` (body acceleration
        [m/s² per m], working space [m/m], tire load [N/m]).
    internal : list of (tuple, tuple)
        Only with `shares`: per element, the numerators of its velocity [m/s per m]
        and force [N per m] over P.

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
    tire = (ms + mu, Z, kt)
    sN = _poly.shift(num, 1)
    P = _poly.polyadd(_poly.polymul(quartic, den), _poly.polymul(sN, tire))
    n_ba = _poly.polyscale(_poly.shift(num, 3), kt)
    n_sws = _poly.polyscale(_poly.shift(den, 2), -kt * ms)
    inner = _poly.polyadd(_poly.polyscale(_poly.shift(den, 2), ms * mu),
                          _poly.polyscale(sN, ms + mu))
    n_dtl = _poly.polyscale(_poly.shift(inner, 2), -kt)
    if shares is None:
        return _cancel_s(P, [n_ba, n_sws, n_dtl])
    # the strut velocity is s n_sws / P = -kt ms s^3 D / P; an element's share is a/D, f/D
    flat = [_poly.polyscale(_poly.shift(x, 3), -kt * ms) for a, f in shares for x in (a, f)]
    P, out = _cancel_s(P, [n_ba, n_sws, n_dtl] + flat)
    return P, out[:3], [(out[3 + 2 * i], out[4 + 2 * i]) for i in range(len(shares))]


def road_polynomials(num, den, values, road=None, *, input="noise", weighting=None):
    """The quarter car's denominator and three numerators for a strut admittance N/D.

    :func:`car_polynomials`, then the ISO 2631-1 weighting of the body acceleration and
    the road's shaping filter: what :meth:`QuarterCar.polynomials` returns for its network,
    for any strut given by its polynomials (a positive-real admittance, say).

    Parameters
    ----------
    num, den : tuple
        Strut admittance coefficients (``isd_control._poly`` tuples: floats or batch arrays).
    values : mapping
        ``ms``, ``mu`` [kg] and ``kt`` [N/m] (floats or arrays).
    road : RoadModel, optional
        Default: class C at 20 m/s.
    input : {"noise", "displacement"}
    weighting : {None, "Wk", "Wd", "We"}

    Returns
    -------
    den : tuple
    nums : list of tuple
        In the order of :data:`OUTPUTS`.

    Examples
    --------
    >>> P, nums = road_polynomials((1000.0, 22000.0), (1.0, 0), DEFAULT_VEHICLE)
    >>> len(P) - 1                       # the passive car and the road's pole
    5
    """
    if input not in ("noise", "displacement"):
        raise ParameterError("input", input, "must be 'noise' or 'displacement'")
    P, nums = car_polynomials(num, den, values["ms"], values["mu"], values["kt"])
    _check_representable(values, P, nums)
    if weighting is not None:
        from .comfort import weighting_coefficients
        wn, wd = (tuple(float(x) for x in c) for c in weighting_coefficients(weighting))
        P = _poly.polymul(P, wd)
        nums = [_poly.polymul(nums[0], wn)] + [_poly.polymul(n, wd) for n in nums[1:]]
    if input == "noise":
        P, nums = _with_road(P, nums, road if road is not None else RoadModel())
    return P, nums


def _float_in_range(v, strict):
    """The range rule of :meth:`QuarterCar.resolve` for one float: `strict` (the car, a spring)
    within VALUE_RANGE; otherwise (a damper, an inerter) 0 or within VALUE_RANGE."""
    lo, hi = VALUE_RANGE
    if strict:
        return lo <= v <= hi
    return v == 0.0 or lo <= v <= hi


def _check_representable(values, P, nums):
    """Refuse values whose model coefficients overflow float64 (they would give inf/NaN)."""
    lead = values["ms"]
    if not isinstance(lead, (float, np.ndarray, np.floating)):
        return                             # exact (mpmath) coefficients do not overflow
    total = 0.0
    for poly in [P] + list(nums):
        for x in poly:
            total = total + x              # inf or NaN if any coefficient is (structural 0 adds 0)
    if not (math.isfinite(total) if type(total) is float else np.all(np.isfinite(total))):
        big = {k: v for k, v in values.items() if np.any(np.abs(np.asarray(v)) > 1e60)}
        raise ParameterError("params", big or values,
                             "the model's polynomial coefficients overflow float64 for these "
                             "values (products of the parameters exceed ~1e308): out of the "
                             "representable range")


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


@dataclass(frozen=True)
class RMSResult:
    """RMS responses of a quarter car under a random road.

    Attributes
    ----------
    body_acceleration : float or ndarray
        RMS of the sprung-mass acceleration [m/s²].
    suspension_working_space : float or ndarray
        RMS of z_s - z_u [m].
    dynamic_tire_load : float or ndarray
        RMS of kt (z_u - z_r) [N].
    layout : str
        Name of the layout evaluated.
    method : str
        ``"fast"``, ``"control"`` or ``"exact"``.
    weighting : str or None
        The ISO 2631-1 weighting carried by `body_acceleration` (``"Wk"``, ...), or None.

    Examples
    --------
    >>> import isd_control as isd
    >>> r = isd.h2_rms("passive")
    >>> round(r.as_dict()["dynamic_tire_load"], 1), r.as_array().shape
    (915.3, (3,))
    """

    body_acceleration: object
    suspension_working_space: object
    dynamic_tire_load: object
    layout: str = ""
    method: str = ""
    weighting: object = None

    @classmethod
    def of_floats(cls, ba, sws, dtl, layout, weighting):
        """The fast method's result of one design, without the dataclass' per-field setattr
        (the lean route's constructor: the same object, a third of the cost)."""
        r = object.__new__(cls)
        r.__dict__.update(body_acceleration=ba, suspension_working_space=sws,
                          dynamic_tire_load=dtl, layout=layout, method="fast",
                          weighting=weighting)
        return r

    def as_dict(self):
        """The three RMS values keyed by :data:`isd_control.OUTPUTS`."""
        return {name: getattr(self, name) for name in OUTPUTS}

    def as_array(self):
        """The three RMS values stacked on a last axis of size 3."""
        return np.stack([np.asarray(getattr(self, n), dtype=float) for n in OUTPUTS], axis=-1)

    def __repr__(self):
        parts = []
        for name in OUTPUTS:
            v = getattr(self, name)
            txt = f"{v:.6g}" if np.ndim(v) == 0 else f"array{np.shape(v)}"
            parts.append(f"{name}={txt} {OUTPUT_UNITS[name]}")
        w = f", body acceleration weighted {self.weighting}" if self.weighting else ""
        return f"RMSResult({self.layout!r}: " + ", ".join(parts) + w + ")"


def _check_range(values):
    """Every nonzero value within :data:`VALUE_RANGE` (SI units), else a named error."""
    lo, hi = VALUE_RANGE
    for key, v in values.items():
        if type(v) is float:
            bad = v != 0.0 and not lo <= abs(v) <= hi
        else:
            a = np.abs(v)
            bad = bool(np.any((a != 0) & ((a < lo) | (a > hi))))
        if bad:
            raise ParameterError(key, v, f"is outside the supported range: nonzero values "
                                 f"from {lo:g} to {hi:g} (SI units)")


def _check_broadcast(shapes):
    """The shapes (key -> shape) broadcast together, else a named error showing them."""
    if len(set(shapes.values())) > 1:
        try:
            np.broadcast_shapes(*shapes.values())
        except ValueError:
            raise ParameterError("params", shapes, "arrays do not broadcast together "
                                 "(numpy rules: trailing axes equal or 1)") from None


def _check_shapes(values, scalar):
    """The arrays broadcast together (and, with `scalar`, there are none)."""
    shapes = {k: np.shape(v) for k, v in values.items() if type(v) is not float and np.ndim(v)}
    _check_broadcast(shapes)
    if scalar and shapes:
        for key, v in values.items():
            if np.ndim(v) != 0:
                raise ParameterTypeError(key, v, "must be a scalar here (one design; "
                                         "use h2_rms or frequency_response for batches)")


class Step(enum.Enum):
    """How :meth:`QuarterCar.resolve_floats` completes one value (a step of its plan)."""

    #: A default, checked once when the plan is made (``arg``: the value).
    DEFAULT = "default"
    #: A given car or spring value: nonzero, in :data:`VALUE_RANGE`.
    STRICT = "strict"
    #: A given strut value: >= 0, in :data:`VALUE_RANGE` if nonzero.
    STRUT = "strut"
    #: An eccentric inertance by eq. (2) (``arg``: per geometry key, (given, key or value)).
    INERTANCE = "inertance"


# the steps as plain names: an Enum member looked up on its class costs a call each time
_DEFAULT, _STRICT, _STRUT, _INERTANCE = Step.DEFAULT, Step.STRICT, Step.STRUT, Step.INERTANCE


class PlanStep(NamedTuple):
    """One step of a float plan: the resolved value `key`, how it is made, its argument."""

    key: str
    how: Step
    arg: object


@dataclass(frozen=True)
class QuarterCar(Vehicle):
    """Quarter-car model with any strut network between the two masses (a
    :class:`isd_control.models.vehicle.Vehicle` with one road input).

    Parameters
    ----------
    strut : Network
        The suspension between sprung and unsprung mass (its admittance uses
        parameter names such as ``"k"``, ``"c"``, ``"b"``).
    defaults : mapping, optional
        Parameter values used when a call does not give them, on top of the
        package defaults (the Table 1 vehicle and flywheel, and the inferred
        passive damping c = 1000 N s/m).
    name : str
        Name for display.
    description : str
        One line on what the layout is.
    eccentric : str or tuple of str
        Inerter parameters whose inertance is given by the eccentric ball-screw
        inerter's geometry (eq. 2): for each, a call may give the geometry
        (names by :func:`geometry_keys`: ``e, p, m, r`` for one such inerter,
        ``e_b1, p_b1, ...`` for several) or the inertance itself, not both.
        Default none: every inertance is given directly.

    Attributes
    ----------
    parameter_names : tuple of str
        Every key :meth:`~isd_control.QuarterCar.resolve` accepts.
    geometry : mapping
        Eccentric inerter name -> names of its (e, p, m, r) parameters.
    base_values : dict
        The values every call starts from: the default vehicle, the passive damping, then
        the layout's `defaults`.

    Examples
    --------
    >>> from isd_control import QuarterCar, Spring, Damper, Inerter, parallel
    >>> car = QuarterCar(parallel(Spring(), Damper()), name="passive")
    >>> car.system({"c": 1000.0}).nstates       # 4 car states + 1 road filter
    5
    >>> isd_car = QuarterCar(parallel(Spring(), Damper(), Inerter()), eccentric="b")
    >>> isd_car.parameter_names
    ('ms', 'mu', 'kt', 'k', 'c', 'b', 'e', 'p', 'm', 'r')
    """

    strut: Network
    defaults: object = ()
    name: str = "custom"
    description: str = ""
    eccentric: tuple = ()

    kind = "quarter car"
    outputs = OUTPUTS
    output_units = OUTPUT_UNITS
    goal_outputs = OUTPUTS
    closed_form = True                      # car_polynomials: the fast routes apply
    weightings = (None, "iso") + tuple(WEIGHTINGS)
    iso_weighting = "Wk"                    # the body's vertical acceleration
    road_inputs = ("road",)

    def __post_init__(self):
        if not isinstance(self.strut, Network):
            raise ParameterTypeError("strut", self.strut, "must be a Network (springs, dampers, "
                                     "inerters combined with series/parallel)")
        items = check_mapping("defaults", self.defaults, pairs=True).items()
        object.__setattr__(self, "defaults", tuple(sorted(items)))
        ecc = self.eccentric
        if ecc is None or (isinstance(ecc, (tuple, list)) and not len(ecc)):
            ecc = ()
        elif isinstance(ecc, str):
            ecc = (ecc,)
        elif not isinstance(ecc, (tuple, list)) or not all(isinstance(x, str) for x in ecc):
            raise ParameterTypeError("eccentric", ecc, "must name the strut's eccentric "
                                     "inerters: a name or a tuple of names")
        ecc = tuple(ecc)
        inerters = {el.symbol for el in self.strut.elements() if isinstance(el, Inerter)}
        others = {el.symbol for el in self.strut.elements() if not isinstance(el, Inerter)}
        for name in ecc:
            if name not in inerters or name in others:
                raise ParameterError("eccentric", name,
                                     "must name an inerter parameter of the strut used by "
                                     f"inerters only; the strut's inerters: "
                                     f"{', '.join(sorted(x for x in inerters if x)) or 'none'}")
        if len(set(ecc)) != len(ecc):
            raise ParameterError("eccentric", ecc, "names an inerter twice")
        # a strut parameter may not reuse a car parameter's name (Spring("ms") would silently
        # take the sprung mass's value) nor an eccentric inerter's geometry name
        geometry = sorted(set().union(*(geometry_keys(b, len(ecc)) for b in ecc)))
        for sym in self.strut.symbols:
            if sym in CAR_KEYS or sym in geometry:
                also = f" or an eccentric inerter's geometry ({', '.join(geometry)})" \
                    if geometry else ""
                raise ParameterError("strut", sym, "a strut parameter may not be named like a "
                                     f"car parameter ({', '.join(CAR_KEYS)}){also}; rename it")
        object.__setattr__(self, "eccentric", ecc)
        # constants of the car, derived once here (not caches: a pickle is the constructor
        # call, __reduce__); the compiled evaluators and plans are kept beside it (_cache)
        geo = {b: geometry_keys(b, len(ecc)) for b in ecc}
        names = list(CAR_KEYS) + list(self.strut.symbols)   # (disjoint: checked above)
        for keys in geo.values():
            names += list(keys)
        object.__setattr__(self, "geometry", MappingProxyType(geo))
        object.__setattr__(self, "parameter_names", tuple(names))
        object.__setattr__(self, "base_values",
                           {**DEFAULT_VEHICLE, "c": PASSIVE_DAMPING, **dict(self.defaults)})

    def __reduce__(self):
        """Pickled as its constructor call (the derived constants are rebuilt)."""
        return (type(self), (self.strut, self.defaults, self.name, self.description,
                             self.eccentric))

    # -- the vehicle protocol -----------------------------------------------
    @property
    def result_type(self):
        """type: :class:`RMSResult`."""
        return RMSResult

    @property
    def struts(self):
        """tuple of (str, QuarterCar): its one strut, unprefixed."""
        return (("", self),)

    @property
    def model_key(self):
        """str: the strut network's repr."""
        return repr(self.strut)

    @property
    def variable_names(self):
        """tuple of str: every name an optimization may vary (``parameter_names``)."""
        return self.parameter_names

    def expand(self, params):
        """The parameters as a dict (a quarter car has no tied names)."""
        return dict(check_mapping("params", params))

    def passive_counterpart(self, params):
        """The passive layout on this car's vehicle (``ms, mu, k, kt`` from `params`, the rest
        ignored) with the passive damping c = 1000 N s/m (inferred)."""
        vehicle = {k: v for k, v in check_mapping("params", params).items()
                   if k in ("ms", "mu", "k", "kt")}
        return "passive", {"c": PASSIVE_DAMPING, **vehicle}

    def reported_inertances(self, given):
        """The eccentric inerters whose inertance is not in `given` (computed from a geometry)."""
        return [b for b in self.eccentric if b not in given]

    def road_delays(self, resolved, v):
        """(0.0,): one road input, undelayed."""
        return (0.0,)

    def model(self, resolved, road=None, *, points=None):
        """The three outputs over one denominator as float arrays, for the one road input
        (:meth:`polynomials`; with a road, its noise through the shaping filter).

        Parameters
        ----------
        resolved : mapping
            Scalar output of :meth:`~isd_control.QuarterCar.resolve`.
        road : RoadModel, optional
            None: per unit road displacement.
        points : None
            (Body points are the half car's.)

        Returns
        -------
        den : ndarray
        nums : list of list of ndarray
            ``[numerators of OUTPUTS]``, for the one road input.
        """
        if points:
            raise ParameterError("points", points, "body points are the half car's")
        P, nums = self.polynomials(resolved, road, input="noise" if road is not None
                                   else "displacement")
        return (np.array([float(x) for x in P]),
                [[np.array([float(x) for x in n]) for n in nums]])

    def assembly(self, values):
        """The quarter car as a :class:`isd_control.models.vehicle.Description` (sprung
        and unsprung mass, the strut between them, the tire to the road): the general
        assembly's input. The fast routes use the closed form of :func:`car_polynomials`;
        ``assemble(car.assembly(values))`` gives the same transfer functions (a test).

        Parameters
        ----------
        values : mapping
            Scalar output of :meth:`~isd_control.QuarterCar.resolve`.

        Returns
        -------
        Description
        """
        N, D = (np.array([float(x) for x in p])
                for p in self.strut.admittance_polynomials(values))
        return Description(coordinates=("zs", "zu"), inputs=self.road_inputs,
                           mass=((values["ms"], 0.0), (0.0, values["mu"])),
                           struts=(Strut((1.0, -1.0), N, D),),
                           tires=(Tire(1, values["kt"], 0),),
                           outputs=(Output("acceleration", (1.0, 0.0)),
                                    Output("displacement", (1.0, -1.0)), Output("tire", 0)))

    # -- parameters ---------------------------------------------------------
    @property
    def uses_inerter_geometry(self):
        """bool: whether the layout declares an eccentric inerter (see `eccentric`)."""
        return bool(self.eccentric)

    def resolve(self, params=None, *, scalar=False):
        """Complete and check a parameter mapping.

        Parameters
        ----------
        params : mapping, optional
            Paper symbols to values (SI units; scalars or arrays that
            broadcast). Missing keys take the layout's defaults, then Table 1
            (and c = 1000 N s/m, the inferred passive damping). For each
            eccentric inerter, give either its inertance [kg] or its geometry
            (``geometry``: e, p [m] and optionally m [kg], r [m]), not both.
        scalar : bool
            Require every value to be a scalar (one design, as for a
            python-control system).

        Returns
        -------
        dict of str to float or ndarray
            ``ms``, ``mu``, ``kt`` and every strut parameter (eccentric
            inertances computed by eq. (2) where needed).

        Raises
        ------
        ParameterError
            For an unknown key, a value out of range, NaN, or an inertance
            together with its geometry.

        Examples
        --------
        >>> import isd_control as isd
        >>> v = isd.get_layout("series").resolve({"c": 1200.0})
        >>> sorted(v), round(v["b"], 1)
        (['b', 'c', 'k', 'kt', 'ms', 'mu'], 499.4)
        """
        if params is None or type(params) is dict:
            fast = self.resolve_floats(params)
            if fast is not None:
                return fast
        params = check_mapping("params", params)
        merged = self._merged(params)
        # the arrays as given broadcast (checked on the user's keys: e and p, not the b
        # they make); a value that is no array at all is named by the checks below
        try:
            given = {k: np.shape(v) for k, v in params.items() if not isinstance(v, (str, bytes))}
        except (TypeError, ValueError):
            given = {}
        _check_broadcast({k: sh for k, sh in given.items() if sh})
        values = self._completed(merged)
        values.update(self.strut.check_values(values))
        _check_range(values)
        _check_shapes(values, scalar)
        return values

    def _merged(self, params):
        """The given values over the defaults, after checking the keys (each eccentric
        inerter given by its inertance or its geometry, not both)."""
        allowed = self.parameter_names
        for key in params:
            if key not in allowed:
                raise ParameterError(key, params[key],
                                     f"unknown parameter for layout {self.name!r}; "
                                     f"allowed: {', '.join(allowed)}")
        geometry = self.geometry
        for b, keys in geometry.items():
            given = [k for k in keys if k in params]
            if b in params and given:
                raise ParameterError(b, params[b],
                                     f"give either {b} or the inerter geometry "
                                     f"({', '.join(given)}), not both")
        merged = dict(self.base_values)
        for b, keys in geometry.items():
            if b in params:
                for key in keys:
                    merged.pop(key, None)
        merged.update(params)
        return merged

    def _completed(self, merged):
        """The car's and the strut's values from the merged ones (the car's checked > 0,
        each eccentric inertance by eq. (2) from its geometry)."""
        geometry = self.geometry
        values = {}
        for key in CAR_KEYS:
            values[key] = check_positive(key, merged[key], _UNITS[key])
        for sym in self.strut.symbols:
            if sym in geometry and sym not in merged:
                e, p, m, r = geometry[sym]
                missing = [k for k in (e, p) if k not in merged]
                if missing:
                    raise ParameterError(missing[0], None,
                                         f"needed to compute the inertance {sym} by eq. (2); "
                                         f"give {e} and {p}, or {sym} directly")
                values[sym] = inertance(merged[e], merged[p], merged.get(m, FLYWHEEL_MASS),
                                        merged.get(r, FLYWHEEL_RADIUS))
            elif sym in merged:
                values[sym] = merged[sym]
            else:
                raise ParameterError(sym, None, f"needs a value (layout {self.name!r} "
                                     "has no default for it)")
        return values

    def float_plan(self, keys):
        """How :meth:`resolve_floats` completes a dict with these keys (made once per key
        tuple and kept beside the car, a bounded cache).

        Parameters
        ----------
        keys : tuple of str

        Returns
        -------
        tuple of PlanStep or False
            One step per resolved value, in order; False where the general route
            (:meth:`~isd_control.QuarterCar.resolve`) must decide.
        """
        cache = cache_of(self)
        plan = cache.get(("float plan", keys))
        if plan is None:
            plan = self._plan_floats(keys)
            n = cache["float plans"] = cache.get("float plans", 0) + 1
            if n <= 256:
                cache[("float plan", keys)] = plan
        return plan

    def _plan_floats(self, keys):
        """The steps of :meth:`float_plan` (see :class:`Step`)."""
        allowed = set(self.parameter_names)
        if any(k not in allowed for k in keys):
            return False
        given = set(keys)
        merged = dict(self.base_values)
        for b, geo in self.geometry.items():
            if b in given:
                if any(k in given for k in geo):
                    return False
                for k in geo:
                    merged.pop(k, None)
        springs = {el.symbol for el in self.strut.elements()
                   if el.symbol is not None and isinstance(el, Spring)}
        plan = []
        for key in CAR_KEYS + tuple(self.strut.symbols):
            strict = key in CAR_KEYS or key in springs
            if key in given:
                plan.append(PlanStep(key, Step.STRICT if strict else Step.STRUT, None))
            elif key in self.geometry and key not in merged:
                sources = []
                for k, default in zip(self.geometry[key], (None, None, FLYWHEEL_MASS,
                                                           FLYWHEEL_RADIUS)):
                    if k in given:
                        sources.append((True, k))
                    elif k in merged or default is not None:
                        sources.append((False, merged.get(k, default)))
                    else:
                        return False               # e or p missing: the general route names it
                if any(not g and type(v) is not float for g, v in sources):
                    return False
                plan.append(PlanStep(key, Step.INERTANCE, tuple(sources)))
            elif key in merged and type(merged[key]) is float and _float_in_range(merged[key],
                                                                                  strict):
                plan.append(PlanStep(key, Step.DEFAULT, merged[key]))
            else:
                return False
        return tuple(plan)

    def resolve_floats(self, params=None):
        """:meth:`~isd_control.QuarterCar.resolve` for one design of plain floats, prepared once (the lean route).

        Parameters
        ----------
        params : dict, optional
            As for :meth:`~isd_control.QuarterCar.resolve`, every value a Python float.

        Returns
        -------
        dict or None
            The values of :meth:`~isd_control.QuarterCar.resolve`, bit for bit, where every value is a float and
            passes every check; None otherwise (:meth:`~isd_control.QuarterCar.resolve` then decides, and names
            any error).

        Examples
        --------
        >>> import isd_control as isd
        >>> car = isd.get_layout("series")
        >>> car.resolve_floats({"c": 1200.0}) == car.resolve({"c": 1200.0})
        True
        >>> car.resolve_floats({"c": 1200}) is None      # an int: the general route
        True
        """
        if not params:
            params = {}
        for v in params.values():
            if type(v) is not float:
                return None
        keys = tuple(params)
        plan = cache_of(self).get(("float plan", keys))      # (float_plan's cache, inlined)
        if plan is None:
            plan = self.float_plan(keys)
        if plan is False:
            return None
        values = {}
        for key, how, arg in plan:
            if how is _DEFAULT:
                values[key] = arg
                continue
            if how is _INERTANCE:
                ev, pv, mv, rv = [params[x] if g else x for g, x in arg]
                if not (0.0 <= ev < math.inf and 0.0 < pv < math.inf and 0.0 < mv < math.inf
                        and 0.0 < rv < math.inf):
                    return None
                v = inertance(ev, pv, mv, rv)
                if not _float_in_range(v, False):
                    return None
            else:
                v = params[key]
                if not _float_in_range(v, how is _STRICT):
                    return None
            values[key] = v
        return values

    # -- model --------------------------------------------------------------
    def polynomials(self, values, road=None, *, input="noise", exact=False, weighting=None):
        """Common denominator and the three numerators, from resolved values.

        Parameters
        ----------
        values : mapping
            Output of :meth:`~isd_control.QuarterCar.resolve` (floats, or arrays that broadcast as a batch).
        road : RoadModel, optional
            Used when ``input="noise"`` (default: class C at 20 m/s).
        input : {"noise", "displacement"}
            Unit-intensity white noise through the road filter, or the road
            displacement z_r [m] itself.
        exact : bool
            Also cancel non-structural common factors of the admittance
            (identical branches), numerically (scalar values only).
        weighting : {None, "Wk", "Wd", "We"}
            Append an ISO 2631-1 weighting (:func:`isd_control.weighting_filter`) to the
            body acceleration: the common denominator takes the filter's poles, the
            body-acceleration numerator its zeros (the other outputs are unchanged: their
            numerators take the same poles).

        Returns
        -------
        den : tuple
        nums : list of tuple
            Coefficient tuples of ``isd_control._poly``, in the order of
            :data:`OUTPUTS`.
        """
        if input not in ("noise", "displacement"):
            raise ParameterError("input", input, "must be 'noise' or 'displacement'")
        num, den = self.strut.admittance_polynomials(values, exact=exact)
        return road_polynomials(num, den, values, road, input=input, weighting=weighting)

    def element_polynomials(self, values, road=None, *, input="noise"):
        """The strut's internal outputs: each element's velocity and force over the car's P.

        The same model as :meth:`polynomials` (:func:`car_polynomials` with the shares
        of :meth:`isd_control.Network.element_polynomials`), so the loads are further outputs of it.

        Parameters
        ----------
        values : mapping
            Output of :meth:`~isd_control.QuarterCar.resolve` (no strut element of value 0).
        road : RoadModel, optional
        input : {"noise", "displacement"}

        Returns
        -------
        den : tuple
        internal : list of (tuple, tuple)
            Per element of ``strut.elements()``: numerators of its relative velocity
            [m/s] and of the force through it [N].

        Examples
        --------
        >>> import isd_control as isd
        >>> car = isd.get_layout("series")
        >>> den, internal = car.element_polynomials(car.resolve(scalar=True))
        >>> len(internal)                 # k, b, c
        3
        """
        if input not in ("noise", "displacement"):
            raise ParameterError("input", input, "must be 'noise' or 'displacement'")
        num, den, shares = self.strut.element_polynomials(values)
        P, nums, internal = car_polynomials(num, den, values["ms"], values["mu"], values["kt"],
                                            shares)
        _check_representable(values, P, nums)
        if input == "noise":
            flat = [x for pair in internal for x in pair]
            P, flat = _with_road(P, flat, road if road is not None else RoadModel())
            internal = [(flat[2 * i], flat[2 * i + 1]) for i in range(len(internal))]
        return P, internal

    def system(self, params=None, road=None, *, input="noise"):
        """The car as a python-control state space with three outputs.

        Parameters
        ----------
        params : mapping, optional
            Scalar parameters, see :meth:`~isd_control.QuarterCar.resolve`.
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
        A, B, C, D = self.statespace_matrices(self.resolve(params, scalar=True), road,
                                              input=input)
        return control.ss(A, B, C, D, inputs=["w" if input == "noise" else "zr"],
                          outputs=list(OUTPUTS), name=self.name)

    def statespace_matrices(self, values, road=None, *, input="noise", weighting=None):
        """State-space matrices (A, B, C, D) of one resolved design, minimal.

        The one entry point of every state-space route (the python-control
        system, the Lyapunov H2 path, the simulations): the controllable
        canonical form over the common denominator of :meth:`polynomials`
        (with exact cancellations), balanced.

        Parameters
        ----------
        values : mapping
            Scalar output of :meth:`~isd_control.QuarterCar.resolve`.
        road : RoadModel, optional
            For ``input="noise"`` (default: class C at 20 m/s).
        input : {"noise", "displacement"}
            As for :meth:`system`.
        weighting : {None, "Wk", "Wd", "We"}
            The body acceleration frequency-weighted (see :meth:`polynomials`).

        Returns
        -------
        A, B, C, D : ndarray
            Outputs in the order of :data:`OUTPUTS` (body acceleration
            [m/s²], working space [m], tire load [N]).

        Examples
        --------
        >>> import isd_control as isd
        >>> car = isd.get_layout("passive")
        >>> A, B, C, D = car.statespace_matrices(car.resolve(scalar=True), input="displacement")
        >>> A.shape, C.shape
        ((4, 4), (3, 4))
        """
        den, nums = self.polynomials(values, road, input=input, exact=True, weighting=weighting)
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
        values = self.resolve(params, scalar=True)
        den, nums = self.polynomials(values, road, input=input, exact=True)
        out = {}
        for name, num in zip(OUTPUTS, nums):
            j = _poly.trailing_zeros([num, den])
            n, d = _poly.drop_trailing(_poly.trim(num), j), _poly.drop_trailing(den, j)
            out[name] = control.tf(_poly.to_array(n), _poly.to_array(d),
                                   inputs="w" if input == "noise" else "zr", outputs=name)
        return out
