"""The clipped-optimal semi-active damper: the H2-optimal active force where a damper can
give it.

A semi-active damper only dissipates: its force on the body is -c δ' with c(t) in
c_min..c_max. The clipped-optimal law (Karnopp's idea applied to the optimal active law)
sets c(t) so that the force is the full-state optimum u* = -K x of
:func:`~isd_control.optimization.active.active_suspension` for the car with the spring
alone, clipped to what the damper can do: c = clip(-u*/δ', c_min, c_max) (smoothed over
:attr:`~isd_control.SemiActive.velocity`). The law is nonlinear: its RMS values come from
the toolbox's nonlinear route (:func:`isd_control.nonlinear_monte_carlo`, RK4 on common
random roads) with standard errors, beside the passive and the active values; the fraction
of the active gain it recovers is (J_passive - J_semi) / (J_passive - J_active).
"""

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, check_mapping
from ..models.road import RoadModel
from ..numerics.devices import SemiActive
from ..numerics.h2 import h2_rms
from ..numerics.nonlinear import nonlinear_monte_carlo
from .active import active_plant, active_suspension
from .objective import Goal

__all__ = ["SemiActiveResult", "semi_active_suspension", "clipped_law", "SEMI_ACTIVE_RANGE"]

#: The damper's default range [N s/m]: 0.2 to 4 times the paper's passive damping (a
#: continuously variable damper of the kind fitted to cars).
SEMI_ACTIVE_RANGE = (200.0, 4000.0)


def clipped_law(active, params=None, road=None, *, c_min=SEMI_ACTIVE_RANGE[0],
                c_max=SEMI_ACTIVE_RANGE[1], velocity=1e-3):
    """The clipped-optimal damper law of a full-state active design of the quarter car.

    Parameters
    ----------
    active : ActiveResult
        ``feedback="state"``, no preview, of the ``"passive"`` layout.
    params : mapping, optional
        The design's parameters (to order its states).
    road : RoadModel, optional
    c_min, c_max : float
        The damper's range [N s/m].
    velocity : float
        [m/s], the law's smoothing near δ' = 0.

    Returns
    -------
    SemiActive
        Law ``"clipped"`` with the gains on (z_s, v_s, z_u, v_u, z_r).

    Examples
    --------
    >>> import isd_control as isd
    >>> a = isd.active_suspension("passive", {"c": 0.0}, weights={"body_acceleration": 1.0,
    ...                           "suspension_working_space": 1.0, "dynamic_tire_load": 1.0})
    >>> clipped_law(a, {"c": 0.0}).law
    'clipped'
    """
    if active.feedback != "state" or active.preview is not None or active.vehicle != "quarter car":
        raise ParameterError("active", active.route, "the clipped law takes a quarter car's "
                             "full-state design without preview")
    plant, _, _ = active_plant("passive", params, road)
    if plant.A.shape[0] != 4:
        raise ParameterError("active", active.route, "the clipped law takes the passive "
                             "strut (a spring and the damper it sets)")
    K = -np.asarray(active.controller.D)[0]          # u* = -K (zs, zu, vs, vu, x_f)
    q = plant.gain
    return SemiActive("clipped", c_min=c_min, c_max=c_max, velocity=velocity,
                      feedback=(K[0], K[2], K[1], K[3], K[4] / q))


@dataclass(frozen=True)
class SemiActiveResult:
    """The clipped-optimal semi-active damper beside the active optimum it clips.

    Attributes
    ----------
    rms : dict
        Output -> RMS value by simulation [m/s², m, N].
    standard_error : dict
        Output -> its standard error (the replicates' spread).
    ratios : dict
        Output -> ratio to the passive car.
    J, J_standard_error : float
        The goal's value of the ratios, and a guide to its error: the outputs' standard
        errors combined as if independent (they are correlated: the same roads).
    goal : str
    active : ActiveResult
        The full-state design whose force the damper follows.
    recovered : float
        (J_passive - J) / (J_passive - J_active): the share of the active gain.
    law : SemiActive
    route : str

    Examples
    --------
    >>> r = semi_active_suspension(weights={"body_acceleration": 1.0,
    ...     "suspension_working_space": 1.0, "dynamic_tire_load": 1.0}, c_min=1000.0,
    ...     c_max=1000.0, duration=5.0, n_replicates=2)
    >>> r.law.law, r.law.c_min == r.law.c_max, sorted(r.rms)
    ('clipped', True, ['body_acceleration', 'dynamic_tire_load', 'suspension_working_space'])
    """

    rms: dict
    standard_error: dict
    ratios: dict
    J: float
    J_standard_error: float
    goal: str
    active: object
    recovered: float
    law: object
    route: str

    def as_dict(self):
        """The values as plain numbers (JSON-ready)."""
        return {"rms": dict(self.rms), "standard_error": dict(self.standard_error),
                "ratios": dict(self.ratios), "J": self.J,
                "J_standard_error": self.J_standard_error, "goal": self.goal,
                "active_J": self.active.J, "recovered": self.recovered,
                "c_min": self.law.c_min, "c_max": self.law.c_max, "route": self.route}


