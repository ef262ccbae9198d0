"""The structure atlas: every strut k ∥ X of up to n elements, optimized, certified, ranked.

For each structure of :func:`isd_control.networks.structures.enumerate_networks` the atlas
minimizes the objective (eq. 11 by default) over every parameter of X within the
device's bounds, by differential evolution (:func:`isd_control.optimize`,
``algorithm="de"``) beside the batched multi-start certificate
(:func:`isd_control.certify`), keeps the better of the two, reports their gap, and
re-evaluates the optimum through python-control (``method="control"``).

It then says which structures are really smaller ones: an optimum with a damper or
inerter at 0 (an open circuit, exact) or a spring at its upper bound (nearly a
rigid link) *reduces* to the structure left without that element; and structures
whose optima coincide (same J and RMS values, same strut admittance) form one
*group*, led by its smallest member. The ranking thus shows which elements make
the difference.

Structures are independent: they run in this process or on a Dask cluster
(``client=``) with the same results to the last bit (each structure's seed comes
from the atlas seed and its name).
"""

from dataclasses import dataclass, field, replace
import time
from typing import NamedTuple
import warnings
import zlib

import numpy as np

from .._progress import Progress
from ..errors import (AccuracyWarning, ParameterError, ParameterTypeError, check_count,
                      check_mapping, check_seed)
from ..models.comfort import check_weighting
from ..models.inerter import FLYWHEEL_MASS, FLYWHEEL_RADIUS, inertance
from ..models.quarter_car import QuarterCar
from ..networks.structures import (OPEN, SHORT, Structure, compact_name, enumerate_networks,
                                 reduce_tree)
from ..numerics.h2 import h2_rms
from ..numerics.loads import FLYWHEEL_QUANTITIES
from ..numerics.workers import set_workers
from ..paper_data import PAPER_BOUNDS
from .objective import Goal, UnifiedObjective, equivalent_geometries, parse_limit, passive_reference

__all__ = ["atlas", "Atlas", "AtlasEntry", "AtlasSettings", "AtBound", "optimize_structure",
           "structure_car",
           "DEFAULT_ATLAS_BOUNDS",
           "AT_BOUND", "SAME_J", "SAME_RMS", "SAME_ADMITTANCE", "MAX_ATLAS_ELEMENTS", "CERT_MARGIN"]

#: Largest `max_elements` of :func:`~isd_control.atlas`: 1,889 structures, each optimized and certified
#: (the count grows about fourfold per element: 2, 6, 16, 47, 152, 525, 1,889).
MAX_ATLAS_ELEMENTS = 7

#: Default ranges by kind: the eccentric inerter's geometry (e [m], p [m]; b from eq. 2),
#: each damper c [N s/m], each extra spring k [N/m].
DEFAULT_ATLAS_BOUNDS = {"e": (PAPER_BOUNDS[0][0], PAPER_BOUNDS[1][0]),
                        "p": (PAPER_BOUNDS[0][2], PAPER_BOUNDS[1][2]),
                        "c": (PAPER_BOUNDS[0][1], PAPER_BOUNDS[1][1]),
                        "k": (1e3, 1e6)}
#: The atlas keeps the certificate's optimum unless the global search's J is lower by more
#: than this (relative): the certificate's polish stays 1e-9 inside the constraints (a few
#: 1e-9 of J, measured 3.4e-9), the global search may sit on their edge.
CERT_MARGIN = 1e-8
#: A variable within this fraction of its (internal) range from a bound is at the bound.
AT_BOUND = 1e-6
#: Two optima coincide when J agrees to SAME_J, each RMS value to SAME_RMS (relative; the
#: certificate's optima are good to about 1e-10 in J, less in flat directions) ...
SAME_J, SAME_RMS = 1e-7, 1e-5
#: ... and the strut admittances agree to SAME_ADMITTANCE (relative, 0.5-50 Hz).
SAME_ADMITTANCE = 1e-3
_GRID_HZ = np.geomspace(0.5, 50.0, 40)


