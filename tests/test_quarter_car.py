"""The quarter car: minimal order, and agreement with the paper's equations of motion."""

import numpy as np
import pytest

import isd_control as isd
from isd_control import Damper, Inerter, Spring, parallel, series

TABLE1 = dict(ms=320.0, mu=45.0, k=22000.0, kt=190000.0)   # paper Table 1


@pytest.mark.parametrize("layout, with_road, without_road", [
    ("passive", 5, 4), ("series", 6, 5), ("parallel", 5, 4),
])
def test_minimal_order(layout, with_road, without_road):
    car = isd.get_layout(layout)
    sys = car.system()
    assert sys.nstates == with_road
    assert car.system(input="displacement").nstates == without_road
    # minimal: controllable and observable
    import control
    assert np.linalg.matrix_rank(control.ctrb(sys.A, sys.B)) == with_road
    assert np.linalg.matrix_rank(control.obsv(sys.A, sys.C)) == with_road
    assert sys.noutputs == 3 and sys.ninputs == 1


def _paper_state_space(layout, c, b, road):
    """Hand-built from the paper's equations of motion (6) and (9), no network algebra.

    Coordinates q = (zs, zu[, zb]) with M q'' + C q' + K q = f zr; for the series
    layout zb (the inerter-damper junction) enters only through its velocity.
    """
    ms, mu, k, kt = (TABLE1[x] for x in ("ms", "mu", "k", "kt"))
    if layout == "series":      # eq. (3)-(5)
        M = np.array([[ms + b, 0, -b], [0, mu, 0], [-b, 0, b]])
        C = np.array([[0, 0, 0], [0, c, -c], [0, -c, c]])
        K = np.array([[k, -k, 0], [-k, k + kt, 0], [0, 0, 0]])
    else:                       # eq. (7)-(8); b = 0 is the passive car
        M = np.array([[ms + b, -b], [-b, mu + b]])
        C = np.array([[c, -c], [-c, c]])
        K = np.array([[k, -k], [-k, k + kt]])
    n = M.shape[0]
    f = np.zeros(n)
    f[1] = kt
    Mi = np.linalg.inv(M)
    # state x = (zs, zu, q', zr): positions of zs, zu only
    npos = 2
    A = np.zeros((npos + n + 1, npos + n + 1))
    A[:npos, npos:npos + 2] = np.eye(2)
    A[npos:npos + n, :npos] = -Mi @ K[:, :npos]
    A[npos:npos + n, npos:npos + n] = -Mi @ C
    A[npos:npos + n, -1] = Mi @ f
    A[-1, -1] = -road.pole
    B = np.zeros((A.shape[0], 1))
    B[-1, 0] = road.noise_gain
    Cout = np.zeros((3, A.shape[0]))
    Cout[0] = A[npos]                           # body acceleration zs''
    Cout[1, 0], Cout[1, 1] = 1.0, -1.0          # zs - zu
    Cout[2, 1], Cout[2, -1] = kt, -kt           # kt (zu - zr)
    return A, B, Cout


@pytest.mark.parametrize("layout, params", [
    ("passive", {"c": 1000.0}),
    ("series", {"e": 0.046, "c": 1317.0, "p": 0.015}),
    ("parallel", {"e": 0.0064, "c": 1959.0, "p": 0.026}),
    ("series", {"b": 50.0, "c": 300.0}),
    ("parallel", {"b": 900.0, "c": 3500.0}),
])
def test_network_model_equals_the_papers_equations(layout, params):
    road = isd.RoadModel()
    car = isd.get_layout(layout)
    vals = car.resolve(params)
    b = float(vals.get("b", 0.0))
    A, B, C = _paper_state_space(layout, float(vals["c"]), b, road)
    sys = car.system(params, road)
    # same frequency response at a few frequencies (rad/s)
    for w in [0.5, 7.0, 60.0, 400.0]:
        s = 1j * w
        direct = C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B)
        np.testing.assert_allclose(sys(s)[:, 0], direct[:, 0], rtol=1e-10)
    # and the same variances (Lyapunov on the hand-built matrices)
    var_direct = isd.h2_variance_statespace(A, B, C, lyap_method="scipy")
    r = isd.h2_rms(car, params, road)
    np.testing.assert_allclose(r.as_array() ** 2, var_direct, rtol=1e-9)


