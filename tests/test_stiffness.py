"""The literature's stiffness sweep: each optimum re-evaluated by python-control's route, the
structures' nesting respected, the improvement as the literature defines it."""

import numpy as np
import pytest

import isd_control as isd
from isd_control.app.stiffness import CONVENTIONAL, LITERATURE_CAR_FILE
from isd_control.networks.structures import enumerate_networks


def _structure(name):
    return next(s for n in range(1, 4) for s in enumerate_networks(n) if s.name == name)


@pytest.fixture(scope="module")
def study():
    return isd.stiffness_study([20e3, 60e3], structures=("k ∥ (b — c)", "k ∥ (b — (c ∥ k1))"),
                               indices=("J1", "J3"))


def test_the_default_car_is_the_scenario_file_of_the_literature(study):
    # the shipped file, read as any user's: 250 / 35 kg, 150 kN/m tire, kappa 5e-7 at 25 m/s
    # (Smith & Wang 2004), typed here from the paper
    s = isd.Envelope.from_file(LITERATURE_CAR_FILE).scenarios[0]
    assert study.scenario == s
    assert s.params == {"ms": 250.0, "mu": 35.0, "kt": 150e3}
    assert s.road == isd.RoadModel.white_velocity(5e-7, v=25.0)


def test_each_optimum_is_its_network_evaluated_by_python_control(study):
    # a second route: the optimal elements put into the structure's network, the car solved
    # by python-control's state space and control.lyap (method="control", 1e-8: its
    # cross-checked Lyapunov solution against the exact polynomial route)
    for r in study.rows:
        s = _structure(r["structure"])
        values = {**study.scenario.params, "k": r["k"], **r["params"]}
        car = isd.QuarterCar(s.strut, {}, name=s.name)
        got = getattr(isd.h2_rms(car, values, study.scenario.road, method="control"), r["output"])
        assert got == pytest.approx(r["value"], rel=1e-8), r


def test_nesting_and_the_literatures_improvement(study):
    # k ∥ (b — (c ∥ k1)) holds k ∥ (b — c) (k1 -> 0) and k ∥ (b — c) holds k ∥ c (b -> inf,
    # outside the box: so only to the box's edge), so each optimum is no worse than the one
    # it holds, up to the searches' 1e-8
    for k in study.stiffnesses:
        for index in study.indices:
            three = study.value(index, "k ∥ (b — (c ∥ k1))", k)
            two = study.value(index, "k ∥ (b — c)", k)
            conv = study.value(index, CONVENTIONAL, k)
            assert three <= two * (1 + 1e-8)
            row = next(r for r in study.rows if r["k"] == k and r["index"] == index
                       and r["structure"] == "k ∥ (b — (c ∥ k1))")
            assert row["improvement_percent"] == pytest.approx(100 * (conv - three) / conv,
                                                               rel=1e-12)
    # the independent value: J1 of k ∥ (b — (c ∥ k1)) at 60 kN/m, 1.548016 (7 digits)
    assert study.value("J1", "k ∥ (b — (c ∥ k1))", 60e3) == pytest.approx(1.548016, abs=5e-7)


def test_the_plot_has_a_line_per_structure_and_a_panel_per_index(study):
    import matplotlib.pyplot as plt
    fig, axes = isd.stiffness_plot(study)
    try:
        assert len(axes) == 2 and all(len(a.lines) == 2 for a in axes)
        xs = axes[0].lines[0].get_xdata()
        np.testing.assert_array_equal(xs, [20.0, 60.0])                  # kN/m
    finally:
        plt.close(fig)


@pytest.mark.parametrize("kwargs, match", [
    ({"stiffnesses": []}, "stiffnesses"), ({"stiffnesses": [-1.0]}, "stiffnesses"),
    ({"stiffnesses": [1e4], "indices": ("J2",)}, "indices"),
    ({"stiffnesses": [1e4], "structures": ("k ∥ z",)}, "structures"),
    ({"stiffnesses": [1e4], "scenario": "car.yaml"}, "path"),
])
def test_bad_input_is_a_named_error(kwargs, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        isd.stiffness_study(**kwargs)
