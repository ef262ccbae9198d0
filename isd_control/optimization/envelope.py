"""Design for the envelope: one strut judged over a set of scenarios (load cases, speeds,
road classes), each against the passive car of that scenario.

A :class:`Scenario` is a car (``ms, mu, k, kt`` beside the defaults), a road and a weight;
an :class:`Envelope` is a set of them, written in Python, crossed from lists
(:meth:`Envelope.grid`) or read from a small TOML or JSON file (:meth:`Envelope.from_file`).
For designs X of a layout, each scenario s has its eq. (11) value J_s(X) (or another goal),
on the ratios to *its own* passive car, the punishment included where a ratio exceeds 1
there. Over the envelope:

* ``"worst"``: max_s J_s(X), min-max. A design worse than passive in any scenario carries
  that scenario's punishment, so the constraints of eq. (11) hold in every scenario
  wherever the worst case is below the punishment;
* ``"mean"``: sum_s w_s J_s(X) / sum_s w_s.

:func:`optimize_envelope` minimizes either (scipy's differential evolution, vectorized over
its population and batched over the scenarios; then a Nelder-Mead polish), and beside it
each scenario's own optimum by the same route; the regret of a design in a scenario is its
J there minus that scenario's own optimum (:func:`regret_table`).
"""

from dataclasses import dataclass, field
import json
import math
import numbers
import os

import numpy as np

from ..errors import (MAX_GENERATIONS, ParameterError, ParameterTypeError, check_choice,
                      check_count, check_mapping, check_nonnegative, check_seed)
from ..models.quarter_car import DEFAULT_VEHICLE
from ..models.road import RoadModel
from ..paper_data import PUNISHMENT
from .ga import MAX_POPULATION
from .objective import UnifiedObjective

__all__ = ["Scenario", "Envelope", "EnvelopeDesign", "envelope_objective", "optimize_envelope",
           "regret_table", "ENVELOPE_KINDS", "MAX_SCENARIOS"]

#: How an envelope's scenarios are combined: the worst case or the weighted mean.
ENVELOPE_KINDS = ("worst", "mean")

#: The most scenarios an envelope may hold (each is an H2 batch per generation).
MAX_SCENARIOS = 256

#: Keys of a scenario's road in a file: the class's fields, or an ISO 8608 class.
_ROAD_KEYS = ("gq", "v", "n0", "cutoff", "gain", "road_class", "kappa")


def _road(spec, where):
    """A RoadModel from a mapping: ``road_class`` (ISO 8608, with ``v``), ``kappa`` (the
    literature's white road velocity, with ``v``) or the class's own fields."""
    if isinstance(spec, RoadModel):
        return spec
    spec = dict(check_mapping(where, spec))
    for key in spec:
        if key not in _ROAD_KEYS:
            raise ParameterError(f"{where}.{key}", spec[key],
                                 f"unknown road key; allowed: {', '.join(_ROAD_KEYS)}")
    if "road_class" in spec and "kappa" in spec:
        raise ParameterError(where, spec, "give road_class or kappa, not both")
    if "road_class" in spec:
        cls = spec.pop("road_class")
        return RoadModel.iso8608(cls, **spec)
    if "kappa" in spec:
        kappa = spec.pop("kappa")
        return RoadModel.white_velocity(kappa, **spec)
    return RoadModel(**spec)


