"""The positive-real bound: the class is PR, the bound sits below the atlas's structures of
its degree, equals the best one where that is the optimum, and its realization's H2
values, recomputed through python-control, are the bound's."""

import control
import numpy as np
import pytest

import isd_control as isd
from isd_control.networks.structures import enumerate_networks
from isd_control.networks.synthesis import realize
from isd_control.optimization.atlas import optimize_structure
from isd_control.optimization.bound import PositiveRealClass, optimize_positive_real
from isd_control.optimization.objective import FEASIBILITY_TOL


def _structure(name):
    for n in range(1, 5):
        for s in enumerate_networks(n):
            if s.name == name:
                return s
    raise KeyError(name)


@pytest.mark.parametrize("degree", [1, 2, 3])
def test_every_parameter_vector_gives_a_positive_real_strut(degree):
    space = PositiveRealClass(degree)
    rng = np.random.default_rng(degree)
    lo, hi = np.array(space.bounds).T
    theta = lo + rng.random((40, space.n_parameters)) * (hi - lo)
    num, den = space.polynomials(theta)
    A, B, C, S, b = space.matrices(theta)
    w, y = space.omega_scale, space.admittance_scale
    for i in range(len(theta)):
        assert isd.positive_real((num[i], den[i])), theta[i]          # exact verdict
        # a second route: python-control's state space of the same matrices, at jω
        G = control.ss(A[i] * w, B[i][:, None] * w, C[i][None, :] * y, S[i] * y)
        for s in (0.3j, 7j, 80j):
            want = complex(G(s)) + b[i] * s
            got = np.polyval(num[i], s) / np.polyval(den[i], s)
            assert got == pytest.approx(want, rel=1e-9)


def test_below_the_search_box_the_class_stays_positive_real():
    # the diagonal's continuation below the box (down to 0 and past it) keeps W = L Lᵀ >= 0:
    # still PR, and singular dissipations are finite parameter vectors
    space = PositiveRealClass(2)
    rng = np.random.default_rng(7)
    lo, hi = np.array(space.bounds).T
    theta = lo + rng.random((40, space.n_parameters)) * (hi - lo)
    theta[:, [0, 2]] = rng.uniform(-12.0, -7.0, (40, 2))          # the two diagonal entries of R
    num, den = space.polynomials(theta)
    for i in range(len(theta)):
        assert isd.positive_real((num[i], den[i])), theta[i]


def _reached(space, net, values):
    """θ of the network's admittance, its class's transfer function against the network's at jω
    (python-control on both sides; the construction's own check is on coefficients)."""
    theta = space.parameters(net, values)
    got, want = space.admittance(theta), net.admittance(values)
    for s in (0.05j, 0.7j, 6j, 60j, 900j):
        assert complex(got(s)) == pytest.approx(complex(want(s)), rel=1e-8, abs=1e-12 * abs(want(s)))
    return theta


@pytest.mark.parametrize("max_elements, max_inerters", [(5, 1), (5, 2)])
def test_every_atlas_network_is_a_parameter_vector_of_its_class(max_elements, max_inerters):
    # the class is complete: every network X of the atlas (k ∥ X, up to five elements, with one
    # or two inerters), at random values, is constructed as a θ of the class of its degree by
    # the positive-real lemma, including those whose dissipation must be singular (Re Z(jω) = 0
    # at 0 and at infinity, as for b — c — k1) and lossless parts (b — k1: a rotation in J)
    rng = np.random.default_rng(max_inerters)
    singular = lossless = 0
    for n in range(1, max_elements + 1):
        for s in enumerate_networks(n, max_inerters=max_inerters):
            values = {k: float(10 ** rng.uniform(1.5, 3.5)) for k in s.network.symbols}
            test = isd.positive_real(s.network, values)
            degree = len(test.den) - 1
            space = PositiveRealClass(max(degree, 1), b_max=1e6)
            theta = _reached(space, s.network, values)
            A, *_ = space.matrices(theta)
            R = -(A + np.swapaxes(A, -1, -2)) / 2
            eig = np.linalg.eigvalsh(R)
            singular += eig.min() <= 1e-9 * max(eig.max(), 1e-300)
            lossless += bool(np.any(np.abs(np.linalg.eigvals(A).real) <= 1e-9))
    assert singular > 0 and lossless > 0, (singular, lossless)


