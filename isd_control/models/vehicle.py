"""The vehicle protocol, and vehicles assembled from a description by one routine.

**The protocol.** Everything the numerics, the optimizers and the sweeps ask of a vehicle
(:class:`isd_control.QuarterCar`, :class:`isd_control.HalfCar`) is an attribute or a
method of :class:`Vehicle`; no module outside the vehicle modules asks what type of
vehicle it holds:

* names: :attr:`~Vehicle.parameter_names`, :attr:`~Vehicle.variable_names` (what an
  optimization may vary), :attr:`~Vehicle.geometry` and :attr:`~Vehicle.eccentric` (the
  eccentric inerters), :meth:`~Vehicle.expand` (tied names), :meth:`~Vehicle.resolve`;
* outputs: :attr:`~Vehicle.outputs` and :attr:`~Vehicle.output_units` (what
  ``h2_rms`` returns, in order), :attr:`~Vehicle.goal_outputs` (the ratios of a goal),
  :attr:`~Vehicle.weightings` (the ``weighting=`` it takes), :attr:`~Vehicle.result_type`;
* the road: :attr:`~Vehicle.road_inputs` (one name per road input; the quarter car has
  one, the half car two, the rear the front delayed); a vehicle with more than one is
  evaluated on the delayed-input route (``isd_control.numerics.delayed``);
* struts: :attr:`~Vehicle.struts`, (prefix, quarter car) per strut, and
  :meth:`~Vehicle.passive_counterpart`, the reference of every ratio;
* :attr:`~Vehicle.model_key`, the text that identifies the model (a sweep's store).

**The assembly.** A vehicle of rigid bodies, struts and tires is a :class:`Description`:
generalized coordinates q (displacements and rotations), a constant mass matrix M, struts
each acting along a row g of the coordinates (deflection δ = g·q, force F = Y(s) s δ,
Y = N/D the strut's admittance), tires (stiffness kt between one coordinate and one road
input r). The equations of motion

    [s² M + Σ_struts g gᵀ Y(s) s + Σ_tires kt e eᵀ] q = Σ_tires kt e r

have polynomial entries once each row is multiplied by the denominators D of the struts
acting on it; :func:`assemble` solves them by Cramer's rule (determinants by Laplace
expansion with every minor computed once: n 2^(n-1) products, 448 for seven degrees of
freedom, instead of n! terms) and forms each output's numerator per road input over the
one denominator det(s). The half car is a description of four coordinates; a full car is a
new description, not new algebra.

The same description also has a physical state-space realization (:func:`statespace`:
the coordinates, their velocities and each strut's internal states), minimal and well
conditioned where the polynomial one grows with the vehicle: the full car's route, and a
second route for the half car's.

det(s) carries the factor Π_j D_j^(r_j - 1) (r_j: the rows strut j acts on) in common
with every numerator, the strut denominators' stable roots: the transfer functions are
exact, the realization not minimal. It is kept, not divided out in floating point, so that
the half car's values are those of its hand-typed 0.3.0 model bit for bit.

Examples
--------
>>> d = Description(coordinates=("zs", "zu"), inputs=("road",),
...                 mass=((320.0, 0.0), (0.0, 45.0)),
...                 struts=(Strut((1.0, -1.0), (1000.0, 22000.0), (1.0, 0.0)),),  # c s + k over s
...                 tires=(Tire(1, 190000.0, 0),),
...                 outputs=(Output("acceleration", (1.0, 0.0)),))
>>> den, nums = assemble(d)
>>> den, nums = cancel_common_s(den, nums[0])          # the one road input
>>> den.tolist()                     # the passive quarter car's characteristic polynomial
[14400.0, 365000.0, 68830000.0, 190000000.0, 4180000000.0]
"""

from dataclasses import dataclass
import functools

import numpy as np

from .. import _poly
from ..errors import ParameterError, UnsupportedError, check_choice

__all__ = ["Vehicle", "StrutVehicle", "RMSRecord", "Description", "Strut", "Tire", "Output", "assemble",
           "cancel_common_s", "statespace", "statespace_batch", "process_realizations"]