def test_user_network_gets_a_minimal_system():
    # spring k parallel [spring k2 series damper c] (a relaxation strut)
    net = parallel(Spring(), series(Spring("k2"), Damper()))
    car = isd.QuarterCar(net, {"k2": 60000.0})
    assert car.system().nstates == 4 + 1 + 1     # masses + strut internal state + road
    r = isd.h2_rms(car, {"c": 2000.0})
    assert np.all(np.isfinite(r.as_array()))


def test_transfer_functions_are_coprime_and_consistent_with_system():
    car = isd.get_layout("series")
    tfs = car.transfer_functions()
    sys = car.system(input="displacement")
    for i, name in enumerate(isd.OUTPUTS):
        G = tfs[name]
        assert G.den[0][0].size - 1 == 5
        for w in [1.0, 10.0, 70.0]:
            assert complex(G(1j * w)) == pytest.approx(complex(sys(1j * w)[i, 0]), rel=1e-10)


def test_static_gains_are_physical():
    # A constant road lift: the car follows it rigidly, so working space and tire
    # load return to zero (zero at s = 0) and the body follows 1:1.
    for layout in ("passive", "series", "parallel"):
        tfs = isd.get_layout(layout).transfer_functions()
        assert abs(complex(tfs["suspension_working_space"](1e-9j))) < 1e-12
        assert abs(complex(tfs["dynamic_tire_load"](1e-9j))) < 1e-6
        # body displacement = body acceleration / s^2 -> 1
        assert complex(tfs["body_acceleration"](1e-4j)) / (1e-4j) ** 2 == pytest.approx(1.0, rel=1e-6)


@pytest.mark.parametrize("params, name", [
    ({"ms": -320.0}, "ms"), ({"mu": 0.0}, "mu"), ({"kt": 0.0}, "kt"), ({"k": 0.0}, "k"),
    ({"k": -5.0}, "k"), ({"c": -1.0}, "c"), ({"p": 0.0}, "p"), ({"e": -0.01}, "e"),
    ({"c": float("nan")}, "c"), ({"ms": float("inf")}, "ms"), ({"m": 0.0}, "m"),
    ({"q": 1.0}, "q"), ({"b": 400.0, "e": 0.01}, "b"), ({"b": 400.0, "p": 0.01}, "b"),
    ({"e": np.array([0.01, np.nan])}, "e"),
])
def test_bad_parameters_name_the_parameter(params, name):
    with pytest.raises(isd.ParameterError) as err:
        isd.h2_rms("series", params)
    assert err.value.name == name
    assert repr(name) in str(err.value)
    assert isinstance(err.value, ValueError)


def test_bad_types_and_layouts():
    with pytest.raises(isd.ParameterTypeError, match="'c'"):
        isd.h2_rms("passive", {"c": "abc"})
    with pytest.raises(isd.ParameterError, match="unknown layout"):
        isd.h2_rms("hydraulic", {})
    with pytest.raises(isd.ParameterError, match="'e'"):
        isd.h2_rms("passive", {"e": 0.01})          # passive car has no inerter
    with pytest.raises(isd.ParameterTypeError, match="layout"):
        isd.h2_rms(42)
    with pytest.raises(isd.ParameterError, match="method"):
        isd.h2_rms("passive", method="matlab")


def test_user_layout_needs_its_own_parameters():
    car = isd.QuarterCar(parallel(Spring(), Damper("c2")))
    with pytest.raises(isd.ParameterError, match="'c2'"):
        isd.h2_rms(car)
    assert np.isfinite(isd.h2_rms(car, {"c2": 900.0}).body_acceleration)


