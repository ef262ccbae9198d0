"""The ladder: every kind of suspension of one quarter car on one road, on one scale.

From the passive damper up to the active suspension that knows the road ahead, each rung
is evaluated on the same car, road and goal (eq. (11) by default), with the route that gave
it named:

1. the passive car (c = 1000 N s/m, inferred): the reference, each ratio 1;
2. the registered inerter layouts (``"series"``, ``"parallel"``) at their defaults;
3. the best strut structure of the atlas (:func:`isd_control.atlas`);
4. the positive-real bound of each degree (:func:`isd_control.optimize_positive_real`):
   the best-found value over every passive strut of that McMillan degree;
5. the clipped-optimal semi-active damper (:func:`isd_control.semi_active_suspension`,
   by simulation, with its standard error);
6. the H2-optimal active suspension from measured accelerations and deflections, then
   with the full state, then with the road ahead known (:func:`isd_control.active_suspension`),
   each with the actuator's RMS force and mean power.

:func:`ladder` computes it; :func:`isd_control.ladder_table` renders it.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, ParameterTypeError, check_choice, check_count, \
    check_flag, check_mapping, check_nonnegative, check_seed
from ..models.layouts import as_car
from ..models.quarter_car import OUTPUTS
from ..models.road import RoadModel
from ..numerics.h2 import h2_rms
from .objective import Goal

__all__ = ["Rung", "Ladder", "ladder", "LADDER_PREVIEW", "RUNG_KINDS"]

#: The look-ahead of the ladder's preview rung [s]: 0.2 s, about half the road's
#: correlation time at 20 m/s (the gain levels off beyond: tests/test_active.py).
LADDER_PREVIEW = 0.2


@dataclass(frozen=True)
class Rung:
    """One suspension of the ladder.

    Attributes
    ----------
    kind : str
        ``"passive"``, ``"layout"``, ``"atlas"``, ``"bound"``, ``"semi-active"``,
        ``"active"``.
    name : str
    J : float
        The goal's value of the ratios.
    ratios : dict
        Output -> RMS ratio to the passive car.
    rms : dict
        Output -> RMS value [m/s², m, N].
    route : str
        How it was computed.
    force_rms, mean_power, rms_power : float or None
        The actuator's RMS force [N], mean power [W] (negative: it takes energy out) and RMS
        power [W] (active rungs; None otherwise).
    J_standard_error : float or None
        The semi-active rung's simulation error (None: an exact value).
    feasible : bool
        Whether the goal's constraints hold (eq. (11): every ratio <= 1; else J carries
        the punishment).

    Examples
    --------
    >>> r = ladder(kinds=("passive", "layout")).rungs[2]
    >>> r.name, r.feasible, round(r.ratios["body_acceleration"], 3)
    ('parallel layout (its defaults)', False, 2.316)
    """

    kind: str
    name: str
    J: float
    ratios: dict
    rms: dict
    route: str
    force_rms: object = None
    mean_power: object = None
    rms_power: object = None
    J_standard_error: object = None
    feasible: bool = True

    def as_dict(self):
        """The rung as one flat row (JSON- and CSV-ready)."""
        row = {"kind": self.kind, "name": self.name, "J": self.J, "feasible": self.feasible}
        row.update({f"ratio_{k}": v for k, v in self.ratios.items()})
        row.update({"force_rms": self.force_rms, "mean_power": self.mean_power,
                    "rms_power": self.rms_power, "J_standard_error": self.J_standard_error,
                    "route": self.route})
        return row


@dataclass(frozen=True)
class Ladder:
    """The rungs of one car and road, in the order of :func:`ladder`.

    Attributes
    ----------
    rungs : tuple of Rung
    goal : str
    params : dict
    road : RoadModel

    Examples
    --------
    >>> lad = ladder(kinds=("passive",))
    >>> lad["passive (c = 1000 N s/m)"].J, len(lad.rows())
    (3.0, 1)
    """

    rungs: tuple
    goal: str
    params: dict
    road: object

    def rows(self):
        """list of dict: each rung's :meth:`Rung.as_dict`."""
        return [r.as_dict() for r in self.rungs]

    def __getitem__(self, name):
        for r in self.rungs:
            if r.name == name:
                return r
        raise KeyError(name)


def _rung(kind, name, rms, passive, goal, route, **extra):
    R = np.array([rms[k] / passive[k] for k in goal.outputs])
    return Rung(kind, name, float(goal.value(R)), dict(zip(goal.outputs, map(float, R))),
                {k: float(v) for k, v in rms.items()}, route, feasible=bool(goal.feasible(R)),
                **extra)


#: The kinds of rung, in the ladder's order.
RUNG_KINDS = ("passive", "layout", "atlas", "bound", "semi-active", "active")