class AtBound(NamedTuple):
    """A parameter of an optimum at a bound of its range (formatted only when shown:
    ``"c = 0"``, ``"k1 = upper"``)."""

    name: str
    #: ``"0"`` (a zero lower bound: the element removed), ``"lower"`` or ``"upper"``.
    bound: str

    def __str__(self):
        return f"{self.name} = {self.bound}"


@dataclass(frozen=True)
class AtlasSettings:
    """What every structure of an atlas is optimized with (one task's arguments).

    Attributes
    ----------
    objective : str or mapping or None
        The goal (:class:`isd_control.optimization.objective.Goal`).
    bounds : mapping or None
        Ranges by kind (:data:`.DEFAULT_ATLAS_BOUNDS`).
    params : dict
        Fixed vehicle (and flywheel) parameters.
    road : RoadModel or None
    seed : int
    pop_size, stall_generations : int
        Of the differential evolution.
    weighting : str or None
    limits : tuple of (LoadKey, float)
        The load limits, parsed once (:func:`isd_control.optimization.objective.parse_limit`).
    vehicle : Vehicle or None
        A half or full car whose struts on `axles` are each structure (None: the quarter
        car).
    axles : str
        ``"front"``, ``"rear"`` or ``"both"``.
    """

    objective: object = None
    bounds: object = None
    params: dict = field(default_factory=dict)
    road: object = None
    seed: int = 0
    pop_size: int = 40
    stall_generations: int = 50
    weighting: object = None
    limits: tuple = ()
    vehicle: object = None
    axles: str = "both"

    @classmethod
    def of(cls, *, limits=None, params=None, **kw):
        """Settings from the keywords of :func:`~isd_control.optimization.atlas.optimize_structure` (limits parsed)."""
        parsed = tuple((parse_limit(k), v) for k, v in check_mapping("limits", limits).items())
        return cls(params=dict(check_mapping("params", params)), limits=parsed, **kw)

    def limits_for(self, names, n_inerters):
        """The limits that apply to a strut with these element names: its elements' (and
        the main spring's), and the flywheel's where it has exactly one inerter."""
        return {key: v for key, v in self.limits
                if key.element in names or (not key.element and n_inerters == 1)}


@dataclass(frozen=True)
class AtlasEntry:
    """One optimized structure of the atlas.

    Attributes
    ----------
    structure : Structure
    name : str
        The compact name of the strut.
    n_elements : int
        Elements of X (the strut has one more: the main spring k).
    params : dict
        Optimal values of X's parameters (SI units; an inerter as b [kg]; in a vehicle
        atlas without the axle's prefix).
    geometry : dict
        Inerter name -> (e, p) pairs [m] that give its optimal b within the device's
        bounds (empty where none reaches it).
    objective : float
        J at the optimum (inf where every design is unbounded).
    rms, ratios : dict
        RMS values (SI units) and their ratios to the passive car (the vehicle's outputs
        and goal outputs in a vehicle atlas).
    feasible : bool
        Whether the optimum meets the goal's constraints.
    gap : float
        J of the global search minus the certified J.
    evaluations : int
        Designs evaluated (global search and certificate).
    wall_time : float
        Seconds for this structure.
    control_error : float
        Largest relative difference of the three RMS values between the fast path and
        the reference route at the optimum.
    reference : str
        ``"control"`` (python-control state space and Lyapunov solution) or, where
        python-control cannot solve the design (a zero element leaving an undamped or
        unexcited mode), ``"exact"`` (60-digit arithmetic).
    at_bounds : tuple of AtBound
        Parameters at a bound (shown as ``"c = 0"`` or ``"k1 = upper"``).
    reduces_to : str
        Name of the smaller structure the optimum reduces to, ``"k"`` (X open) or
        ``""``; see ``reduction``.
    reduction : str
        Why: for example ``"c2 = 0 (open, exact)"`` or ``"k1 at its upper bound
        (nearly rigid)"``.
    group : int
        Structures with coinciding optima share a group number.
    group_leader : str
        The smallest structure of the group.

    Examples
    --------
    >>> import isd_control as isd
    >>> e = isd.atlas(1)["k ∥ c"]
    >>> e.feasible, round(e.params["c"]), e.as_row()["name"]
    (True, 1000, 'k ∥ c')
    """

    structure: Structure
    name: str
    n_elements: int
    params: dict
    geometry: dict
    objective: float
    rms: dict
    ratios: dict
    feasible: bool
    gap: float
    evaluations: int
    wall_time: float
    control_error: float
    reference: str
    at_bounds: tuple
    reduces_to: str = ""
    reduction: str = ""
    group: int = -1
    group_leader: str = ""

    @property
    def effective(self):
        """str: the structure that really makes this optimum (reduction, else group leader)."""
        return self.reduces_to or self.group_leader or self.name

    def as_row(self):
        """A flat dict for tables (CSV/JSON)."""
        row = {"name": self.name, "n_elements": self.n_elements, "J": self.objective,
               "feasible": self.feasible}
        row.update({f"ratio_{k}": v for k, v in self.ratios.items()})
        row.update({f"rms_{k}": v for k, v in self.rms.items()})
        row["params"] = "; ".join(f"{k} = {v:.6g}" for k, v in self.params.items())
        row["inerter_geometry"] = "; ".join(
            f"{b}: e {ep[0, 0]:.4g}-{ep[-1, 0]:.4g} m, p {ep[0, 1]:.4g}-{ep[-1, 1]:.4g} m"
            for b, ep in self.geometry.items() if len(ep))
        row.update({"gap": self.gap, "evaluations": self.evaluations,
                    "wall_time_s": self.wall_time, "control_error": self.control_error,
                    "reference": self.reference,
                    "at_bounds": "; ".join(map(str, self.at_bounds)),
                    "reduces_to": self.reduces_to,
                    "reduction": self.reduction, "group": self.group,
                    "group_leader": self.group_leader, "effective": self.effective})
        return row


