"""RMS responses under the random road as H2 norms, by two independent routes.

For unit-intensity white noise w driving a stable, strictly proper system G,
the stationary output variance is the squared H2 norm
||G||² = (1/2π) ∫ |G(jω)|² dω. Two routes compute it:

* ``method="control"``: the python-control state space of
  :meth:`QuarterCar.system` and the controllability Gramian from
  :func:`control.lyap` (slycot's SB03MD where installed, scipy otherwise,
  selectable with ``lyap_method``): one parameter set at a time.
* ``method="fast"`` (default): the same polynomials evaluated for a whole
  batch of parameter sets at once in numpy, and the integral by Åström's
  recursion over the polynomial coefficients, which also decides Hurwitz
  stability (Routh). It is exact, not an approximation.

An unstable or marginally stable configuration (for example c = 0) or an
output with direct feedthrough has unbounded variance: ``inf``, never NaN.

This module is the dispatcher: a vehicle with delayed road inputs goes to
:mod:`isd_control.numerics.delayed`; one design of floats to the lean compiled route; a batch to the
stages of :mod:`isd_control.numerics.pipeline`; ``method="control"`` to :mod:`isd_control.numerics.lyapunov`,
``method="exact"`` to :mod:`isd_control.numerics.exact`. The recursion itself is
:mod:`isd_control.numerics.recursion`.
"""

import math

import numpy as np

from ..errors import (ParameterTypeError, UnsupportedError, check_batch, check_choice,
                      check_count, check_mapping)
from ..models.layouts import as_vehicle
from ..models.quarter_car import OUTPUTS, RMSResult
from ..models.road import RoadModel
from ._compiled import lean_evaluator
from .exact import variance_exact
from .lyapunov import control_checked, h2_variance_statespace
from .pipeline import LEAN_SAFE, SMALL, batch_variances, one_design
from .recursion import h2_variance_polynomial

__all__ = ["RMSResult", "h2_rms", "h2_variance_statespace", "h2_variance_polynomial"]

_DEFAULT_ROAD = RoadModel()
_METHODS = ("fast", "control", "exact")


