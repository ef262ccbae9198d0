"""Records of the real-device simulation shared by the tests: a road sampled exactly and the
response at its samples."""

import numpy as np

import isd_control as isd
from isd_control.numerics.nonlinear import nonlinear_response, road_samples


def road(dt_road=4e-3, seconds=5.0, seed=3):
    """Times [s] and the ISO road's displacement [m] at steps of dt_road."""
    n = int(round(seconds / dt_road)) + 1
    return np.arange(n) * dt_road, road_samples(isd.RoadModel(), dt_road, n, (1, 1), seed)[0, 0]


def response_at(layout, device, dt, tf, zf, control=None):
    """The response at the road's samples, integrated at step dt (the same piecewise-linear
    road: dt divides the road's step)."""
    t = np.arange(0, tf[-1] + dt / 2, dt)
    y = nonlinear_response(layout, None, device, t, np.interp(t, tf, zf), control=control)
    step = int(round((tf[1] - tf[0]) / dt))
    return {k: v[::step] for k, v in y.items()}
