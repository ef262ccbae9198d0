"""RMS values: the paper's Table 4, independent routes, limits, unbounded cases."""

import warnings

import numpy as np
import pytest
import scipy.integrate

import isd_control as isd
from isd_control import RoadModel
from isd_control.errors import AccuracyWarning

PAPER_DESIGNS = {   # paper Tables 2-3; passive c = 1000 N s/m is inferred (not in the paper)
    "passive": {"c": 1000.0},
    "series": {"e": 0.046, "c": 1317.0, "p": 0.015},
    "parallel": {"e": 0.0064, "c": 1959.0, "p": 0.026},
}

TABLE4 = [  # paper Table 4 (shared/reference/paper_tables.json: table4_rms)
    ("passive", "body_acceleration", 1.3096),
    ("passive", "suspension_working_space", 0.0130),
    ("passive", "dynamic_tire_load", 900.47),
    ("series", "body_acceleration", 1.2834),
    ("series", "suspension_working_space", 0.0117),
    ("series", "dynamic_tire_load", 822.61),
    ("parallel", "body_acceleration", 3.0559),
    ("parallel", "suspension_working_space", 0.0093),
    ("parallel", "dynamic_tire_load", 1459.12),
]


def test_table4_reproduced_within_3_percent():
    print("\nTable 4: layout, response, paper, ours, difference (tolerance 3 %)")
    worst = 0.0
    for layout, name, paper in TABLE4:
        ours = getattr(isd.h2_rms(layout, PAPER_DESIGNS[layout]), name)
        diff = ours / paper - 1.0
        worst = max(worst, abs(diff))
        print(f"  {layout:9s} {name:25s} paper {paper:10.4f}  ours {ours:10.4f}  {100 * diff:+.2f} %")
        assert abs(diff) < 0.03, (layout, name, paper, ours)
    print(f"  worst {100 * worst:.2f} %")


@pytest.mark.parametrize("name, paper", [(n, p) for lay, n, p in TABLE4 if lay == "passive"])
def test_inferred_passive_damping_within_2_percent(name, paper):
    # c = 1000 N s/m is our inference: it reproduces the passive row within 2 %
    ours = getattr(isd.h2_rms("passive"), name)
    assert abs(ours / paper - 1) < 0.02


@pytest.mark.bitwise
def test_defaults_are_the_paper_designs():
    for layout, params in PAPER_DESIGNS.items():
        a = isd.h2_rms(layout).as_array()
        b = isd.h2_rms(layout, params).as_array()
        np.testing.assert_array_equal(a, b)


#: Regression pins (issue 27): the paper's designs (Tables 2-3) on the default road, RMS of
#: (body acceleration [m/s^2], working space [m], tire load [N]) by the 60-digit route
#: (``method="exact"``) at this package's version 0.3.0, rounded to 16 digits. They are not
#: an independent check (those are the frequency integral and the closed forms below); they
#: catch any change of the model or the road that the paper's 3 % cannot see.
PINNED = {
    "passive": (1.321747225476330, 0.01315322512298135, 915.3057222772690),
    "series": (1.306739770846853, 0.01198849624100352, 843.5718809354046),
    "parallel": (3.061038445117423, 0.009422590598927279, 1462.143000081983),
}


@pytest.mark.parametrize("layout", sorted(PINNED))
def test_paper_designs_pinned_to_1e12(layout):
    exact = isd.h2_rms(layout, PAPER_DESIGNS[layout], method="exact").as_array()
    # 16 digits written: 1e-14 covers the rounding of the pin; the 60-digit route is exact
    np.testing.assert_allclose(exact, PINNED[layout], rtol=1e-14, atol=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)
        fast = isd.h2_rms(layout, PAPER_DESIGNS[layout]).as_array()
    # the fast path rounds ~1e-16 per operation over a ~60-operation recursion; its check
    # (ERROR_TOL) vouches for 1e-11; measured 3e-16 here, so 1e-12 has ample room
    np.testing.assert_allclose(fast, PINNED[layout], rtol=1e-12, atol=0)


def test_paper_eq10_gain_contradicts_table4():
    # The printed eq. (10) gain is ten times too large: RMS values ~10x Table 4.
    r = isd.h2_rms("passive", road=RoadModel(gain="paper_eq10"))
    assert r.body_acceleration / 1.3096 == pytest.approx(10.0, rel=0.03)


