"""The positive-real test: exact verdicts against closed forms, the networks, and a
numerical route through the classical pole and real-part conditions."""

import math

import control
import numpy as np
import pytest

import isd_control as isd
from isd_control import _rational as rq
from isd_control.networks.positive_real import COEFFICIENT_RTOL, PositiveRealTest, positive_real
from isd_control.networks.structures import enumerate_networks


def _biquadratic_closed_form(a, d):
    """A biquadratic (a2 s² + a1 s + a0)/(d2 s² + d1 s + d0) with d2 > 0 and no coefficient
    zero is PR iff every coefficient is positive and a1 d1 >= (√(a2 d0) - √(a0 d2))²
    (the classical condition, e.g. Chen & Smith 2009, eq. (4)): a quadratic with
    coefficients of mixed signs has a root in the right half-plane."""
    if not (np.all(a > 0) and np.all(d > 0)):
        return False, math.inf
    lhs, rhs = a[1] * d[1], (math.sqrt(a[2] * d[0]) - math.sqrt(a[0] * d[2])) ** 2
    return lhs >= rhs, abs(lhs - rhs) / max(lhs, rhs)


def test_the_closed_form_biquadratic_condition_on_ten_thousand_random_biquadratics():
    rng = np.random.default_rng(0)
    decided = both = 0
    for _ in range(10_000):
        a, d = 10 ** rng.uniform(-3, 3, 3), 10 ** rng.uniform(-3, 3, 3)
        if rng.random() < 0.2:                       # a coefficient of the wrong sign
            (a if rng.random() < 0.5 else d)[rng.integers(3)] *= -1
        expected, gap = _biquadratic_closed_form(a, d)
        if gap < 1e-9:                               # the float closed form cannot decide
            continue
        decided += 1
        got = positive_real((a, d))
        assert got.positive_real == expected, (a, d, got)
        both += expected
    assert decided > 9_900 and 2_000 < both < 8_000   # both verdicts well represented


def _classical(num, den):
    """PR by the classical conditions, numerically (an independent route): poles in the
    closed left half-plane, those on the axis simple with positive residues, at most a
    simple pole or zero at infinity (positive residue), and Re Y(jω) >= 0 on a dense grid.
    Returns None where the numerics are too close to a boundary to decide."""
    num, den = np.trim_zeros(num, "f"), np.trim_zeros(den, "f")
    if abs(len(num) - len(den)) > 1:
        return False
    if len(num) == len(den) + 1 and num[0] / den[0] <= 0:
        return False
    poles = np.roots(den) if len(den) > 1 else np.array([])
    scale = max([1.0] + [abs(p) for p in poles])
    if np.any(np.abs(poles.real) < 1e-6 * scale):
        return None
    if np.any(poles.real > 0):
        return False
    w = np.concatenate([[0.0], np.logspace(-4, 4, 20001)])
    re = np.real(np.polyval(num, 1j * w) / np.polyval(den, 1j * w))
    size = np.max(np.abs(np.polyval(num, 1j * w) / np.polyval(den, 1j * w)))
    if np.min(re) < -1e-6 * size:
        return False
    if np.min(re) < 1e-6 * size:
        return None
    # the grid cannot see beyond 1e4 rad/s: the limit there must be decided too
    return True


@pytest.mark.parametrize("degree", [1, 2, 3])
def test_random_rationals_agree_with_the_classical_conditions(degree):
    rng = np.random.default_rng(degree)
    checked = rejected = 0
    for _ in range(300):
        if rng.random() < 0.5:                       # coefficients at random
            num = rng.normal(size=degree + rng.integers(0, 2)) * 10 ** rng.uniform(-1, 1)
            den = np.abs(rng.normal(size=degree + 1)) if rng.random() < 0.7 else rng.normal(size=degree + 1)
            den[0] = abs(den[0]) + 0.1
        else:                                        # a PR function d + Σ r/(s + p), perturbed
            poles, res = 10 ** rng.uniform(-1, 1, degree), 10 ** rng.uniform(-1, 1, degree)
            den = np.poly(-poles)
            num = rng.uniform(0, 1) * den
            for i in range(degree):
                num = np.polyadd(num, res[i] * np.poly(-np.delete(poles, i)))
            num = num * (1 + 0.3 * rng.normal(size=num.size))
        expected = _classical(num, den)
        if expected is None:
            continue
        got = positive_real((num, den))
        assert got.positive_real == expected, (num, den, got)
        checked += 1
        rejected += not expected
        if not got.positive_real:
            assert got.condition and got.detail
    assert checked > 200 and 0 < rejected < checked


