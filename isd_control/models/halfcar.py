"""The half car: heave and pitch, two struts of any network, the rear wheel a wheelbase behind.

A rigid sprung body (mass ``ms`` [kg], pitch inertia ``iy`` [kg m²]) with its centre of
mass ``lf`` behind the front axle and ``lr`` ahead of the rear one [m]; front and rear
unsprung masses ``muf``, ``mur`` [kg] on tires ``ktf``, ``ktr`` [N/m]; a front and a
rear strut, each any strut network (a :class:`isd_control.Network` or a registered
layout, whose eccentric inerter and defaults come with it), its parameters prefixed
``front_`` or ``rear_`` (``front_c``, ``rear_e``, ...).

Sign convention: z (heave) up, θ (pitch) positive nose up; a body point x ahead of the
centre of mass moves z + x θ (front axle x = lf, rear axle x = -lr). The strut forces
F = Y(s) s δ act on the body downward for a compression δ = z_body - z_wheel:

    ms z''  = -Ff - Fr,            iy θ'' = -lf Ff + lr Fr,
    muf zuf'' = Ff - ktf (zuf - zrf),  mur zur'' = Fr - ktr (zur - zrr),

with Ff = Yf s (z + lf θ - zuf), Fr = Yr s (z - lr θ - zur): a
:class:`~isd_control.models.vehicle.Description` (:meth:`HalfCar.assembly`) that the one
assembly routine (:func:`~isd_control.models.vehicle.assemble`) turns into polynomials,
each equation multiplied by the strut denominators and the four unknowns solved by
Cramer's rule: every output is (N_f(s) z_rf + N_r(s) z_rr) / det(s).

The road: the rear wheel follows the front on the same track, z_rr(t) = z_rf(t - τ),
τ = (lf + lr) / v, and z_rf is the shaping filter q/(s + a) of unit white noise w. An
output is y = g_f * w(t) + g_r * w(t - τ); realized on one state matrix A driven by
e1 (the controllable form of both numerators over one denominator), its stationary
variance is exactly

    Var y = c_f X c_fᵀ + c_r X c_rᵀ + 2 c_f e^{Aτ} X c_rᵀ,   A X + X Aᵀ + e1 e1ᵀ = 0,

a Lyapunov solution and one matrix exponential: no rational approximation of the delay
(computed in :mod:`isd_control.numerics.delayed`). The white-velocity road (``cutoff=0``,
a = 0) is not stationary: refused.

With dynamic index 1 (iy = ms lf lr) the body's two ends move independently: the corners
are quarter cars of sprung masses ms lr/(lf + lr) (front) and ms lf/(lf + lr) (rear),
whatever the delay (tests check this to 1e-9).
"""

from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from .. import _poly
from ..errors import ParameterError, ParameterTypeError, check_mapping, check_positive
from ..paper_data import TABLE1
from .layouts import strut_car
from .quarter_car import CAR_KEYS
from .vehicle import (Description, Output, RMSRecord, Strut, StrutVehicle, Tire, assemble,
                      cancel_common_s)

__all__ = ["ISO_WEIGHTS", "HALF_CAR_GOAL_OUTPUTS", "HalfCar", "HalfCarRMS", "HALF_CAR_OUTPUTS",
           "HALF_CAR_UNITS", "HALF_CAR_DEFAULTS", "half_car_polynomials"]

#: Illustrative default half car (not from the paper): twice the paper's quarter-car sprung
#: mass, its unsprung mass and tire at each axle, a 2.6 m wheelbase with the centre of mass
#: 1.2 m behind the front axle, and a pitch inertia of dynamic index iy/(ms lf lr) = 0.93.
HALF_CAR_DEFAULTS = MappingProxyType({
    "ms": 2 * TABLE1["ms"], "iy": 1000.0, "lf": 1.2, "lr": 1.4,
    "muf": TABLE1["mu"], "mur": TABLE1["mu"], "ktf": TABLE1["kt"], "ktr": TABLE1["kt"]})

#: The outputs of :class:`HalfCarRMS`, in order.
HALF_CAR_OUTPUTS = ("heave_acceleration", "pitch_acceleration", "front_body_acceleration",
                    "rear_body_acceleration", "front_suspension_working_space",
                    "rear_suspension_working_space", "front_dynamic_tire_load",
                    "rear_dynamic_tire_load")
