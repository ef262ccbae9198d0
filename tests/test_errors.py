"""Every bad parameter is named: a ParameterError (ValueError) or ParameterTypeError (TypeError)
with the parameter, the value given and what is allowed."""

import numpy as np
import pytest

import isd_control as isd
from isd_control.numerics.exact import variance_exact


@pytest.mark.parametrize("call, name, cls", [
    # booleans and complex numbers are not numbers here (p=True used to compute with 1 m)
    (lambda: isd.h2_rms("series", {"p": True}), "p", isd.ParameterTypeError),
    (lambda: isd.h2_rms("passive", {"c": False}), "c", isd.ParameterTypeError),
    (lambda: isd.h2_rms("passive", {"c": np.complex128(1000 + 1j)}), "c", isd.ParameterTypeError),
    (lambda: isd.h2_rms("passive", {"c": np.array([1000.0 + 0j])}), "c", isd.ParameterTypeError),
    (lambda: isd.h2_rms("passive", {"c": np.array([True, False])}), "c", isd.ParameterTypeError),
    # shapes: arrays that do not broadcast, ragged lists, lists of strings
    (lambda: isd.h2_rms("series", {"c": [1.0, 2.0, 3.0], "e": [0.01, 0.02]}), "params",
     isd.ParameterError),
    (lambda: isd.h2_rms("passive", {"c": [[1.0, 2.0], [3.0]]}), "c", isd.ParameterTypeError),
    (lambda: isd.h2_rms("passive", {"c": ["a", "b"]}), "c", isd.ParameterTypeError),
    (lambda: isd.h2_rms("passive", {"c": [1.0, None]}), "c", isd.ParameterTypeError),
    # the road takes single numbers
    (lambda: isd.RoadModel(v=[10, 20]), "v", isd.ParameterTypeError),
    (lambda: isd.RoadModel(gq=True), "gq", isd.ParameterTypeError),
    (lambda: isd.RoadModel(gain=["iso8608"]), "gain", isd.ParameterError),
    # options
    (lambda: isd.monte_carlo_rms("passive", duration=20.0, seed="x"), "seed",
     isd.ParameterTypeError),
    (lambda: isd.monte_carlo_rms("passive", duration=20.0, seed=-3), "seed", isd.ParameterError),
    (lambda: isd.monte_carlo_rms("passive", duration=20.0, n_replicates="3"), "n_replicates",
     isd.ParameterTypeError),
    (lambda: isd.monte_carlo_rms("passive", duration=20.0, n_replicates=1), "n_replicates",
     isd.ParameterError),
    (lambda: isd.simulate(["passive"], duration=20.0, n_replicates=2.5), "n_replicates",
     isd.ParameterTypeError),
    (lambda: isd.sweep("passive", c=[1.0, 2.0], chunk_size="a"), "chunk_size",
     isd.ParameterTypeError),
    (lambda: isd.sweep("passive", c=[1.0, 2.0], chunk_size=0), "chunk_size", isd.ParameterError),
    (lambda: isd.sweep("passive", c=[1.0, 2.0], store=3), "store", isd.ParameterTypeError),
    (lambda: isd.h2_rms("passive", method="control", lyap_method="foo"), "lyap_method",
     isd.ParameterError),
    (lambda: isd.h2_rms("passive", method=1), "method", isd.ParameterError),
    (lambda: isd.optimize("series", stall_generations=0), "stall_generations",
     isd.ParameterError),
    (lambda: isd.optimize("series", seed=2**40), "seed", isd.ParameterError),
    (lambda: isd.optimize("passive"), "layout", isd.ParameterError),
    # values out of the representable range
    (lambda: isd.h2_rms("series", {"e": 1e200}), "e", isd.ParameterError),
    (lambda: isd.h2_rms("series", {"p": 1e-300}), "p", isd.ParameterError),
    (lambda: isd.h2_rms("passive", {"c": 1e308}), "c", isd.ParameterError),
    (lambda: isd.h2_rms("passive", {"ms": 1e-262}), "ms", isd.ParameterError),
    # within the range each, but their products overflow float64
    (lambda: isd.h2_rms(isd.QuarterCar(isd.parallel(isd.Spring(), isd.Damper(), isd.series(
        isd.Inerter("b1"), isd.Inerter("b2"), isd.Damper("c2")))),
        {"b1": 1e99, "b2": 1e99, "c2": 1e99, "ms": 1e99, "mu": 1e99}), "params", isd.ParameterError),
    (lambda: isd.inertance(np.array([0.01, 1e200]), 0.01), "e", isd.ParameterError),
    # frequency peaks' options
    (lambda: isd.frequency_peaks("passive", f_min=20.0), "f_min", isd.ParameterError),
    (lambda: isd.frequency_peaks("passive", f_max=2.0), "f_max", isd.ParameterError),
    (lambda: isd.frequency_peaks("passive", f_min=-1.0), "f_min", isd.ParameterError),
    (lambda: isd.frequency_peaks("passive", n_grid=3), "n_grid", isd.ParameterError),
    (lambda: isd.frequency_peaks("passive", n_grid=100.5), "n_grid", isd.ParameterTypeError),
])
def test_bad_input_is_named(call, name, cls):
    assert_named(call, name, cls)


