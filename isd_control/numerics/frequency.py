"""Frequency responses per unit road displacement, and their peaks (Figures 7-9, Table 5),
of every vehicle.

The gains are ``|G(jω)|`` of the outputs for the road displacement z_r as input: the
quarter car's body acceleration [(m/s²)/m], suspension working space [m/m] and dynamic
tire load [N/m], evaluated from the same polynomials as the H2 values
(:meth:`QuarterCar.polynomials`), vectorized over frequency and over parameter batches; a
vehicle with delayed road inputs (the half and the full car) from its realization at jω,
each later wheel's input delayed exactly (e^{-jωτ}: :func:`.delayed_frequency_response`).
"""

import dataclasses
from dataclasses import dataclass
from typing import NamedTuple
import warnings

import numpy as np
import scipy.optimize

from .. import _poly
from ..errors import (ParameterError, UnsupportedError, check_batch, check_count, check_finite,
                      check_flag, check_mapping, check_number, check_positive)
from ..models.layouts import as_car, as_vehicle
from ..networks.network import Bridge, Damper, Parallel, Series
from ..models.quarter_car import OUTPUTS, QuarterCar

__all__ = ["FrequencyResponse", "frequency_response", "half_car_frequency_response", "Peak", "PeakPair", "frequency_peaks",
           "natural_frequencies", "GAIN_UNITS", "MAX_GRID"]

#: Largest frequency grid of :func:`frequency_peaks` (its peaks are refined between points).
MAX_GRID = 10**6

#: Unit of each gain per unit road displacement.
GAIN_UNITS = {"body_acceleration": "(m/s^2)/m", "suspension_working_space": "m/m",
              "dynamic_tire_load": "N/m"}


@dataclass(frozen=True)
class FrequencyResponse:
    """Complex responses of a vehicle's outputs per unit road displacement.

    Attributes
    ----------
    omega : ndarray
        Angular frequencies [rad/s].
    response : dict of str to ndarray
        Complex G(jω) per output (the quarter car's :data:`OUTPUTS`, a vehicle's
        ``row_outputs``); the last axis is frequency, leading axes follow the parameter
        batch.
    layout : str
        Layout name (a vehicle's kind).
    units : dict of str to str
        Unit of each gain per unit road displacement (:data:`GAIN_UNITS` for the quarter
        car).
    delay : float
        The last road input's delay [s] (0 for the quarter car).
    combined : dict of str to ndarray
        Gains of outputs that are no response of their own but a root sum of squares of
        others (the full car's seat a_v); empty for most vehicles.

    Examples
    --------
    >>> import isd_control as isd
    >>> fr = isd.frequency_response("series", omega=[2.0, 5.0], hz=True)
    >>> fr.frequency_hz, sorted(fr.gain)
    (array([2., 5.]), ['body_acceleration', 'dynamic_tire_load', 'suspension_working_space'])
    """

    omega: np.ndarray
    response: dict
    layout: str = ""
    units: dict = dataclasses.field(default_factory=lambda: dict(GAIN_UNITS))
    delay: float = 0.0
    combined: dict = dataclasses.field(default_factory=dict)

    @property
    def frequency_hz(self):
        """ndarray: frequencies [Hz]."""
        return self.omega / (2.0 * np.pi)

    @property
    def gain(self):
        """dict of str to ndarray: ``|G(jω)|`` per output (the combined ones last), units in
        ``units``."""
        return {**{k: np.abs(v) for k, v in self.response.items()}, **self.combined}

    def to_frd(self):
        """The response as a python-control ``FrequencyResponseData`` (one output per
        response, 1 input: the road displacement).

        Only for a single parameter set (no batch axes).
        """
        import control
        names = list(self.response)
        data = np.stack([self.response[k] for k in names])
        if data.ndim != 2:
            raise ParameterError("params", f"a batch of shape {data.shape[1:-1]}",
                                 "to_frd needs a single parameter set")
        return control.frd(data[:, None, :], self.omega, inputs="zr", outputs=names)


def _omega_grid(omega, hz):
    if omega is None:
        return 2 * np.pi * np.logspace(-1, 2, 1000)
    w = check_positive("omega", omega, "Hz" if hz else "rad/s")
    w = np.atleast_1d(np.asarray(w, dtype=float))
    return 2 * np.pi * w if hz else w