def _integrate_psd(G_of_w):
    """(1/pi) * integral_0^inf |G(jw)|^2 dw by adaptive quadrature on pieces."""
    edges = [0.0, 1.0, 3.0, 6.0, 10.0, 20.0, 40.0, 70.0, 120.0, 300.0, 1000.0, 1e4]
    total = 0.0
    for lo, hi in zip(edges[:-1], edges[1:]):
        total += scipy.integrate.quad(lambda w: abs(G_of_w(w)) ** 2, lo, hi,
                                      epsabs=0.0, epsrel=1e-12, limit=400)[0]
    total += scipy.integrate.quad(lambda w: abs(G_of_w(w)) ** 2, edges[-1], np.inf,
                                  epsabs=0.0, epsrel=1e-10, limit=400)[0]
    return total / np.pi


@pytest.mark.parametrize("layout", ["passive", "series", "parallel"])
def test_h2_equals_frequency_integral(layout):
    car = isd.get_layout(layout)
    sys = car.system()
    r = isd.h2_rms(layout)
    for i, name in enumerate(isd.OUTPUTS):
        var = _integrate_psd(lambda w: complex(sys(1j * w)[i, 0]))
        # the pieces are integrated to 1e-12 relative (the tail, a tiny share, to 1e-10):
        # 1e-9 leaves room for their sum; measured <= 1.4e-15 (it allowed 1e-6, issue 27)
        assert r.as_dict()[name] ** 2 == pytest.approx(var, rel=1e-9)


def test_passive_closed_form_white_velocity_input():
    # White-noise road velocity dz_r/dt = q w (cutoff 0): the classic passive
    # quarter-car results, E[x^2] per unit velocity intensity (e.g. Smith & Wang
    # 2004, Vehicle System Dynamics 42, eq. for J1, J2, J3), here derived by a
    # symbolic Lyapunov solve:
    #   E[zs''^2]      = ((ms+mu) k^2 + c^2 kt) / (2 c ms^2)
    #   E[(zs-zu)^2]   = (ms+mu) / (2 c)
    #   E[(kt(zu-zr))^2] = ((ms+mu)^3 k^2 + c^2 kt (ms+mu)^2 - 2 k kt ms mu (ms+mu)
    #                      + kt^2 ms^2 mu) / (2 c ms^2)
    road = RoadModel(cutoff=0.0)
    q2 = road.noise_gain**2
    for ms, mu, k, kt, c in [(320, 45, 22000, 190000, 1000), (250, 35, 15000, 250000, 2500),
                             (500, 60, 40000, 150000, 400)]:
        M = ms + mu
        expect = np.sqrt(q2 * np.array([
            (M * k**2 + c**2 * kt) / (2 * c * ms**2),
            M / (2 * c),
            (M**3 * k**2 + c**2 * kt * M**2 - 2 * k * kt * ms * mu * M + kt**2 * ms**2 * mu)
            / (2 * c * ms**2)]))
        params = dict(ms=ms, mu=mu, k=k, kt=kt, c=c)
        for method in ("fast", "control"):
            got = isd.h2_rms("passive", params, road, method=method).as_array()
            np.testing.assert_allclose(got, expect, rtol=1e-10)


def test_parallel_with_vanishing_inerter_is_passive():
    passive = isd.h2_rms("passive", {"c": 1959.0}).as_array()
    np.testing.assert_allclose(isd.h2_rms("parallel", {"b": 0.0, "c": 1959.0}).as_array(),
                               passive, rtol=1e-12)
    np.testing.assert_allclose(isd.h2_rms("parallel", {"b": 1e-6, "c": 1959.0}).as_array(),
                               passive, rtol=1e-7)


def test_series_with_huge_inerter_tends_to_passive():
    passive = isd.h2_rms("passive", {"c": 1317.0}).as_array()
    gaps = [np.max(np.abs(isd.h2_rms("series", {"b": b, "c": 1317.0}).as_array() / passive - 1))
            for b in (1e5, 1e7, 1e9)]
    assert gaps[2] < 1e-6
    assert gaps[0] > gaps[1] > gaps[2]
    assert gaps[0] / gaps[1] == pytest.approx(100.0, rel=0.1)     # O(1/b)