class Vehicle:
    """The protocol of a vehicle model (a base class: a vehicle names what it has).

    Subclasses are frozen dataclasses that set the class attributes below and implement
    the methods. The numerics take any vehicle: one with a closed form (``closed_form``)
    goes to the batched polynomial route of :func:`isd_control.h2_rms`, every other one
    (delayed copies of one road) to ``isd_control.numerics.delayed``.

    Attributes
    ----------
    kind : str
        ``"quarter car"``, ``"half car"``: for messages.
    closed_form : bool
        Whether the fast polynomial routes apply (the quarter car's closed form) or the
        routes of the description and its realizations.
    outputs : tuple of str
        The RMS outputs, in the order of the result's ``as_array``.
    output_units : mapping
        Output -> SI unit.
    goal_outputs : tuple of str
        The outputs whose ratios to the passive vehicle a goal combines.
    weightings : tuple
        The ``weighting=`` values the vehicle takes (None first).
    road_inputs : tuple of str
        One name per road input, the first the leading wheel's.
    road_tracks : tuple of int
        The wheel track of each road input (0: the left or only one, 1: the right): the
        inputs of one track see one profile, each a delay behind the first.
    combined_outputs : mapping
        Output -> ((row output, factor), ...): an output that is no response of its own but
        the root of Σ (factor · RMS of the row output)² (ISO 2631-1's vibration total value
        of the full car's seat); empty for most vehicles. The combined outputs come last in
        ``outputs``.
    """

    kind = "vehicle"
    #: True where the outputs are one road input's closed-form polynomials (the quarter car:
    #: :meth:`~isd_control.QuarterCar.polynomials`, the batched polynomial pipeline and its
    #: compiled evaluators); False (the default): the numerics take the vehicle through its
    #: description, road processes and realizations (``isd_control.numerics.delayed``).
    closed_form = False
    outputs = ()
    output_units = {}
    goal_outputs = ()
    weightings = (None,)
    road_inputs = ("road",)
    road_tracks = (0,)
    combined_outputs = {}

    @property
    def row_outputs(self):
        """tuple of str: the outputs that are responses of the model (its rows), in order:
        ``outputs`` without the ``combined_outputs``."""
        return tuple(o for o in self.outputs if o not in self.combined_outputs)

    def combine(self, mean_squares, axis=-1):
        """The mean squares of all ``outputs`` from those of the row outputs.

        Parameters
        ----------
        mean_squares : array_like
            Along `axis`: the ``row_outputs``' mean squares (variances), then any
            further entries (body points), which are kept after the combined outputs.
        axis : int

        Returns
        -------
        ndarray
            Along `axis`: ``outputs`` (each combined one Σ factor² · its rows' mean
            squares, exact: the mean squares of independent directions add), then the rest.

        Examples
        --------
        >>> import isd_control as isd
        >>> car = isd.FullCar("passive", "passive", seat="rigid")
        >>> ms = car.combine(np.arange(1.0, 17.0))      # 16 row outputs
        >>> abs(float(ms[16]) - (16.0 + 0.40**2 * 2.0 + 0.63**2 * 3.0)) < 1e-12
        True
        """
        ms = np.moveaxis(np.asarray(mean_squares, dtype=float), axis, -1)
        if not self.combined_outputs:
            return np.moveaxis(ms, -1, axis)
        rows = self.row_outputs
        k = len(rows)
        extra = [sum(f * f * ms[..., rows.index(name)] for name, f in parts)
                 for parts in self.combined_outputs.values()]
        out = np.concatenate([ms[..., :k], np.stack(extra, axis=-1), ms[..., k:]], axis=-1)
        return np.moveaxis(out, -1, axis)

    @property
    def result_type(self):
        """type: the class of :func:`isd_control.h2_rms`'s result for this vehicle."""
        raise NotImplementedError

    @property
    def struts(self):
        """tuple of (str, QuarterCar): each strut's parameter prefix and its quarter car."""
        raise NotImplementedError

    @property
    def model_key(self):
        """str: text identifying the model's struts (part of a sweep's fingerprint)."""
        raise NotImplementedError

    def expand(self, params):
        """The parameters with tied names given to every strut that has them."""
        raise NotImplementedError

    def passive_counterpart(self, params):
        """The passive vehicle and its parameters, the reference of every ratio.

        Parameters
        ----------
        params : mapping
            This vehicle's parameters: those of the body, tires and springs carry over.

        Returns
        -------
        (Vehicle or str, dict)
        """
        raise NotImplementedError

    #: What ``weighting=`` means on every vehicle: None (unweighted), ``"iso"`` (each
    #: acceleration with ISO 2631-1's weighting for its axis: Wk vertical, We pitch and
    #: roll), or one of the standard's filters by name (a vehicle of one acceleration only).
    weighting_vocabulary = (None, "iso", "Wk", "Wd", "We")

    def check_weighting(self, weighting):
        """`weighting` as the vehicle applies it: one of ``weightings`` (``"iso"`` read as
        the standard's filter where the vehicle has one acceleration), else an
        :class:`~isd_control.UnsupportedError` for a name of the vocabulary the vehicle does
        not take, or a :class:`~isd_control.ParameterError` for any other value.

        Examples
        --------
        >>> import isd_control as isd
        >>> isd.get_layout("passive").check_weighting("iso")
        'Wk'
        >>> isd.HalfCar("passive", "passive").check_weighting("iso")
        'iso'
        """
        if weighting is None:                  # the common case, first (the scalar h2_rms)
            return None
        allowed = ", ".join(map(repr, self.weightings))
        try:
            known = any(weighting == w and type(weighting) is type(w)
                        for w in self.weighting_vocabulary)
        except Exception:                      # an array compared with a string, say
            known = False
        if known and weighting not in self.weightings:
            raise UnsupportedError("weighting", weighting, f"the {self.kind} takes {allowed}")
        check_choice("weighting", weighting, self.weightings)
        return self.iso_weighting if weighting == "iso" and self.iso_weighting else weighting

    #: The filter ``weighting="iso"`` stands for on a vehicle of one acceleration (None: the
    #: vehicle weights each of its outputs by ``weighting_of``).
    iso_weighting = None

    def road_delays(self, resolved, v):
        """The delay [s] of each road input at speed `v` [m/s] (the first 0)."""
        raise NotImplementedError

    def model(self, resolved, road=None, *, points=None):
        """The outputs per road input over one denominator: (den, nums), ``nums[j][k]``
        output k's numerator for road input j (float arrays); with a road, its unit noise
        through the shaping filter."""
        raise NotImplementedError

    def road_model(self, road):
        """The road model the vehicle runs on: `road` checked, default ISO 8608 class C at
        20 m/s (a :class:`isd_control.RoadModel`; the full car takes two tracks)."""
        from .road import RoadModel
        road = RoadModel() if road is None else road
        if not isinstance(road, RoadModel):
            from ..errors import ParameterTypeError
            raise ParameterTypeError("road", road, "must be a RoadModel")
        return road

    def noise_processes(self, resolved, road):
        """None, or the road as independent processes through modal filters for the batched
        route: ``(poles, [(residues, weights), ...], groups, tau)`` (one design or a batch;
        see :meth:`isd_control.FullCar.noise_processes`). None (the default): a batch is
        evaluated design by design."""
        return None

    def check_points(self, points):
        """Body points (label -> x [m] ahead of the centre of mass), checked: finite numbers."""
        from ..errors import ParameterError
        for label, x in points.items():
            if isinstance(x, (bool, str)) or not np.ndim(x) == 0 or not np.isfinite(float(x)):
                raise ParameterError(f"points[{label!r}]", x, "is a distance in m ahead of the "
                                     "centre of mass")
        return points

    def mirror_parts(self, resolved, road, points=None):
        """None, or the independent halves of a car symmetric left to right for the batched
        route (see :meth:`isd_control.FullCar.mirror_parts`). None (the default): the whole
        realization."""
        return None

    def frequency_inputs(self, resolved, tracks):
        """None, or the realization and road-input weights of a frequency response:
        ``((A, B, C, D), weights)`` for the tracks' pattern `tracks` (the full car:
        ``"common"``, ``"difference"``, ``"left"``). None (the default, `tracks` None): all
        road inputs are one road, delayed, through :meth:`model`."""
        if tracks is not None:
            from ..errors import UnsupportedError
            raise UnsupportedError("tracks", tracks, f"the {self.kind} has one track: None")
        return None

    def noise_realizations(self, resolved, road, *, points=None, weighting=None):
        """The state-space realizations whose output variances add up to the vehicle's, one
        per independent road process: the physical realization of :meth:`assembly`
        (``statespace``) driven by ``noise_processes``' filters, one copy per delay
        (``process_realizations``). None where the vehicle gives no road processes (the
        delayed route then realizes :meth:`model`'s polynomials).

        Parameters
        ----------
        resolved : tuple
            ``resolve``'s output, one design.
        road : RoadModel or TwoTrackRoad
        points : mapping, optional
            Body points (label -> x [m]).
        weighting : {None, "iso"}
            Each output weighted as ``weighting_of`` says.

        Returns
        -------
        parts : list of (A, B, Cs) or (A, B, Cs, rows)
            Per independent process: x' = A x + B ξ for its unit white noise ξ, and the
            outputs Σ_j C_j x(t - τ_j) over the delays; with a weighting, per process and
            output group: the indices `rows` of the outputs its Cs give.
        delays : tuple of float
            (0, τ) [s].
        """
        processes = self.noise_processes(resolved, road)
        if processes is None:
            return None
        from .realization import weighted_realization
        poles, procs, groups, tau = processes
        parts = process_realizations(statespace(self.assembly(*resolved, points)), poles,
                                     procs, groups)
        if weighting is not None:
            # each weighted output on its own realization (the car and that output's filter
            # copies: Lyapunov equations of ~60 states, not one of ~250 with every filter),
            # the unweighted ones together
            names = list(self.row_outputs) + [f"point {p}" for p in (points or {})]
            kinds = [self.weighting_of(k) for k in names]
            plain = [i for i, w in enumerate(kinds) if w is None]
            split = []
            for Az, Bz, Cs in parts:
                if plain:
                    split.append((Az, Bz, [C[plain] for C in Cs], plain))
                for i, w in enumerate(kinds):
                    if w is not None:
                        A1, B1, C1 = weighted_realization(Az, Bz, [C[i:i + 1] for C in Cs], [w])
                        split.append((A1, B1, C1, [i]))
            parts = split
        return parts, (0.0, tau)

    def assembly(self, *resolved):
        """The vehicle as a :class:`Description` (the input of :func:`assemble`)."""
        raise NotImplementedError

    def reported_inertances(self, given):
        """The eccentric inertances a sweep reports beside the outputs (those computed from
        a geometry, not in `given`)."""
        return []