@dataclass(frozen=True)
class Scenario:
    """One case of the envelope: a car, a road and a weight.

    Parameters
    ----------
    name : str
    params : mapping, optional
        Vehicle parameters beside Table 1's: ``ms``, ``mu`` [kg], ``k``, ``kt`` [N/m].
    road : RoadModel or mapping, optional
        Default ISO 8608 class C at 20 m/s; a mapping as in a file (``road_class`` and
        ``v``, ``kappa`` and ``v``, or the class's fields).
    weight : float
        Weight in the mean (>= 0).

    Examples
    --------
    >>> s = Scenario("loaded, motorway", {"ms": 420.0}, {"road_class": "C", "v": 30.0})
    >>> s.params["ms"], s.road.v, s.weight
    (420.0, 30.0, 1.0)
    """

    name: str
    params: dict = field(default_factory=dict)
    road: RoadModel = None
    weight: float = 1.0

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ParameterTypeError("name", self.name, "a scenario's name is a non-empty string")
        params = dict(check_mapping(f"{self.name}.params", self.params))
        for key, v in params.items():
            if key not in DEFAULT_VEHICLE:
                raise ParameterError(f"{self.name}.params.{key}", v, "a scenario's car takes "
                                     f"{', '.join(DEFAULT_VEHICLE)} (the strut is the design)")
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or not (
                    math.isfinite(v) and v > 0):
                raise ParameterError(f"{self.name}.params.{key}", v, "must be a finite number > 0")
            params[key] = float(v)
        object.__setattr__(self, "params", params)
        road = RoadModel() if self.road is None else _road(self.road, f"{self.name}.road")
        object.__setattr__(self, "road", road)
        weight = self.weight
        if isinstance(weight, bool) or not isinstance(weight, numbers.Real):
            raise ParameterTypeError(f"{self.name}.weight", weight, "must be a number >= 0")
        object.__setattr__(self, "weight", float(check_nonnegative(f"{self.name}.weight", weight)))


@dataclass(frozen=True)
class Envelope:
    """A set of scenarios (distinct names, at least one, weights not all zero).

    Parameters
    ----------
    scenarios : sequence of Scenario

    Examples
    --------
    >>> env = Envelope.grid(loads={"empty": 320.0, "loaded": 420.0}, speeds=(15.0, 30.0))
    >>> [s.name for s in env.scenarios]
    ['empty, 15 m/s', 'empty, 30 m/s', 'loaded, 15 m/s', 'loaded, 30 m/s']
    """

    scenarios: tuple

    def __post_init__(self):
        if isinstance(self.scenarios, (str, bytes, Scenario)) or not hasattr(
                self.scenarios, "__iter__"):
            raise ParameterTypeError("scenarios", self.scenarios, "must be a sequence of Scenario")
        items = tuple(self.scenarios)
        check_count("scenarios (their number)", len(items), 1, MAX_SCENARIOS)
        for s in items:
            if not isinstance(s, Scenario):
                raise ParameterTypeError("scenarios", s, "each must be a Scenario")
        names = [s.name for s in items]
        if len(set(names)) != len(names):
            dup = next(n for n in names if names.count(n) > 1)
            raise ParameterError("scenarios", dup, "scenario names must be distinct")
        if not any(s.weight > 0 for s in items):
            raise ParameterError("scenarios", [s.weight for s in items],
                                 "needs at least one weight > 0")
        object.__setattr__(self, "scenarios", items)

    @property
    def names(self):
        """tuple of str: the scenarios' names."""
        return tuple(s.name for s in self.scenarios)

    @property
    def weights(self):
        """ndarray: the weights, normalized to sum 1."""
        w = np.array([s.weight for s in self.scenarios])
        return w / w.sum()

    @classmethod
    def grid(cls, loads=None, speeds=(20.0,), road_classes=("C",)):
        """Every combination of sprung masses, speeds and ISO 8608 classes.

        Parameters
        ----------
        loads : mapping, optional
            Load case name -> sprung mass ms [kg]; default Table 1's alone.
        speeds : sequence of float
            [m/s].
        road_classes : sequence of str
            ISO 8608 classes (A-H).
        """
        loads = {"Table 1": DEFAULT_VEHICLE["ms"]} if loads is None else dict(
            check_mapping("loads", loads))
        for name, seq in (("speeds", speeds), ("road_classes", road_classes)):
            if isinstance(seq, (str, bytes)) or not hasattr(seq, "__iter__") or not len(seq):
                raise ParameterTypeError(name, seq, "must be a non-empty sequence")
        out = []
        for name, ms in loads.items():
            for v in speeds:
                for rc in road_classes:
                    label = f"{name}, {v:g} m/s" + (f", class {rc}" if len(road_classes) > 1 else "")
                    out.append(Scenario(label, {"ms": ms}, RoadModel.iso8608(rc, v=v)))
        return cls(tuple(out))

    @classmethod
    def from_mapping(cls, data):
        """An envelope from ``{"scenario": [{"name", "params", "road", "weight"}, ...]}``
        (the form of a file)."""
        data = check_mapping("envelope", data)
        if set(data) != {"scenario"}:
            raise ParameterError("envelope", sorted(data), "must hold one key, 'scenario': a "
                                 "list of tables with name, params, road and weight")
        rows = data["scenario"]
        if isinstance(rows, (str, bytes)) or not isinstance(rows, (list, tuple)):
            raise ParameterTypeError("scenario", rows, "must be a list of tables")
        out = []
        for i, row in enumerate(rows):
            row = dict(check_mapping(f"scenario[{i}]", row))
            extra = set(row) - {"name", "params", "road", "weight"}
            if extra:
                raise ParameterError(f"scenario[{i}]", sorted(extra), "unknown keys; allowed: "
                                     "name, params, road, weight")
            if "name" not in row:
                raise ParameterError(f"scenario[{i}]", row, "needs a name")
            out.append(Scenario(row["name"], row.get("params", {}), row.get("road"),
                                row.get("weight", 1.0)))
        return cls(tuple(out))

    @classmethod
    def from_file(cls, path):
        """An envelope from a TOML (``.toml``) or JSON (``.json``) file.

        A TOML file holds ``[[scenario]]`` tables::

            [[scenario]]
            name = "loaded, motorway"
            params = { ms = 420.0 }
            road = { road_class = "C", v = 30.0 }
            weight = 1.0
        """
        try:
            path = os.fspath(path)
        except TypeError:
            raise ParameterTypeError("path", path, "must be a path (str or os.PathLike)") from None
        ext = os.path.splitext(path)[1].lower()
        if ext not in (".toml", ".json"):
            raise ParameterError("path", path, "must end in .toml or .json")
        try:
            with open(path, "rb") as f:
                raw = f.read()
        except OSError as exc:
            raise ParameterError("path", path, f"cannot be read: {exc.strerror}") from None
        try:
            if ext == ".toml":
                import tomllib
                data = tomllib.loads(raw.decode("utf-8"))
            else:
                data = json.loads(raw.decode("utf-8"))
        except (ValueError, UnicodeDecodeError) as exc:
            raise ParameterError("path", path, f"is not valid {ext[1:].upper()}: {exc}") from None
        return cls.from_mapping(data)

    def objectives(self, layout, *, variables=None, objective=None, weighting=None):
        """One :class:`isd_control.UnifiedObjective` per scenario: the layout on its car and
        road, judged against its passive car."""
        return [UnifiedObjective(layout, params=s.params, road=s.road, variables=variables,
                                 goal=objective, weighting=weighting) for s in self.scenarios]