@pytest.mark.parametrize("n, max_inerters", [(1, 1), (2, 1), (3, 1), (4, 1), (5, 1), (3, 2), (4, 2)])
def test_every_enumerated_network_is_positive_real(n, max_inerters):
    rng = np.random.default_rng(n * 10 + max_inerters)
    for structure in enumerate_networks(n, max_inerters=max_inerters):
        for _ in range(2):
            values = {name: float(10 ** rng.uniform(-1, 5)) for name in structure.strut.symbols}
            for net in (structure.strut, structure.network):
                got = positive_real(net, values)
                assert got.positive_real, (structure.name, values, got)


@pytest.mark.parametrize("num, den, condition, frequency", [
    ([1.0], [1.0, -1.0], "right-half-plane pole", 0.0),                   # 1/(s - 1)
    ([1.0, 0.0], [1.0, -0.2, 4.0], "right-half-plane pole", 1.99),        # RHP pair near 2 rad/s
    ([1.0], [1.0, 0.0, 0.0], "imaginary-axis pole", 0.0),                 # 1/s²: double pole
    ([-1.0], [1.0, 0.0], "imaginary-axis pole", 0.0),                     # -k/s: negative spring
    ([-1.0, 0.0], [1.0, 0.0, 9.0], "imaginary-axis pole", 3.0),           # negative residue at 3j
    ([1.0, 0.0, 0.0], [1.0], "pole at infinity", math.inf),               # s²
    ([-2.0, 0.0], [1.0], "pole at infinity", math.inf),                   # negative inerter
    ([1.0], [1.0, 1.0, 1.0], "zero at infinity", math.inf),               # 1/(s²+s+1)
    ([1.0, 1.0], [1.0, 0.1, 1.0], "negative real part", None),            # lightly damped pole pair
    ([1.0, -1.0], [1.0, 2.0], "negative real part", 0.0),                 # (s - 1)/(s + 2)
    ([-1.0], [1.0], "negative real part", 0.0),                           # a negative damper
])
def test_non_positive_real_admittances_are_rejected_with_the_failing_condition(num, den, condition,
                                                                               frequency):
    got = positive_real((num, den))
    assert not got and got.condition == condition, got
    if frequency is not None:
        assert got.frequency == pytest.approx(frequency, rel=1e-2, abs=1e-9)
    if condition == "negative real part":
        # the margin is Re Y there, recomputed directly (a second evaluation)
        w = got.frequency
        assert got.margin < 0
        assert got.margin == pytest.approx(np.real(np.polyval(num, 1j * w) / np.polyval(den, 1j * w)),
                                           rel=1e-9)


def test_the_margin_is_the_minimum_of_the_real_part():
    # (s² + 2s + 3)/(s² + s + 1): Re Y(jω) > 0, its minimum found against a dense grid
    num, den = [1.0, 2.0, 3.0], [1.0, 1.0, 1.0]
    got = positive_real((num, den))
    w = np.logspace(-3, 3, 200001)
    grid = np.min(np.real(np.polyval(num, 1j * w) / np.polyval(den, 1j * w)))
    assert got and got.margin == pytest.approx(grid, rel=1e-6)            # grid spacing
    lossless = positive_real(([1.0, 0.0], [1.0, 0.0, 1.0]))               # s/(s² + 1): an LC tank
    assert lossless and lossless.margin == 0.0