def frequency_response(layout, params=None, omega=None, *, hz=False, weighting=None, v=None,
                       tracks=None):
    """Frequency response of a vehicle's outputs to the road displacement.

    Parameters
    ----------
    layout : str, Network, QuarterCar, HalfCar, FullCar, control.TransferFunction or control.StateSpace
        See :func:`isd_control.h2_rms`.
    params : mapping, optional
        Parameters in the paper's symbols (arrays broadcast; the response then
        has the batch shape before the frequency axis).
    omega : array_like, optional
        Frequencies, in rad/s (default) or in Hz with ``hz=True``. Default:
        1000 points log-spaced from 0.1 to 100 Hz.
    hz : bool
        Interpret `omega` as frequencies in Hz.
    weighting : {None, "iso", "Wk", "Wd", "We"}
        ISO 2631-1 frequency weighting (:func:`isd_control.weighting_filter`), exactly:
        the quarter car's body acceleration by the filter named (``"iso"``: Wk); the half
        and full car's accelerations each by the standard's filter for its axis (``"iso"``).
    v : float, optional
        Speed [m/s]: the later wheels' delay τ = wheelbase / v of a half or full car
        (default 20 m/s); the quarter car has one road input and no delay.
    tracks : {None, "common", "difference", "left"}
        The full car's road pattern (:meth:`isd_control.FullCar.frequency_inputs`; None:
        both tracks alike).

    Returns
    -------
    FrequencyResponse
        With the gains' units and the delay.

    See Also
    --------
    frequency_peaks : the body-mode and wheel-hop peaks of these gains.
    h2_rms : the RMS values under the random road.
    gain_plot : the gains drawn.

    Examples
    --------
    >>> import isd_control as isd
    >>> fr = isd.frequency_response("passive", omega=[1.0, 10.0], hz=True)
    >>> fr.gain["suspension_working_space"].round(3)
    array([1.297, 2.677])
    >>> half = isd.frequency_response(isd.HalfCar("passive", "passive"), omega=[2.0], hz=True)
    >>> round(half.delay, 3), half.units["pitch_acceleration"]
    (0.13, '(rad/s^2)/m')
    """
    hz = check_flag("hz", hz)
    car = as_vehicle(layout)
    w = _omega_grid(omega, hz)
    weighting = car.check_weighting(weighting)
    if not car.closed_form:
        return _vehicle_response(car, params, w, v, tracks, weighting)
    if tracks is not None:
        raise UnsupportedError("tracks", tracks, f"the {car.kind} has one track: None")
    if v is not None:
        check_number("v", v, low=0.0, unit="m/s")     # checked; no delay to set
    # a batch's memory before any work: a complex response per output and frequency
    check_batch(params, 16 * (len(OUTPUTS) + 2) * w.size, "the responses")
    values = car.resolve(params)
    den, nums = car.polynomials(values, input="displacement", weighting=weighting)
    s = 1j * w
    d = _polyval(den, s)
    return FrequencyResponse(w, {k: _polyval(n, s) / d for k, n in zip(OUTPUTS, nums)}, car.name)


def _gain_units(car):
    """Each output's unit per unit road displacement, written as :data:`GAIN_UNITS` is."""
    return {k: f"({u})/m" if "/" in u else f"{u}/m" for k, u in car.output_units.items()}


def _vehicle_response(car, params, w, v, tracks, weighting):
    """A delayed-road vehicle's :class:`FrequencyResponse`, design by design for a batch."""
    from .delayed import delayed_frequency_response, flat_batch
    v = 20.0 if v is None else v
    params = check_mapping("params", params)
    check_batch(params, 16 * (len(car.outputs) + 2) * w.size, "the responses")
    params = {k: check_finite(k, x) for k, x in params.items()}
    if not any(np.ndim(x) for x in params.values()):
        resp, comb, tau = delayed_frequency_response(car, params, w, v=v, tracks=tracks,
                                                     weighting=weighting)
        return FrequencyResponse(w, resp, car.kind, _gain_units(car), tau, comb)
    shape, flat = flat_batch(params)
    size = int(np.prod(shape))
    parts = [delayed_frequency_response(car, {k: float(x[i]) for k, x in flat.items()}, w, v=v,
                                        tracks=tracks, weighting=weighting) for i in range(size)]
    resp = {k: np.stack([p[0][k] for p in parts]).reshape(shape + w.shape) for k in parts[0][0]}
    comb = {k: np.stack([p[1][k] for p in parts]).reshape(shape + w.shape) for k in parts[0][1]}
    return FrequencyResponse(w, resp, car.kind, _gain_units(car), parts[0][2], comb)


