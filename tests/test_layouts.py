"""python-control's own objects wherever a strut is: a TransferFunction or StateSpace built with
python-control's algebra, its float rounding undone, against the same strut as a network."""

import control
import numpy as np
import pytest

import isd_control as isd
from isd_control import Damper, Inerter, Spring, parallel, series
from isd_control.networks.positive_real import ROUNDING_RTOL
from isd_control.networks.synthesis import REALIZATION_RTOL

s = control.tf("s")


def _random_strut(rng, depth=0):
    """A random strut as (Network, the same admittance by python-control's algebra)."""
    if depth >= 2 or rng.random() < 0.35:
        kind = rng.choice(["k", "c", "b"])
        lo, hi = {"k": (3, 5), "c": (2, 4), "b": (1, 3)}[kind]
        v = float(10 ** rng.uniform(lo, hi))
        return {"k": (Spring(v), v / s), "c": (Damper(v), v + 0 * s),
                "b": (Inerter(v), v * s)}[kind]
    parts = [_random_strut(rng, depth + 1) for _ in range(rng.integers(2, 4))]
    if rng.random() < 0.5:
        Y = parts[0][1]
        for p in parts[1:]:
            Y = Y + p[1]
        return parallel(*(p[0] for p in parts)), Y
    Z = 1 / parts[0][1]
    for p in parts[1:]:
        Z = Z + 1 / p[1]
    return series(*(p[0] for p in parts)), 1 / Z


def _gain(net, w):
    Y = net.admittance()
    return np.array([complex(Y(1j * x)) for x in w])