def test_a_network_a_transfer_function_and_coefficients_give_the_same_verdict():
    net = isd.parallel(isd.Spring("k"), isd.series(isd.Inerter("b"), isd.Damper("c")))
    values = {"k": 22000.0, "b": 500.0, "c": 1400.0}
    Y = net.admittance(values)
    exact = positive_real(net, values)
    assert exact and exact.num == (1400.0, 22000.0, 61600.0) and exact.den == (1.0, 2.8, 0.0)
    # the float coefficients of the same admittance: k c / b and c / b rounded separately,
    # so the spring's pole at 0 no longer has a purely imaginary share. Given as coefficient
    # sequences they are taken exactly: not PR, by a real part at rounding level, which the
    # verdict says
    got = positive_real((Y.num[0][0], Y.den[0][0]))
    assert got.num == exact.num and got.den == exact.den
    assert not got and got.condition == "negative real part" and "rounding" in got.detail
    assert -1e-12 < got.margin < 0
    # given as the python-control TransferFunction they came from, they stand for the
    # network's admittance: PR, with the rounding undone reported (a cancellation in the
    # real part's x coefficient, at COEFFICIENT_RTOL or below)
    got = positive_real(Y)
    assert got and got.num == exact.num and got.den == exact.den
    assert 0 < got.rounding <= COEFFICIENT_RTOL
    assert positive_real(Y, rtol=0.0) and positive_real(control.ss(Y))
    # a clearly passive transfer function passes as such; -Y fails, not at rounding level
    assert positive_real(control.tf([1000.0, 22000.0], [1.0, 0.0]))
    assert "rounding" not in positive_real(-Y).detail


def test_common_factors_are_cancelled_exactly():
    # (s + 1)(s + 2) / ((s + 1)(s + 3)): PR after the exact cancellation, degree 1 left
    got = positive_real(([1.0, 3.0, 2.0], [1.0, 4.0, 3.0]))
    assert got and got.num == (1.0, 2.0) and got.den == (1.0, 3.0)
    assert positive_real(([0.0], [1.0, 2.0])).positive_real                # Y = 0


@pytest.mark.parametrize("Y, error", [
    ("1/x", isd.ParameterError),                                          # not in s
    (3.0, isd.ParameterTypeError),
    (([1.0, math.nan], [1.0, 1.0]), isd.ParameterError),
    (([1.0], [math.inf]), isd.ParameterError),
    (([1.0], [0.0, 0.0]), isd.ParameterError),
    (([], [1.0]), isd.ParameterError),
    ((["a"], [1.0]), isd.ParameterTypeError),
    (control.tf([1], [1, 1], 0.1), isd.ParameterError),                   # discrete time
    (control.tf([[[1]], [[1]]], [[[1, 1]], [[1, 2]]]), isd.ParameterError),  # two outputs
])
def test_bad_input_is_a_named_error(Y, error):
    with pytest.raises(error):
        positive_real(Y)


def test_the_exact_helpers_against_floats():
    rng = np.random.default_rng(5)
    for _ in range(50):
        roots = rng.normal(size=4) * 3
        p = rq.poly(np.poly(roots))
        # Sturm: the real roots above a are counted exactly
        a = float(rng.normal())
        assert rq.sturm_count(p, rq.poly([a])[0]) == int(np.sum(roots > a))
        # Routh: strictly Hurwitz iff every root in the open left half-plane
        c = np.poly(-np.abs(roots) - 0.01) if rng.random() < 0.5 else np.poly(rng.normal(size=3) + 1j * 0)
        assert rq.strictly_hurwitz(rq.poly(np.real(c))) == bool(np.all(np.roots(np.real(c)).real < 0))
    # squared factors do not change sign: (x - 1)² (x - 2) has odd part x - 2
    p = rq.mul(rq.mul(rq.poly([1, -1]), rq.poly([1, -1])), rq.poly([1, -2]))
    assert rq.squarefree_odd_part(p) == rq.poly([1, -2])
    assert isinstance(positive_real(([1.0], [1.0, 1.0])), PositiveRealTest)