def _polyval(p, s):
    """Horner evaluation of a coefficient tuple at s (batch axes first, frequency last)."""
    out = 0.0
    for c in p:
        c = 0.0 if _poly.is_zero(c) else np.asarray(c)[..., None]
        out = out * s + c
    return out


def _without_dampers(net):
    if isinstance(net, Damper):
        return Damper(0.0)
    if isinstance(net, (Series, Parallel, Bridge)):
        return type(net)(tuple(_without_dampers(p) for p in net.parts))
    return net


def natural_frequencies(layout, params=None):
    """Undamped natural frequencies [Hz] of the car: every damper of the strut removed.

    Parameters
    ----------
    layout : str, Network or QuarterCar
    params : mapping, optional
        Scalar parameters.

    Returns
    -------
    ndarray
        Sorted frequencies [Hz] of the lossless car's modes.

    Examples
    --------
    >>> natural_frequencies("passive").round(3)   # body and wheel-hop modes
    array([ 1.248, 10.932])
    """
    car = as_car(layout)
    values = car.resolve(params, scalar=True)
    lossless = QuarterCar(_without_dampers(car.strut), car.defaults, car.name)
    den, _ = lossless.polynomials(values, input="displacement")
    roots = _roots(_poly.to_array(den), values)
    scale = np.max(np.abs(roots))
    w = np.sort(roots[(roots.imag > 0) & (np.abs(roots) > 1e-9 * scale)].imag)
    return w / (2 * np.pi)


def _roots(den, values):
    """Roots of a scalar polynomial; parameters too extreme for them are a named error."""
    coeffs = np.trim_zeros(np.asarray(den, dtype=float), "f")
    with np.errstate(all="ignore"):
        monic = coeffs / coeffs[0] if coeffs.size else coeffs
    if not np.all(np.isfinite(monic)):
        raise ParameterError("params", values if values is not None else "these values",
                             "out of the representable range: the car's characteristic "
                             "polynomial overflows float64 when normalized")
    return np.roots(coeffs)


def _marginal_frequencies(den):
    """(frequency [Hz], root) of the poles on the imaginary axis (undamped modes), Im > 0."""
    roots = _roots(den, None)
    scale = max(np.max(np.abs(roots)), 1e-300) if roots.size else 1.0
    on_axis = (np.abs(roots.real) <= 1e-9 * np.maximum(np.abs(roots), 1e-12 * scale)) & \
        (roots.imag > 1e-9 * scale)
    return [(float(z.imag / (2 * np.pi)), z) for z in roots[on_axis]]


def _vanishes(num, z):
    """Whether the polynomial `num` is zero at `z`, relative to the size of its terms there."""
    terms = np.abs(num) * np.abs(z) ** np.arange(num.size - 1, -1, -1)
    return abs(np.polyval(num, z)) <= 1e-8 * max(terms.sum(), 1e-300)


class Peak(NamedTuple):
    """One resonance peak of a gain curve: frequency [Hz] and gain.

    Attributes
    ----------
    frequency_hz : float
        Frequency of the peak [Hz].
    gain : float
        The gain there (units :data:`GAIN_UNITS`).
    is_local_maximum : bool
        False where the band has no local maximum (its largest value is given).

    Examples
    --------
    >>> pk = Peak(1.3, 212.9)
    >>> round(pk.omega, 4)
    8.1681
    """

    frequency_hz: float
    gain: float
    is_local_maximum: bool = True

    @property
    def omega(self):
        """float: the peak's angular frequency [rad/s]."""
        return 2 * np.pi * self.frequency_hz


class PeakPair(NamedTuple):
    """The body-mode (low) and wheel-hop (high) peaks of one response.

    Attributes
    ----------
    low, high : Peak
        The body-mode and the wheel-hop peak.

    Examples
    --------
    >>> pair = frequency_peaks("passive")["dynamic_tire_load"]
    >>> pair.low.frequency_hz < 2 < 8 < pair.high.frequency_hz
    True
    """

    low: Peak
    high: Peak