def semi_active_suspension(params=None, road=None, *, c_min=SEMI_ACTIVE_RANGE[0],
                           c_max=SEMI_ACTIVE_RANGE[1], weights=None, objective=None,
                           duration=60.0, dt=2e-3, n_replicates=6, seed=0):
    """The clipped-optimal semi-active damper of the quarter car, by simulation.

    Parameters
    ----------
    params : mapping, optional
        The quarter car's ``ms``, ``mu``, ``k``, ``kt`` (the strut: the spring ``k`` and
        the controlled damper; a ``c`` given is the damper's when the law is not running,
        unused here).
    road : RoadModel, optional
    c_min, c_max : float
        The damper's range [N s/m], 0 <= c_min <= c_max.
    weights, objective : optional
        The active design's, as :func:`isd_control.active_suspension`
        takes them (default: the weights minimizing eq. (11) for the active car).
    duration, dt, n_replicates, seed
        The simulation's, as :func:`isd_control.nonlinear_monte_carlo` takes them.

    Returns
    -------
    SemiActiveResult

    See Also
    --------
    active_suspension : the active optimum the damper follows.
    nonlinear_monte_carlo : the simulation; skyhook and groundhook laws by ``SemiActive``.

    Examples
    --------
    >>> r = semi_active_suspension(weights={"body_acceleration": 1.0,
    ...     "suspension_working_space": 1.0, "dynamic_tire_load": 1.0}, duration=20.0,
    ...     n_replicates=2)
    >>> r.J < 3.0 and r.active.J < r.J
    True
    """
    params = {k: v for k, v in check_mapping("params", params).items() if k != "c"}
    road = RoadModel() if road is None else road
    spring = {**params, "c": 0.0}                 # the active design on the spring alone
    active = active_suspension("passive", spring, road, weights=weights, objective=objective)
    law = clipped_law(active, spring, road, c_min=c_min, c_max=c_max)
    sim = nonlinear_monte_carlo("passive", {**params, "c": c_max}, road=road,
                                duration=duration, dt=dt, seed=seed,
                                n_replicates=n_replicates, control=law)
    outputs = ("body_acceleration", "suspension_working_space", "dynamic_tire_load")
    rms = {k: float(np.ravel(getattr(sim, k))[0]) for k in outputs}
    se = {k: float(np.ravel(sim.standard_error[k])[0]) for k in outputs}
    passive = h2_rms("passive", params, road).as_dict()
    goal = Goal.parse(objective, outputs)
    R = np.array([rms[k] / passive[k] for k in goal.outputs])
    J = float(goal.value(R))
    J_passive = float(goal.value(np.ones(len(goal.outputs))))
    grad = goal.smooth_weights                    # dJ/dr where no constraint is broken
    J_se = float(np.sqrt(sum((g * se[k] / passive[k]) ** 2
                             for g, k in zip(grad, goal.outputs))))
    return SemiActiveResult(
        rms=rms, standard_error=se, ratios=dict(zip(goal.outputs, map(float, R))), J=J,
        J_standard_error=J_se, goal=goal.label, active=active,
        recovered=float((J_passive - J) / (J_passive - active.J)), law=law,
        route=(f"the full-state optimum's force clipped to a damper of {c_min:g}..{c_max:g} "
               f"N s/m; RK4 at dt = {dt:g} s, {n_replicates} replicates of {duration:g} s "
               "(nonlinear_monte_carlo)"))
