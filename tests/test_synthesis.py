"""realize: networks of springs, dampers and inerters for positive-real admittances, each
checked against Y by a second route (the network's frequency response)."""

import math

import numpy as np
import pytest

import isd_control as isd
from isd_control.networks.positive_real import positive_real
from isd_control.networks.structures import enumerate_networks
from isd_control.networks.synthesis import REALIZATION_RTOL, realize

from nodal import nodal, nodal_mp

W = np.logspace(-3, 4, 15)           # rad/s


def _values_positive(net):
    for el in net.elements():
        v = getattr(el, {isd.Spring: "k", isd.Damper: "c", isd.Inerter: "b"}[type(el)])
        assert isinstance(v, float) and v > 0, el


def _agrees(result, num, den):
    """The realized network's admittance (its python-control transfer function, from the
    network algebra), evaluated at jω, against Y."""
    assert result.error <= REALIZATION_RTOL
    _values_positive(result.network)
    G = result.network.admittance()
    got = np.polyval(G.num[0][0], 1j * W) / np.polyval(G.den[0][0], 1j * W)
    want = np.polyval(num, 1j * W) / np.polyval(den, 1j * W)
    # the network algebra and python-control in floats: 1e-9 covers the element count
    np.testing.assert_allclose(got, want, rtol=1e-9)


def test_two_hundred_random_positive_real_biquadratics_round_trip():
    rng = np.random.default_rng(3)
    done, methods = 0, set()
    while done < 200:
        a, d = 10 ** rng.uniform(-2, 2, 3), 10 ** rng.uniform(-2, 2, 3)
        if not positive_real((a, d)):
            continue
        # bridges, and (every fourth) series-parallel Bott-Duffin steps
        for form in ("auto", "bott-duffin") if done % 4 == 0 else ("auto",):
            r = realize((a, d), form=form)
            _agrees(r, a, d)
            methods.add(r.method)
        done += 1
    assert methods == {"bridge", "bott-duffin", "ladder"}    # both kinds of biquadratic


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_every_atlas_network_round_trips(n):
    rng = np.random.default_rng(n)
    for structure in enumerate_networks(n):
        values = {k: float(10 ** rng.uniform(0, 4)) for k in structure.strut.symbols}
        r = realize(structure.strut, values)
        Y = structure.strut.admittance(values)
        _agrees(r, Y.num[0][0], Y.den[0][0])


def test_a_lossless_admittance_comes_out_in_foster_form():
    # Y = k/s + b s + tank: a spring, an inerter and a spring-inerter series pair, 4 elements
    k, b, k1, b1 = 2.0e4, 30.0, 5.0e3, 2.0
    net = isd.parallel(isd.Spring(k), isd.Inerter(b), isd.series(isd.Spring(k1), isd.Inerter(b1)))
    r = realize(net)
    assert r.method == "foster" and r.n_elements == 4
    values = sorted(getattr(el, "k", None) or getattr(el, "b") for el in r.network.elements())
    np.testing.assert_allclose(values, sorted([k, b, k1, b1]), rtol=1e-12)


def test_the_paper_series_strut_is_realized_as_itself():
    net = isd.parallel(isd.Spring(2.2e4), isd.series(isd.Inerter(540.0), isd.Damper(1400.0)))
    r = realize(net)
    assert r.n_elements == 3 and r.method == "ladder"
    kinds = sorted((type(el).__name__, getattr(el, {isd.Spring: "k", isd.Damper: "c", isd.Inerter: "b"}[type(el)]))
                   for el in r.network.elements())
    assert [k for k, _ in kinds] == ["Damper", "Inerter", "Spring"]
    np.testing.assert_allclose([v for _, v in kinds], [1400.0, 540.0, 2.2e4], rtol=1e-12)


def test_a_non_positive_real_admittance_is_refused_with_the_reason():
    with pytest.raises(isd.ParameterError, match="positive real: Y has a pole at s = 1"):
        realize(([1.0], [1.0, -1.0]))
    with pytest.raises(isd.ParameterError, match="Re Y"):
        realize(([1.0, 1.0], [1.0, 0.1, 1.0]))


def test_zero_and_constants():
    assert realize(([0.0], [1.0])).network is None
    r = realize(([1500.0], [1.0]))
    assert r.n_elements == 1 and r.network.c == 1500.0