def _as_envelope(envelope):
    if isinstance(envelope, Envelope):
        return envelope
    if isinstance(envelope, (str, os.PathLike)):
        return Envelope.from_file(envelope)
    if hasattr(envelope, "items"):
        return Envelope.from_mapping(envelope)
    return Envelope(envelope)


def envelope_objective(layout, envelope, *, kind="worst", variables=None, objective=None,
                       weighting=None):
    """J over the envelope, vectorized over designs.

    Parameters
    ----------
    layout : str, Network or QuarterCar
    envelope : Envelope, path, mapping or sequence of Scenario
    kind : {"worst", "mean"}
    variables : mapping, optional
        The design variables and ranges (:class:`isd_control.DesignSpace`); default the
        layout's (the paper's [e, c, p] for its layouts).
    objective : str or mapping, optional
        The goal in each scenario (default eq. 11).
    weighting : {None, "Wk", "Wd", "We"}

    Returns
    -------
    callable
        ``f(X)`` -> (J over the envelope, J per scenario of shape ``(..., n_scenarios)``)
        for designs X (``[..., n]``, natural units); ``f.space`` the design space,
        ``f.objectives`` the scenarios' objectives.

    Examples
    --------
    >>> env = Envelope.grid(loads={"empty": 320.0, "loaded": 420.0})
    >>> f = envelope_objective("series", env)
    >>> J, per = f([0.046, 1317.0, 0.015])
    >>> bool(J == per.max()), per.shape
    (True, (2,))
    """
    envelope = _as_envelope(envelope)
    kind = check_choice("kind", kind, ENVELOPE_KINDS)
    objs = envelope.objectives(layout, variables=variables, objective=objective,
                               weighting=weighting)
    w = envelope.weights
    counted = w > 0              # a scenario of weight 0 is in the worst case, not the mean

    def f(X):
        per = np.stack([np.asarray(o(np.asarray(X, dtype=float)), dtype=float) for o in objs],
                       axis=-1)
        total = per.max(axis=-1) if kind == "worst" else per[..., counted] @ w[counted]
        return total, per
    f.space, f.objectives, f.kind, f.envelope = objs[0].space, objs, kind, envelope
    return f