@pytest.mark.parametrize("layout", ["passive", "series", "parallel"])
def test_rms_scales_with_sqrt_roughness(layout):
    c = isd.h2_rms(layout, road=RoadModel.iso8608("C")).as_array()
    for cls, factor in [("A", 0.25), ("D", 2.0), ("H", 32.0)]:
        np.testing.assert_allclose(isd.h2_rms(layout, road=RoadModel.iso8608(cls)).as_array(),
                                   factor * c, rtol=1e-12)


@pytest.mark.parametrize("lyap_method", ["slycot", "scipy"])
@pytest.mark.parametrize("layout", ["passive", "series", "parallel"])
def test_control_path_with_both_lyapunov_solvers(layout, lyap_method):
    if lyap_method == "slycot":
        pytest.importorskip("slycot")
    ref = isd.h2_rms(layout, method="fast").as_array()
    with warnings.catch_warnings():
        # the control path falls back to the exact value with an AccuracyWarning when its
        # Lyapunov value is off: that fallback must not pass for the control path (issue 27)
        warnings.simplefilter("error", AccuracyWarning)
        got = isd.h2_rms(layout, method="control", lyap_method=lyap_method).as_array()
    np.testing.assert_allclose(got, ref, rtol=1e-10)


@pytest.mark.parametrize("layout, params", [
    ("passive", {"c": 0.0}), ("series", {"c": 0.0}), ("parallel", {"c": 0.0}),
    ("series", {"b": 0.0}),          # no inerter: the damper carries no force
])
@pytest.mark.parametrize("method", ["fast", "control"])
def test_unbounded_variance_is_inf_not_nan(layout, params, method):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = isd.h2_rms(layout, params, method=method)
    assert np.all(np.isposinf(r.as_array()))


def test_inf_entries_leave_the_rest_of_a_batch_alone():
    c = np.array([1000.0, 0.0, 1317.0])
    r = isd.h2_rms("series", {"c": c, "e": 0.046, "p": 0.015}).as_array()
    assert np.all(np.isinf(r[1])) and np.all(np.isfinite(r[[0, 2]]))
    np.testing.assert_array_equal(r[2], isd.h2_rms("series").as_array())


def test_broadcasting_shapes_and_values():
    e = np.linspace(0.0, 0.1, 4)[:, None]
    p = np.linspace(0.005, 0.03, 3)[None, :]
    r = isd.h2_rms("series", {"e": e, "p": p, "c": 1317.0})
    assert r.body_acceleration.shape == (4, 3)
    for i in range(4):
        for j in range(3):
            with warnings.catch_warnings():
                warnings.simplefilter("error", AccuracyWarning)   # no silent exact fallback
                one = isd.h2_rms("series", {"e": float(e[i, 0]), "p": float(p[0, j]),
                                            "c": 1317.0}, method="control")
            np.testing.assert_allclose(r.as_array()[i, j], one.as_array(), rtol=1e-10)


def test_result_object():
    r = isd.h2_rms("series")
    d = r.as_dict()
    assert list(d) == list(isd.OUTPUTS)
    assert d["body_acceleration"] == r.body_acceleration
    assert "m/s^2" in repr(r) and "series" in repr(r)
    assert isinstance(r.body_acceleration, float)


def test_polynomial_integral_small_cases():
    # 1/(s+a): 1/(2a); 1/(s^2 + 2 z w s + w^2): 1/(4 z w^3); s/(same): 1/(4 z w)
    z, w = 0.1, 3.0
    got = isd.h2_variance_polynomial(np.array([1.0, 2 * z * w, w**2]),
                                     np.array([[0.0, 1.0], [1.0, 0.0]]))
    np.testing.assert_allclose(got, [1 / (4 * z * w**3), 1 / (4 * z * w)], rtol=1e-14)
    # unstable and marginal denominators
    assert np.isinf(isd.h2_variance_polynomial(np.array([1.0, -1.0]), np.array([[1.0]]))).all()
    assert np.isinf(isd.h2_variance_polynomial(np.array([1.0, 0.0, 4.0]), np.array([[1.0]]))).all()
    # direct feedthrough: unbounded
    assert np.isinf(isd.h2_variance_polynomial(np.array([1.0, 2.0]), np.array([[1.0, 0.0]]))).all()