def ladder(params=None, road=None, *, objective=None, degrees=(1, 2, 3), atlas_elements=3,
           preview=LADDER_PREVIEW, semi_active=None, bound=None, seed=0, quick=False,
           kinds=RUNG_KINDS):
    """Every kind of suspension of the quarter car on one road and goal.

    Parameters
    ----------
    params : mapping, optional
        The quarter car's ``ms``, ``mu``, ``k``, ``kt`` (Table 1 by default).
    road : RoadModel, optional
        Default ISO 8608 class C at 20 m/s.
    objective : str or mapping, optional
        The goal (default ``"eq11"``).
    degrees : sequence of int
        The positive-real bound's degrees.
    atlas_elements : int
        The atlas's structures of up to this many elements.
    preview : float
        The preview rung's look-ahead [s].
    semi_active, bound : mapping, optional
        Keywords of :func:`isd_control.semi_active_suspension` and
        :func:`isd_control.optimize_positive_real` (whose atlas starts are the ladder's
        atlas, when it has that rung: the bound is then never above it).
    seed : int
    quick : bool
        A smoke run: the bound of degree 1 only from 2 starts, the atlas of two elements,
        the semi-active damper over 2 x 20 s, the active weights from one start.
    kinds : sequence of str
        The kinds of rung to compute (``RUNG_KINDS``, default all; the passive one is
        always there: the reference).

    Returns
    -------
    Ladder

    Examples
    --------
    >>> lad = ladder(kinds=("passive", "layout"))
    >>> [(r.name, round(r.J, 4)) for r in lad.rungs][:2]
    [('passive (c = 1000 N s/m)', 3.0), ('series layout (its defaults)', 2.8217)]
    """
    from .active import active_suspension
    from .atlas import atlas
    from .bound import optimize_positive_real
    from .semi_active import semi_active_suspension
    params = {k: v for k, v in check_mapping("params", params).items()}
    unknown = set(params) - {"ms", "mu", "k", "kt"}
    if unknown:
        raise ParameterError("params", params, "the ladder takes the car's ms, mu, k, kt (each "
                             "rung chooses its own strut)")
    road = RoadModel() if road is None else road
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel (the quarter car's road)")
    bound = dict(check_mapping("bound", bound))
    semi_active = dict(check_mapping("semi_active", semi_active))
    # every value checked before the first rung's work (the whole ladder is minutes)
    quick = check_flag("quick", quick)
    seed = check_seed("seed", seed, generator=False)
    atlas_elements = check_count("atlas_elements", atlas_elements, 1, 6)
    if isinstance(degrees, (str, bytes)) or np.ndim(degrees) != 1 or not len(degrees):
        raise ParameterTypeError("degrees", degrees, "must be a sequence of degrees (1 to 3)")
    degrees = tuple(check_count(f"degrees[{i}]", d, 1, 3) for i, d in enumerate(degrees))
    if isinstance(preview, bool) or np.ndim(preview) != 0:
        raise ParameterTypeError("preview", preview, "must be a time [s]")
    preview = check_nonnegative("preview", preview, "s")
    if isinstance(kinds, (str, bytes)) or np.ndim(kinds) != 1:
        raise ParameterTypeError("kinds", kinds, f"must be a sequence of {', '.join(RUNG_KINDS)}")
    for k in kinds:
        check_choice("kinds", k, RUNG_KINDS)
    kinds = set(kinds)
    search = {}
    if quick:
        degrees, atlas_elements = tuple(d for d in degrees if d == 1) or (1,), 2
        bound = {"starts": 2, "maxiter": 10, "popsize": 8, **bound}
        semi_active = {"duration": 20.0, "n_replicates": 2, **semi_active}
        search = {"weight_starts": (0.0,)}
    goal = Goal.parse(objective, OUTPUTS)
    passive_car, passive_params = as_car("passive").passive_counterpart(params)
    passive = h2_rms(passive_car, passive_params, road).as_dict()
    rungs = [_rung("passive", "passive (c = 1000 N s/m)", passive, passive, goal,
                   "h2_rms, the reference")]
    if "layout" in kinds:
        for layout in ("series", "parallel"):
            rungs.append(_rung("layout", f"{layout} layout (its defaults)",
                               h2_rms(layout, params, road).as_dict(), passive, goal,
                               "h2_rms at the registered layout's defaults"))
    structures = "auto"
    if "atlas" in kinds:
        structures = atlas(atlas_elements, objective=objective, params=params or None,
                           road=road, seed=seed)
        best = structures.entries[0]
        rungs.append(_rung("atlas", f"best structure of <= {atlas_elements} elements: "
                           f"{best.name}", best.rms, passive, goal,
                           "atlas: every structure optimized, h2_rms"))
    for d in degrees if "bound" in kinds else ():
        b = optimize_positive_real("passive", d, objective=objective if objective else "eq11",
                                   params=params or None, road=road, seed=seed,
                                   **{"atlas": structures, **bound})
        rungs.append(_rung("bound", f"positive-real bound, degree {d}", b.rms, passive, goal,
                           f"optimize_positive_real: best found from the global search, "
                           f"the atlas and {b.starts} local starts (from {b.start})"))
    active = {}
    if kinds & {"active", "semi-active"}:
        plans = [("active, full state", {})]
        if "active" in kinds:
            plans = [("active, output feedback", {"feedback": "output"})] + plans + [
                (f"active, full state, {preview:g} s preview", {"preview": preview})]
        active = {name: active_suspension("passive", params, road, objective=objective,
                                          **search, **kw) for name, kw in plans}
    if "semi-active" in kinds:
        # the clipped damper follows the full-state optimum on the spring alone: the same
        # closed loop as beside the passive strut (a static strut's force is a state
        # feedback), so the same weights, not searched again
        state = active["active, full state"]
        if "weights" not in semi_active and "objective" not in semi_active:
            semi_active["weights"] = state.weights
        s = semi_active_suspension(params, road, seed=seed, **semi_active)
        rungs.append(_rung("semi-active", "clipped-optimal semi-active damper", s.rms, passive,
                           goal, s.route + "; the full-state optimum's weights",
                           J_standard_error=s.J_standard_error))
    for name, a in active.items() if "active" in kinds else ():
        rungs.append(_rung("active", name, a.rms, passive, goal, a.route,
                           force_rms=a.force_rms[0], mean_power=a.mean_power[0],
                           rms_power=a.rms_power[0]))
    return Ladder(tuple(rungs), goal.label, params, road)