def test_simplest_realization_finds_the_structure_and_its_values():
    from isd_control.networks.synthesis import simplest_realization
    matches = simplest_realization("22000/s + 1/(1/(540*s) + 1/1400)", max_elements=4)
    assert [m.name for m in matches] == ["k ∥ (b — c)"]
    values = sorted(getattr(el, {isd.Spring: "k", isd.Damper: "c", isd.Inerter: "b"}[type(el)])
                    for el in matches[0].network.elements())
    np.testing.assert_allclose(values, [540.0, 1400.0, 22000.0], rtol=1e-8)


def test_simplest_realization_of_the_best_five_element_strut():
    from isd_control.networks.synthesis import simplest_realization
    best5 = isd.parallel(isd.Spring(2.2e4), isd.series(isd.Inerter(319.0), isd.parallel(
        isd.Damper(1310.0), isd.series(isd.Damper(3700.0), isd.Spring(9342.0)))))
    matches = simplest_realization(best5, max_elements=5, starts=2)
    names = [m.name for m in matches]
    # the structure itself, and its equivalent with the damper pair rearranged
    # (c1 ∥ (c2 — k1) = c — (c' ∥ k'), the same admittance with other values)
    assert "k ∥ (b — (c1 ∥ (c2 — k1)))" in names and all(m.n_elements == 5 for m in matches)
    Y = best5.admittance()
    for m in matches:                    # a StructureMatch has the network and error checked
        _agrees(m, Y.num[0][0], Y.den[0][0])


def test_no_small_structure_holds_a_minimum_biquadratic():
    from isd_control.networks.synthesis import simplest_realization
    assert simplest_realization("(s^2 + s + 1)/(s^2 + s + 4)", max_elements=3) == []
    with pytest.raises(isd.ParameterError, match="positive real"):
        simplest_realization("1/(s - 1)")
    with pytest.raises(isd.ParameterError, match="max_elements"):
        simplest_realization("1 + 1/s", max_elements=7)


# --- the Bott-Duffin step as a bridge of one element fewer (RPFG) -------------------------

def _minimum_biquadratic(rng):
    """A random biquadratic minimum function, exact in binary floating point:
    Y = g (s² + a1 Ω s + p² Ω²) / (s² + d1 Ω s + q² Ω²) with a1 d1 = (p - q)², so that
    Re Y(jω) ∝ (ω² - p q Ω²)² touches zero at ω1² = p q Ω² (integers p ≠ q, powers of two
    d1, g and Ω: every coefficient a float exactly, the PR test exact)."""
    p, q = (int(x) for x in rng.choice(np.arange(1, 17), 2, replace=False))
    d1, g, om = (2.0 ** int(rng.integers(lo, hi)) for lo, hi in ((-3, 4), (-4, 12), (-3, 6)))
    num = [g, g * (p - q) ** 2 / d1 * om, g * p * p * om * om]
    den = [1.0, d1 * om, q * q * om * om]
    return num, den, math.sqrt(p * q) * om


def _bridges(net):
    if isinstance(net, isd.Bridge):
        yield net
    for p in getattr(net, "parts", ()):
        yield from _bridges(p)


def test_minimum_biquadratics_take_the_seven_element_bridge():
    # Bott-Duffin needs 8 elements (6 springs and inerters, 2 dampers) for a biquadratic
    # minimum function; the RPFG bridge 7 (5 and 2). Each bridge is checked by the node
    # equations (tests/nodal.py), independent of the network algebra that realize checks
    # itself with; Y and 1/Y both, so that the step runs on the admittance and on the
    # impedance side (X > 0 and X < 0 at ω1)
    rng = np.random.default_rng(8)
    sides = set()
    for _ in range(40):
        num, den, w1 = _minimum_biquadratic(rng)
        for N, D in ((num, den), (den, num)):
            r, bd = realize((N, D)), realize((N, D), form="bott-duffin")
            assert (r.method, r.n_elements, bd.method, bd.n_elements) == ("bridge", 7, "bott-duffin", 8)
            assert not list(_bridges(bd.network))
            kinds = [type(el).__name__ for el in r.network.elements()]
            assert kinds.count("Damper") == 2 and len(kinds) == 7
            _values_positive(r.network)
            # the node equations in 40 digits (in floats their conditioning, k/s against
            # b s over values up to 1e8 apart, would cost up to ~1e-9): the float-valued
            # bridge is Y to the rounding of its values, ~1e-15
            w = w1 * np.logspace(-2, 2, 9)
            want = np.polyval(N, 1j * w) / np.polyval(D, 1j * w)
            got = np.array([nodal_mp(r.network, 1j * x) for x in w])
            np.testing.assert_allclose(got, want, rtol=1e-12)
            # the bridge does carry force in its middle arm (it is not the balanced one)
            _, vel, _, _ = nodal(r.network, 1j * w1 * 0.7)
            assert abs(vel[-1]) > 1e-6 * np.max(np.abs(vel))
            sides.add(type(r.network.parts[0]).__name__)
    assert sides == {"Spring", "Inerter"}        # the step on Y and, dualized, on Z


