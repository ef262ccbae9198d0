"""Mechanical network algebra: admittances, mechanical series, cancellation."""

import control
import numpy as np
import pytest

import isd_control as isd
from isd_control import Damper, Inerter, Spring, parallel, series


def _eval(Y, s):
    return np.polyval(Y.num[0][0], s) / np.polyval(Y.den[0][0], s)


S_POINTS = np.array([0.3j, 2.0 + 5.0j, 40.0j, -1.5 + 0.7j])


@pytest.mark.parametrize("element, expected", [
    (Spring(22000.0), lambda s: 22000.0 / s),
    (Damper(1000.0), lambda s: 1000.0 + 0 * s),
    (Inerter(500.0), lambda s: 500.0 * s),
])
def test_element_admittances(element, expected):
    Y = element.admittance()
    np.testing.assert_allclose(_eval(Y, S_POINTS), expected(S_POINTS), rtol=1e-14)


def test_mechanical_series_is_not_control_series():
    # Two springs in series: k1 k2 / (k1 + k2) / s, not the product k1 k2 / s^2.
    Y = series(Spring(3.0), Spring(6.0)).admittance()
    assert Y.den[0][0].size - 1 == 1
    np.testing.assert_allclose(_eval(Y, S_POINTS), 2.0 / S_POINTS, rtol=1e-14)
    cascade = control.series(Spring(3.0).admittance(), Spring(6.0).admittance())
    assert cascade.den[0][0].size - 1 == 2    # what control.series would have given


def test_series_layout_admittance_against_the_formula():
    b, c, k = 499.4, 1317.0, 22000.0
    Y = isd.get_layout("series").strut.admittance({"b": b, "c": c, "k": k})
    s = S_POINTS
    np.testing.assert_allclose(_eval(Y, s), k / s + 1 / (1 / (b * s) + 1 / c), rtol=1e-13)
    assert Y.den[0][0].size - 1 == 2          # spring + inerter: degree 2


def test_parallel_layout_is_improper_but_exact():
    Y = isd.get_layout("parallel").strut.admittance({"b": 117.8, "c": 1959.0, "k": 22000.0})
    np.testing.assert_allclose(Y.num[0][0], [117.8, 1959.0, 22000.0])
    np.testing.assert_allclose(Y.den[0][0], [1.0, 0.0])


@pytest.mark.parametrize("net, degree", [
    # identical branches share a factor that must cancel: degree 1, not 2
    (parallel(series(Inerter(2.0), Damper(3.0)), series(Inerter(2.0), Damper(3.0))), 1),
    (parallel(Spring(1.0), Spring(2.0), Spring(4.0)), 1),
    (series(Inerter(1.0), Inerter(3.0)), 1),
    (series(Damper(1.0), Damper(4.0)), 0),
    (parallel(Spring(5.0), series(Spring(7.0), Damper(2.0))), 2),
    (series(Spring(5.0), parallel(Inerter(2.0), Damper(1.0)), Spring(3.0)), 2),
])
def test_no_spurious_pole_zero_pairs(net, degree):
    Y = net.admittance()
    num, den = np.trim_zeros(Y.num[0][0], "f"), Y.den[0][0]
    assert max(num.size, den.size) - 1 == degree
    assert degree <= net.n_storage


def test_random_networks_degree_and_value():
    rng = np.random.default_rng(7)

    def random_net(depth):
        if depth == 0 or rng.random() < 0.3:
            cls = [Spring, Damper, Inerter][rng.integers(3)]
            return cls(float(rng.uniform(0.5, 5.0)))
        parts = [random_net(depth - 1) for _ in range(rng.integers(2, 4))]
        return (series if rng.random() < 0.5 else parallel)(*parts)

    def direct(net, s):
        if isinstance(net, Spring):
            return net.k / s
        if isinstance(net, Damper):
            return net.c + 0 * s
        if isinstance(net, Inerter):
            return net.b * s
        vals = [direct(p, s) for p in net.parts]
        if isinstance(net, isd.Parallel):
            return sum(vals)
        return 1 / sum(1 / v for v in vals)

    for _ in range(60):
        net = random_net(3)
        Y = net.admittance()
        deg = max(np.trim_zeros(Y.num[0][0], "f").size, Y.den[0][0].size) - 1
        assert deg <= net.n_storage, net
        np.testing.assert_allclose(_eval(Y, S_POINTS), direct(net, S_POINTS), rtol=1e-9)


def test_symbols_and_batched_coefficients():
    net = parallel(Spring(), series(Inerter(), Damper()))
    assert net.symbols == ("k", "b", "c")
    num, den = net.coefficients({"k": 22000.0, "b": np.array([100.0, 200.0]), "c": 1000.0})
    assert num.shape[:-1] == den.shape[:-1] == (2,)
    for i, b in enumerate([100.0, 200.0]):
        Y = net.admittance({"k": 22000.0, "b": b, "c": 1000.0})
        np.testing.assert_allclose(np.polyval(num[i], S_POINTS) / np.polyval(den[i], S_POINTS),
                                   _eval(Y, S_POINTS), rtol=1e-13)


def test_elements_are_immutable():
    sp = Spring(1.0)
    with pytest.raises(AttributeError):
        sp.k = 2.0


@pytest.mark.parametrize("make, name", [
    (lambda: Spring(0.0), "k"), (lambda: Spring(-1.0), "k"), (lambda: Damper(-3.0), "c"),
    (lambda: Inerter(float("nan")), "b"), (lambda: Spring("not a name"), "k"),
])
def test_bad_element_values(make, name):
    with pytest.raises(isd.ParameterError, match=repr(name)):
        make()


def test_bad_parts():
    with pytest.raises(isd.ParameterTypeError, match="parts"):
        parallel(Spring(1.0), 3.0)
    with pytest.raises(isd.ParameterError, match="at least two"):
        isd.Parallel((Spring(1.0),))
