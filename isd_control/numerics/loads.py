"""Loads on the strut and on the device: every element's RMS force and velocity, the flywheel.

The element outputs are further outputs of the quarter-car model
(:meth:`isd_control.QuarterCar.element_polynomials`): each element's relative velocity and
force over the car's common denominator, from the shares of the velocity across the strut
(a parallel group passes its velocity to every part, a series group its force). Their RMS
values under the random road are exact H2 norms, checked like :func:`isd_control.h2_rms`
(the rounding check, and the 60-digit route where float64 cannot vouch).

For an eccentric ball-screw inerter with geometry (e, p, m, r), the flywheel turns at
ω = 2π v / p for the relative velocity v across the inerter, and its angular acceleration
is 2π a / p, with a = F / b the relative acceleration (F the inerter force). The eccentric
mass m at radius e feels m e ω² radially and m e dω/dt tangentially; for the zero-mean
Gaussian response E[ω⁴] = 3 σ_ω⁴ and ω, dω/dt are uncorrelated (a stationary process and
its derivative), so the mean square of the unbalance force is exact:
E[F²] = (m e)² (3 σ_ω⁴ + σ_ω̇²). The expected rate at which ``|ω|`` exceeds a speed u
(crossings of +u upward and of -u downward) is Rice's (1/π)(σ_ω̇/σ_ω) exp(-u²/(2σ_ω²)).
"""

from collections.abc import Mapping
from dataclasses import dataclass
import math

import numpy as np

from ..errors import ParameterTypeError, check_batch, check_mapping, check_nonnegative, check_positive
from ..models.inerter import FLYWHEEL_MASS
from ..models.layouts import as_car, as_vehicle
from ..networks.network import Damper, Inerter, Spring
from ..models.road import RoadModel
from .exact import variance_exact_polynomials
from .recursion import variances_checked

__all__ = ["ElementLoad", "InerterLoad", "StrutLoads", "strut_loads", "element_variances",
           "ElementSpectra", "element_spectra",
           "FLYWHEEL_QUANTITIES"]

#: The eccentric inerter's flywheel loads (attributes of :class:`InerterLoad`).
FLYWHEEL_QUANTITIES = ("flywheel_speed", "flywheel_speed_rpm", "flywheel_acceleration",
                       "unbalance_force")

_KINDS = {Spring: "spring", Damper: "damper", Inerter: "inerter"}


@dataclass(frozen=True)
class ElementLoad:
    """RMS load of one element of the strut.

    Attributes
    ----------
    name : str or None
        The element's parameter name (None for a numeric value).
    kind : str
        ``"spring"``, ``"damper"`` or ``"inerter"``.
    position : int
        Index in ``strut.elements()``.
    force : float
        RMS force through the element [N].
    velocity : float
        RMS relative velocity across it [m/s].

    Examples
    --------
    >>> loads = strut_loads("series")
    >>> loads["c"].kind, round(loads["c"].force, 1) == round(loads["b"].force, 1)
    ('damper', True)
    """

    name: object
    kind: str
    position: int
    force: float
    velocity: float