class StrutVehicle(Vehicle):
    """A vehicle of several struts whose parameters carry the strut's prefix (the half and
    the full car): the names an optimization may vary and the eccentric inerters, derived
    from :attr:`~Vehicle.struts` and the subclass's ``tied_names``.

    Examples
    --------
    >>> import isd_control as isd
    >>> isd.HalfCar("series", "passive").eccentric
    ('front_b',)
    """

    tied_names = ()

    @property
    def variable_names(self):
        """tuple of str: every name an optimization may vary (prefixed or tied)."""
        return self.parameter_names + self.tied_names

    @property
    def geometry(self):
        """dict: each eccentric inerter (``front_b``, ``fl_b``, ...) -> its geometry
        parameters, prefixed like it."""
        return {f"{prefix}{b}": tuple(f"{prefix}{k}" for k in keys)
                for prefix, car in self.struts for b, keys in car.geometry.items()}

    @property
    def eccentric(self):
        """tuple of str: the eccentric inerters, prefixed."""
        return tuple(self.geometry)

    #: Keys of a strut's quarter car that are not the strut's (its body, wheel and tire):
    #: set by the subclass (the quarter car's ``CAR_KEYS``).
    strut_exclude = ()

    #: The axles whose struts :meth:`with_struts` replaces, by name.
    AXLES = ("front", "rear", "both")

    def with_struts(self, strut, axles="both"):
        """This vehicle with `strut` on the named axles (its body, defaults, other axle and
        seat kept), and the prefix that names the new strut's parameters.

        Parameters
        ----------
        strut : str, Network or QuarterCar
        axles : {"front", "rear", "both"}

        Returns
        -------
        vehicle : Vehicle
        prefix : str
            ``"front_"`` or ``"rear_"``; ``""`` for both axles (a bare name ties them).

        Examples
        --------
        >>> import isd_control as isd
        >>> car, prefix = isd.FullCar("passive", "passive").with_struts("series", "rear")
        >>> car.rear.name, prefix
        ('series', 'rear_')
        """
        import dataclasses
        from ..errors import ParameterError
        if not isinstance(axles, str) or axles not in self.AXLES:
            raise ParameterError("axles", axles, "must be 'front', 'rear' or 'both'")
        sides = ("front", "rear") if axles == "both" else (axles,)
        return (dataclasses.replace(self, name="", **{side: strut for side in sides}),
                "" if axles == "both" else f"{axles}_")

    def known_parameters(self, params):
        """The defaults and `params` with ties expanded, every key checked to be a parameter
        of the vehicle (else a named error listing the allowed names).

        Parameters
        ----------
        params : mapping

        Returns
        -------
        dict
        """
        from ..errors import ParameterError
        params = {**dict(self.defaults), **self.expand(params)}
        allowed = set(self.parameter_names)
        for key in params:
            if key not in allowed:
                raise ParameterError(key, params[key], f"unknown parameter of the {self.kind}; "
                                     f"allowed: {', '.join(self.variable_names)}")
        return params

    def strut_values(self, params, scalar):
        """Each strut's resolved values (its network's parameters), in the order of
        :attr:`~Vehicle.struts`, from the prefixed keys of `params`.

        Parameters
        ----------
        params : mapping
            From :meth:`known_parameters`.
        scalar : bool
            Require scalars (one design).

        Returns
        -------
        list of dict
        """
        out = []
        for prefix, car in self.struts:
            own = {k[len(prefix):]: v for k, v in params.items() if k.startswith(prefix)}
            values = car.resolve(own, scalar=scalar)
            out.append({k: values[k] for k in car.strut.symbols if k not in self.strut_exclude})
        return out