def test_the_quadratic_shortcut_agrees_with_the_sturm_route():
    # for a biquadratic the even part's numerator is a quadratic in x = ω², decided in
    # closed form; the general route (square-free part and a Sturm count) must agree
    rng = np.random.default_rng(11)
    for _ in range(400):
        a, d = 10 ** rng.uniform(-2, 2, 3), 10 ** rng.uniform(-2, 2, 3)
        N, D = rq.poly(a), rq.poly(d)
        E = rq.add(rq.mul(N, rq.compose_neg(D)), rq.mul(rq.compose_neg(N), D))
        _, P1 = rq.strip_x(rq.even_to_x(E))
        sturm = P1[0] > 0 and rq.sturm_count(rq.squarefree_odd_part(P1), 0) == 0
        assert positive_real((a, d)).positive_real == (rq.strictly_hurwitz(rq.add(N, D)) and sturm)


def test_roots_of_a_high_degree_system_are_not_taken_for_a_split_zero():
    # issue 40: a positive-real expression of degree 28, as python-control float coefficients,
    # had its three smallest pole pairs (at 1, 1.4, 1.7 rad/s of 3.7) "reassembled" into a
    # multiple root at zero: a 28 % move reported as rounding, the verdict on another Y
    import control
    text = "1 + " + " + ".join(f"s/(s^2 + {i})" for i in range(1, 15))
    exact = isd.positive_real(text)
    Y = control.tf([float(c) for c in exact.num], [float(c) for c in exact.den])
    test = isd.positive_real(Y)
    assert test and test.rounding <= isd.ROUNDING_RTOL
    # the cleaned coefficients are Y's: the same poles (14 pairs at sqrt(i)), none at zero
    num, den, moved = isd.clean_rounding(Y.num[0][0], Y.den[0][0])
    poles = np.sort(np.abs(np.roots(den)))
    # (np.roots of a degree-28 float polynomial: its roots' conditioning leaves ~1e-8)
    np.testing.assert_allclose(poles, np.repeat(np.sqrt(np.arange(1, 15)), 2), rtol=1e-6)
    # a genuine split double root at zero is still reassembled: s^2 (s + 1), its double
    # root split by 1e-12 in the coefficients into +-1e-6
    split = np.poly([1e-6, -1e-6, -1.0])
    _, den2, moved2 = isd.clean_rounding([1.0, 3.0, 1.0], split)
    assert np.allclose(den2, [1.0, 1.0, 0.0, 0.0]) and 0 < moved2 < 1e-5


def test_float_coefficients_beyond_their_degree_limit_are_refused_before_work():
    # issue 40: a degree-50 system of float coefficients took 236 s to be judged "not
    # positive real, a pole at 0.12 + 4.9j in the right half-plane" (its float roots'
    # error; the expression it came from is PR). Refused by name at once now, and the same
    # admittance typed as an expression (exact) is judged and realized
    import time
    from isd_control.networks.positive_real import MAX_FLOAT_DEGREE
    text = "1 + " + " + ".join(f"s/(s^2 + {i})" for i in range(1, 26))
    exact = isd.positive_real(text)
    assert exact and len(exact.den) - 1 == 50 > MAX_FLOAT_DEGREE
    Y = control.tf([float(c) for c in exact.num], [float(c) for c in exact.den])
    t0 = time.perf_counter()
    for call in (lambda: isd.positive_real(Y), lambda: isd.realize(Y)):
        with pytest.raises(isd.ParameterError, match="MAX_FLOAT_DEGREE"):
            call()
    assert time.perf_counter() - t0 < 5
    # integer coefficients are short rationals: the limit does not apply to them
    big = isd.positive_real(([float(c) for c in np.poly(-np.arange(1.0, 33.0))],
                             [float(c) for c in np.poly(-np.arange(2.0, 34.0))]))
    assert big.condition is not None