@dataclass(frozen=True)
class Atlas:
    """The ranked atlas (compute with :func:`~isd_control.atlas`, render with :func:`isd_control.atlas_report`).

    Attributes
    ----------
    entries : tuple of AtlasEntry
        Ranked: by J, then fewer elements.
    settings : dict
        max_elements, max_inerters, objective, bounds, seed, wall time, workers.
    passive : dict
        The reference RMS values (passive car, c = 1000 N s/m).
    paper_route : dict
        ``"series"``, ``"parallel"`` -> the certified optimum of the paper-layout
        optimizer (:func:`isd_control.certify` over the layout's own variables, e and p
        for the inerter) within the same bounds: ``J``, ``feasible``, ``params``. The
        atlas's entries of these two structures must agree with it.

    Examples
    --------
    >>> import isd_control as isd
    >>> a = isd.atlas(2)
    >>> sorted(a.paper_layouts), a.entries[0].name
    (['parallel', 'passive', 'series'], 'k ∥ (b — c)')
    """

    entries: tuple
    settings: dict
    passive: dict = field(default_factory=dict)
    paper_route: dict = field(default_factory=dict)

    def __getitem__(self, name):
        for e in self.entries:
            if e.name == name:
                return e
        raise ParameterError("name", name, "is not a structure of this atlas")

    @property
    def paper_layouts(self):
        """dict: ``"series"``, ``"parallel"``, ``"passive"`` -> their entries (those the
        atlas holds: the ISD layouts need ``max_elements >= 2``)."""
        from ..models.layouts import get_layout
        names = {e.name for e in self.entries}
        out = {}
        for lay in ("passive", "series", "parallel"):
            name = compact_name(get_layout(lay).strut)
            if name in names:
                out[lay] = self[name]
        return out

    def better_than(self, name):
        """Entries with a J lower than structure `name`'s by more than ``SAME_J``
        relative (feasible ones; two optima that agree to the certificate's accuracy are a
        tie, and a tie beats nothing), other than `name` itself and the structures whose
        optimum is `name`'s (they reduce to it or are grouped under it)."""
        ref = self[name].objective
        tol = SAME_J * abs(ref)
        return [e for e in self.entries if e.feasible and e.objective < ref - tol
                and e.name != name and e.effective != name]