class RMSRecord:
    """The methods of a vehicle's RMS result: a frozen dataclass (``repr=False``) whose fields
    are the outputs, then ``points``, ``delay``, ``method``, ``weighting``; the subclass
    names its outputs and their units in ``_outputs`` and ``_units``.

    Examples
    --------
    >>> import isd_control as isd
    >>> r = isd.h2_rms(isd.HalfCar("passive", "passive"))
    >>> isinstance(r, RMSRecord), len(r.as_array()) == len(r.as_dict()) == 8
    (True, True)
    """

    _outputs = ()
    _units = ()

    def as_dict(self):
        """The RMS values keyed by the vehicle's outputs, in order."""
        return {k: getattr(self, k) for k in self._outputs}

    def as_array(self):
        """The RMS values stacked on a last axis, in the order of the vehicle's outputs."""
        return np.stack([np.asarray(getattr(self, k), dtype=float) for k in self._outputs],
                        axis=-1)

    def __repr__(self):
        body = ", ".join(f"{k}={getattr(self, k):.6g} {u}" for k, u in zip(self._outputs, self._units))
        return f"{type(self).__name__}({body}, delay={self.delay:.4g} s)"


@dataclass(frozen=True)
class Strut:
    """A strut of admittance N/D acting along `attach`: deflection δ = attach · q.

    Parameters
    ----------
    attach : tuple of float
        One coefficient per coordinate (1 for the body side, -1 for the wheel, the lever
        arm for a rotation).
    num, den : array_like
        The admittance's polynomials (highest power first), floats.
    """

    attach: tuple
    num: object
    den: object