def test_registry_registers_and_unregisters():
    assert "test_tmd" not in isd.LAYOUTS
    car = isd.register_layout("test_tmd", parallel(Spring(), Damper(), Inerter(10.0)))
    assert isd.get_layout("test_tmd") is car
    assert isd.h2_rms("test_tmd").as_array().tolist() == isd.h2_rms(car).as_array().tolist()
    with pytest.raises(isd.ParameterError, match="already registered"):
        isd.register_layout("test_tmd", parallel(Spring(), Damper()))
    isd.unregister_layout("test_tmd")
    with pytest.raises(isd.ParameterError, match="'layout'"):
        isd.get_layout("test_tmd")
    with pytest.raises(isd.ParameterError, match="built-in"):
        isd.unregister_layout("series")


@pytest.mark.bitwise
def test_eccentric_inerter_is_declared_by_the_layout():
    net = parallel(Spring(), Damper(), Inerter())
    # undeclared: b is an ordinary parameter, e and p are unknown
    plain = isd.QuarterCar(net, {"b": 300.0})
    assert "e" not in plain.parameter_names
    with pytest.raises(isd.ParameterError, match="'e'"):
        isd.h2_rms(plain, {"e": 0.01, "p": 0.01})
    # declared: e, p give b by eq. (2), the same car as b given directly
    ecc = isd.QuarterCar(net, eccentric="b")
    b = isd.inertance(0.02, 0.012)
    np.testing.assert_array_equal(isd.h2_rms(ecc, {"e": 0.02, "p": 0.012}).as_array(),
                                  isd.h2_rms(plain, {"b": b}).as_array())
    with pytest.raises(isd.ParameterError, match="not both"):
        isd.h2_rms(ecc, {"b": 100.0, "e": 0.02, "p": 0.012})


@pytest.mark.bitwise
def test_an_inerter_named_otherwise_and_two_eccentric_inerters():
    # one eccentric inerter named "bx": its geometry keeps the paper's names e, p, m, r
    one = isd.QuarterCar(parallel(Spring(), series(Inerter("bx"), Damper())), eccentric="bx")
    assert one.geometry == {"bx": ("e", "p", "m", "r")}
    b = isd.inertance(0.05, 0.02)
    np.testing.assert_array_equal(isd.h2_rms(one, {"e": 0.05, "p": 0.02}).as_array(),
                                  isd.h2_rms(one, {"bx": b}).as_array())
    # two: each has its own e_<name>, p_<name> (m_<name>, r_<name> default to Table 1)
    net = parallel(Spring(), series(Inerter("b1"), Damper("c1")), Inerter("b2"))
    two = isd.QuarterCar(net, {"c1": 1500.0}, eccentric=("b1", "b2"))
    assert two.geometry["b2"] == ("e_b2", "p_b2", "m_b2", "r_b2")
    geo = {"e_b1": 0.04, "p_b1": 0.015, "e_b2": 0.0, "p_b2": 0.03, "m_b2": 0.2}
    direct = {"b1": isd.inertance(0.04, 0.015), "b2": isd.inertance(0.0, 0.03, m=0.2)}
    vals = two.resolve(geo)
    assert vals["b1"] == direct["b1"] and vals["b2"] == direct["b2"]
    np.testing.assert_array_equal(isd.h2_rms(two, geo).as_array(),
                                  isd.h2_rms(two, direct).as_array())
    with pytest.raises(isd.ParameterError, match="'e_b1'"):
        isd.h2_rms(two, {"p_b1": 0.01, "e_b2": 0.0, "p_b2": 0.03})
    with pytest.raises(isd.ParameterError, match="'e'"):       # no shared e with two inerters
        isd.h2_rms(two, {"e": 0.01, **geo})