#: The ratios of eq. (11)-style goals on the half car (the body above each axle is heave
#: and pitch combined, so it is left out).
HALF_CAR_GOAL_OUTPUTS = ("heave_acceleration", "pitch_acceleration",
                         "front_suspension_working_space", "rear_suspension_working_space",
                         "front_dynamic_tire_load", "rear_dynamic_tire_load")
_UNITS = ("m/s^2", "rad/s^2", "m/s^2", "m/s^2", "m", "m", "N", "N")
#: The unit of each output of :class:`HalfCarRMS` (SI; body points are m/s^2).
HALF_CAR_UNITS = dict(zip(HALF_CAR_OUTPUTS, _UNITS))
_BODY = ("ms", "iy", "lf", "lr", "muf", "mur", "ktf", "ktr")
#: With ``weighting="iso"``: the ISO 2631-1 weighting of each output (None: unweighted;
#: body points are vertical, Wk).
ISO_WEIGHTS = MappingProxyType({"heave_acceleration": "Wk", "pitch_acceleration": "We",
                                "front_body_acceleration": "Wk", "rear_body_acceleration": "Wk"})


@dataclass(frozen=True)
class HalfCar(StrutVehicle):
    """A half car with a front and a rear strut of any network (a :class:`.Vehicle`).

    Parameters
    ----------
    front, rear : str, Network or QuarterCar
        The struts: a registered layout name (its eccentric inerter and defaults
        come along), a network, or a quarter car (its strut).
    defaults : mapping, optional
        Parameter values on top of :data:`HALF_CAR_DEFAULTS` and the struts' own defaults
        (prefixed ``front_`` / ``rear_``).
    name : str

    Examples
    --------
    >>> hc = HalfCar("series", "series")
    >>> hc.parameter_names[:8]
    ('ms', 'iy', 'lf', 'lr', 'muf', 'mur', 'ktf', 'ktr')
    >>> "rear_e" in hc.parameter_names
    True
    """

    front: object
    rear: object
    defaults: object = ()
    name: str = ""

    kind = "half car"
    outputs = HALF_CAR_OUTPUTS
    output_units = MappingProxyType(HALF_CAR_UNITS)
    goal_outputs = HALF_CAR_GOAL_OUTPUTS
    weightings = (None, "iso")
    road_inputs = ("front", "rear")
    road_tracks = (0, 0)
    strut_exclude = CAR_KEYS

    def __post_init__(self):
        for side in ("front", "rear"):
            object.__setattr__(self, side, strut_car(side, getattr(self, side)))
        object.__setattr__(self, "defaults", tuple(sorted(check_mapping("defaults", self.defaults, pairs=True).items())))
        if not isinstance(self.name, str):
            raise ParameterTypeError("name", self.name, "must be a string (the car's label)")
        if not self.name:
            object.__setattr__(self, "name", f"half car ({self.front.name} / {self.rear.name})")

    @property
    def result_type(self):
        """type: :class:`HalfCarRMS`."""
        return HalfCarRMS

    @property
    def struts(self):
        """tuple of (str, QuarterCar): ``("front_", front)``, ``("rear_", rear)``."""
        return (("front_", self.front), ("rear_", self.rear))

    @property
    def model_key(self):
        """str: the half car's repr (its struts, defaults and name)."""
        return repr(self)

    def passive_counterpart(self, params):
        """The passive half car (passive struts on both axles) with this car's body, tires
        and springs; its dampers at their default (inferred) value."""
        passive = HalfCar("passive", "passive")
        keep = set(passive.parameter_names) - {"front_c", "rear_c"}
        return passive, {k: v for k, v in self.expand(params).items() if k in keep}

    def road_delays(self, resolved, v):
        """The delay of each road input [s] at speed `v` [m/s]: the rear wheel follows the
        front by τ = (lf + lr) / v.

        Parameters
        ----------
        resolved : tuple
            :meth:`resolve`'s (body, front, rear).
        v : float
            [m/s].
        """
        body = resolved[0]
        return (0.0, (body["lf"] + body["lr"]) / v)

    def noise_processes(self, resolved, road):
        """The road as one process for the batched route: the filter q/(s + a) in modal
        form (pole -a, residue q), the front wheel undelayed, the rear τ behind.

        Parameters
        ----------
        resolved : tuple
            :meth:`resolve`'s (body, front, rear), one design or a batch.
        road : RoadModel

        Returns
        -------
        poles, processes, groups, tau
            As :meth:`isd_control.FullCar.noise_processes`.
        """
        body = resolved[0]
        tau = (body["lf"] + body["lr"]) / road.v
        poles = np.array([-road.pole])
        return (poles, [(np.array([road.noise_gain]), np.ones(2))],
                (np.array([1.0, 0.0]), np.array([0.0, 1.0])), tau)

    def model(self, resolved, road=None, *, points=None):
        """The outputs per road input over one denominator (:func:`~isd_control.models.halfcar.half_car_polynomials`).

        Parameters
        ----------
        resolved : tuple
            :meth:`resolve`'s (body, front, rear).
        road : RoadModel, optional
            With a road, unit white noise through its shaping filter.
        points : mapping, optional

        Returns
        -------
        den : ndarray
        nums : list of list of ndarray
            Per road input, the numerator of each output.
        """
        den, nf, nr = half_car_polynomials(self, *resolved, road, points=points)
        return den, [nf, nr]

    def weighting_of(self, output):
        """The ISO 2631-1 weighting of an output under ``weighting="iso"`` (None: none)."""
        return ISO_WEIGHTS.get(output, "Wk" if output.startswith("point") else None)

    def assembly(self, body, front, rear, points=None):
        """The half car as a :class:`isd_control.models.vehicle.Description`: coordinates
        (z, θ, z_uf, z_ur), struts at x = lf and x = -lr, tires to the front and rear
        road, outputs :data:`~isd_control.HALF_CAR_OUTPUTS` then the body points.

        Parameters
        ----------
        body, front, rear : dict
            From :meth:`resolve`.
        points : mapping, optional
            Label -> x [m] ahead of the centre of mass.

        Returns
        -------
        Description
        """
        # floats, or rows of a batch (the batched route's realization)
        nf, df = (_poly.to_array(p) for p in self.front.strut.admittance_polynomials(front))
        nr, dr = (_poly.to_array(p) for p in self.rear.strut.admittance_polynomials(rear))
        lf, lr = body["lf"], body["lr"]
        gf, gr = (1.0, lf, -1.0, 0.0), (1.0, -lr, 0.0, -1.0)      # δ = z + x θ - z_u
        outputs = [Output("acceleration", (1.0, 0.0, 0.0, 0.0)),
                   Output("acceleration", (0.0, 1.0, 0.0, 0.0)),
                   Output("acceleration", (1.0, lf, 0.0, 0.0)),
                   Output("acceleration", (1.0, -lr, 0.0, 0.0)),
                   Output("displacement", gf), Output("displacement", gr),
                   Output("tire", 0), Output("tire", 1)]
        outputs += [Output("acceleration", (1.0, float(x), 0.0, 0.0))
                    for x in (points or {}).values()]
        zero = 0.0
        return Description(
            coordinates=("z", "theta", "zuf", "zur"), inputs=self.road_inputs,
            mass=((body["ms"], zero, zero, zero), (zero, body["iy"], zero, zero),
                  (zero, zero, body["muf"], zero), (zero, zero, zero, body["mur"])),
            struts=(Strut(gf, nf, df), Strut(gr, nr, dr)),
            tires=(Tire(2, body["ktf"], 0), Tire(3, body["ktr"], 1)),
            outputs=tuple(outputs))

    @property
    def parameter_names(self):
        """tuple of str: the body's parameters, then each strut's with its prefix."""
        names = list(_BODY)
        for side, car in (("front", self.front), ("rear", self.rear)):
            names += [f"{side}_{k}" for k in car.parameter_names if k not in CAR_KEYS]
        return tuple(names)

    @property
    def tied_names(self):
        """tuple of str: strut parameters both struts have; given without prefix (``"c"``),
        one value sets both axles (tied struts)."""
        front = [k for k in self.front.parameter_names if k not in CAR_KEYS]
        return tuple(k for k in front if k in self.rear.parameter_names and k not in _BODY)

    def expand(self, params):
        """Parameters with each tied name (``"c"``) given to both struts (``front_c``,
        ``rear_c``).

        Parameters
        ----------
        params : mapping

        Returns
        -------
        dict
        """
        out = {}
        tied = self.tied_names
        for key, v in check_mapping("params", params).items():
            if key in tied and key not in _BODY:
                for side in ("front", "rear"):
                    if f"{side}_{key}" in params:
                        raise ParameterError(key, v, f"give {key} (both axles) or "
                                             f"{side}_{key}, not both")
                    out[f"{side}_{key}"] = v
            else:
                out[key] = v
        return out

    def resolve(self, params=None, *, scalar=True):
        """Complete and check the parameters of one design.

        Parameters
        ----------
        params : mapping, optional
            Body parameters (``ms, iy, lf, lr, muf, mur, ktf, ktr``) and the struts'
            (``front_<name>``, ``rear_<name>``, or a tied ``<name>`` for both), SI units.
        scalar : bool
            Require scalars (one design); False only checks a batch's values.

        Returns
        -------
        body : dict
            The eight body parameters.
        front, rear : dict
            Each strut's resolved values (its network's parameters).
        """
        params = self.known_parameters(params)
        body = {}
        for key in _BODY:
            v = params.get(key, HALF_CAR_DEFAULTS[key])
            if np.ndim(v) != 0:
                if scalar:
                    raise ParameterTypeError(key, v, "must be a scalar (one design)")
                body[key] = check_positive(key, v)
                continue
            body[key] = float(check_positive(key, v))     # (named: a complex, a string, a bool)
        front, rear = self.strut_values(params, scalar)
        return body, front, rear