def h2_rms(layout, params=None, road=None, *, method="fast", lyap_method=None, weighting=None,
           workers=None, points=None):
    """RMS body acceleration, working space and tire load under the random road.

    Parameters
    ----------
    layout : str, Network, QuarterCar, HalfCar, FullCar, control.TransferFunction or control.StateSpace
        A registered layout name (``"passive"``, ``"series"``, ``"parallel"``
        or one added by :func:`register_layout`), a strut network, a strut's admittance
        as a python-control system (realized, its rounding undone:
        :func:`isd_control.admittance_car`), or a car; a
        :class:`isd_control.HalfCar` gives a :class:`isd_control.HalfCarRMS`, a
        :class:`isd_control.FullCar` a :class:`isd_control.FullCarRMS` (the rear road the
        front one a wheelbase later, exactly).
    params : mapping, optional
        The paper's symbols: ``ms``, ``mu`` [kg], ``k``, ``kt`` [N/m],
        ``c`` [N s/m], and the inerter either as ``b`` [kg] or as its
        geometry ``e``, ``p`` [m], ``m`` [kg], ``r`` [m]; scalars or arrays
        that broadcast (the result then has the broadcast shape). Missing
        keys take the layout's defaults (Tables 2-3 for the ISD layouts,
        c = 1000 N s/m for the passive one, inferred) and Table 1.
    road : RoadModel or TwoTrackRoad, optional
        Road model; default ISO 8608 class C at 20 m/s with the ISO gain (the full car:
        its two tracks, :class:`isd_control.TwoTrackRoad`, isotropic).
    method : {"fast", "control", "exact"}
        ``"fast"``: batched numpy evaluation (Åström's recursion, the model compiled
        to straight-line code); a design for which float64 cannot vouch
        (:func:`.variances_checked`) is recomputed in a wider float with the same
        checks (:data:`~isd_control.numerics.pipeline.WIDE_FLOAT`, where numpy has one) or else on the exact route.
        ``"control"``: python-control state space and Lyapunov Gramian, one parameter
        set at a time, cross-checked (an ill-conditioned design gives the exact value
        and an ``AccuracyWarning``). ``"exact"``:
        the same polynomials in 60-digit arithmetic (:func:`.variance_exact`),
        one design at a time, slow.
    lyap_method : {None, "slycot", "scipy"}
        Lyapunov solver for ``method="control"``.
    weighting : {None, "iso", "Wk", "Wd", "We"}
        ISO 2631-1 frequency weighting (:func:`isd_control.weighting_filter`), exactly: the
        filter appended to the model, on every method. ``"iso"``, on every vehicle: each
        acceleration with the standard's weighting for its axis (vertical Wk, pitch and
        roll We; a seat's a_v); the quarter car's body acceleration (at the strut, no seat
        model) also by a filter's name. The other outputs are unchanged.
    points : mapping, optional
        A half or full car's body points, label -> x [m] ahead of the centre of mass (the
        full car: (x, y) [m]): their RMS vertical acceleration in the result's ``points``
        (a seat, say). The quarter car has one body point: None.
    workers : int, optional
        Threads for a batch of a vehicle with delayed road inputs (a
        :class:`isd_control.HalfCar` or :class:`isd_control.FullCar`: its eigenbasis
        route's chunks side by side, the values the same bit for bit for any number);
        None: :func:`isd_control.get_workers`. A quarter-car batch runs in the calling
        thread (checked all the same).

    Returns
    -------
    RMSResult, HalfCarRMS or FullCarRMS
        The quarter car: ``body_acceleration`` [m/s²], ``suspension_working_space`` [m],
        ``dynamic_tire_load`` [N]; the half and full car: each of their outputs
        (``as_dict()``, units in ``HALF_CAR_UNITS`` / ``FULL_CAR_UNITS``). ``inf`` where
        the variance is unbounded (an undamped mode), never NaN; arrays of the
        parameters' broadcast shape for a batch.

    Raises
    ------
    ParameterError
        A value out of its range or of the wrong shape (named, with what is allowed), an
        unknown parameter, a method or weighting the vehicle does not have.
    ParameterTypeError
        A value of the wrong type (a string for a number, a layout of no known kind).

    Warns
    -----
    AccuracyWarning
        ``method="control"`` on a design python-control cannot solve accurately (the
        exact value is returned).

    See Also
    --------
    monte_carlo_rms : the same RMS values by simulation, with standard errors.
    frequency_response : the gains behind them.
    sweep : a grid of designs, in chunks, on Dask if asked.
    optimize : the design that minimizes an objective of these values.

    Examples
    --------
    >>> import isd_control as isd
    >>> r = isd.h2_rms("series", {"e": 0.046, "c": 1317, "p": 0.015})
    >>> round(r.body_acceleration, 4), round(r.suspension_working_space, 5)
    (1.3067, 0.01199)
    >>> isd.h2_rms("passive", {"c": [500.0, 1000.0, 0.0]}).dynamic_tire_load.round(1)
    array([1220.4,  915.3,    inf])
    """
    car = as_vehicle(layout)
    if not car.closed_form:
        # one road, delayed at the later wheels: the exact Lyapunov + e^{Aτ} route
        from .delayed import delayed_h2
        if lyap_method is not None:
            raise UnsupportedError("lyap_method", lyap_method, f"the {car.kind} has fast (scipy) "
                                 "and control (control.lyap) methods only")
        return delayed_h2(car, params, road, method=method, weighting=weighting, workers=workers,
                          points=points)
    if points is not None:
        check_mapping("points", points)
        if points:
            raise UnsupportedError("points", points, f"the {car.kind} has one body point, "
                                   "the body_acceleration (body points: a HalfCar or FullCar)")
    if workers is not None:
        check_count("workers", workers, 1)
    if type(method) is not str or method not in _METHODS:
        check_choice("method", method, _METHODS)
    if lyap_method is not None:
        check_choice("lyap_method", lyap_method, (None, "slycot", "scipy"))
    if road is None:
        road = _DEFAULT_ROAD
    elif not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    w = car.check_weighting(weighting)
    if method == "fast" and road.pole > 0.0 and (params is None or type(params) is dict):
        # one design of plain floats, the common case: checks and model in one prepared call
        lean = lean_evaluator(car, tuple(params) if params else (), w)
        got = lean(params, road.pole, road.noise_gain) if lean is not None else None
        if got is not None and got[1] >= LEAN_SAFE:
            var = got[0]
            return RMSResult.of_floats(math.sqrt(var[0]), math.sqrt(var[1]), math.sqrt(var[2]),
                                       car.name, w)
    values = car.resolve_floats(params) if params is None or type(params) is dict else None
    if values is None:
        # a batch: its memory checked before it is built (each parameter and each output's
        # variance and RMS per design)
        check_batch(params, 8 * (len(car.parameter_names) + 2 * len(OUTPUTS)))
        values = car.resolve(params)
    if method == "fast" and all(type(v) is float for v in values.values()):
        var = one_design(car, values, road, w)
        return RMSResult.of_floats(math.sqrt(var[0]), math.sqrt(var[1]), math.sqrt(var[2]),
                                   car.name, w)
    shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
    size = int(np.prod(shape))
    # values common to the batch stay floats (on the compiled route, in one-design dicts)
    fixed = {k: float(v) for k, v in values.items() if np.ndim(v) == 0}
    varying = {k: np.broadcast_to(v, shape).reshape(-1) for k, v in values.items()
               if k not in fixed}

    def design(i):
        one = dict(fixed)
        one.update({k: float(v[i]) for k, v in varying.items()})
        return one

    if method == "exact":
        var = np.empty((len(OUTPUTS), size))
        for i in range(size):
            var[:, i] = [float(x) for x in variance_exact(car, design(i), road, weighting=w)]
    elif method == "control":
        var = np.empty((len(OUTPUTS), size))
        for i in range(size):
            var[:, i] = control_checked(car, design(i), road, lyap_method, w)
    elif size <= SMALL:
        # a few designs: one by one (numpy's cost per operation would outweigh the work)
        var = np.empty((len(OUTPUTS), size))
        for i in range(size):
            var[:, i] = one_design(car, design(i), road, w)
    else:
        var = batch_variances(car, fixed, varying, size, road, w)
    rms = np.sqrt(var)
    cols = [rms[i].reshape(shape) if shape else float(rms[i, 0]) for i in range(len(OUTPUTS))]
    return RMSResult(*cols, layout=car.name, method=method, weighting=w)