@dataclass(frozen=True)
class EnvelopeDesign:
    """The result of :func:`isd_control.optimize_envelope`.

    Attributes
    ----------
    layout : str
    kind : str
        ``"worst"`` or ``"mean"``.
    envelope : Envelope
    x : dict
        The robust design (natural units of the variables).
    objective : float
        Its J over the envelope.
    per_scenario : dict
        Scenario name -> its J there.
    ratios : dict
        Scenario name -> output -> RMS ratio to that scenario's passive car.
    feasible : dict
        Scenario name -> whether every constraint of the goal holds there.
    own : dict
        Scenario name -> (its own optimal design, its own optimal J), by the same route;
        empty when not asked for.
    cross : ndarray
        J of each scenario's own optimum (rows) in every scenario (columns).
    evaluations : int

    Examples
    --------
    >>> res = optimize_envelope("passive", [Scenario("a")], variables={"c": (0.0, 4000.0)},
    ...                         maxiter=30)
    >>> res.kind, sorted(res.per_scenario), bool(res.x["c"] > 0)
    ('worst', ['a'], True)
    """

    layout: str
    kind: str
    envelope: Envelope
    x: dict
    objective: float
    per_scenario: dict
    ratios: dict
    feasible: dict
    own: dict
    cross: np.ndarray = field(repr=False)
    evaluations: int = 0

    @property
    def broken_elsewhere(self):
        """tuple of str: the scenarios whose own optimum is worse than passive (punished)
        in some other scenario."""
        return tuple(n for n, row in zip(self.own, self.cross) if np.any(row >= PUNISHMENT))

    @property
    def regret(self):
        """dict: scenario name -> the robust design's J there minus the scenario's own
        optimum (>= 0 up to the searches' tolerance)."""
        return {n: self.per_scenario[n] - self.own[n][1] for n in self.own}


def _search(f_total, space, seed, maxiter, popsize):
    """Differential evolution in the space's internal coordinates, then Nelder-Mead."""
    import scipy.optimize
    lo, hi = (np.asarray(b, dtype=float) for b in space.internal_bounds)

    def F(Z):                                  # Z: (n, m) internal, as DE passes it
        return f_total(space.from_internal(np.atleast_2d(Z.T)))
    de = scipy.optimize.differential_evolution(
        F, list(zip(lo, hi)), maxiter=maxiter, popsize=popsize, seed=seed, tol=1e-10,
        polish=False, vectorized=True, updating="deferred")
    z, fz = de.x, float(de.fun)
    nm = scipy.optimize.minimize(lambda q: float(F(np.clip(q, lo, hi)[:, None])[0]), z,
                                 method="Nelder-Mead",
                                 options={"xatol": 1e-10, "fatol": 1e-13, "maxiter": 4000})
    zq = np.clip(nm.x, lo, hi)
    fq = float(F(zq[:, None])[0])
    if fq < fz:
        z, fz = zq, fq
    return space.from_internal(z[None, :])[0], fz, int(de.nfev + nm.nfev)