def _bounds(bounds, params):
    b = dict(DEFAULT_ATLAS_BOUNDS)
    if bounds is not None:
        if not hasattr(bounds, "items"):
            raise ParameterTypeError("bounds", bounds, "must be a mapping of kind -> (lower, "
                                     "upper): e, p (or b), c, k")
        for key in bounds:
            if key not in ("e", "p", "b", "c", "k"):
                raise ParameterError("bounds", key, "keys are e, p (the inerter's geometry) or "
                                     "b (its inertance), c (dampers) and k (extra springs)")
        b.update(bounds)
        if "b" in bounds and ("e" in bounds or "p" in bounds):
            raise ParameterError("bounds", bounds, "give the inerter's range as b or as its "
                                 "geometry e, p, not both")
    if "b" not in (bounds or {}):
        m = params.get("m", FLYWHEEL_MASS)
        r = params.get("r", FLYWHEEL_RADIUS)
        (e_lo, e_hi), (p_lo, p_hi) = b["e"], b["p"]
        b["b"] = (float(inertance(e_lo, p_hi, m, r)), float(inertance(e_hi, p_lo, m, r)))
    out = {k: tuple(float(x) for x in b[k]) for k in ("b", "c", "k")}
    out.update({k: tuple(float(x) for x in b[k]) for k in ("e", "p") if k in b})
    return out


def _structure_seed(seed, name):
    ss = np.random.SeedSequence([seed, zlib.crc32(name.encode("utf-8"))])
    return int(ss.generate_state(1)[0])


def structure_car(structure):
    """The quarter car of an atlas structure: its strut, named as the structure, its inerters
    declared eccentric (each given by an eccentric inerter's geometry or its inertance).

    Parameters
    ----------
    structure : Structure

    Returns
    -------
    QuarterCar

    Examples
    --------
    >>> from isd_control.networks.structures import Structure
    >>> structure_car(Structure.from_tree(("P", ("k", ("S", ("b", "c")))))).eccentric
    ('b',)
    """
    return QuarterCar(structure.strut, name=structure.name, eccentric=structure.inerters)


def optimize_structure(structure, *, objective=None, bounds=None, params=None, road=None,
                       seed=0, pop_size=40, stall_generations=50, weighting=None, limits=None,
                       vehicle=None, axles="both"):
    """Optimize and certify one structure (one task of :func:`~isd_control.atlas`).

    Parameters
    ----------
    structure : Structure
    objective : str or mapping, optional
        The goal (:class:`isd_control.optimization.objective.Goal`); default eq. (11).
    bounds : mapping, optional
        Ranges by kind (:data:`.DEFAULT_ATLAS_BOUNDS`).
    params : mapping, optional
        Fixed vehicle (and flywheel) parameters.
    road : RoadModel, optional
    seed : int
    pop_size, stall_generations : int
        Of the differential evolution.
    weighting : {None, "Wk", "Wd", "We"}
        ISO 2631-1 weighting of the body acceleration in the objective.
    limits : mapping, optional
        Load limits as constraints (:class:`isd_control.UnifiedObjective`); with a flywheel
        limit the inerter is optimized by its geometry e, p within the bounds.
    vehicle : HalfCar or FullCar, optional
    axles : {"front", "rear", "both"}
        The structure on these struts of `vehicle` (see :func:`~isd_control.atlas`).

    Returns
    -------
    AtlasEntry
        Without reduction and group (set by :func:`~isd_control.atlas`).

    Examples
    --------
    >>> from isd_control.networks.structures import Structure
    >>> e = optimize_structure(Structure.from_tree(("S", ("b", "c"))))
    >>> e.name, e.feasible, round(e.objective, 4)
    ('k ∥ (b — c)', True, 2.7884)
    """
    settings = AtlasSettings.of(objective=objective, bounds=bounds, params=params, road=road,
                                seed=seed, pop_size=pop_size,
                                stall_generations=stall_generations, weighting=weighting,
                                limits=limits, vehicle=vehicle, axles=axles)
    return _task(structure, settings)