@dataclass(frozen=True)
class InerterLoad(ElementLoad):
    """Load of an eccentric ball-screw inerter, with its flywheel.

    Attributes
    ----------
    name, kind, position, force, velocity
        As :class:`ElementLoad`.
    flywheel_speed : float
        RMS angular speed of the flywheel [rad/s] (2π v / p).
    flywheel_acceleration : float
        RMS angular acceleration [rad/s²] (2π F / (b p)).
    unbalance_force : float
        RMS force of the eccentric mass [N]: (m e) sqrt(3 σ_ω⁴ + σ_ω̇²).
    eccentric_mass : float
        m e [kg m].

    Examples
    --------
    >>> fly = strut_loads("series")["b"]
    >>> round(fly.flywheel_speed_rpm / fly.flywheel_speed, 4)   # 60 / (2 pi)
    9.5493
    """

    flywheel_speed: float = math.nan
    flywheel_acceleration: float = math.nan
    unbalance_force: float = math.nan
    eccentric_mass: float = math.nan

    @property
    def flywheel_speed_rpm(self):
        """float: RMS flywheel speed [rpm]."""
        return self.flywheel_speed * 60.0 / (2 * math.pi)

    def exceedance_rate(self, speed):
        """Expected rate [1/s] at which ``|ω|`` exceeds `speed` [rad/s] (Rice's formula).

        Parameters
        ----------
        speed : float or array_like
            Flywheel speed threshold [rad/s], >= 0.

        Returns
        -------
        float or ndarray
            Crossings of +speed upward plus of -speed downward, per second.
        """
        u = np.asarray(check_nonnegative("speed", speed, "rad/s"))
        s, sd = self.flywheel_speed, self.flywheel_acceleration
        rate = sd / (math.pi * s) * np.exp(-u ** 2 / (2 * s ** 2))
        return float(rate) if rate.ndim == 0 else rate


class StrutLoads(Mapping):
    """The RMS loads of every element of a strut, keyed by parameter name or position.

    An element whose parameter name is unique in the strut is keyed by that name
    (``"k"``, ``"c"``, ``"b"``); any other (a numeric value, a shared name) by its
    position in ``strut.elements()`` (an int).

    Parameters
    ----------
    layout : str
    loads : list of ElementLoad

    Examples
    --------
    >>> sorted(strut_loads("parallel"))
    ['b', 'c', 'k']
    """

    def __init__(self, layout, loads):
        self.layout = layout
        self._loads = list(loads)
        names = [ld.name for ld in self._loads]
        self._keys = [ld.name if ld.name is not None and names.count(ld.name) == 1
                      else ld.position for ld in self._loads]

    def __getitem__(self, key):
        try:
            return self._loads[self._keys.index(key)]
        except ValueError:
            raise KeyError(key) from None

    def __iter__(self):
        return iter(self._keys)

    def __len__(self):
        return len(self._keys)

    def as_dict(self):
        """{key: {"force": [N], "velocity": [m/s], ...}} of plain floats."""
        out = {}
        for key, ld in zip(self._keys, self._loads):
            d = {"kind": ld.kind, "force": ld.force, "velocity": ld.velocity}
            if isinstance(ld, InerterLoad):
                d.update(flywheel_speed=ld.flywheel_speed,
                         flywheel_speed_rpm=ld.flywheel_speed_rpm,
                         flywheel_acceleration=ld.flywheel_acceleration,
                         unbalance_force=ld.unbalance_force)
            out[key] = d
        return out

    def __repr__(self):
        def show(v):                      # a batch (array input) shows its shape
            return f"{v:.4g}" if np.ndim(v) == 0 else f"array{np.shape(v)}"
        return (f"StrutLoads({self.layout!r}: " + ", ".join(
            f"{k}: {show(ld.force)} N, {show(ld.velocity)} m/s"
            for k, ld in zip(self._keys, self._loads)) + ")")