@dataclass(frozen=True)
class Tire:
    """A tire of stiffness `stiffness` [N/m] between `coordinate` and road input `input`."""

    coordinate: int
    stiffness: float
    input: int


@dataclass(frozen=True)
class Output:
    """An output of the assembled model.

    Parameters
    ----------
    kind : {"acceleration", "velocity", "displacement", "tire"}
        s² (c · q), s (c · q), c · q, or the tire force kt (q_i - r) of tire number `c`.
    c : tuple of float or int
        The coefficients over the coordinates, or (tire) the tire's index.
    """

    kind: str
    c: object


@dataclass(frozen=True)
class Description:
    """A vehicle as bodies, struts, tires and road inputs (see the module docstring).

    Parameters
    ----------
    coordinates : tuple of str
        The generalized coordinates (names for messages).
    inputs : tuple of str
        The road inputs.
    mass : tuple of tuple of float
        The constant mass matrix [kg, kg m²].
    struts : tuple of Strut
    tires : tuple of Tire
    outputs : tuple of Output
    forces : tuple of tuple of float, optional
        Force inputs (an actuator across a strut, say): each a row g of the coordinates
        along which a force u [N] acts (generalized force g u, the strut's ``attach`` for
        an actuator in parallel with it). ``statespace`` gives them as inputs after
        the road inputs; :func:`assemble` does not take them.
    """

    coordinates: tuple
    inputs: tuple
    mass: tuple
    struts: tuple
    tires: tuple
    outputs: tuple
    forces: tuple = ()


def _is_zero(p):
    return not np.any(p)


def _det(M):
    """Determinant of a square matrix of polynomials: Laplace along the first row, zero
    entries skipped, every minor (rows k.., a set of columns) computed once."""
    n = len(M)

    @functools.lru_cache(maxsize=None)
    def minor(k, cols):
        if k == n - 1:
            return M[k][cols[0]]
        total = np.array([0.0])
        for pos, j in enumerate(cols):
            if _is_zero(M[k][j]):
                continue
            term = np.convolve(M[k][j], minor(k + 1, cols[:pos] + cols[pos + 1:]))
            total = _poly.array_add(total, term if pos % 2 == 0 else -term)
        return total

    return minor(0, tuple(range(n)))


def _combination(c, sol):
    """Σ c_i sol_i, in the order of the coordinates, zero coefficients skipped."""
    out = None
    for ci, x in zip(c, sol):
        if ci == 0:
            continue
        term = x if ci == 1 else ci * x
        out = term if out is None else _poly.array_add(out, term)
    return out if out is not None else np.array([0.0])