def optimize_envelope(layout, envelope, *, kind="worst", variables=None, objective=None,
                      weighting=None, own=True, seed=0, maxiter=200, popsize=15):
    """The design best over the envelope, beside each scenario's own optimum.

    Parameters
    ----------
    layout : str, Network or QuarterCar
    envelope : Envelope, path, mapping or sequence of Scenario
    kind : {"worst", "mean"}
        Min-max over the scenarios, or the weighted mean.
    variables, objective, weighting
        As for :func:`isd_control.envelope_objective`.
    own : bool
        Also optimize each scenario alone (the regret's reference).
    seed : int
        Of the differential evolution (each scenario's own search too).
    maxiter, popsize : int
        Differential evolution's generations and population (times the dimension).

    Returns
    -------
    EnvelopeDesign

    Examples
    --------
    >>> env = Envelope.grid(loads={"empty": 320.0, "loaded": 420.0})
    >>> res = optimize_envelope("series", env, variables={"b": (50.0, 5000.0), "c": (0.0, 4000.0)},
    ...                         maxiter=60)
    >>> all(res.feasible.values()), all(r >= -1e-7 for r in res.regret.values())
    (True, True)
    """
    envelope = _as_envelope(envelope)
    seed = check_seed("seed", seed, generator=False)
    maxiter = check_count("maxiter", maxiter, 1, MAX_GENERATIONS)
    popsize = check_count("popsize", popsize, 5, MAX_POPULATION // 5)
    if not isinstance(own, bool):
        raise ParameterTypeError("own", own, "must be True or False")
    f = envelope_objective(layout, envelope, kind=kind, variables=variables,
                           objective=objective, weighting=weighting)
    space = f.space
    x, J, nfev = _search(lambda X: f(X)[0], space, seed, maxiter, popsize)
    total, per = f(x)
    names = envelope.names
    own_designs = {}
    if own:
        for i, name in enumerate(names):
            xi, Ji, n = _search(lambda X, i=i: f.objectives[i](X), space, seed, maxiter, popsize)
            own_designs[name] = (dict(zip(space.names, map(float, xi))), float(Ji))
            nfev += n
    cross = np.array([f(np.array(list(d.values())))[1] for d, _ in own_designs.values()]) \
        if own_designs else np.zeros((0, len(names)))
    ratios, feasible = {}, {}
    for name, o in zip(names, f.objectives):
        R = np.asarray(o.ratios(x), dtype=float)
        ratios[name] = dict(zip(o.outputs, map(float, R)))
        feasible[name] = bool(o.goal.feasible(R))
    return EnvelopeDesign(
        layout=str(getattr(f.objectives[0].layout, "name", layout)), kind=f.kind,
        envelope=envelope, x=dict(zip(space.names, map(float, x))), objective=float(total),
        per_scenario=dict(zip(names, map(float, per))), ratios=ratios, feasible=feasible,
        own=own_designs, cross=cross, evaluations=nfev)


def regret_table(result):
    """Rows of the regret table: for each design (the robust one, then each scenario's own
    optimum), its J in every scenario, its worst case and mean, and its largest regret.

    Parameters
    ----------
    result : EnvelopeDesign
        With its scenarios' own optima (``own=True``).

    Returns
    -------
    list of dict
        ``design``, then J per scenario name, ``worst``, ``mean``, ``max_regret``.

    Examples
    --------
    >>> env = Envelope.grid(loads={"empty": 320.0, "loaded": 420.0})
    >>> res = optimize_envelope("series", env, variables={"b": (50.0, 5000.0), "c": (0.0, 4000.0)},
    ...                         maxiter=60)
    >>> [r["design"] for r in regret_table(res)]
    ['robust (worst)', 'own optimum of empty, 20 m/s', 'own optimum of loaded, 20 m/s']
    """
    if not isinstance(result, EnvelopeDesign):
        raise ParameterTypeError("result", result, "must be an EnvelopeDesign")
    if not result.own:
        raise ParameterError("result", result.kind, "has no own optima: optimize_envelope(own=True)")
    names = result.envelope.names
    best = np.array([result.own[n][1] for n in names])
    w = result.envelope.weights
    designs = [(f"robust ({result.kind})", np.array([result.per_scenario[n] for n in names]))]
    designs += [(f"own optimum of {n}", row) for n, row in zip(names, result.cross)]
    rows = []
    for label, Js in designs:
        row = {"design": label}
        row.update({n: float(j) for n, j in zip(names, Js)})
        row.update({"worst": float(Js.max()), "mean": float(Js @ w),
                    "max_regret": float((Js - best).max())})
        rows.append(row)
    return rows