def strut_loads(layout, params=None, road=None):
    """RMS force and velocity of every strut element, and the eccentric inerter's flywheel.

    Parameters
    ----------
    layout : str, Network, QuarterCar, HalfCar or FullCar
        A vehicle with several struts gives the loads of each (below).
    params : mapping, optional
        Parameters as for :func:`isd_control.h2_rms` (scalars, or arrays that broadcast:
        every load then has the batch shape); for an eccentric inerter the flywheel
        quantities need its geometry (e, p): with b given directly they are NaN (not
        defined).
    road : RoadModel, optional
        (:class:`isd_control.TwoTrackRoad` for the full car.)

    Returns
    -------
    StrutLoads
        For a half or full car a dict: each strut's prefix without its underscore
        (``"front"``, ``"rear"``; ``"fl"``, ``"fr"``, ``"rl"``, ``"rr"``) -> its
        :class:`StrutLoads` (``numerics.delayed.strut_element_variances``,
        one design; arrays are evaluated design by design).

    See Also
    --------
    element_spectra : the loads' spectra.
    h2_rms : the vehicle's RMS responses on the same route.
    load_spectrum_plot : the spectra drawn.

    Examples
    --------
    >>> loads = strut_loads("series")
    >>> round(loads["b"].flywheel_speed_rpm)                 # RMS flywheel speed
    121
    >>> import math; math.isnan(strut_loads("series", {"b": 500.0})["b"].flywheel_speed)
    True
    >>> strut_loads("series", {"c": [1000.0, 2000.0]})["c"].force.shape
    (2,)
    >>> import isd_control as isd
    >>> loads = strut_loads(isd.FullCar("series", "passive"))
    >>> sorted(loads), round(loads["fl"]["b"].force) == round(loads["fr"]["b"].force)
    (['fl', 'fr', 'rl', 'rr'], True)
    """
    vehicle = as_vehicle(layout)
    params = check_mapping("params", params)
    # a batch's memory before any work: per design each parameter and, per element, its
    # variances, RMS values and flywheel quantities
    elements = sum(len(list(qc.strut.elements())) for _, qc in vehicle.struts)
    check_batch(params, 8 * (len(params) + 8 * elements))
    if not vehicle.closed_form:
        return _vehicle_loads(vehicle, params, road)
    car = as_car(layout)
    road = road if road is not None else RoadModel()
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    values = car.resolve(params)
    return _loads(car, params, values, np.sqrt(element_variances(car, values, road)))


def _vehicle_loads(vehicle, params, road):
    """Each strut's StrutLoads of a delayed-road vehicle (a batch design by design)."""
    from .delayed import flat_batch, strut_element_variances
    shape, flat = flat_batch(params)
    designs = ([{k: float(v[i]) for k, v in flat.items()} for i in range(int(np.prod(shape)))]
               if shape else [params])
    rms = [[np.sqrt(v) for v in strut_element_variances(vehicle, p, road)] for p in designs]
    known = vehicle.known_parameters(params)
    out = {}
    for i, (prefix, qc) in enumerate(vehicle.struts):
        own = {k[len(prefix):]: v for k, v in known.items() if k.startswith(prefix)}
        per = np.stack([r[i] for r in rms]).reshape(shape + rms[0][i].shape)
        out[prefix.rstrip("_")] = _loads(qc, own, qc.resolve(own, scalar=False), per)
    return out


def _loads(car, params, values, rms):
    """The StrutLoads of `car`'s strut from its elements' RMS velocities and forces
    (``rms[..., i, 0]``, ``rms[..., i, 1]``)."""
    merged = {**dict(car.defaults), **params}
    loads = []
    for i, el in enumerate(car.strut.elements()):
        vel, force = _plain(rms[..., i, 0]), _plain(rms[..., i, 1])
        name = el.symbol
        kind = _KINDS[type(el)]
        geo = car.geometry.get(name)
        if kind == "inerter" and geo is not None:
            e, p, m = (merged.get(k) for k in geo[:3])
            if name in params or e is None or p is None:     # b given directly: no geometry
                loads.append(InerterLoad(name, kind, i, force, vel))
                continue
            m = FLYWHEEL_MASS if m is None else np.asarray(m, dtype=float)
            b = np.asarray(values[name], dtype=float)
            p = np.asarray(p, dtype=float)
            s_w = 2 * np.pi * vel / p
            s_wd = 2 * np.pi * force / (b * p)
            me = m * np.asarray(e, dtype=float)
            loads.append(InerterLoad(name, kind, i, force, vel, _plain(s_w), _plain(s_wd),
                                     _plain(me * np.sqrt(3 * s_w ** 4 + s_wd ** 2)), _plain(me)))
        else:
            loads.append(ElementLoad(name, kind, i, force, vel))
    return StrutLoads(car.name, loads)


def _plain(x):
    return float(x) if np.ndim(x) == 0 else np.asarray(x)