def assemble(description):
    """The outputs of a described vehicle per unit road input, over one denominator.

    Parameters
    ----------
    description : Description

    Returns
    -------
    den : ndarray
        det(s), highest power first (common powers of s not cancelled: see
        :func:`cancel_common_s`).
    nums : list of list of ndarray
        ``nums[j][k]``: output k's numerator for road input j (the order of
        :meth:`Vehicle.model`).
    """
    d = description
    n = len(d.coordinates)
    s1, s2 = np.array([1.0, 0.0]), np.array([1.0, 0.0, 0.0])
    acting = [[j for j, st in enumerate(d.struts) if st.attach[i] != 0] for i in range(n)]
    sn = [np.convolve(np.asarray(st.num, dtype=float), s1) for st in d.struts]   # N(s) s
    dens = [np.asarray(st.den, dtype=float) for st in d.struts]
    rows = [_poly.array_mul(*(dens[j] for j in acting[i])) for i in range(n)]
    M = []
    for i in range(n):
        row = []
        for c in range(n):
            entry = None
            if d.mass[i][c] != 0:
                entry = d.mass[i][c] * _poly.array_mul(s2, rows[i])
            for j in acting[i]:
                g = d.struts[j].attach[i] * d.struts[j].attach[c]
                if g == 0:
                    continue
                others = _poly.array_mul(*(dens[l] for l in acting[i] if l != j))
                term = np.convolve(sn[j], others)
                term = term if g == 1 else g * term
                entry = term if entry is None else _poly.array_add(entry, term)
            for t in d.tires:
                if t.coordinate == i == c:
                    term = t.stiffness * rows[i]
                    entry = term if entry is None else _poly.array_add(entry, term)
            row.append(entry if entry is not None else np.array([0.0]))
        M.append(row)
    det = _det(M)
    zero = np.array([0.0])
    per_input = []
    for j in range(len(d.inputs)):
        rhs = [zero] * n
        for t in d.tires:
            if t.input == j:
                rhs[t.coordinate] = t.stiffness * rows[t.coordinate]
        sol = [_det([[rhs[i] if c == k else M[i][c] for c in range(n)] for i in range(n)])
               for k in range(n)]
        outs = []
        for o in d.outputs:
            if o.kind == "acceleration":
                outs.append(np.convolve(s2, _combination(o.c, sol)))
            elif o.kind == "velocity":
                outs.append(np.convolve([1.0, 0.0], _combination(o.c, sol)))
            elif o.kind == "displacement":
                outs.append(_combination(o.c, sol))
            elif o.kind == "tire":
                t = d.tires[o.c]
                q = sol[t.coordinate]
                outs.append(t.stiffness * (_poly.array_add(q, -det) if t.input == j else q))
            else:
                raise ParameterError("kind", o.kind, "an output is 'acceleration', "
                                     "'velocity', 'displacement' or 'tire'")
        per_input.append(outs)
    return det, per_input


def cancel_common_s(den, nums):
    """Cancel the power of s common to the denominator and every numerator (exact zeros).

    Examples
    --------
    >>> cancel_common_s(np.array([1.0, 2.0, 0.0]), [np.array([3.0, 0.0])])
    (array([1., 2.]), [array([3.])])
    """
    def trailing(p):
        nz = np.flatnonzero(p)
        return len(p) - 1 - nz[-1] if nz.size else len(p)
    j = min([trailing(den)] + [trailing(n) for n in nums])
    if j:
        den = den[:-j]
        nums = [n[:-j] for n in nums]
    return den, nums


def _split_stiffness(num, den):
    """The dynamic stiffness T(s) = Y(s) s = N s / D of a strut, for a batch of designs
    (rows of `num`, `den`), split as q2 s² + q1 s + q0 + R(s)/D(s) (R/D strictly proper, D
    monic): the first three add to the mass, damping and stiffness matrices, R/D is realized
    in controllable form. Powers of s and leading zeros common to the batch are structural
    and dropped; a design whose D loses its leading coefficient alone (an element of value
    0) is flagged (`ok` False) for the caller to treat on its own."""
    Nt = np.concatenate([num, np.zeros((num.shape[0], 1))], axis=1)          # N s
    D = den
    while Nt.shape[1] > 1 and D.shape[1] > 1 and not Nt[:, -1].any() and not D[:, -1].any():
        Nt, D = Nt[:, :-1], D[:, :-1]                                        # powers of s
    while Nt.shape[1] > 1 and not Nt[:, 0].any():
        Nt = Nt[:, 1:]
    while D.shape[1] > 1 and not D[:, 0].any():
        D = D[:, 1:]
    ok = D[:, 0] != 0
    lead = np.where(ok, D[:, 0], 1.0)[:, None]
    Nt, D = Nt / lead, D / lead
    m = D.shape[1] - 1
    dq = Nt.shape[1] - D.shape[1]
    if dq > 2:
        raise ParameterError("strut", (num, den), "an admittance improper by more than one "
                             "degree is not a strut of springs, dampers and inerters")
    q = np.zeros((Nt.shape[0], 3))
    if dq >= 0:
        rem = Nt.copy()
        for i in range(dq + 1):                   # long division by the monic D
            c = rem[:, i].copy()
            q[:, 2 - dq + i] = c
            rem[:, i:i + D.shape[1]] -= c[:, None] * D
        rem = rem[:, rem.shape[1] - m:] if m else rem[:, :0]
    else:
        rem = np.concatenate([np.zeros((Nt.shape[0], m - Nt.shape[1])), Nt], axis=1)
    A = np.zeros((Nt.shape[0], m, m))
    if m:
        A[:, :-1, 1:] = np.eye(m - 1)
        A[:, -1] = -D[:, 1:][:, ::-1]
    return q, A, rem[:, ::-1], ok