def half_car_polynomials(car, body, front, rear, road=None, *, points=None):
    """The half car's outputs as (N_f, N_r) over one denominator.

    Parameters
    ----------
    car : HalfCar
    body, front, rear : dict
        From :meth:`~isd_control.HalfCar.resolve`.
    road : RoadModel, optional
        With a road: unit white noise through q/(s + a) at the front wheel (and delayed at
        the rear); without: the road displacements z_rf, z_rr themselves.
    points : mapping, optional
        Label -> x [m] (ahead of the centre of mass): vertical acceleration of those body
        points as further outputs.

    Returns
    -------
    den : ndarray
    nums_f, nums_r : list of ndarray
        Per output (:data:`~isd_control.HALF_CAR_OUTPUTS`, then the points), numerators of the front and
        the rear road input.
    """
    det, outs = assemble(car.assembly(body, front, rear, points))     # per road input
    if road is not None:
        a, q = road.pole, road.noise_gain
        det = np.convolve(det, np.array([1.0, a]))
        outs = [[q * n for n in row] for row in outs]
    den, flat = cancel_common_s(det, outs[0] + outs[1])
    k = len(outs[0])
    return den, flat[:k], flat[k:]


@dataclass(frozen=True, repr=False)
class HalfCarRMS(RMSRecord):
    """RMS responses of a half car under the random road (the rear a wheelbase behind).

    Attributes
    ----------
    heave_acceleration : float
        [m/s²] at the centre of mass.
    pitch_acceleration : float
        [rad/s²].
    front_body_acceleration, rear_body_acceleration : float
        Vertical acceleration of the body above each axle [m/s²].
    front_suspension_working_space, rear_suspension_working_space : float
        [m].
    front_dynamic_tire_load, rear_dynamic_tire_load : float
        [N].
    points : dict
        Label -> RMS vertical acceleration [m/s²] of requested body points.
    delay : float
        The wheelbase delay τ = (lf + lr)/v [s].
    method : str
    weighting : str or None
        ``"iso"`` where the accelerations are ISO 2631-1 weighted (Wk vertical, We pitch).

    Examples
    --------
    >>> import isd_control as isd
    >>> r = isd.h2_rms(HalfCar("passive", "passive"))
    >>> sorted(r.as_dict())[:2]
    ['front_body_acceleration', 'front_dynamic_tire_load']
    """

    _outputs = HALF_CAR_OUTPUTS
    _units = _UNITS

    heave_acceleration: float
    pitch_acceleration: float
    front_body_acceleration: float
    rear_body_acceleration: float
    front_suspension_working_space: float
    rear_suspension_working_space: float
    front_dynamic_tire_load: float
    rear_dynamic_tire_load: float
    points: dict = field(default_factory=dict)
    delay: float = 0.0
    method: str = "fast"
    weighting: object = None