def assert_named(call, name, cls):
    with pytest.raises(cls) as info:
        call()
    assert info.value.name == name, str(info.value)
    assert f"parameter {name!r} = " in str(info.value)


def _b():
    return isd.strut_loads("series")["b"]


# issue 22 (11, 12): each was accepted silently (or ran out of memory) in 0.3.0
@pytest.mark.parametrize("call, name, cls", [
    # flags are booleans: "no" was taken as True
    (lambda: isd.frequency_response("passive", hz="no"), "hz", isd.ParameterTypeError),
    (lambda: isd.frequency_response("passive", hz=1), "hz", isd.ParameterTypeError),
    (lambda: isd.frequency_response(isd.HalfCar("passive", "passive"), hz="yes"), "hz",
     isd.ParameterTypeError),
    (lambda: variance_exact(isd.as_car("passive"), isd.as_car("passive").resolve(),
                            cancel="no"), "cancel", isd.ParameterTypeError),
    (lambda: isd.sweep("passive", c=[1e3, 2e3], progress="no"), "progress",
     isd.ParameterTypeError),
    (lambda: isd.optimize("series", certify_result="no"), "certify_result",
     isd.ParameterTypeError),
    (lambda: isd.register_layout("passive", isd.parallel(isd.Spring(), isd.Damper()),
                                 replace="yes"), "replace", isd.ParameterTypeError),
    (lambda: isd.gain_plot(["passive"], hz="no"), "hz", isd.ParameterTypeError),
    (lambda: isd.gain_plot(["passive"], logy=0), "logy", isd.ParameterTypeError),
    (lambda: isd.network_plot(isd.get_layout("series").strut, terminals="no"), "terminals",
     isd.ParameterTypeError),
    # a strut parameter may not take a car parameter's value
    (lambda: isd.QuarterCar(isd.parallel(isd.Spring("ms"), isd.Damper())), "strut",
     isd.ParameterError),
    (lambda: isd.QuarterCar(isd.parallel(isd.Spring(), isd.Damper("e"), isd.Inerter()),
                            eccentric="b"), "strut", isd.ParameterError),
    # two designs of one label were one
    (lambda: isd.simulate(["passive", ("passive", "series")], duration=5.0), "designs",
     isd.ParameterError),
    # goals and optimizer options
    (lambda: isd.Goal(weights=(1, float("nan"), 1)), "weights", isd.ParameterError),
    (lambda: isd.Goal(weights=(1, -1, 1), kind="weighted"), "weights", isd.ParameterError),
    (lambda: isd.Goal(weights=(True, 1, 1)), "weights", isd.ParameterTypeError),
    (lambda: isd.Goal(weights=(1, 1)), "weights", isd.ParameterTypeError),
    (lambda: isd.Goal(kind="nope"), "kind", isd.ParameterError),
    (lambda: isd.Goal(kind="constrained", index="comfort"), "index", isd.ParameterError),
    (lambda: isd.optimize("series", tol=float("nan")), "tol", isd.ParameterError),
    (lambda: isd.optimize("series", tol=-1.0), "tol", isd.ParameterError),
    # sweep axes take real numbers only: c=True became 1, 1000+1j lost its imaginary part
    (lambda: isd.sweep("passive", c=True), "c", isd.ParameterTypeError),
    (lambda: isd.sweep("passive", c=[True, False]), "c", isd.ParameterTypeError),
    (lambda: isd.sweep("passive", c="1000"), "c", isd.ParameterTypeError),
    (lambda: isd.sweep("passive", c=[1000 + 1j]), "c", isd.ParameterTypeError),
    (lambda: isd.sweep("passive", v=[20.0, float("nan")]), "v", isd.ParameterError),
    (lambda: _b().exceedance_rate(float("nan")), "speed", isd.ParameterError),
    (lambda: _b().exceedance_rate(-1.0), "speed", isd.ParameterError),
    # sizes checked before allocating (n_grid=10**9 was killed by the OOM killer)
    (lambda: isd.frequency_peaks("passive", n_grid=10**9), "n_grid", isd.ParameterError),
    (lambda: isd.optimize("series", pop_size=10**11), "pop_size", isd.ParameterError),
    (lambda: isd.simulate(["passive"], duration=1e7, dt=1e-4), "duration", isd.ParameterError),
])
def test_what_was_silently_accepted_is_named(call, name, cls):
    assert_named(call, name, cls)