def statespace(description):
    """The physical state-space realization of a described vehicle.

    The state is x = (q, q', the struts' internal states): each strut's dynamic stiffness
    T(s) = Y(s) s is split into q2 s² + q1 s + q0 (an inerter, damper and spring part that
    joins M, C and K along the strut's row g) and a strictly proper rest R/D, realized with
    the deflection δ = g·q as its input. Then

        (M + Σ q2 g gᵀ) q'' = -(Σ q1 g gᵀ) q' - (Kt + Σ q0 g gᵀ) q - Σ g F_rest + Kt_r r,

    and the outputs of the description are rows of x with a feedthrough of the road r
    (the tire forces, the accelerations). No polynomial of the whole vehicle is formed, so
    the realization's conditioning is that of the physics, not of a companion form.

    Parameters
    ----------
    description : Description

    Returns
    -------
    A : ndarray, (n, n)
    B : ndarray, (n, number of road inputs + number of forces)
        x' = A x + B (r, u), r the road displacements [m], then the description's force
        inputs u [N] (none unless it has ``forces``).
    C : ndarray, (number of outputs, n)
    D : ndarray, (number of outputs, number of road inputs + number of forces)
        y = C x + D (r, u).

    Examples
    --------
    >>> d = Description(coordinates=("zs", "zu"), inputs=("road",),
    ...                 mass=((320.0, 0.0), (0.0, 45.0)),
    ...                 struts=(Strut((1.0, -1.0), (1000.0, 22000.0), (1.0, 0.0)),),
    ...                 tires=(Tire(1, 190000.0, 0),),
    ...                 outputs=(Output("acceleration", (1.0, 0.0)),))
    >>> A, B, C, D = statespace(d)
    >>> A.shape, B.shape                  # the quarter car: two masses, four states
    ((4, 4), (4, 1))
    """
    A, B, C, D, ok = statespace_batch(description, 1)
    if not ok[0]:
        raise ParameterError("strut", None, "an element of value 0 changes the strut's "
                             "structure: leave it out of the network")
    return A[0], B[0], C[0], D[0]


def statespace_batch(description, size):
    """:func:`statespace` for a batch of designs: the description's values may be arrays of
    shape (size,) (a mass, a lever arm, a tire) and its struts' polynomials rows of shape
    (size, L); the structure is the batch's.

    Returns
    -------
    A, B, C, D : ndarray
        With a leading batch axis of length `size`.
    ok : ndarray of bool
        False for a design whose strut loses a degree (an element of value 0): its
        realization is not the batch's, it needs its own (:func:`statespace`).
    """
    d = description
    n, n_road = len(d.coordinates), len(d.inputs)
    n_in = n_road + len(d.forces)           # road inputs, then force inputs

    def b(x):
        return np.broadcast_to(np.asarray(x, dtype=float), (size,))

    M, Cd, K = (np.zeros((size, n, n)) for _ in range(3))
    for i in range(n):
        for j in range(n):
            if np.any(np.asarray(d.mass[i][j]) != 0):
                M[:, i, j] = b(d.mass[i][j])
    Kr = np.zeros((size, n, n_in))          # generalized force per input: tires, then forces
    for t in d.tires:
        K[:, t.coordinate, t.coordinate] += b(t.stiffness)
        Kr[:, t.coordinate, t.input] += b(t.stiffness)
    for j, attach in enumerate(d.forces):
        Kr[:, :, n_road + j] = np.stack([b(a) for a in attach], axis=1)
    parts, ok = [], np.ones(size, bool)
    for st in d.struts:
        g = np.stack([b(a) for a in st.attach], axis=1)                    # (size, n)
        num = np.asarray(st.num, dtype=float)
        den = np.asarray(st.den, dtype=float)
        num = np.broadcast_to(num, (size, num.shape[-1]))
        den = np.broadcast_to(den, (size, den.shape[-1]))
        q, As, Cs, good = _split_stiffness(num, den)
        ok &= good
        G = g[:, :, None] * g[:, None, :]
        M = M + q[:, 0, None, None] * G
        Cd = Cd + q[:, 1, None, None] * G
        K = K + q[:, 2, None, None] * G
        parts.append((g, As, Cs))
    m = sum(a.shape[1] for _, a, _ in parts)
    N = 2 * n + m
    Minv = np.linalg.inv(M)
    A = np.zeros((size, N, N))
    A[:, :n, n:2 * n] = np.eye(n)
    A[:, n:2 * n, :n] = -Minv @ K
    A[:, n:2 * n, n:2 * n] = -Minv @ Cd
    i = 2 * n
    for g, As, Cs in parts:
        k = As.shape[1]
        if k:
            A[:, i:i + k, i:i + k] = As
            A[:, i + k - 1, :n] = g                                # driven by δ = g·q
            A[:, n:2 * n, i:i + k] = -(Minv @ g[:, :, None]) @ Cs[:, None, :]   # its force
        i += k
    B = np.zeros((size, N, n_in))
    B[:, n:2 * n] = Minv @ Kr
    rows, feed = [], []
    for out in d.outputs:
        if out.kind == "tire":
            t = d.tires[out.c]
            row = np.zeros((size, N))
            row[:, t.coordinate] = b(t.stiffness)
            f = np.zeros((size, n_in))
            f[:, t.input] = -b(t.stiffness)
        else:
            c = np.stack([b(x) for x in out.c], axis=1)           # (size, n)
            if out.kind == "displacement":
                row = np.concatenate([c, np.zeros((size, N - n))], axis=1)
                f = np.zeros((size, n_in))
            elif out.kind == "velocity":                           # c · q'
                row = np.concatenate([np.zeros((size, n)), c, np.zeros((size, N - 2 * n))], axis=1)
                f = np.zeros((size, n_in))
            else:                                              # acceleration: c · q''
                row = np.einsum("bi,bij->bj", c, A[:, n:2 * n])
                f = np.einsum("bi,bij->bj", c, B[:, n:2 * n])
        rows.append(row)
        feed.append(f)
    return A, B, np.stack(rows, axis=1), np.stack(feed, axis=1), ok