def frequency_peaks(layout, params=None, *, f_min=0.05, f_max=200.0, n_grid=4000,
                    weighting=None, v=None, tracks=None):
    """Body-mode and wheel-hop peaks of the three gains, located to machine precision.

    The gain on a log grid is split at the geometric mean of the lowest and the
    highest undamped natural frequency (:func:`natural_frequencies`); in each
    band the largest local maximum of the grid is refined by a bounded Brent
    search of ``-|G|²`` over log-frequency between its grid neighbours.

    Parameters
    ----------
    layout : str, Network or QuarterCar
    params : mapping, optional
        Scalar parameters.
    f_min, f_max : float
        Search range [Hz].
    n_grid : int
        Points of the initial log grid.
    weighting : {None, "iso", "Wk", "Wd", "We"}
        ISO 2631-1 frequency weighting, as :func:`frequency_response`'s.
    v : float, optional
        Speed [m/s] of a half or full car (the wheelbase delay; default 20 m/s).
    tracks : {None, "common", "difference", "left"}
        The full car's road pattern (None: both tracks alike).

    Returns
    -------
    dict of str to PeakPair
        Keyed by the vehicle's outputs (the quarter car's :data:`OUTPUTS`); a half or full
        car's bands split at the geometric mean of its lowest and highest modal frequency
        (the damped modes' eigenvalue magnitudes over 2π). Each pair has ``.low`` and ``.high`` peaks
        with ``.frequency_hz`` [Hz] and ``.gain`` (units :data:`GAIN_UNITS`).
        A band with no local maximum (no resonance there) gives its largest
        value, flagged ``is_local_maximum=False``; an undamped mode (a pole on
        the imaginary axis, for example c = 0) gives ``gain=inf`` at its
        frequency.

    See Also
    --------
    frequency_response : the gains themselves.
    natural_frequencies : the quarter car's undamped modes.

    Examples
    --------
    >>> pk = frequency_peaks("passive")
    >>> round(pk["body_acceleration"].low.frequency_hz, 3), round(pk["body_acceleration"].low.gain, 2)
    (1.295, 212.99)
    >>> import isd_control as isd
    >>> half = frequency_peaks(isd.HalfCar("passive", "passive"))
    >>> half["front_dynamic_tire_load"].high.frequency_hz > 5
    True
    """
    car = as_vehicle(layout)
    weighting = car.check_weighting(weighting)
    f_min = check_number("f_min", f_min, low=0.0, unit="Hz")
    f_max = check_number("f_max", f_max, low=0.0, unit="Hz")
    if np.ndim(f_min) or np.ndim(f_max) or f_max <= f_min:
        raise ParameterError("f_max", f_max, f"must be a number above f_min = {f_min} Hz")
    # the peaks are refined between grid points: beyond a million points only memory grows
    n_grid = check_count("n_grid", n_grid, 16, MAX_GRID)
    if not car.closed_form:
        return _vehicle_peaks(car, params, f_min, f_max, n_grid, weighting, v, tracks)
    if tracks is not None:
        raise UnsupportedError("tracks", tracks, f"the {car.kind} has one track: None")
    if v is not None:
        check_number("v", v, low=0.0, unit="m/s")     # checked; no delay to set
    values = car.resolve(params, scalar=True)
    den, nums = car.polynomials(values, input="displacement", weighting=weighting)
    fn = natural_frequencies(car, params)
    split = _band_split(fn, f_min, f_max, "natural")
    logf = np.linspace(np.log10(f_min), np.log10(f_max), n_grid)
    d_arr = _poly.to_array(den)
    marginal = _marginal_frequencies(d_arr)
    out = {}
    for name, num in zip(OUTPUTS, nums):
        n_arr = _poly.to_array(num)
        # an undamped mode (a pole on the imaginary axis) that this output sees: infinite gain
        unbounded = [f for f, z in marginal if f_min <= f <= f_max and not _vanishes(n_arr, z)]

        def gain2(lf, n_arr=n_arr):
            s = 2j * np.pi * 10.0 ** lf
            return np.abs(np.polyval(n_arr, s) / np.polyval(d_arr, s)) ** 2

        out[name] = _band_peaks(gain2, logf, split, unbounded, f_min, f_max)
    return out


def _band_split(fn, f_min, f_max, kind):
    """The frequency [Hz] between the body modes and the wheel hop: the geometric mean of the
    lowest and highest of `fn` [Hz]; a named error where [f_min, f_max] does not hold it."""
    split = np.sqrt(fn[0] * fn[-1]) if fn.size >= 2 else np.sqrt(f_min * f_max)
    if not f_min < split < f_max:
        raise ParameterError("f_min" if split <= f_min else "f_max", f_min if split <= f_min
                             else f_max, f"the range [f_min, f_max] must hold both bands: they "
                             f"split at {split:.4g} Hz (between the {kind} frequencies "
                             f"{fn[0]:.4g} and {fn[-1]:.4g} Hz)")
    return split


