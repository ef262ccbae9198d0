"""The full car: heave, pitch and roll, four struts of any network, anti-roll bars, two tracks.

A rigid sprung body (mass ``ms`` [kg], roll and pitch inertias ``ix``, ``iy`` [kg m²]),
its centre of mass ``lf`` behind the front axle and ``lr`` ahead of the rear one, the
wheels ``tf`` (front) and ``tr`` (rear) either side of it [m]; four unsprung masses
(``muf`` front, ``mur`` rear [kg]) on tires ``ktf``, ``ktr`` [N/m]; a strut at each corner,
any strut network, its parameters prefixed by the corner (``fl_``, ``fr_``, ``rl_``,
``rr_``), by the axle (``front_``, ``rear_``: both its corners) or bare (all four); an
anti-roll bar per axle (``karf``, ``karr`` [N m/rad], 0: none).

Sign convention: z (heave) up, θ (pitch) positive nose up, φ (roll) positive *right side
down*; a body point x ahead of the centre of mass and y to its left moves z + x θ + y φ
(front left corner x = lf, y = tf; rear right x = -lr, y = -tr). A strut's deflection is
δ = z_body - z_wheel at its corner, its force F = Y(s) s δ, as in the half car. An anti-roll
bar resists the roll of the body relative to its axle,

    M = kar ((δ_left - δ_right) / (2 t)),

a torsion spring along that row of the coordinates (an internal force: it cancels in the
whole car's balance). The tires are springs kt to the road under each wheel.

The road (:class:`isd_control.TwoTrackRoad`): the left wheels run on one track, the right
wheels on the other, B = tf + tr apart (their mean distance: the rear wheels are taken to
run in the front wheels' tracks), each rear wheel τ = (lf + lr)/v behind the front one. The
tracks are z_L = u + w, z_R = u - w for independent common and difference processes of
unit white noises, so every output is

    y = Σ_{σ = u, w} [ (G_fl ± G_fr) H_σ ξ_σ(t) + (G_rl ± G_rr) H_σ ξ_σ(t - τ) ],

and its variance the sum over σ of the half car's exact delayed formula: one Lyapunov
solution and one matrix exponential per source, on the physical realization
(:func:`isd_control.models.vehicle.statespace`) with the road filter appended, one copy per
delay. With coherent tracks and a car symmetric left to right (no roll excited) it is the
half car of half the body: the tests check this, the frequency integral of the spectra
with e^(-jωτ) (QUADPACK), and the whole car's force and moment balance.
"""

from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from .. import _poly
from ..errors import (ParameterError, ParameterTypeError, check_finite, check_mapping,
                      check_nonnegative, check_positive)
from ..paper_data import TABLE1
from .layouts import strut_car
from .quarter_car import CAR_KEYS
from .road import RoadModel, TwoTrackRoad
from .vehicle import (Description, Output, RMSRecord, Strut, StrutVehicle, Tire, statespace)

__all__ = ["FullCar", "FullCarRMS", "FULL_CAR_OUTPUTS", "FULL_CAR_GOAL_OUTPUTS", "FULL_CAR_UNITS",
           "FULL_CAR_DEFAULTS", "CORNERS", "SEAT_DEFAULTS", "SEAT_FACTORS", "SEAT_OUTPUTS", "SEATS"]

#: The corners, in the order of the struts, wheels and road inputs.
CORNERS = ("fl", "fr", "rl", "rr")
_AXLE = {"fl": "front", "fr": "front", "rl": "rear", "rr": "rear"}

#: Illustrative default full car (not from the paper): four times the paper's quarter-car
#: sprung mass, its unsprung mass and tire at each corner, the half car's 2.6 m wheelbase
#: (centre of mass 1.2 m behind the front axle) and pitch dynamic index
#: iy / (ms lf lr) = 0.93, wheels 0.75 m either side, a roll inertia of
#: ix / (ms tf tr) = 0.625, no anti-roll bars.
FULL_CAR_DEFAULTS = MappingProxyType({
    "ms": 4 * TABLE1["ms"], "ix": 450.0, "iy": 2000.0, "lf": 1.2, "lr": 1.4,
    "tf": 0.75, "tr": 0.75, "muf": TABLE1["mu"], "mur": TABLE1["mu"],
    "ktf": TABLE1["kt"], "ktr": TABLE1["kt"], "karf": 0.0, "karr": 0.0})