def _task(structure, settings):
    """One structure of an atlas in one thread (a task, on Dask too)."""
    from threadpoolctl import threadpool_limits

    # one BLAS thread, as on a Dask worker of one thread: a threaded BLAS rounds some small
    # products differently, and the atlas must be the same to the last bit everywhere; and
    # a vehicle's batches in the task's own thread (the cluster's threads are its workers)
    with threadpool_limits(limits=1, user_api="blas"), set_workers(1):
        return _optimize_structure(structure, settings)


def _optimize_structure(structure, settings):
    from .ga import optimize
    t0 = time.perf_counter()
    objective, road, weighting = settings.objective, settings.road, settings.weighting
    params = dict(settings.params)
    rng = _bounds(settings.bounds, params)
    strut_car = structure_car(structure)
    if settings.vehicle is None:
        car, prefix = strut_car, ""
    else:                                         # the structure on the vehicle's axles
        car, prefix = settings.vehicle.with_struts(strut_car, settings.axles)
    kinds = structure.kinds
    variables = {prefix + p: rng[k] for p, k in kinds.items()}
    # the limits that apply: elements this structure has (flywheel ones need its inerter)
    limits = settings.limits_for(structure.parameters + ("k",), len(structure.inerters))
    if prefix or settings.vehicle is not None:    # a vehicle's keys name the axle's strut
        limits = {type(key)(prefix + (key.element or structure.inerters[0]), key.quantity): v
                  for key, v in limits.items()}
    if any(key.quantity in FLYWHEEL_QUANTITIES for key in limits):
        for b in structure.inerters:              # the flywheel needs the geometry itself
            e_key, p_key = (prefix + g for g in strut_car.geometry[b][:2])
            del variables[prefix + b]
            variables[e_key] = rng.get("e", DEFAULT_ATLAS_BOUNDS["e"])
            variables[p_key] = rng.get("p", DEFAULT_ATLAS_BOUNDS["p"])
    if "c" not in kinds.values():
        lossless = _lossless(structure, car, variables, params, road, weighting, t0, prefix)
        if lossless is not None:
            return lossless
    res = optimize(car, params=params, road=road, variables=variables, objective=objective,
                   algorithm="de", seed=_structure_seed(settings.seed, structure.name),
                   pop_size=settings.pop_size, stall_generations=settings.stall_generations,
                   weighting=weighting, limits=limits)
    cert = res.certificate
    # the certificate's optimum unless the global search beats it by more than its polish's
    # margin (the polish keeps the ratios <= 1, FEASIBILITY_TOL inside the bound the global
    # search may touch, where another route's last digits could judge it infeasible)
    if cert.objective <= res.objective * (1 + CERT_MARGIN):
        design, J = dict(cert.params), cert.objective
    else:
        design, J = dict(res.params), res.objective
    full = {**params, **design}
    rms = h2_rms(car, full, road, weighting=weighting)
    goal = UnifiedObjective(car, params, road=road, variables=variables, goal=objective,
                            weighting=weighting, limits=limits)
    judged = goal.assess(params=design)
    ratios = judged.ratios
    fast = rms.as_array()
    control_error, reference = 0.0, "control"
    if np.all(np.isfinite(fast)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", AccuracyWarning)
            ctrl = h2_rms(car, full, road, method="control", weighting=weighting).as_array()
        if any(issubclass(w.category, AccuracyWarning) for w in caught) and settings.vehicle is None:
            # python-control cannot solve this design (a zero element leaves a mode without
            # damping or input): the exact reference of the reliability work instead
            reference = "exact"
            ctrl = h2_rms(car, full, road, method="exact", weighting=weighting).as_array()
        control_error = float(np.max(np.abs(ctrl - fast) / fast))
    at = []
    space = goal.space                           # the optimizer's scales (log where they span)
    Z = space.to_internal([design[v.name] for v in space.variables])
    for v, z, zlo, zhi in zip(space.variables, Z, *space.internal_bounds):
        span = zhi - zlo
        name = v.name[len(prefix):]
        if span > 0 and z - zlo <= AT_BOUND * span:
            at.append(AtBound(name, "0" if v.lower == 0 else "lower"))
        elif span > 0 and zhi - z <= AT_BOUND * span:
            at.append(AtBound(name, "upper"))
    geometry = {}
    m = params.get("m", FLYWHEEL_MASS)
    r = params.get("r", FLYWHEEL_RADIUS)
    e_rng, p_rng = rng.get("e", DEFAULT_ATLAS_BOUNDS["e"]), rng.get("p", DEFAULT_ATLAS_BOUNDS["p"])
    own = {k[len(prefix):]: v for k, v in design.items()}          # the strut's names
    resolved = car.resolve(full) if settings.vehicle is None else strut_car.resolve(own)
    for b in structure.inerters:
        geometry[b] = equivalent_geometries(resolved[b], ((e_rng[0], 0.0, p_rng[0]),
                                                        (e_rng[1], 1.0, p_rng[1])), m=m, r=r)
    return AtlasEntry(structure, structure.name, structure.n_elements, own, geometry,
                      float(J), rms.as_dict(), dict(zip(goal.outputs, map(float, ratios))),
                      bool(judged.feasible), float(res.objective - cert.objective),
                      int(res.n_evaluations + cert.n_evaluations), time.perf_counter() - t0,
                      control_error, reference, tuple(at))


def _lossless(structure, car, variables, params, road, weighting, t0, prefix=""):
    """A strut without a damper: the car has no dissipation at all (the tire is undamped),
    so every RMS value is unbounded whatever the parameters. Evaluated at the range centres:
    the entry that says so, or None where a value is finite there (then the structure is
    optimized like any other, and the values decide)."""
    design = {p: float(np.sqrt(lo * hi)) if lo > 0 else 0.5 * (lo + hi)
              for p, (lo, hi) in variables.items()}
    rms = h2_rms(car, {**params, **design}, road, weighting=weighting)
    if not np.all(np.isposinf(rms.as_array())):
        return None
    inf = float("inf")
    return AtlasEntry(structure, structure.name, structure.n_elements,
                      {k[len(prefix):]: v for k, v in design.items()},
                      {b: np.empty((0, 2)) for b in structure.inerters}, inf, rms.as_dict(),
                      dict.fromkeys(car.goal_outputs, inf), False, float("nan"), 1,
                      time.perf_counter() - t0, 0.0, "none", (), reduction="no damper: lossless, "
                      "unbounded for every value")


def _reduction(entry, J_of):
    """The smaller structure an optimum at a removing bound reduces to."""
    replace, why = {}, []
    kinds = entry.structure.kinds
    for i, p in enumerate(entry.structure.parameters):
        if AtBound(p, "0") in entry.at_bounds and kinds[p] in ("c", "b"):
            replace[i] = OPEN
            why.append(f"{p} = 0 (open, exact)")
        elif AtBound(p, "upper") in entry.at_bounds and kinds[p] == "k":
            replace[i] = SHORT
            why.append(f"{p} at its upper bound (nearly rigid)")
    if not replace:
        return "", ""
    t = reduce_tree(entry.structure.tree, replace)
    if t in (OPEN, SHORT):
        return "", ""            # X would vanish: no structure of the atlas to point at
    name = Structure.from_tree(t).name
    exact = all(v == OPEN for v in replace.values())
    # a spring at its upper bound is only nearly rigid: claim the reduction where the smaller
    # structure does at least as well (its optimum is the limit this one is pushing towards)
    small = J_of.get(name)
    if not exact and not (small is not None and small <= entry.objective * (1 + SAME_J)):
        return "", ""
    return name, "; ".join(why)


def _admittance(entry, omega):
    values = structure_car(entry.structure).resolve(entry.params)
    num, den = entry.structure.strut.admittance_polynomials(values)
    s = 1j * omega
    return np.polyval([float(x) for x in num], s) / np.polyval([float(x) for x in den], s)


def _group(entries):
    """Union of structures whose optima coincide (J, RMS values and admittance)."""
    n = len(entries)
    parent = list(range(n))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    omega = 2 * np.pi * _GRID_HZ
    Y = {}
    order = sorted(range(n), key=lambda i: entries[i].objective)
    for a_pos, i in enumerate(order):
        ei = entries[i]
        if not np.isfinite(ei.objective):
            continue
        for j in order[a_pos + 1:]:
            ej = entries[j]
            if ej.objective - ei.objective > SAME_J * abs(ei.objective):
                break
            ri, rj = np.array(list(ei.rms.values())), np.array(list(ej.rms.values()))
            if np.max(np.abs(ri - rj) / ri) > SAME_RMS:
                continue
            for k in (i, j):
                if k not in Y:
                    Y[k] = _admittance(entries[k], omega)
            if np.max(np.abs(Y[i] - Y[j]) / np.abs(Y[i])) <= SAME_ADMITTANCE:
                parent[find(j)] = find(i)
    groups = {}
    for i in range(n):
        groups.setdefault(find(i), []).append(i)
    return list(groups.values())


def atlas(max_elements=4, *, objective=None, bounds=None, max_inerters=1, params=None,
          road=None, seed=0, client=None, progress=False, weighting=None, limits=None,
          vehicle=None, axles="both"):
    """Optimize and certify every strut k ∥ X with X of 1 to `max_elements` elements.

    Parameters
    ----------
    max_elements : int
        Largest X (elements besides the main spring).
    objective : str or mapping, optional
        ``"eq11"`` (default), a mapping output -> weight, or one output minimized with
        the others not worse than passive (:class:`isd_control.optimization.objective.Goal`).
    bounds : mapping, optional
        Ranges by kind: ``e`` [m] and ``p`` [m] of the eccentric inerter (or ``b`` [kg]
        directly), ``c`` [N s/m] of each damper, ``k`` [N/m] of each extra spring;
        default :data:`.DEFAULT_ATLAS_BOUNDS` (b in about [87.7, 9475] kg).
    max_inerters : int
        At most this many inerters per structure (default 1).
    params : mapping, optional
        Fixed vehicle parameters (``ms, mu, k, kt``; flywheel ``m, r``).
    road : RoadModel, optional
    seed : int
        Seed of the atlas; each structure's seed derives from it and its name.
    client : dask.distributed.Client, optional
        Run the structures on a Dask cluster (same results to the last bit).
    progress : bool
        Progress lines on stderr.
    weighting : {None, "Wk", "Wd", "We"}
        Judge the body acceleration ISO 2631-1 weighted (Wk for vertical comfort), in
        every structure and in the passive reference.
    limits : mapping, optional
        Load limits as constraints, for example ``{"flywheel_speed": 10.0}`` [rad/s RMS]
        (the inerter then optimized by its geometry e, p); element limits such as
        ``{"c.force": 800.0}`` apply where the structure has that element name.
    vehicle : HalfCar or FullCar, optional
        Each structure on this vehicle's struts on `axles` (its other struts, body, seat and
        defaults kept), judged by the vehicle's goal outputs against its passive
        counterpart; `params` then the vehicle's, `road` its road, `weighting` None or
        ``"iso"``. Limits name the structure's elements as for the quarter car (each becomes
        the axle's limit: ``"c.force"`` -> ``"rear_c.force"``).
    axles : {"front", "rear", "both"}
        Which struts of `vehicle` the structures replace (both: one tied design).

    Returns
    -------
    Atlas

    Examples
    --------
    >>> a = atlas(1)
    >>> [(e.name, e.feasible) for e in a.entries]
    [('k ∥ c', True), ('k ∥ b', False)]
    """
    max_elements = check_count("max_elements", max_elements, 1, MAX_ATLAS_ELEMENTS)
    max_inerters = check_count("max_inerters", max_inerters, 0)
    seed = check_seed("seed", seed, generator=False)
    seed = 0 if seed is None else seed
    params = check_mapping("params", params)
    limits = check_mapping("limits", limits)
    if vehicle is not None:
        from ..models.layouts import as_vehicle
        vehicle = as_vehicle(vehicle)
        if len(vehicle.struts) < 2:
            raise ParameterError("vehicle", vehicle, "must be a HalfCar or a FullCar (the "
                                 "quarter car is the atlas without vehicle=)")
        vehicle.with_struts("passive", axles)          # checks axles
        Goal.parse(objective, vehicle.goal_outputs)
        vehicle.check_weighting(weighting)
        vehicle.known_parameters(params)
    else:
        Goal.parse(objective)                          # errors before any work
        check_weighting(weighting)
    rng = _bounds(bounds, params)
    structures = [s for n in range(1, max_elements + 1)
                  for s in enumerate_networks(n, max_inerters=max_inerters)]
    settings = AtlasSettings.of(objective=objective, bounds=bounds, params=params, road=road,
                                seed=seed, weighting=weighting, limits=limits, vehicle=vehicle,
                                axles=axles)
    bar = Progress(progress, "atlas")
    t0 = time.perf_counter()
    results = [None] * len(structures)
    if client is None:
        for i, s in enumerate(structures):
            results[i] = _task(s, settings)
            bar.update(f"{i + 1}/{len(structures)} structures, last {s.name}, "
                       f"{bar.elapsed:.1f} s", final=i + 1 == len(structures))
    else:
        from dask.distributed import as_completed
        futures = client.map(_task, structures, settings=settings, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for done, fut in enumerate(as_completed(futures), 1):
            results[index[fut.key]] = fut.result()
            bar.update(f"{done}/{len(structures)} structures on the cluster, "
                       f"{bar.elapsed:.1f} s", final=done == len(structures))
    J_of = {e.name: e.objective for e in results}
    for i, e in enumerate(results):
        if not e.reduction:                  # a lossless structure already says why
            to, why = _reduction(e, J_of)
            results[i] = replace(e, reduces_to=to, reduction=why)
    groups = _group(results)
    for g_id, members in enumerate(sorted(groups, key=lambda g: min(results[i].objective
                                                                   for i in g))):
        leader = min(members, key=lambda i: (results[i].n_elements, results[i].objective))
        for i in members:
            lead = results[leader].name if len(members) > 1 else ""
            results[i] = replace(results[i], group=g_id, group_leader=lead)
    ranked = tuple(sorted(results, key=lambda e: (e.objective, e.n_elements, e.name)))
    if vehicle is None:
        passive = passive_reference(params, road, weighting).as_dict()
        label = Goal.parse(objective).label
    else:
        passive_car, passive_params = vehicle.passive_counterpart(params)
        passive = h2_rms(passive_car, passive_params, road, weighting=weighting).as_dict()
        label = Goal.parse(objective, vehicle.goal_outputs).label
    shown = {"max_elements": max_elements, "max_inerters": max_inerters,
             "objective": label, "weighting": weighting,
             "vehicle": None if vehicle is None else vehicle.name, "axles": axles,
             "limits": dict(limits or {}),
             "bounds": {k: list(v) for k, v in rng.items()},
             "seed": seed, "structures": len(structures),
             "wall_time_s": time.perf_counter() - t0,
             "workers": 1 if client is None else len(client.scheduler_info()["workers"])}
    route = {} if vehicle is not None else _paper_route(objective, bounds, rng, params, road,
                                                        weighting, settings.limits)
    return Atlas(ranked, shown, passive, route)


def _paper_route(objective, bounds, rng, params, road, weighting=None, limits=()):
    """The paper's two layouts through the paper-layout optimizer and its certificate."""
    from .certificate import certify
    out = {}
    for layout in ("series", "parallel"):
        if bounds is not None and "b" in bounds:
            variables = {"b": rng["b"], "c": rng["c"]}
        else:
            variables = {"e": rng["e"], "c": rng["c"], "p": rng["p"]}
        from ..models.layouts import get_layout
        names = get_layout(layout).strut.symbols
        apply = {key: v for key, v in limits if key.element in names + ("",)}
        if any(key.quantity in FLYWHEEL_QUANTITIES for key in apply) and "b" in variables:
            del variables["b"]
            variables.update(e=rng.get("e", DEFAULT_ATLAS_BOUNDS["e"]),
                             p=rng.get("p", DEFAULT_ATLAS_BOUNDS["p"]))
        cert = certify(UnifiedObjective(layout, params, road=road, variables=variables,
                                        goal=objective, weighting=weighting, limits=apply))
        out[layout] = {"J": cert.objective, "feasible": cert.feasible, "params": cert.params}
    return out