def test_bridges_in_higher_degree_realizations():
    # atlas networks of five elements with two inerters: some need Bott-Duffin steps of
    # higher degree, whose bridges hold whole sub-networks (more than 7 elements); every
    # bridge step saves one element against the series-parallel step
    rng = np.random.default_rng(1)
    sizes, checked = set(), 0
    for structure in enumerate_networks(5, max_inerters=2):
        if checked >= 20:                 # 20 bridge realizations cover both bridge sizes
            break
        values = {k: float(10 ** rng.uniform(0, 4)) for k in structure.strut.symbols}
        r = realize(structure.strut, values)
        if r.method != "bridge":
            continue
        bd = realize(structure.strut, values, form="bott-duffin")
        steps = list(_bridges(r.network))
        assert bd.n_elements - r.n_elements == len(steps)
        sizes.update(sum(1 for _ in b.elements()) for b in steps)
        want = np.array([nodal_mp(structure.strut, 1j * w, values) for w in W])
        got = np.array([nodal_mp(r.network, 1j * w) for w in W])
        np.testing.assert_allclose(got, want, rtol=1e-12)
        checked += 1
    assert 7 in sizes and max(sizes) > 7


def test_a_bridge_strut_gives_the_bott_duffin_struts_rms():
    # two networks with one admittance give one quarter car: the bridge's internal modes
    # (the factors its admittance polynomials share) are stable and cancel in the H2
    # route; checked against the series-parallel realization and through python-control
    # p = 4, q = 3, d1 = 4, Ω = 8: a minimum function of 1024 N s/m at high frequency
    num, den = [1024.0, 2.0 * 1024, 16.0 * 1024 * 64], [1.0, 4.0 * 8, 9.0 * 64]
    r, bd = realize((num, den)), realize((num, den), form="bott-duffin")
    assert (r.method, r.n_elements) == ("bridge", 7)
    rms = [isd.h2_rms(isd.parallel(isd.Spring(22000.0), x.network)).as_array() for x in (r, bd)]
    # the recursion's rounding check vouches for 1e-9 on either network's car
    np.testing.assert_allclose(rms[0], rms[1], rtol=1e-9)
    ctl = isd.h2_rms(isd.parallel(isd.Spring(22000.0), r.network), method="control").as_array()
    np.testing.assert_allclose(ctl, rms[1], rtol=1e-8)     # control.lyap, up to 10 states
    # the loads come from the bridge's element shares: the main spring's (position 0, the
    # working space times k) is the same in both struts, every element's force finite
    loads = [isd.strut_loads(isd.parallel(isd.Spring(22000.0), x.network)) for x in (r, bd)]
    assert len(loads[0]) == 8 and all(np.isfinite(loads[0][key].force) for key in loads[0])
    assert loads[0][0].force == pytest.approx(loads[1][0].force, rel=1e-9)


# --- the classical canonical forms ---------------------------------------------------------

def _random_network(rng, kinds, n):
    parts = [kinds[rng.integers(len(kinds))](float(10 ** rng.uniform(1, 3.5))) for _ in range(n)]
    while len(parts) > 1:
        i, j = sorted(rng.choice(len(parts), 2, replace=False))
        a, b = parts.pop(j), parts.pop(i)
        parts.append((isd.parallel if rng.random() < 0.5 else isd.series)(a, b))
    return parts[0]


def _depth_of_ladder(net):
    """The number of rungs of a ladder (every composite has at most one composite part),
    or None if `net` is not a ladder."""
    if not isinstance(net, (isd.Series, isd.Parallel)):
        return 0
    inner = [p for p in net.parts if isinstance(p, (isd.Series, isd.Parallel))]
    if len(inner) > 1:
        return None
    below = _depth_of_ladder(inner[0]) if inner else 0
    return None if below is None else below + 1