_BODY = tuple(FULL_CAR_DEFAULTS)
_MAY_BE_ZERO = ("karf", "karr")

#: The outputs of :class:`FullCarRMS`, in order.
FULL_CAR_OUTPUTS = (("heave_acceleration", "pitch_acceleration", "roll_acceleration")
                    + tuple(f"{c}_body_acceleration" for c in CORNERS)
                    + tuple(f"{c}_suspension_working_space" for c in CORNERS)
                    + tuple(f"{c}_dynamic_tire_load" for c in CORNERS))
#: The ratios of an eq. (11)-style goal on the full car: heave, pitch and roll, the four
#: working spaces and the four tire loads (the corners' body accelerations are heave,
#: pitch and roll combined, so they are left out).
FULL_CAR_GOAL_OUTPUTS = (("heave_acceleration", "pitch_acceleration", "roll_acceleration")
                         + tuple(f"{c}_suspension_working_space" for c in CORNERS)
                         + tuple(f"{c}_dynamic_tire_load" for c in CORNERS))
_UNITS = ("m/s^2", "rad/s^2", "rad/s^2") + ("m/s^2",) * 4 + ("m",) * 4 + ("N",) * 4

#: The seat kinds of :class:`FullCar`: None (no seat outputs), ``"rigid"`` (the seat surface
#: moves with the body at the seat point) and ``"suspended"`` (a seat mass on a spring and a
#: damper at the seat point).
SEATS = (None, "rigid", "suspended")
#: The outputs a seat adds, after :data:`FULL_CAR_OUTPUTS`: the vertical acceleration of
#: the seat surface [m/s²] and the vibration total value a_v [m/s²].
SEAT_OUTPUTS = ("seat_acceleration", "seat_vibration_total")
#: Illustrative seat (not from the paper or a standard): the driver's seat 0.3 m ahead of
#: the centre of mass and 0.35 m to its left [m]; suspended, the occupant and cushion
#: ``seat_m`` 75 kg on ``seat_k`` 50 kN/m and ``seat_c`` 1000 N s/m (4.1 Hz, damping
#: ratio 0.26: the seated person's vertical resonance of about 4 Hz).
SEAT_DEFAULTS = MappingProxyType({"seat_x": 0.3, "seat_y": 0.35, "seat_m": 75.0,
                                  "seat_k": 50e3, "seat_c": 1000.0})
_SEAT_KEYS = {None: (), "rigid": ("seat_x", "seat_y"),
              "suspended": ("seat_x", "seat_y", "seat_m", "seat_k", "seat_c")}
#: ISO 2631-1:1997, 8.2.2 (comfort; seated person, supporting seat surface): the
#: multiplying factors k of the weighted accelerations in the vibration total value
#: a_v = sqrt(Σ (k a_w)²): vertical (z, Wk) 1; roll (rx, about the fore-aft axis, We)
#: 0.63 m/rad; pitch (ry, about the lateral axis, We) 0.40 m/rad. The seat's rotations
#: are the body's. The fore-aft and lateral components (Wd, k = 1) are left out: the model
#: has no seat height above the roll and pitch axes, so no horizontal motion of the seat.
SEAT_FACTORS = MappingProxyType({"seat_acceleration": 1.0, "roll_acceleration": 0.63,
                                 "pitch_acceleration": 0.40})
#: The unit of each output of :class:`FullCarRMS` (SI).
FULL_CAR_UNITS = dict(zip(FULL_CAR_OUTPUTS + SEAT_OUTPUTS, _UNITS + ("m/s^2", "m/s^2")))

#: The input weights of the common (u) and difference (w) road processes: z_L = u + w,
#: z_R = u - w at the front (inputs 0, 1) and, delayed, at the rear (2, 3).
_SOURCES = (np.array([1.0, 1.0, 1.0, 1.0]), np.array([1.0, -1.0, 1.0, -1.0]))
_DELAY_GROUPS = (np.array([1.0, 1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, 1.0]))


