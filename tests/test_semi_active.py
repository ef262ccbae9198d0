"""The clipped-optimal semi-active damper against its limits and the laws it contains."""

import numpy as np
import pytest

import isd_control as isd
from isd_control.optimization.semi_active import clipped_law, semi_active_suspension

W3 = {"body_acceleration": 1.0, "suspension_working_space": 1.0, "dynamic_tire_load": 1.0}


def test_the_clipped_law_is_the_active_force_where_a_damper_can_give_it():
    # the law's coefficient against u* = -f · (zs, vs, zu, vu, zr) computed here from the
    # active design's state feedback over (zs, zu, vs, vu, x_f): -u*/δ' inside the range,
    # the range's ends outside it (smoothing of 1e-9 m/s: the plain ratio)
    a = isd.active_suspension("passive", {"c": 0.0}, weights=W3)
    law = clipped_law(a, {"c": 0.0}, c_min=100.0, c_max=5000.0)
    law = isd.SemiActive("clipped", c_min=100.0, c_max=5000.0, velocity=1e-9,
                         feedback=law.feedback)
    K = -np.asarray(a.controller.D)[0]
    q = isd.RoadModel().noise_gain
    rng = np.random.default_rng(3)
    for _ in range(200):
        zs, zu, vs, vu, zr = rng.normal(0, [0.02, 0.01, 0.2, 0.5, 0.02])
        u = -(K @ [zs, zu, vs, vu, zr / q])
        c = law.clipped_damping(zs, vs, zu, vu, zr, vs - vu)
        assert c == pytest.approx(np.clip(-u / (vs - vu), 100.0, 5000.0), rel=1e-9)


def test_a_damper_of_no_range_is_the_passive_car():
    # c_min = c_max: the law can only be that damper, whose RMS values are h2_rms's
    # (z < 4.5 with the simulation's standard errors)
    r = semi_active_suspension(weights=W3, c_min=1500.0, c_max=1500.0, duration=30.0,
                               n_replicates=4, seed=2)
    h2 = isd.h2_rms("passive", {"c": 1500.0}).as_dict()
    for k, want in h2.items():
        z = (r.rms[k] - want) / r.standard_error[k]
        assert abs(z) < 4.5, (k, z)


@pytest.mark.slow
def test_the_semi_active_damper_lies_between_the_passive_car_and_the_active_optimum():
    # the LQ cost is the least of every causal controller's on a Gaussian road (linear or
    # not): the clipped damper's cost with the same weights is not below it (within the
    # simulation's error), and its eq. (11) J sits between the active's and the passive's
    r = semi_active_suspension(weights=W3, duration=60.0, n_replicates=6, seed=1)
    cost = sum(W3[k] * r.ratios[k] ** 2 for k in W3)
    se = np.sqrt(sum((2 * W3[k] * r.ratios[k] * r.standard_error[k] /
                      isd.h2_rms("passive").as_dict()[k]) ** 2 for k in W3))
    assert cost > r.active.lq_cost - 4.5 * se
    assert r.active.J - 4.5 * r.J_standard_error < r.J < 3.0
    assert 0.0 < r.recovered < 1.0 + 4.5 * r.J_standard_error / (3.0 - r.active.J)


def test_semi_active_input_is_named():
    with pytest.raises(isd.ParameterError, match="c_min"):
        semi_active_suspension(weights=W3, c_min=3000.0, c_max=1000.0, duration=1.0)
    a = isd.active_suspension("passive", weights=W3, feedback="output")
    with pytest.raises(isd.ParameterError, match="active"):
        clipped_law(a)
    with pytest.raises(isd.ParameterError, match="feedback"):
        isd.SemiActive("clipped", feedback=(1.0, 2.0))
    with pytest.raises(isd.ParameterError, match="feedback"):
        isd.SemiActive("skyhook", feedback=(1.0,) * 5)
    with pytest.raises(isd.ParameterError, match="clipped"):
        isd.nonlinear_monte_carlo("series", control=isd.SemiActive("clipped",
                                                                    feedback=(0.0,) * 5))
