"""The interactive explorer: driven without a browser, its read-outs against h2_rms."""

import numpy as np
import pytest

import isd_control as isd
from isd_control.app.explore import default_variables, explorer_gains, explorer_state

pytest.importorskip("ipywidgets")


def _move(ex, **values):
    for k, v in values.items():
        ex.sliders[k].value = v                 # what a slider move does in the browser


@pytest.mark.parametrize("layout, moves", [
    ("series", {"e": 0.03, "c": 1800.0, "p": 0.02}),
    ("parallel", {"c": 2500.0}),
    ("passive", {"c": 700.0}),
])
def test_the_readouts_are_h2_rms_at_the_sliders(layout, moves):
    ex = isd.explore(layout, plot=False)
    _move(ex, **moves)
    design = ex.design
    assert {k: design[k] for k in moves} == pytest.approx(moves, rel=1e-12)
    # independent of the explorer: h2_rms of the design and of the passive car, eq. (11)
    r = isd.h2_rms(layout, design).as_dict()
    p = isd.h2_rms("passive").as_dict()
    assert ex.state.rms == pytest.approx(r, rel=1e-14)
    ratios = {k: r[k] / p[k] for k in r}
    assert ex.state.ratios == pytest.approx(ratios, rel=1e-14)
    J = sum(ratios.values()) + (100.0 if max(ratios.values()) > 1.0 + 1e-9 else 0.0)
    assert ex.state.objective == pytest.approx(J, rel=1e-12)
    assert ex.state.feasible == (max(ratios.values()) <= 1.0 + 1e-9)
    # the read-out shows these numbers
    assert f"{r['body_acceleration']:.5g}" in ex.readout.value


def test_the_weighted_readout_and_the_copied_design():
    ex = isd.explore("series", {"c": 1317.0}, weighting="Wk", plot=False)
    _move(ex, e=0.046, p=0.015)
    aw = isd.h2_rms("series", ex.design, weighting="Wk").body_acceleration
    assert ex.state.weighted == pytest.approx(aw, rel=1e-14)
    ex.widget.children[2].children[0].click()            # the copy button
    copied = eval(ex.design_text.value)                   # a Python dict literal
    assert copied == pytest.approx(ex.design, rel=1e-5)


def test_any_network_gets_log_sliders_where_its_range_spans_decades():
    strut = isd.parallel(isd.Spring("k"), isd.series(isd.Spring("k1"), isd.Damper("c")))
    ex = isd.explore(strut, plot=False)
    assert set(ex.sliders) == {"k1", "c"}                 # the main spring is the vehicle's
    assert type(ex.sliders["k1"]).__name__ == "FloatLogSlider"
    assert type(ex.sliders["c"]).__name__ == "FloatSlider"
    _move(ex, k1=3.0e4, c=1500.0)
    assert ex.state.rms == pytest.approx(
        isd.h2_rms(isd.QuarterCar(strut), {"k1": 3.0e4, "c": 1500.0}).as_dict(), rel=1e-14)


def test_the_eccentric_inerter_by_its_geometry_or_its_inertance():
    by_b = isd.explore("series", by="inertance", plot=False)
    assert set(by_b.sliders) == {"b", "c"}
    assert type(by_b.sliders["b"]).__name__ == "FloatLogSlider"      # 87.7 .. 9475 kg
    _move(by_b, b=isd.inertance(0.046, 0.015), c=1317.0)
    by_ep = isd.explore("series", plot=False)
    _move(by_ep, e=0.046, p=0.015, c=1317.0)
    # only b enters the dynamics: the same car either way (to the rounding of eq. 2 and the
    # slider's log steps: the b slider lands within 1e-12 of the inertance it was given)
    assert by_b.state.rms == pytest.approx(by_ep.state.rms, rel=1e-9)
    with pytest.raises(isd.ParameterError, match="'by'"):
        isd.explore("series", by="mass")


def test_the_half_car_is_explored_by_its_tied_names():
    car = isd.HalfCar("series", "series")
    assert default_variables(car) == {"b": pytest.approx(isd.UnifiedObjective("series").b_range),
                                      "c": (0.0, 4000.0)}
    ex = isd.explore(car, {"c": 1200.0}, plot=False)
    _move(ex, b=600.0)
    r = isd.h2_rms(car, {"b": 600.0, "c": 1200.0})
    assert ex.state.rms == pytest.approx(r.as_dict(), rel=1e-14)


def test_the_gains_are_the_frequency_responses():
    obj = isd.UnifiedObjective("series")
    design = {"e": 0.046, "c": 1317.0, "p": 0.015}
    f = np.array([1.0, 10.0])
    gains = explorer_gains(obj, design, f)
    fr = isd.frequency_response("series", design, f, hz=True)
    passive = isd.frequency_response("passive", None, f, hz=True)
    for k, (g, p) in gains.items():
        np.testing.assert_array_equal(g, fr.gain[k])
        np.testing.assert_array_equal(p, passive.gain[k])
    state = explorer_state(obj, design)
    assert state.design == design


def test_the_plot_is_drawn_and_redrawn():
    pytest.importorskip("matplotlib")
    ex = isd.explore("series")
    line = next(iter(ex._lines.values()))
    before = np.array(line.get_ydata())
    _move(ex, c=3000.0)
    assert not np.array_equal(before, line.get_ydata())


@pytest.mark.parametrize("call, match", [
    (lambda: isd.explore("nope"), "layout"),
    (lambda: isd.explore("series", {"x": 1.0}), "params"),
    (lambda: isd.explore("series", {"c": 1e6}), "'c'"),
    (lambda: isd.explore("series", weighting="A"), "weighting"),
])
def test_bad_input_is_a_named_error(call, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        call()


def test_without_ipywidgets_the_message_says_what_to_install(monkeypatch):
    import builtins
    real = builtins.__import__

    def no_widgets(name, *args, **kwargs):
        if name == "ipywidgets":
            raise ImportError("no ipywidgets here")
        return real(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", no_widgets)
    with pytest.raises(ModuleNotFoundError, match=r"pip install 'isd_control\[notebook\]'"):
        isd.explore("series", plot=False)