@dataclass(frozen=True)
class FullCar(StrutVehicle):
    """A full car with a front and a rear strut design of any network (a :class:`.Vehicle`).

    Parameters
    ----------
    front, rear : str, Network or QuarterCar
        The struts of each axle (both corners get the same network): a registered layout
        name (its eccentric inerter and defaults come along), a network, or a quarter car.
    defaults : mapping, optional
        Values on top of :data:`FULL_CAR_DEFAULTS` and the struts' own defaults (prefixed
        by corner ``fl_``..., axle ``front_``/``rear_``, or bare for all four).
    name : str
    seat : {None, "rigid", "suspended"}
        A seat adds the outputs ``SEAT_OUTPUTS``: the seat surface's vertical
        acceleration and the vibration total value a_v (ISO 2631-1 with
        ``weighting="iso"``; :data:`SEAT_FACTORS`), and the parameters ``seat_x``,
        ``seat_y`` [m] (ahead of and to the left of the centre of mass, on the body:
        ``-lr <= seat_x <= lf``, ``|seat_y| <= max(tf, tr)``) and, suspended, ``seat_m`` [kg], ``seat_k``
        [N/m], ``seat_c`` [N s/m] (:data:`SEAT_DEFAULTS`). The suspended seat's mass is a
        degree of freedom of the car (it loads the body).

    Examples
    --------
    >>> car = FullCar("series", "passive")
    >>> car.parameter_names[:7]
    ('ms', 'ix', 'iy', 'lf', 'lr', 'tf', 'tr')
    >>> "rl_c" in car.parameter_names and "front_b" in car.variable_names
    True
    >>> FullCar("passive", "passive", seat="suspended").outputs[-2:]
    ('seat_acceleration', 'seat_vibration_total')
    """

    front: object
    rear: object
    defaults: object = ()
    name: str = ""
    seat: object = None

    kind = "full car"
    weightings = (None, "iso")
    road_inputs = CORNERS
    road_tracks = (0, 1, 0, 1)              # fl and rl on the left track, fr and rr the right
    strut_exclude = CAR_KEYS

    def __post_init__(self):
        if not any(self.seat is s or (isinstance(self.seat, str) and self.seat == s)
                   for s in SEATS):
            raise ParameterError("seat", self.seat, "must be None, 'rigid' or 'suspended'")
        for side in ("front", "rear"):
            object.__setattr__(self, side, strut_car(side, getattr(self, side)))
        object.__setattr__(self, "defaults", tuple(sorted(
            check_mapping("defaults", self.defaults, pairs=True).items())))
        if not isinstance(self.name, str):
            raise ParameterTypeError("name", self.name, "must be a string (the car's label)")
        if not self.name:
            object.__setattr__(self, "name", f"full car ({self.front.name} / {self.rear.name})")

    @property
    def result_type(self):
        """type: :class:`FullCarRMS`."""
        return FullCarRMS

    @property
    def outputs(self):
        """tuple of str: ``FULL_CAR_OUTPUTS``, then with a seat ``SEAT_OUTPUTS``."""
        return FULL_CAR_OUTPUTS + (SEAT_OUTPUTS if self.seat else ())

    @property
    def goal_outputs(self):
        """tuple of str: ``FULL_CAR_GOAL_OUTPUTS``, then with a seat its
        ``seat_vibration_total``."""
        return FULL_CAR_GOAL_OUTPUTS + (("seat_vibration_total",) if self.seat else ())

    @property
    def output_units(self):
        """mapping: output -> SI unit."""
        return MappingProxyType({k: FULL_CAR_UNITS[k] for k in self.outputs})

    @property
    def combined_outputs(self):
        """mapping: with a seat, ``seat_vibration_total`` from the seat's vertical, roll and
        pitch accelerations and :data:`SEAT_FACTORS`; else empty."""
        if not self.seat:
            return MappingProxyType({})
        return MappingProxyType({"seat_vibration_total": tuple(SEAT_FACTORS.items())})

    @property
    def _body_keys(self):
        return _BODY + _SEAT_KEYS[self.seat]

    def _car(self, corner):
        return self.front if _AXLE[corner] == "front" else self.rear

    @property
    def struts(self):
        """tuple of (str, QuarterCar): ``("fl_", front)``, ``("fr_", front)``, ``("rl_", rear)``,
        ``("rr_", rear)``."""
        return tuple((f"{c}_", self._car(c)) for c in CORNERS)

    @property
    def model_key(self):
        """str: the full car's repr (its struts, defaults and name)."""
        return repr(self)

    def _own(self, corner):
        return [k for k in self._car(corner).parameter_names if k not in CAR_KEYS]

    @property
    def parameter_names(self):
        """tuple of str: the body's parameters, then each corner's strut parameters."""
        names = list(self._body_keys)
        for c in CORNERS:
            names += [f"{c}_{k}" for k in self._own(c)]
        return tuple(names)

    @property
    def tied_names(self):
        """tuple of str: names that set several corners at once: ``front_<name>`` and
        ``rear_<name>`` (both corners of the axle), and a bare ``<name>`` that all four
        corners have (all four)."""
        axle = [f"{a}_{k}" for a, c in (("front", "fl"), ("rear", "rl")) for k in self._own(c)]
        bare = [k for k in self._own("fl") if k in self._own("rl") and k not in self._body_keys]
        return tuple(axle + bare)

    def expand(self, params):
        """Parameters with each tied name given to its corners.

        ``front_c`` sets ``fl_c`` and ``fr_c``, a bare ``c`` all four corners; a corner set
        twice (a tie and its own value, or a bare name and an axle's) is a named error.

        Parameters
        ----------
        params : mapping

        Returns
        -------
        dict
        """
        params = check_mapping("params", params)
        out, source = {}, {}
        bare = set(self.tied_names) - {k for k in self.tied_names if "_" in k and
                                       k.split("_", 1)[0] in ("front", "rear")}

        def put(corner_key, value, given):
            if corner_key in source:
                raise ParameterError(given, value, f"sets {corner_key}, which "
                                     f"{source[corner_key]!r} sets too: give one of them")
            source[corner_key] = given
            out[corner_key] = value

        for key, v in params.items():
            head, _, rest = key.partition("_")
            if key in self._body_keys:
                out[key] = v
            elif key in bare:
                for c in CORNERS:
                    put(f"{c}_{key}", v, key)
            elif head in ("front", "rear") and rest:
                corners = [c for c in CORNERS if _AXLE[c] == head]
                if rest not in self._own(corners[0]):
                    raise ParameterError(key, v, f"names no parameter of the {head} struts; "
                                         f"they have: {', '.join(self._own(corners[0]))}")
                for c in corners:
                    put(f"{c}_{rest}", v, key)
            elif head in CORNERS and rest in self._own(head):
                put(key, v, key)
            else:
                out[key] = v                       # resolve names the unknown ones
        return out

    def passive_counterpart(self, params):
        """The passive full car (passive struts at every corner) with this car's body,
        tires, anti-roll bars and springs; its dampers at their default (inferred) value."""
        passive = FullCar("passive", "passive", seat=self.seat)
        keep = set(passive.parameter_names) - {f"{c}_c" for c in CORNERS}
        return passive, {k: v for k, v in self.expand(params).items() if k in keep}

    def weighting_of(self, output):
        """The ISO 2631-1 weighting of an output under ``weighting="iso"``: Wk for heave and
        every vertical body acceleration (corners, points), We for pitch and roll, None for
        the working spaces and tire loads."""
        if output in ("pitch_acceleration", "roll_acceleration"):
            return "We"
        if output in ("heave_acceleration", "seat_acceleration") \
                or output.endswith("body_acceleration") or output.startswith("point"):
            return "Wk"
        return None

    def check_points(self, points):
        """Body points (label -> (x, y) [m]: ahead of and to the left of the centre of mass),
        checked: pairs of finite numbers."""
        out = {}
        for label, p in points.items():
            try:
                x, y = (float(v) for v in p)
                ok = not any(isinstance(v, (bool, str)) for v in p) and np.isfinite([x, y]).all()
            except (TypeError, ValueError):
                ok = False
            if not ok:
                raise ParameterError(f"points[{label!r}]", p, "is (x, y) in m: ahead of and to "
                                     "the left of the centre of mass")
            out[label] = (x, y)
        return out

    def road_model(self, road):
        """The two-track road: `road` as given, a :class:`RoadModel` with isotropic coherence,
        or by default ISO 8608 class C at 20 m/s with isotropic coherence."""
        if road is None:
            return TwoTrackRoad()
        if isinstance(road, RoadModel):
            return TwoTrackRoad(road)
        if not isinstance(road, TwoTrackRoad):
            raise ParameterTypeError("road", road, "must be a TwoTrackRoad or a RoadModel")
        return road

    def road_delays(self, resolved, v):
        """The delay of each road input [s]: the rear wheels τ = (lf + lr)/v behind the front.

        Parameters
        ----------
        resolved : tuple
            :meth:`resolve`'s (body, corners).
        v : float
            [m/s].
        """
        body = resolved[0]
        tau = (body["lf"] + body["lr"]) / v
        return (0.0, 0.0, tau, tau)

    def resolve(self, params=None, *, scalar=True):
        """Complete and check the parameters of one design.

        Parameters
        ----------
        params : mapping, optional
            The body's (``ms, ix, iy, lf, lr, tf, tr, muf, mur, ktf, ktr, karf, karr``) and
            the struts' (by corner, axle or bare), SI units.
        scalar : bool
            Require scalars (one design).

        Returns
        -------
        body : dict
            The thirteen body parameters (anti-roll bars >= 0, the rest > 0), then the
            seat's (its point finite and on the body, ``seat_c`` >= 0, the rest > 0).
        corners : tuple of dict
            Each corner's strut values (its network's parameters), in the order fl, fr, rl, rr.
        """
        params = self.known_parameters(params)
        body = {}
        units = {"karf": "N m/rad", "karr": "N m/rad", "seat_m": "kg", "seat_k": "N/m",
                 "seat_c": "N s/m"}
        for key in self._body_keys:
            v = params.get(key, FULL_CAR_DEFAULTS[key] if key in FULL_CAR_DEFAULTS
                           else SEAT_DEFAULTS[key])
            if scalar and np.ndim(v) != 0:
                raise ParameterTypeError(key, v, "must be a scalar (one design)")
            if key in ("seat_x", "seat_y"):
                v = check_finite(key, v)           # (named: a complex, a string, a bool)
            elif key in _MAY_BE_ZERO + ("seat_c",):
                v = check_nonnegative(key, v, units[key])
            else:
                v = check_positive(key, v, units.get(key, ""))
            body[key] = float(v) if np.ndim(v) == 0 else v
        if self.seat:
            x, y = body["seat_x"], body["seat_y"]
            if np.any((x < -body["lr"]) | (x > body["lf"])):
                raise ParameterError("seat_x", x, f"must be on the body: -lr <= seat_x <= lf "
                                     f"(here {-np.max(body['lr']):g} .. {np.min(body['lf']):g} m)")
            wide = np.maximum(body["tf"], body["tr"])
            if np.any(np.abs(y) > wide):
                raise ParameterError("seat_y", y, "must be on the body: |seat_y| <= max(tf, tr) "
                                     f"(here {np.min(wide):g} m)")
        return body, tuple(self.strut_values(params, scalar))

    def assembly(self, body, corners, points=None):
        """The full car as a :class:`isd_control.models.vehicle.Description`: coordinates
        (z, θ, φ, z_fl, z_fr, z_rl, z_rr), a strut per corner and the anti-roll bars, tires to
        the four road inputs, outputs :data:`~isd_control.FULL_CAR_OUTPUTS` then the points.

        Parameters
        ----------
        body : dict
        corners : tuple of dict
            From :meth:`resolve`.
        points : mapping, optional
            Label -> (x, y) [m]: ahead of and to the left of the centre of mass.

        Returns
        -------
        Description
        """
        lf, lr, tf, tr = body["lf"], body["lr"], body["tf"], body["tr"]
        place = {"fl": (lf, tf), "fr": (lf, -tf), "rl": (-lr, tr), "rr": (-lr, -tr)}
        suspended = self.seat == "suspended"
        n = 8 if suspended else 7               # the seat mass: one more coordinate
        zero = (0.0,) * (n - 3)
        rows, struts = [], []
        for i, c in enumerate(CORNERS):
            x, y = place[c]
            g = [1.0, x, y] + [0.0] * (n - 3)
            g[3 + i] = -1.0
            rows.append(tuple(g))
            num, den = (_poly.to_array(p)                 # floats, or rows of a batch
                        for p in self._car(c).strut.admittance_polynomials(corners[i]))
            struts.append(Strut(tuple(g), num, den))
        for kar, t, (left, right) in ((body["karf"], tf, (0, 1)), (body["karr"], tr, (2, 3))):
            if np.any(kar > 0):              # (δ_left - δ_right) / (2t): the relative roll
                g = tuple((a - b) / (2 * t) for a, b in zip(rows[left], rows[right]))
                struts.append(Strut(g, np.asarray(kar, dtype=float)[..., None],
                                    np.array([1.0, 0.0])))
        if suspended:
            # the seat's coordinate is its deflection d = (body at the seat point) - z_seat,
            # not z_seat: a stiff seat's tiny d is then a state of its own, not a difference
            # of two nearly equal ones (whose cancellation rounding would amplify)
            seat = (1.0, body["seat_x"], body["seat_y"]) + (0.0,) * 4 + (-1.0,)   # z_seat
            struts.append(Strut((0.0,) * 7 + (1.0,), np.stack(np.broadcast_arrays(
                body["seat_c"], body["seat_k"]), axis=-1), np.array([1.0, 0.0])))
        outputs = [Output("acceleration", (1.0, 0.0, 0.0) + zero),
                   Output("acceleration", (0.0, 1.0, 0.0) + zero),
                   Output("acceleration", (0.0, 0.0, 1.0) + zero)]
        outputs += [Output("acceleration", (1.0, place[c][0], place[c][1]) + zero) for c in CORNERS]
        outputs += [Output("displacement", g) for g in rows]
        outputs += [Output("tire", i) for i in range(4)]
        if suspended:
            outputs.append(Output("acceleration", seat))
        elif self.seat:
            outputs.append(Output("acceleration", (1.0, body["seat_x"], body["seat_y"]) + zero))
        for label, (x, y) in (points or {}).items():
            outputs.append(Output("acceleration", (1.0, float(x), float(y)) + zero))
        # (z, θ, φ, ...): pitch θ has the inertia iy, roll φ has ix
        m = [body["ms"], body["iy"], body["ix"], body["muf"], body["muf"], body["mur"], body["mur"]]
        m += [0.0] if suspended else []
        # the seat mass's kinetic energy ½ m_s (seat · q')²: m_s seat seatᵀ in the mass matrix
        mass = tuple(tuple((m[i] if i == j else 0.0)
                           + (body["seat_m"] * seat[i] * seat[j] if suspended else 0.0)
                           for j in range(n)) for i in range(n))
        kt = (body["ktf"], body["ktf"], body["ktr"], body["ktr"])
        return Description(
            coordinates=("z", "theta", "phi", "zfl", "zfr", "zrl", "zrr")
            + (("dseat",) if suspended else ()), inputs=CORNERS,
            mass=mass, struts=tuple(struts),
            tires=tuple(Tire(3 + i, kt[i], i) for i in range(4)), outputs=tuple(outputs))

    def model(self, resolved, road=None, *, points=None):
        """Not available: the full car has two independent road processes, whose outputs
        ``noise_realizations`` gives (the polynomial model is the half car's)."""
        raise ParameterError("car", self, "the full car's model is its realization per road "
                             "process (noise_realizations)")

    def frequency_inputs(self, resolved, tracks):
        """The realization and the road-input weights of a frequency response per unit
        displacement of the tracks.

        Parameters
        ----------
        resolved : tuple
            :meth:`resolve`'s (body, corners).
        tracks : {"common", "difference", "left"}
            ``"common"``: both tracks z (z_L = z_R = z: heave and pitch); ``"difference"``:
            z_L = z, z_R = -z (roll); ``"left"``: the left track z, the right one flat. None
            means ``"common"``.

        Returns
        -------
        (A, B, C, D), weights
            ``isd_control.models.vehicle.statespace`` of the car, and the weight of each
            road input (the rear ones are delayed by the caller).
        """
        choices = {"common": (1.0, 1.0, 1.0, 1.0), "difference": (1.0, -1.0, 1.0, -1.0),
                   "left": (1.0, 0.0, 1.0, 0.0)}
        tracks = "common" if tracks is None else tracks
        if not isinstance(tracks, str) or tracks not in choices:
            raise ParameterError("tracks", tracks, "for the full car: 'common', 'difference' or "
                                 "'left'")
        return statespace(self.assembly(*resolved)), np.array(choices[tracks])

    def noise_processes(self, resolved, road):
        """The road as independent processes through modal filters (one design or a batch).

        Parameters
        ----------
        resolved : tuple
            :meth:`resolve`'s (body, corners).
        road : TwoTrackRoad

        Returns
        -------
        poles : ndarray, (..., m)
            The filters' poles μ_j [rad/s] (:meth:`isd_control.TwoTrackRoad.modal_filters`).
        processes : list of (residues, weights)
            Per process with a nonzero filter: H = Σ_j r_j / (s - μ_j), and its weight at each
            road input (z_L = u + w, z_R = u - w).
        groups : tuple of ndarray
            The road inputs of each delay (front, rear) as 0/1 masks.
        tau : float or ndarray
            The rear wheels' delay [s].
        """
        body = resolved[0]
        poles, residues = road.modal_filters(body["tf"] + body["tr"])
        processes = [(r, w) for r, w in zip(residues, _SOURCES) if np.any(r)]
        return poles, processes, _DELAY_GROUPS, (body["lf"] + body["lr"]) / road.v

    def mirror_parts(self, resolved, road, points=None):
        """For a car symmetric left to right (each axle's two struts alike in every design,
        no seat mass), its two independent halves: the common road process drives only the
        symmetric motion (heave, pitch, the wheels in phase), the difference process only the
        antisymmetric one (roll, the wheels in anti-phase). Each half is a description of
        its own (4 and 3 coordinates instead of 7: a quarter of the eigenvalue work), with
        every output of the car mapped to it, the pair of wheels of an axle one coordinate
        (masses, struts and tires doubled: two struts alike are one of admittance 2Y).

        Parameters
        ----------
        resolved : tuple
            :meth:`resolve`'s (body, corners), one design or a batch.
        road : TwoTrackRoad
        points : mapping, optional

        Returns
        -------
        list of (Description, processes) or None
            Per half with a nonzero road process: its description (road inputs front, rear)
            and ``[(residues, weights)]`` for ``numerics.delayed.eig_variances``;
            None where the car is not symmetric (then the whole realization).
        """
        body, corners = resolved
        if self.seat == "suspended" or not all(
                np.array_equal(np.asarray(corners[a][k]), np.asarray(corners[b][k]))
                for a, b in ((0, 1), (2, 3)) for k in corners[a]):
            return None
        full = self.assembly(body, corners, points)
        poles, residues = road.modal_filters(body["tf"] + body["tr"])
        lf, lr = body["lf"], body["lr"]
        # q = T p: the symmetric coordinates (z, θ, z_front, z_rear), the antisymmetric ones
        # (φ, z_front, z_rear: the left wheels' displacement, the right ones' its negative)
        parts = []
        for half, r in (("symmetric", residues[0]), ("antisymmetric", residues[1])):
            if not np.any(r):
                continue
            if half == "symmetric":   # columns: z, θ, z_f, z_r
                T = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 1, 0], [0, 0, 1, 0],
                     [0, 0, 0, 1], [0, 0, 0, 1]]
                mass = [body["ms"], body["iy"], 2 * body["muf"], 2 * body["mur"]]
            else:                     # columns: φ, z_f, z_r (the left wheel's sign)
                T = [[0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1],
                     [0, 0, -1]]
                mass = [body["ix"], 2 * body["muf"], 2 * body["mur"]]
            T = np.array(T, dtype=float)
            m = len(mass)

            def row(c, T=T):             # c · q = (c T) · p
                return tuple(sum((c[i] * T[i, j] for i in range(7) if T[i, j]), 0.0)
                             for j in range(T.shape[1]))
            struts = []
            for i, c in zip((0, 2), ("fl", "rl")):        # one strut of 2Y per axle
                st = full.struts[i]
                struts.append(Strut(row(st.attach), 2 * np.asarray(st.num, dtype=float), st.den))
            if half == "antisymmetric":                   # the anti-roll bars: one each
                struts += [Strut(row(st.attach), st.num, st.den) for st in full.struts[4:]]
            kt = (body["ktf"], body["ktr"])
            wheel = (T.shape[1] - 2, T.shape[1] - 1)
            # two tires alike per axle on the axle's coordinate: tire 2a carries the left
            # wheel's load (the right one's is the same up to its sign in this half)
            tires = tuple(Tire(wheel[a], kt[a], a) for a in (0, 1) for _ in (0, 1))
            outputs = []
            for out in full.outputs:
                if out.kind == "tire":
                    outputs.append(Output("tire", 2 * (out.c // 2)))
                else:
                    outputs.append(Output(out.kind, row(out.c)))
            desc = Description(
                coordinates=tuple(f"{half} {k}" for k in range(m)), inputs=("front", "rear"),
                mass=tuple(tuple(mass[i] if i == j else 0.0 for j in range(m)) for i in range(m)),
                struts=tuple(struts), tires=tires, outputs=tuple(outputs))
            parts.append((desc, [(r, np.ones(2))]))
        return parts, poles, (np.array([1.0, 0.0]), np.array([0.0, 1.0])), (lf + lr) / road.v



@dataclass(frozen=True, repr=False)
class FullCarRMS(RMSRecord):
    """RMS responses of a full car under the two-track random road.

    Attributes
    ----------
    heave_acceleration : float
        [m/s²] at the centre of mass.
    pitch_acceleration, roll_acceleration : float
        [rad/s²].
    fl_body_acceleration, fr_body_acceleration, rl_body_acceleration, rr_body_acceleration : float
        Vertical acceleration of the body above each wheel [m/s²].
    fl_suspension_working_space, fr_suspension_working_space, rl_suspension_working_space, rr_suspension_working_space : float
        [m].
    fl_dynamic_tire_load, fr_dynamic_tire_load, rl_dynamic_tire_load, rr_dynamic_tire_load : float
        [N].
    seat_acceleration : float or None
        With a seat: the vertical acceleration of the seat surface [m/s²] (weighted by Wk
        with ``weighting="iso"``).
    seat_vibration_total : float or None
        With a seat: a_v = sqrt(a_z² + (0.63 a_roll)² + (0.40 a_pitch)²) [m/s²]
        (:data:`SEAT_FACTORS`; ISO 2631-1's vibration total value with ``weighting="iso"``,
        the same sum of the unweighted values without).
    points : dict
        Label -> RMS vertical acceleration [m/s²] of requested body points.
    delay : float
        The wheelbase delay τ = (lf + lr)/v [s].
    method : str
    weighting : None or str

    Examples
    --------
    >>> import isd_control as isd
    >>> r = isd.h2_rms(FullCar("passive", "passive"))
    >>> abs(r.fl_dynamic_tire_load / r.fr_dynamic_tire_load - 1) < 1e-12   # a symmetric car
    True
    """

    @property
    def _outputs(self):
        return FULL_CAR_OUTPUTS + (() if self.seat_acceleration is None else SEAT_OUTPUTS)

    @property
    def _units(self):
        return tuple(FULL_CAR_UNITS[k] for k in self._outputs)

    heave_acceleration: float
    pitch_acceleration: float
    roll_acceleration: float
    fl_body_acceleration: float
    fr_body_acceleration: float
    rl_body_acceleration: float
    rr_body_acceleration: float
    fl_suspension_working_space: float
    fr_suspension_working_space: float
    rl_suspension_working_space: float
    rr_suspension_working_space: float
    fl_dynamic_tire_load: float
    fr_dynamic_tire_load: float
    rl_dynamic_tire_load: float
    rr_dynamic_tire_load: float
    seat_acceleration: object = None
    seat_vibration_total: object = None
    points: dict = field(default_factory=dict)
    delay: float = 0.0
    method: str = "fast"
    weighting: object = None