def test_the_issues_strut_is_realized_and_is_the_series_layout():
    # issue 38: Y = 22000/s + 1/(1/(540 s) + 1/1400) by python-control's arithmetic was
    # called PR and then crashed realize with a bare ZeroDivisionError
    Y = 22000 / s + 1 / (1 / (540 * s) + 1 / 1400)
    r = isd.realize(Y)
    assert str(r.network) == "parallel(Spring(22000.0), series(Inerter(540.0), Damper(1400.0)))"
    assert r.rounding <= ROUNDING_RTOL and r.error <= REALIZATION_RTOL
    # as a strut: the same RMS values as the paper's series layout at b = 540, c = 1400
    # (the realized network is that strut to rounding: 1e-12 covers the coefficients' 1e-16
    # through the H2 recursion's conditioning)
    ref = isd.h2_rms("series", {"b": 540.0, "c": 1400.0}).as_array()
    for given in (Y, control.ss(Y), control.tf(control.ss(Y))):
        np.testing.assert_allclose(isd.h2_rms(given).as_array(), ref, rtol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_sixty_random_struts_given_as_python_control_systems(seed):
    # of 60 random struts given as TFs today's main realized 15, refused 35 and crashed on
    # 10: each must now be realized, its network's admittance the strut's own (evaluated
    # independently on the original network) to the rounding undone (1e-7 of a root moves
    # the gain by about as much near it: 1e-6 relative)
    rng = np.random.default_rng(seed)
    w = np.logspace(-1, 3, 60)
    for _ in range(20):
        net, Y = _random_strut(rng)
        k = float(10 ** rng.uniform(4, 5))
        net, Y = parallel(Spring(k), net), k / s + Y
        proper = len(Y.num[0][0]) <= len(Y.den[0][0])       # (a state space is proper)
        r = isd.realize(control.ss(Y) if proper and rng.random() < 0.5 else Y)
        np.testing.assert_allclose(_gain(r.network, w), _gain(net, w), rtol=1e-6)


def test_a_network_as_its_own_transfer_function_and_as_a_car_on_every_vehicle():
    net = parallel(Spring(25000.0), series(Inerter(300.0), parallel(Damper(1500.0),
                                                                    Spring(80000.0))))
    Y = net.admittance()                         # the package's own TransferFunction
    assert isd.positive_real(Y)                  # was refused as not PR at rounding level
    car = isd.as_car(Y)
    assert isinstance(car, isd.QuarterCar) and "realized" in car.description
    # the quarter, half and full car with the strut given both ways: the same RMS values
    # (the realization is the network's admittance to rounding; 1e-9 covers the routes)
    np.testing.assert_allclose(isd.h2_rms(Y).as_array(), isd.h2_rms(net).as_array(), rtol=1e-9)
    for make in (lambda x: isd.HalfCar(x, "passive"), lambda x: isd.FullCar(x, x)):
        a, b = isd.h2_rms(make(Y)).as_dict(), isd.h2_rms(make(net)).as_dict()
        for key in a:
            assert a[key] == pytest.approx(b[key], rel=1e-9), key
    # the frequency response, the peaks and the loads (the loads' sum of forces: the strut's)
    f = np.geomspace(0.5, 20, 50)
    g1 = isd.frequency_response(Y, omega=f, hz=True).gain["body_acceleration"]
    g2 = isd.frequency_response(net, omega=f, hz=True).gain["body_acceleration"]
    np.testing.assert_allclose(g1, g2, rtol=1e-9)
    assert isd.frequency_peaks(Y)["dynamic_tire_load"].low.gain == pytest.approx(
        isd.frequency_peaks(net)["dynamic_tire_load"].low.gain, rel=1e-9)


def test_what_is_not_a_passive_strut_is_refused_by_name():
    with pytest.raises(isd.ParameterError, match="positive real"):
        isd.as_car(-(22000 / s + 1000))                       # a negative damper
    with pytest.raises(isd.ParameterError, match="positive real"):
        isd.realize((s - 1) / (s + 2))
    with pytest.raises(isd.ParameterError, match="single-input single-output"):
        isd.positive_real(control.tf([[[1.0], [2.0]]], [[[1.0, 1.0], [1.0, 2.0]]]))
    with pytest.raises(isd.ParameterError, match="continuous-time"):
        isd.realize(control.tf([1.0, 1.0], [1.0, 0.5], 0.01))
    with pytest.raises(isd.ParameterError, match="rtol"):
        isd.positive_real(([1.0], [1.0]), rtol=1e-7)         # exact input takes no tolerance
    with pytest.raises(isd.ParameterTypeError, match="TransferFunction"):
        isd.HalfCar(3.0, "passive")


def test_clean_rounding_leaves_exact_structure_alone_and_moves_at_most_rtol():
    # (s + 1)(s + 2)/((s + 1)(s + 3)) with the common root split by 1e-12: cancelled
    num = np.poly([-1.0, -2.0])
    den = np.poly([-1.0 - 1e-12, -3.0])
    n, d, moved = isd.clean_rounding(num, den)
    np.testing.assert_allclose(n, [1.0, 2.0], rtol=1e-15)
    np.testing.assert_allclose(d, [1.0, 3.0], rtol=1e-15)
    assert 0 < moved <= 1e-11
    # a lossless pair just off the axis is put on it: s² + ω² exactly
    n, d, moved = isd.clean_rounding([1.0, 0.0], [1.0, 1e-10, 4.0])
    assert d[1] == 0.0 and d[2] == pytest.approx(4.0, rel=1e-15) and moved <= ROUNDING_RTOL
    # roots that are apart by more than rtol stay apart (nothing cancelled)
    n, d, moved = isd.clean_rounding(np.poly([-1.0]), np.poly([-1.001, -3.0]))
    assert len(n) == 2 and len(d) == 3 and moved == 0.0


def test_residue_elements_of_float_coefficients_are_dropped_and_real_ones_kept():
    # issue 38: bound's realization kept a damper of 5e-8 N s/m beside thousands. An element
    # whose removal moves Y(jω) by less than RESIDUE_RTOL (1e-9) is dropped; one of 0.01
    # N s/m (1e-5 of Y) is a real element and stays
    from isd_control.networks.synthesis import RESIDUE_RTOL
    w = np.logspace(-2, 4, 80)
    for tiny, kept in ((3.4e-7, 3), (0.01, 4)):
        net = parallel(Spring(22000.0), Damper(tiny), series(Inerter(472.0), Damper(2915.0)))
        r = isd.realize(net.admittance())
        assert r.n_elements == kept, r.network
        np.testing.assert_allclose(_gain(r.network, w), _gain(net, w), rtol=10 * RESIDUE_RTOL)