def _band_peaks(gain2, logf, split, unbounded, f_min, f_max):
    """The low and the high band's peak of one gain: the largest local maximum of the grid
    refined by a bounded Brent search of -|G|² between its neighbours (a band's largest
    value where it has no local maximum; inf at an undamped mode the output sees)."""
    bands = [[f for f in unbounded if f < split], [f for f in unbounded if f >= split]]
    g = gain2(logf)
    is_max = np.zeros(g.size, bool)
    is_max[1:-1] = (g[1:-1] > g[:-2]) & (g[1:-1] >= g[2:])
    peaks = []
    for k, band in enumerate((logf < np.log10(split), logf >= np.log10(split))):
        if bands[k]:
            peaks.append(Peak(bands[k][0], float("inf"), True))
            continue
        idx = np.nonzero(band & is_max)[0]
        interior = idx.size > 0
        if not interior:
            idx = np.nonzero(band)[0]
        i = idx[np.argmax(g[idx])]
        if interior:
            res = scipy.optimize.minimize_scalar(lambda x: -gain2(x), method="bounded",
                                                 bounds=(logf[i - 1], logf[i + 1]),
                                                 options={"xatol": 1e-13})
            lf, g2 = float(res.x), float(-res.fun)
            if g2 < g[i]:
                lf, g2 = float(logf[i]), float(g[i])
        else:
            lf, g2 = float(logf[i]), float(g[i])
        peaks.append(Peak(min(max(10.0 ** lf, f_min), f_max), float(np.sqrt(g2)),
                          bool(interior)))
    return PeakPair(*peaks)


def _vehicle_peaks(car, params, f_min, f_max, n_grid, weighting, v, tracks):
    """:func:`frequency_peaks` of a delayed-road vehicle: the bands split at the geometric
    mean of its lowest and highest modal frequency (the damped modes' |λ|/2π: body modes
    and wheel hop), each output's gain from its realization at jω."""
    from .delayed import delayed_frequency_response, vehicle_modes
    v = 20.0 if v is None else v
    params = check_mapping("params", params)
    for k, x in params.items():
        if np.ndim(check_finite(k, x)):
            raise ParameterError(k, x, "frequency_peaks takes one design: scalars")
    fn, marginal = vehicle_modes(car, params, v=v, tracks=tracks)
    split = _band_split(fn, f_min, f_max, "modal")
    logf = np.linspace(np.log10(f_min), np.log10(f_max), n_grid)
    names = list(car.outputs)

    def gains2(lf):
        resp, comb, _ = delayed_frequency_response(car, params, 2 * np.pi * 10.0 ** np.atleast_1d(lf),
                                                   v=v, tracks=tracks, weighting=weighting)
        g = {**{k: np.abs(x) for k, x in resp.items()}, **comb}
        return {k: g[k] ** 2 for k in names}

    grid = gains2(logf)
    out = {}
    for name in names:
        seen = [f for f, outs in marginal if f_min <= f <= f_max and name in outs]

        def gain2(lf, name=name):
            if np.ndim(lf) and np.size(lf) == logf.size and np.all(lf == logf):
                return grid[name]                         # the grid, evaluated once
            return gains2(lf)[name] if np.ndim(lf) else float(gains2(lf)[name][0])

        out[name] = _band_peaks(gain2, logf, split, seen, f_min, f_max)
    return out


def half_car_frequency_response(car, params=None, omega=None, *, hz=False, v=20.0, tracks=None):
    """Deprecated: :func:`isd_control.frequency_response` takes every vehicle (its
    :class:`~isd_control.FrequencyResponse` holds the complex responses, the gains and the
    delay). Returns ``(omega, gains, tau)`` as before.

    Parameters
    ----------
    car : HalfCar or FullCar
    params : mapping, optional
    omega : array_like, optional
        [rad/s], or [Hz] with `hz`.
    hz : bool
    v : float
        Speed [m/s].
    tracks : {None, "common", "difference", "left"}
        As :func:`frequency_response`'s.

    Returns
    -------
    omega : ndarray
        [rad/s].
    gains : dict
        Output -> ``|H(jω)|`` per unit road displacement.
    tau : float
        [s].

    Examples
    --------
    >>> import isd_control as isd
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     w, g, tau = half_car_frequency_response(isd.HalfCar("passive", "passive"), omega=[2.0],
    ...                                             hz=True)
    >>> round(tau, 3)
    0.13
    """
    warnings.warn("half_car_frequency_response is deprecated: frequency_response takes every "
                  "vehicle (its .gain and .delay)", DeprecationWarning, stacklevel=2)
    fr = frequency_response(car, params, omega, hz=hz, v=v, tracks=tracks)
    return fr.omega, fr.gain, fr.delay