@pytest.mark.parametrize("kinds", [(isd.Spring, isd.Inerter), (isd.Spring, isd.Damper),
                                   (isd.Inerter, isd.Damper)],
                         ids=["lossless", "springs-dampers", "inerters-dampers"])
def test_the_four_canonical_forms_of_one_reactance_networks(kinds):
    # random networks of a class, up to six elements: each form realizes Y (against the
    # network's response at jω), with the minimum number of energy-storing elements (the
    # McMillan degree n), at most 2n + 1 in all, and the form's shape: Foster I parallel
    # branches of at most two elements, Foster II series parts of at most two, Cauer a ladder
    rng = np.random.default_rng(len(kinds[0].__name__) + len(kinds[1].__name__))
    for _ in range(40):
        net = _random_network(rng, kinds, int(rng.integers(1, 7)))
        test = positive_real(net)
        n = max(len(test.num), len(test.den)) - 1
        for form in ("foster1", "foster2", "cauer1", "cauer2"):
            r = realize(net, form=form)
            assert r.method == form
            _agrees(r, test.num, test.den)
            storing = sum(1 for el in r.network.elements() if not isinstance(el, isd.Damper))
            assert storing == n and r.n_elements <= 2 * n + 1, (net, form, r.network)
            if form.startswith("foster"):
                whole = isd.Parallel if form == "foster1" else isd.Series
                parts = r.network.parts if isinstance(r.network, whole) else (r.network,)
                assert all(sum(1 for _ in p.elements()) <= 2 for p in parts), (form, r.network)
            else:
                assert _depth_of_ladder(r.network) is not None, (form, r.network)


def test_cauer_forms_of_a_textbook_reactance_function():
    # Y = (s⁴ + 4s² + 3)/(s³ + 2s): the continued fraction about infinity by hand is
    # s + 1/(s/2 + 1/(4s + 1/(s/6))): inerter 1, spring 2, inerter 4, spring 6; about zero,
    # Y = 3/(2s) + 1/(... ) starts with the spring 3/2 (the residue of Y at 0)
    Y = ([1.0, 0.0, 4.0, 0.0, 3.0], [1.0, 0.0, 2.0, 0.0])
    one = realize(Y, form="cauer1").network
    values = sorted((type(el).__name__, round(v, 12)) for el in one.elements()
                    for v in [getattr(el, "b", None) or getattr(el, "k", None)])
    assert values == [("Inerter", 1.0), ("Inerter", 4.0), ("Spring", 2.0), ("Spring", 6.0)]
    two = realize(Y, form="cauer2").network
    first = [p for p in two.parts if isinstance(p, isd.Spring)]
    assert [round(p.k, 12) for p in first] == [1.5]


def test_a_canonical_form_of_a_mixed_admittance_is_a_named_error():
    Y = ([1.0, 1.0, 1.0], [1.0, 1.0, 4.0])               # needs springs, dampers and inerters
    for form in ("foster1", "cauer2"):
        with pytest.raises(isd.ParameterError, match="'form'.*none of them"):
            realize(Y, form=form)
    with pytest.raises(isd.ParameterError, match="'form'"):
        realize(Y, form="brune")


@pytest.mark.parametrize("c", [300, 0.5, 1200.5, 7.25, 1e3])
def test_natural_decimals_are_taken_exactly(c):
    # issue 38/40: "300 + 1/(1/(0.3*s) + s/15000)" was multiplied out in float64 and refused
    # ("Re Y(jω) = 300 N s/m < 0"), as 75 of 150 such combinations were. A decimal typed is
    # a rational: each combination is realized, and its network's admittance is the
    # expression's own value, evaluated in complex floats (an independent route), to 1e-12
    for b in (0.3, 2.7, 150.25):
        for k in (15000, 1e4, 2.2e4, 3.3e5, 0.7):
            text = f"{c} + 1/(1/({b}*s) + s/{k})"
            net = isd.realize(text).network
            Y = net.admittance()
            for w in (0.1, 3.0, 40.0, 900.0):
                s = 1j * w
                assert complex(Y(s)) == pytest.approx(c + 1 / (1 / (b * s) + s / k), rel=1e-12)