def test_what_the_new_checks_still_accept():
    # the limiting cases of the checks above: numpy booleans are flags, a repeated road
    # value is two equal points, array loads have a repr
    a = isd.frequency_response("passive", omega=[1.0, 2.0], hz=np.bool_(True))
    b = isd.frequency_response("passive", omega=[1.0, 2.0], hz=True)
    np.testing.assert_array_equal(a.gain["body_acceleration"], b.gain["body_acceleration"])
    res = isd.sweep("series", None, v=[20.0, 20.0, 25.0])
    at25 = isd.h2_rms("series", road=isd.RoadModel(v=25.0)).body_acceleration
    ba = res["body_acceleration"]
    assert ba[0] == ba[1] == isd.h2_rms("series").body_acceleration and ba[2] == at25
    text = repr(isd.strut_loads("series", {"c": np.array([1000.0, 1500.0])}))
    assert "array(2,) N" in text
    assert isd.Goal(kind="weighted", weights=(0, 0, 2)).weights == (0.0, 0.0, 2.0)


def test_the_value_shown_is_the_value_given():
    # no placeholder words in the value slot
    t = [0.0, 1.0, 3.0]
    with pytest.raises(isd.ParameterError) as info:
        isd.road_response("passive", None, t, [0.0, 0.0, 0.0])
    assert info.value.name == "t" and "spacing" not in repr(info.value.value)
    np.testing.assert_array_equal(info.value.value, t)
    with pytest.raises(isd.ParameterError) as info:
        isd.sweep("passive", zeta=[1.0, 2.0])
    assert info.value.name == "zeta" and info.value.value == [1.0, 2.0]


def test_errors_are_value_and_type_errors():
    assert issubclass(isd.ParameterError, ValueError)
    assert issubclass(isd.ParameterTypeError, TypeError)


@pytest.mark.bitwise
def test_integer_and_float_numpy_scalars_are_numbers():
    ref = isd.h2_rms("passive", {"c": 1000.0}).as_array()
    for c in (1000, np.int64(1000), np.float32(1000.0), np.array(1000.0)):
        np.testing.assert_array_equal(isd.h2_rms("passive", {"c": c}).as_array(), ref)


@pytest.mark.parametrize("call, name", [
    # issue 40's cases that were raw exceptions (IndexError, TypeError, ValueError,
    # OverflowError) or silent NaN: each now a named error naming the parameter
    (lambda: isd.h2_rms(isd.HalfCar("passive", "passive"), {"c": np.array([])}), "c"),
    (lambda: isd.h2_rms(isd.FullCar("passive", "passive"), {"c": []}), "c"),
    (lambda: isd.h2_rms(isd.HalfCar("passive", "passive"), {"ms": 1000 + 1j}), "ms"),
    (lambda: isd.h2_rms(isd.HalfCar("passive", "passive"), {"c": [[1000.0, 2.0], [3.0]]}), "c"),
    (lambda: isd.positive_real(([1e308, 1e308], [1e-308, 1.0])), "Y"),
    (lambda: isd.nonlinear_monte_carlo("series", duration=1e-4, dt=1e-3, n_replicates=2),
     "duration"),
    (lambda: isd.erosion_study(friction="12", monte_carlo=False), "friction"),
    # budgets checked before any work (each was a raw MemoryError or ran without end)
    (lambda: isd.optimize_positive_real(starts=10**9), "starts"),
    (lambda: isd.optimize_positive_real(popsize=10**9), "popsize"),
    (lambda: isd.optimize_positive_real(maxiter=10**9), "maxiter"),
    (lambda: isd.simplest_realization("1000/s + 500", starts=10**9), "starts"),
    (lambda: isd.nonlinear_monte_carlo("series", dt=1e-9), "duration"),
    (lambda: isd.nonlinear_monte_carlo("series", duration=1e12), "duration"),
    (lambda: isd.nonlinear_monte_carlo("series", n_replicates=10**9), "duration"),
    (lambda: isd.nonlinear_monte_carlo("series", {"c": []}, duration=2.0), "c"),
    (lambda: isd.nonlinear_monte_carlo("series", {"b": 0.0}, duration=2.0), "b"),
    # road speeds and coherences the numerics cannot honour (LinAlgError, inf, NaN before)
    (lambda: isd.monte_carlo_rms("series", road=isd.RoadModel(v=1e6), duration=10.0), "v"),
    (lambda: isd.h2_rms(isd.HalfCar("series", "series"), road=isd.RoadModel(v=1e300)), "v"),
    (lambda: isd.TwoTrackRoad(isd.RoadModel(), 1e300), "coherence"),
    # found by the keyword fuzz's new vehicle entries: a raw "truth value of an array"
    (lambda: isd.HalfCar("passive", "series", name=np.array([1.0, 2.0])), "name"),
    (lambda: isd.FullCar("passive", "series", name=np.array([1.0, 2.0])), "name"),
])
def test_issue_40_inputs_are_named_errors(call, name):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError)) as err:
        call()
    assert err.value.name == name