@pytest.mark.parametrize("Z, match", [
    (([1.0, -1.0], [1.0, 1.0]), "positive real"),                    # (s - 1)/(s + 1)
    (isd.Spring(1000.0), "pole at s = 0"),
    (isd.parallel(isd.Inerter(2e6), isd.Damper(10.0)), "b_max"),
    ((np.poly([-1.0, -2.0, -3.0]), np.poly([-1.5, -2.5, -3.5])), "degree 3"),
])
def test_parameters_of_what_is_not_in_the_class_is_a_named_error(Z, match):
    with pytest.raises(isd.ParameterError, match=match) as info:
        PositiveRealClass(2).parameters(Z)
    assert "'Z'" in str(info.value)


def _check_realization(res, vehicle_k=22000.0, params=None, road=None):
    """The optimum realized; its quarter car through python-control gives the bound's RMS."""
    assert isd.positive_real(res.Z)
    r = realize(res.Z)
    params = dict(params or {})
    strut = isd.parallel(isd.Spring(params.pop("k", vehicle_k)), r.network)
    ctl = isd.h2_rms(strut, params or None, road, method="control").as_array()
    # control.lyap on a model of up to 9 states, against the recursion's: 1e-8
    np.testing.assert_allclose(ctl, list(res.rms.values()), rtol=1e-8)
    return r


def test_degree_one_without_inertance_at_infinity_is_the_series_layout():
    # the class k/s + G, G PR of degree 1, holds k ∥ (b — c) and k ∥ c1 ∥ (b — c2); its
    # optimum for eq. (11) is the series layout's, found by the atlas's route independently
    res = optimize_positive_real(degree=1, b_max=0.0, seed=0, maxiter=100, starts=8)
    atlas_route = optimize_structure(_structure("k ∥ (b — c)"))
    assert res.feasible and res.objective == pytest.approx(atlas_route.objective, rel=1e-8)
    r = _check_realization(res)
    big = {type(el).__name__: v for el in r.network.elements()
           for v in [getattr(el, {isd.Spring: "k", isd.Damper: "c", isd.Inerter: "b"}[type(el)])]
           if v > 1.0}
    # J is flat at the optimum: b and c agree with the atlas's to about 1e-4
    assert big["Inerter"] == pytest.approx(atlas_route.params["b"], rel=1e-3)
    assert big["Damper"] == pytest.approx(atlas_route.params["c"], rel=1e-3)


def test_the_readmes_bound_meets_its_constraints_and_its_j_is_its_ratios_sum():
    # the README's `bound --degree 1 --starts 8` (the defaults otherwise): SLSQP had ended
    # 1.7e-8 above a ratio of 1, so the bound was reported infeasible with J = 102.76 (the
    # punishment); moved onto the constraint, it is feasible, J the sum of the ratios, and
    # below the series layout's optimum by the atlas's route (an independent search)
    res = optimize_positive_real(degree=1, starts=8)
    assert res.feasible and max(res.ratios.values()) <= 1.0 + FEASIBILITY_TOL
    assert res.objective == pytest.approx(sum(res.ratios.values()), rel=1e-15)
    series = optimize_structure(_structure("k ∥ (b — c)"))
    assert res.objective <= series.objective * (1 + 1e-8)