def test_the_printed_polynomials_parse_back():
    # realize prints Y as "1400 s^2 + 22000 s + 57037"; that form (a number before s) parses
    from isd_control.cli import _poly_text
    from isd_control.networks.positive_real import parse_admittance
    r = isd.realize("22000/s + 1/(1/(540*s) + 1/1400)")
    num, den = parse_admittance(f"({_poly_text(r.num)}) / ({_poly_text(r.den)})")
    np.testing.assert_allclose(num, r.num, rtol=5e-6)          # 6 significant digits shown
    np.testing.assert_allclose(den, r.den, rtol=5e-6)
    assert parse_admittance("2s + 3")[0].tolist() == [2.0, 3.0]


@pytest.mark.parametrize("text, match", [
    ("(s**20)**20/((s+1)**20)**20", "degree"),            # was 60 s of exact work, silent
    ("1/" + "(s+1)*" * 70 + "1", "degree"),
    ("s" + " + s" * 6000, "characters"),
    ("1/(s - s)", "divides by zero"),
    # issue 40: a RecursionError, an OverflowError before
    ("-" * 5000 + "s", "'admittance'"),
    ("+".join(["s"] * 1000), "nested too deep"),
    ("1" * 400 + "*s", "'Y'|digits|range"),
])
def test_a_parsed_admittance_is_bounded_before_work(text, match):
    import time
    t0 = time.perf_counter()
    with pytest.raises(isd.ParameterError, match=match):
        isd.realize(text)
    assert time.perf_counter() - t0 < 5


def test_an_error_names_what_was_typed():
    with pytest.raises(isd.ParameterError) as err:
        isd.realize("1400 s^2")
    assert "'1400 s^2'" in str(err.value) and "pole of order 2 at infinity" in str(err.value)


def test_realize_is_exact_up_to_the_largest_degree_it_parses():
    # issue 40: 26 lossless branches beside a damper ended in "realization bug: Bott-Duffin
    # branch residue nan" after ~30 s (25 were fine). Now the largest degree an expression
    # may have (MAX_PARSED_DEGREE = 60: 30 branches) realizes in seconds, and the network
    # is Y at every frequency by the node equations in 40 digits (tests/nodal.py), an
    # independent route from the network algebra realize checks itself with
    import time
    from isd_control.networks.positive_real import MAX_PARSED_DEGREE
    n = MAX_PARSED_DEGREE // 2
    text = "1 + " + " + ".join(f"s/(s^2 + {i})" for i in range(1, n + 1))
    t0 = time.perf_counter()
    r = realize(text)
    assert time.perf_counter() - t0 < 60                  # measured 2 s here (36 s for 26)
    kinds = [type(el).__name__ for el in r.network.elements()]
    assert kinds.count("Damper") == 1 and len(kinds) == 2 * n + 1      # Foster form
    for w in (0.3, 1.5, 2.7, 4.3, 12.0):                # between the poles at sqrt(i)
        s = 1j * w
        want = 1 + sum(s / (s * s + i) for i in range(1, n + 1))
        assert abs(nodal_mp(r.network, s) - want) <= 1e-10 * abs(want)


def test_compact_name_of_a_bridge_inside_a_series_network():
    # issue 40: realize returns bridges nested in series and parallel networks, and
    # compact_name failed on them
    net = isd.series(isd.Spring("k0"), isd.bridge(isd.Spring("k1"), isd.Damper("c1"),
                                                   isd.Inerter("b1"), isd.Spring("k2"),
                                                   isd.Damper("c2")))
    assert isd.compact_name(net) == "k0 — bridge(k1, c1; b1, k2; c2)"


def test_a_non_ascii_expression_in_a_c_locale_is_a_usage_error(tmp_path):
    # issue 40: in a C locale any non-ASCII character of a realize expression was an
    # internal UnicodeEncodeError; it is a one-line named error, exit 2
    import os
    import subprocess
    import sys
    env = {k: v for k, v in os.environ.items() if not k.startswith(("LC_", "LANG", "PYTHONIOENCODING"))}
    env.update(LC_ALL="C", LANG="C", PYTHONUTF8="0")
    exe = os.path.join(os.path.dirname(sys.executable), "isd-control")     # as a user types it
    proc = subprocess.run([exe, "realize", "1 + 2·s"], env=env, capture_output=True, cwd=tmp_path)
    proc.stderr = proc.stderr.decode("ascii", "replace")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "parameter 'admittance'" in proc.stderr