@pytest.mark.parametrize("eccentric", ["c", "zz", ("b", "b")])
def test_eccentric_must_name_an_inerter(eccentric):
    with pytest.raises(isd.ParameterError, match="'eccentric'"):
        isd.QuarterCar(parallel(Spring(), Damper(), Inerter()), eccentric=eccentric)


def test_resolve_of_plain_floats_is_the_general_route():
    # resolve() takes a prepared route for a dict of plain floats; any other mapping takes the
    # general one: both give the same values, bit for bit, and the same errors
    from types import MappingProxyType
    import isd_control as isd
    rng = np.random.default_rng(3)
    cases = [{}, {"c": 1200.0}, {"b": 300.0}, {"e": 0.05, "p": 0.02}, {"e": 0.0, "p": 0.01},
             {"ms": 300.0, "k": 20000.0, "c": 0.0}, {"m": 2.0, "r": 0.05, "e": 0.03, "p": 0.02}]
    cases += [{"c": float(c), "e": float(e), "p": float(p)}
              for c, e, p in zip(rng.uniform(0, 4000, 20), rng.uniform(0, 0.1, 20),
                                 rng.uniform(0.005, 0.03, 20))]
    for layout in ("passive", "series", "parallel"):
        car = isd.get_layout(layout)
        for p in cases:
            p = {k: v for k, v in p.items() if k in car.parameter_names}
            fast, general = car.resolve(p), car.resolve(MappingProxyType(p))
            assert fast == general and list(fast) == list(general)
            assert all(type(v) is float for v in fast.values())
    car = isd.get_layout("series")
    for bad in ({"c": -1.0}, {"b": 100.0, "e": 0.01}, {"x": 1.0}, {"p": 0.0}, {"c": float("nan")},
                {"ms": 1e200}, {"c": 1}):
        errors = []
        for mapping in (dict(bad), MappingProxyType(dict(bad))):
            try:
                errors.append(repr(car.resolve(mapping)))
            except (isd.ParameterError, isd.ParameterTypeError) as err:
                errors.append(f"{type(err).__name__}: {err}")
        assert errors[0] == errors[1], bad


@pytest.mark.bitwise
def test_a_used_car_pickles_without_its_caches():
    # compiled evaluators and prepared plans are kept beside the car (isd_control._cache),
    # not in it: use adds nothing to its __dict__ (its fields and the constants derived at
    # construction), and it pickles (multiprocessing, Dask) with the same results
    import pickle
    from isd_control import Damper, Inerter, Spring, parallel, series
    car = isd.QuarterCar(parallel(Spring(), series(Inerter(), Damper())), {"b": 300.0},
                         name="used", eccentric="b")
    p = {"e": 0.05, "p": 0.02, "c": 900.0}
    batch = {"c": np.linspace(500.0, 2000.0, 100), "e": 0.05, "p": 0.02}
    before = [isd.h2_rms(car, p).as_array(), isd.h2_rms(car, batch).as_array(),
              isd.h2_rms(car, p, weighting="Wk").as_array()]
    isd.frequency_response(car, p)
    import dataclasses
    fresh = isd.QuarterCar(car.strut, car.defaults, name="used", eccentric="b")
    assert set(vars(car)) == set(vars(fresh))
    assert set(vars(car)) - {f.name for f in dataclasses.fields(car)} == \
        {"geometry", "parameter_names", "base_values"}
    assert not hasattr(isd.QuarterCar, "__getstate__") or \
        isd.QuarterCar.__getstate__ is object.__getstate__
    copy = pickle.loads(pickle.dumps(car))
    assert copy == car and copy.geometry == car.geometry
    after = [isd.h2_rms(copy, p).as_array(), isd.h2_rms(copy, batch).as_array(),
             isd.h2_rms(copy, p, weighting="Wk").as_array()]
    for a, b in zip(before, after):
        np.testing.assert_array_equal(a, b)
