"""Baselines for the speed benchmarks (not part of the package).

``tf_algebra_rms`` is the way one computes the RMS values with python-control
alone: transfer-function algebra for the series layout, ``minreal`` and one
``control.norm`` call per output. It is the named baseline of the benchmarks.
"""

import warnings

import control

import isd_control as isd

__all__ = ["tf_algebra_rms"]


def tf_algebra_rms(c, b, ms=320.0, mu=45.0, k=22000.0, kt=190000.0, road=None):
    """Series-layout RMS values [m/s², m, N] by python-control transfer-function algebra."""
    road = road or isd.RoadModel()
    s = control.tf("s")
    Y = k / s + 1 / (1 / (b * s) + 1 / c)          # mechanical series of inerter and damper
    K = s * Y
    delta = ms * mu * s**4 + kt * ms * s**2 + K * ((ms + mu) * s**2 + kt)
    g_s = kt * K / delta
    g_u = kt * (ms * s**2 + K) / delta
    road_filter = control.tf([road.noise_gain], [1.0, road.pole])
    outputs = [s**2 * g_s * road_filter, (g_s - g_u) * road_filter, kt * (g_u - 1) * road_filter]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return [control.norm(G.minreal(), 2) for G in outputs]
