"""The ladder: its rungs against each other (what each class contains) and by their own
routes."""

import json

import pytest

import isd_control as isd
from isd_control.optimization.ladder import ladder


@pytest.fixture(scope="module")
def quick():
    return ladder(quick=True)


def test_each_rung_is_its_own_route_recomputed(quick):
    # the passive and layout rungs by h2_rms here; the ratios' sum is eq. (11)'s J
    passive = isd.h2_rms("passive").as_dict()
    assert quick.rungs[0].J == 3.0 and all(v == 1.0 for v in quick.rungs[0].ratios.values())
    series = isd.h2_rms("series").as_dict()
    r = quick["series layout (its defaults)"]
    assert r.J == pytest.approx(sum(series[k] / passive[k] for k in isd.OUTPUTS), rel=1e-12)
    # the parallel layout at its defaults breaks a constraint: punished, and said so
    assert not quick["parallel layout (its defaults)"].feasible
    for rung in quick.rungs:
        if rung.feasible:
            assert rung.J == pytest.approx(sum(rung.ratios.values()), rel=1e-12)
        for k, v in rung.ratios.items():
            assert v == pytest.approx(rung.rms[k] / passive[k], rel=1e-12)


def test_each_class_contains_the_one_below_it(quick):
    # the degree-1 positive-real class holds the two-element structure k ∥ (b — c): the
    # bound is not above it; full state is not above output feedback (it can emulate the
    # observer); preview is not above no preview; the clipped damper is a causal
    # controller of the full state, not below it (4.5 standard errors); every rung is
    # below the passive car
    J = {r.kind + ":" + r.name: r for r in quick.rungs}
    atlas = next(r for r in quick.rungs if r.kind == "atlas")
    bound = next(r for r in quick.rungs if r.kind == "bound")
    semi = next(r for r in quick.rungs if r.kind == "semi-active")
    out, state, preview = [r for r in quick.rungs if r.kind == "active"]
    assert bound.J <= atlas.J * (1 + 1e-9)
    assert state.J <= out.J * (1 + 1e-9) and preview.J < state.J
    assert semi.J > state.J - 4.5 * semi.J_standard_error
    assert all(r.J < 3.0 for r in J.values() if r.feasible and r.kind != "passive")
    # the actuator's force and power on the active rungs only
    assert all((r.force_rms is None) == (r.kind != "active") for r in quick.rungs)
    assert all(r.force_rms > 0 for r in (out, state, preview))


def test_the_ladder_renders_and_its_rows_are_plain(quick):
    rows = quick.rows()
    json.dumps(rows)                                 # plain numbers, strings and None
    table = isd.ladder_table(quick)
    assert table.count("\n") == len(quick.rungs) + 2 and "infeasible" in table
    fig, ax = isd.ladder_plot(quick)
    assert len(ax.patches) == len(quick.rungs)
    import matplotlib.pyplot as plt
    plt.close(fig)


@pytest.mark.parametrize("kwargs, name", [
    ({"params": {"c": 1000.0}}, "params"), ({"road": "C"}, "road"),
    ({"degrees": [4]}, "degrees[0]"), ({"degrees": []}, "degrees"), ({"degrees": "1"}, "degrees"),
    ({"atlas_elements": 0}, "atlas_elements"), ({"atlas_elements": 2.5}, "atlas_elements"),
    ({"preview": -1.0}, "preview"), ({"preview": [0.1]}, "preview"),
    ({"seed": -1}, "seed"), ({"quick": "yes"}, "quick"), ({"bound": 3}, "bound"),
    ({"semi_active": [1]}, "semi_active"), ({"objective": "comfort"}, "objective"),
    ({"kinds": ["bogus"]}, "kinds"), ({"kinds": "active"}, "kinds"),
])
def test_ladder_input_is_named_before_any_work(kwargs, name):
    # each refused at once (the ladder is minutes): the parameter named
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError)) as err:
        ladder(**{"quick": True, **kwargs})
    assert err.value.name == name


def test_active_weight_starts_are_named():
    with pytest.raises(isd.ParameterError, match="weight_starts"):
        isd.active_suspension("passive", weight_starts=(20.0,))
    with pytest.raises(isd.ParameterTypeError, match="weight_starts"):
        isd.active_suspension("passive", weight_starts=())