def element_variances(car, values, road):
    """Variances of every element's velocity and force, shape ``batch + (n_elements, 2)``.

    Parameters
    ----------
    car : QuarterCar
    values : mapping
        Output of :meth:`QuarterCar.resolve` (floats or arrays that broadcast).
    road : RoadModel

    Returns
    -------
    ndarray
        [..., i, 0]: velocity variance [m²/s²]; [..., i, 1]: force variance [N²]; inf
        where unbounded. A design float64 cannot vouch for is recomputed at 60 digits.

    Examples
    --------
    >>> import isd_control as isd
    >>> car = isd.get_layout("series")
    >>> element_variances(car, car.resolve(), isd.RoadModel()).shape
    (3, 2)
    """
    n_el = sum(1 for _ in car.strut.elements())
    shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
    den, internal = car.element_polynomials(values, road)
    var, suspect = variances_checked(den, [x for pair in internal for x in pair])
    out = np.stack([np.broadcast_to(np.asarray(v, dtype=float), shape) for v in var], axis=-1)
    out = np.array(out).reshape(shape + (n_el, 2))
    flat = {k: np.broadcast_to(v, shape).reshape(-1) for k, v in values.items()}
    view = out.reshape(-1, n_el, 2)
    for j in np.flatnonzero(np.broadcast_to(suspect, shape)):
        import mpmath
        one = {k: float(v[j]) for k, v in flat.items()}

        def build():
            d, inner = car.element_polynomials({k: mpmath.mpf(v) for k, v in one.items()}, road)
            return d, [x for pair in inner for x in pair]
        view[j] = np.array([float(v) for v in variance_exact_polynomials(build)]).reshape(n_el, 2)
    return out


@dataclass(frozen=True)
class ElementSpectra:
    """One-sided power spectral densities of the strut elements' forces and velocities.

    Attributes
    ----------
    frequency : ndarray
        [Hz].
    force, velocity : dict
        Key (as in :class:`StrutLoads`) -> PSD [N²/Hz] and [(m/s)²/Hz] under the road.
    layout : str

    Examples
    --------
    >>> sp = element_spectra("series", frequency=[1.0, 5.0])
    >>> sorted(sp.force), sp.force["c"].shape
    (['b', 'c', 'k'], (2,))
    """

    frequency: np.ndarray
    force: dict
    velocity: dict
    layout: str = ""


def element_spectra(layout, params=None, road=None, *, frequency=None):
    """Force and velocity spectra of every strut element under the random road.

    The same polynomials as :func:`strut_loads` at s = j2πf; for the unit-intensity
    white noise of the road model the one-sided PSD is ``2 |G(j2πf)|²``, whose integral over
    f is the variance :func:`strut_loads` gives.

    Parameters
    ----------
    layout : str, Network or QuarterCar
    params : mapping, optional
        Scalar parameters.
    road : RoadModel, optional
    frequency : array_like, optional
        [Hz]; default 0.1-100 Hz, 600 points log-spaced.

    Returns
    -------
    ElementSpectra

    Examples
    --------
    >>> sp = element_spectra("parallel", frequency=[2.0])
    >>> bool(sp.velocity["k"][0] == sp.velocity["b"][0])      # parallel: one velocity
    True
    """
    car = as_car(layout)
    road = road if road is not None else RoadModel()
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    f = np.geomspace(0.1, 100.0, 600) if frequency is None else \
        np.atleast_1d(check_positive("frequency", frequency, "Hz"))
    values = car.resolve(params, scalar=True)
    den, internal = car.element_polynomials(values, road)
    s = 2j * np.pi * f

    def ev(poly):
        out = np.zeros_like(s)
        for x in poly:
            out = out * s + (0.0 if isinstance(x, int) else float(x))
        return out
    d = ev(den)
    keys = list(strut_loads(car, params, road))
    force = {k: 2 * np.abs(ev(fn) / d) ** 2 for k, (_, fn) in zip(keys, internal)}
    velocity = {k: 2 * np.abs(ev(a) / d) ** 2 for k, (a, _) in zip(keys, internal)}
    return ElementSpectra(f, force, velocity, car.name)