BIG = {"c": np.linspace(1e3, 2e3, 10**4)[:, None], "e": np.linspace(0.01, 0.05, 10**4)[None, :]}


@pytest.mark.parametrize("call", [
    lambda: isd.h2_rms("series", BIG),
    lambda: isd.h2_rms(isd.HalfCar("series", "series"), {"c": BIG["c"], "b": BIG["e"] * 1e3}),
    lambda: isd.h2_rms(isd.FullCar("series", "series"), {"c": BIG["c"], "b": BIG["e"] * 1e3}),
    lambda: isd.strut_loads("series", BIG),
    lambda: isd.frequency_response("series", BIG),
    lambda: isd.frequency_response(isd.HalfCar("series", "series"),
                                   {"c": BIG["c"], "b": BIG["e"] * 1e3}),
])
def test_a_batch_beyond_memory_is_refused_before_any_work(call):
    # 10^8 designs from two broadcast axes of 10^4 (a 160 kB input): refused up front, as
    # sweep refuses the same grid, naming the shapes given (they ran for minutes before)
    import time
    t0 = time.perf_counter()
    with pytest.raises(isd.ParameterError, match="MAX_IN_MEMORY_BYTES") as err:
        call()
    assert err.value.name == "params" and time.perf_counter() - t0 < 2.0


def test_the_limits_are_named_constants_and_a_value_at_them_runs():
    from isd_control.errors import MAX_STARTS
    from isd_control.models.road import MAX_CORNER_WAVENUMBER, MAX_SPEED
    # at the limits, a value (finite): the coherence's corner at its limit is the coherent
    # road to 1e-5 (the difference process's share: (omega / b)^2 over the band)
    coherent = isd.h2_rms(isd.FullCar("passive", "passive"),
                          road=isd.TwoTrackRoad(isd.RoadModel(), "coherent")).as_array()
    corner = isd.h2_rms(isd.FullCar("passive", "passive"),
                        road=isd.TwoTrackRoad(isd.RoadModel(), MAX_CORNER_WAVENUMBER)).as_array()
    np.testing.assert_allclose(corner[:2], coherent[:2], rtol=1e-5)
    fast = isd.h2_rms(isd.HalfCar("series", "series"), road=isd.RoadModel(v=MAX_SPEED))
    assert np.all(np.isfinite(fast.as_array()))
    assert MAX_STARTS == 10**4


def test_a_tiny_damper_is_finite_on_every_route_as_its_limit_says():
    # c -> 0: the variance grows as 1/c (the undamped resonance's peak), so RMS(1e-60) /
    # RMS(1e-20) = 1e20 exactly in the limit; every route was inf at 1e-60 (the exact one
    # rounded the damper's terms away at 60 digits)
    for method in ("fast", "exact"):
        a = isd.h2_rms("passive", {"c": 1e-60}, method=method).as_array()
        b = isd.h2_rms("passive", {"c": 1e-20}, method=method).as_array()
        np.testing.assert_allclose(a / b, 1e20, rtol=1e-9)


def test_a_bound_against_an_unbounded_passive_reference_is_refused(monkeypatch):
    # every ratio to an infinite reference is 0: "a strut infinitely better than passive";
    # refused by name (the reference made unbounded here by its route)
    import isd_control.optimization.bound as bound

    class Unbounded:
        def as_array(self):
            return np.array([np.inf, 0.01, 900.0])

    monkeypatch.setattr(bound, "h2_rms", lambda *a, **k: Unbounded())
    with pytest.raises(isd.ParameterError, match="passive reference"):
        isd.optimize_positive_real(degree=1, starts=1, maxiter=5)


def test_the_command_line_names_the_option_it_was_given(capsys):
    from isd_control.cli import main
    for argv, option in ((["nonlinear", "series", "--control", "skyhook", "--control-gain", "-1",
                           "--duration", "2"], "--control-gain"),
                         (["mc", "series", "--speed", "1e6"], "--speed")):
        assert main(argv) == 2
        assert f"option {option} = " in capsys.readouterr().err