def process_realizations(realization, poles, processes, groups):
    """The realizations driven by each independent road process: the vehicle's state space
    with the process's filter appended, one copy per delay group.

    Parameters
    ----------
    realization : (A, B, C, D)
        x' = A x + B r, y = C x + D r (:func:`statespace`), r the road inputs.
    poles : ndarray, (m,)
        The filters' poles μ_j [rad/s] (a vehicle's ``noise_processes``).
    processes : list of (residues, weights)
        Per process: its filter Σ_j r_j / (s - μ_j) of unit white noise, and its weight at
        each road input.
    groups : sequence of ndarray
        0/1 masks over the road inputs, one per delay (a vehicle's two: undelayed,
        delayed; a look-ahead sensor's preview adds one).

    Returns
    -------
    list of (A, B, Cs)
        Per process: x' = A x + B ξ and the outputs Σ_j C_j x(t - τ_j) over the groups'
        delays (block diagonal: each copy its own states).

    Examples
    --------
    >>> import isd_control as isd
    >>> car = isd.HalfCar("passive", "passive")
    >>> res = car.resolve()
    >>> poles, procs, groups, tau = car.noise_processes(res, isd.RoadModel())
    >>> [(A.shape, len(Cs)) for A, B, Cs in process_realizations(
    ...     statespace(car.assembly(*res)), poles, procs, groups)]
    [((18, 18), 2)]
    """
    A, B, C, D = realization
    n = A.shape[0]
    parts = []
    for residues, weights in processes:
        # the filter in modal form: x_f' = diag(μ) x_f + 1 ξ, ρ = r · x_f
        Af, Bf, Cf = np.diag(poles), np.ones((poles.size, 1)), residues[None, :]
        m = Af.shape[0]
        blocks, inputs, outs = [], [], []
        for group in groups:
            w = weights * group                # this process at these wheels
            Ag = np.zeros((n + m, n + m))
            Ag[:n, :n] = A
            Ag[:n, n:] = (B @ w)[:, None] @ Cf
            Ag[n:, n:] = Af
            blocks.append(Ag)
            inputs.append(np.concatenate([np.zeros((n, 1)), Bf]))
            outs.append(np.concatenate([C, (D @ w)[:, None] @ Cf], axis=1))
        size, k = n + m, len(groups)
        Az = np.zeros((k * size, k * size))
        for g, block in enumerate(blocks):
            Az[g * size:(g + 1) * size, g * size:(g + 1) * size] = block
        Bz = np.concatenate(inputs)
        Cs = [np.concatenate([outs[g] if h == g else np.zeros_like(outs[g]) for h in range(k)],
                             axis=1) for g in range(k)]
        parts.append((Az, Bz, Cs))
    return parts