@pytest.mark.slow
def test_the_bounds_lie_below_the_atlas_structures_of_their_degree():
    # the search alone (no atlas starts: those put it below them by construction), on a
    # small budget, gets below the structures found by the atlas's route
    one = optimize_positive_real(degree=1, seed=0, maxiter=60, popsize=10, starts=2, atlas=None)
    series = optimize_structure(_structure("k ∥ (b — c)"))
    assert one.feasible and one.objective <= series.objective
    two = optimize_positive_real(degree=2, seed=0, maxiter=50, popsize=8, starts=2, atlas=None)
    # the best structure of up to five elements (docs/performance.md, the atlas section)
    best5 = optimize_structure(_structure("k ∥ (b — (c1 ∥ (c2 — k1)))"))
    assert two.feasible and two.objective <= best5.objective <= one.objective
    for res in (one, two):
        _check_realization(res)
        assert res.gap == res.gap                                   # a number, not NaN


@pytest.mark.parametrize("kwargs, match", [
    ({"degree": 0}, "degree"), ({"degree": 9}, "degree"), ({"degree": "2"}, "degree"),
    ({"b_max": -1.0}, "b_max"), ({"seed": -1}, "seed"), ({"params": {"ms": -1.0}}, "ms"),
    ({"params": {"zz": 1.0}}, "zz"), ({"limits": {"c.force": 800.0}}, "limits"),
])
def test_bad_input_is_a_named_error(kwargs, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        optimize_positive_real(**kwargs)


def test_the_half_car_is_refused_by_name():
    with pytest.raises(isd.ParameterTypeError, match="quarter car"):
        optimize_positive_real(isd.HalfCar("series", "series"), degree=1)


@pytest.mark.parametrize("name, degree", [
    ("k ∥ (b — c)", 1), ("k ∥ c1 ∥ (b — c2)", 1), ("k ∥ (c1 — (c2 ∥ b))", 2),
])
def test_the_atlas_networks_of_a_degree_are_in_the_class(name, degree):
    # round trip: a network X of degree n, its admittance sampled, reached by a parameter
    # vector of the degree-n class (by least squares from the class's own starts) to the
    # rounding of the sampled response; X's poles lie in the open left half-plane, so X is
    # inside the class, not on its boundary
    from isd_control.optimization.fit import fit_admittance
    s = _structure(name)
    rng = np.random.default_rng(degree)
    values = {k: float(10 ** rng.uniform(2, 3.5)) for k in s.network.symbols}
    Z = s.network.admittance(values)
    w = np.logspace(-1, 3, 30)
    data = np.array([complex(Z(1j * x)) for x in w])
    fit = fit_admittance(w, data, degree=degree, static_stiffness=False, starts=4)
    assert fit.error < 1e-7, (name, fit.error)
    got = np.array([complex(fit.admittance(1j * x)) for x in w])
    np.testing.assert_allclose(got, data, rtol=1e-6)


# The literature's quarter car (Smith & Wang 2004; Scheibe & Smith 2009): 250 / 35 kg, a
# 150 kN/m tire, white-noise road velocity of two-sided roughness κ = 5e-7 m³/cycle at
# V = 25 m/s; J1 the RMS body acceleration alone, here at a static stiffness of 60 kN/m.
KAPPA, LIT_V, N0 = 5e-7, 25.0, 0.1
LIT_CAR = {"ms": 250.0, "mu": 35.0, "k": 60e3, "kt": 150e3}


def _literature_road():
    return isd.RoadModel.white_velocity(KAPPA, v=LIT_V, n0=N0)


def test_the_literature_road_is_white_velocity_of_gain_two_pi_root_kappa_v():
    # the one-sided ISO Gq of a two-sided κ is 2 κ / n0²: the road's noise gain
    # π n0 √(2 Gq v) is then the literature's 2π √(κ V), typed here from the papers
    road = _literature_road()
    assert road.pole == 0.0 and road.variance == float("inf")
    assert road == isd.RoadModel(gq=2 * KAPPA / N0**2, v=LIT_V, n0=N0, cutoff=0.0)
    assert road.noise_gain == pytest.approx(2 * np.pi * np.sqrt(KAPPA * LIT_V), rel=1e-15)
    # a second route: the literature's J1 = 2π √(κ V) ‖H‖₂, H = z̈s / żr of the passive
    # car (written here by hand), ‖H‖₂² = (1/π) ∫_0^∞ |H(jω)|² dω by quadrature
    import scipy.integrate
    ms, mu, k, kt, c = 250.0, 35.0, 60e3, 150e3, 1000.0

    def H(w):                          # z̈s / żr = s zs/zr; the two-mass car by hand
        s = 1j * w
        num = kt * (c * s + k)
        den = (ms * s**2 + c * s + k) * (mu * s**2 + c * s + k + kt) - (c * s + k) ** 2
        return s * num / den
    norm2 = scipy.integrate.quad(lambda w: abs(H(w)) ** 2, 0, np.inf, limit=400, epsabs=0,
                                 epsrel=1e-11)[0] / np.pi
    J1 = 2 * np.pi * np.sqrt(KAPPA * LIT_V) * np.sqrt(norm2)
    got = isd.h2_rms("passive", {**LIT_CAR, "c": c}, road).body_acceleration
    # quadrature to 1e-11 relative against the exact H2 route
    assert got == pytest.approx(J1, rel=1e-9)
    with pytest.raises(isd.ParameterError, match="kappa"):
        isd.RoadModel.white_velocity(-1.0)


@pytest.mark.slow
def test_the_bound_is_below_every_network_on_the_literatures_car():
    # issue 42: the global search alone stalled at J1 = 1.549928 for every seed, above the
    # three-element k ∥ (b — (c ∥ k1)) at 1.548016; an independent multistart found
    # 1.5426725 in the class (exact PR test passed). Started from the atlas's structures,
    # the bound reaches it and says which start won
    goal = {"body_acceleration": 1.0}
    res = optimize_positive_real(degree=2, b_max=0.0, params=LIT_CAR, road=_literature_road(),
                                 objective=goal)
    three = optimize_structure(_structure("k ∥ (b — (c ∥ k1))"), objective=goal,
                               params=LIT_CAR, road=_literature_road())
    # 1.548016 (the value of the fixed three-element strut, to its 7 digits)
    assert three.rms["body_acceleration"] == pytest.approx(1.548016, abs=5e-7)
    J1 = res.rms["body_acceleration"]
    assert J1 <= three.rms["body_acceleration"]
    # the independent search's 1.5426725 is rounded to 8 digits: at most half a unit above
    assert J1 <= 1.5426725 + 5e-8
    assert res.start.startswith("atlas "), res.start
    assert dict(res.outcomes)[res.start] == pytest.approx(res.objective, rel=1e-12)
    # no start ends below the result, each atlas structure held is among the starts
    assert min(f for _, f in res.outcomes) == pytest.approx(res.objective, rel=1e-12)
    assert "atlas k ∥ (b — (c ∥ k1))" in dict(res.outcomes)
    # a second route: the optimum realized as a network, evaluated by python-control
    _check_realization(res, params=LIT_CAR, road=_literature_road())
    assert isd.positive_real(res.admittance)


@pytest.mark.slow
def test_the_degree_three_bound_on_the_paper_car_is_not_above_the_class_point_found_apart():
    # issue 42: the degree-3 bound was reported as 2.651212 on one CPU while a strut of the
    # class inside its box reaches J = 2.6433596 (an independent multistart, confirmed by
    # the exact PR test, the realization, Lyapunov, quadrature and h2_rms). The atlas's
    # starts carry the search there on any CPU: with a global search of 30 generations and
    # no Sobol starts at all, the descents from the structures of up to four elements reach it
    res = optimize_positive_real(degree=3, seed=0, maxiter=30, starts=0)
    assert res.feasible
    # 2.6433596 is the value rounded to 8 digits: at most half a unit above it
    assert res.objective <= 2.6433596 + 5e-8
    assert res.start.startswith("atlas "), res.start
    # the best atlas structure of up to four elements is above it (the bound is not one of
    # them): the 4-element atlas's best, 2.6692 (docs/performance.md's atlas section)
    atlas_best = min(f for k, f in res.outcomes if k.startswith("atlas "))
    assert atlas_best == res.objective
    _check_realization(res)
