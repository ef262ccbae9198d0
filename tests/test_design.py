"""General optimization: design spaces, goals, the certificate and optimize(variables=...)."""

import numpy as np
import pytest

import isd_control as isd
from isd_control import DesignSpace, Goal, UnifiedObjective
from isd_control.optimization.certificate import CERTIFY_FATOL, pattern_search
from isd_control.optimization.objective import FEASIBILITY_TOL

B_RANGE = (87.7, 9475.0)          # the eccentric inerter's reach within the paper's bounds
TUNED = isd.parallel(isd.Spring("k"), isd.series(isd.Inerter("b"),
                                                  isd.parallel(isd.Damper("c"), isd.Spring("k1"))))
TUNED_VARS = {"b": B_RANGE, "c": (0.0, 4000.0), "k1": (1e3, 1e6)}


def test_design_space_scales_and_round_trips():
    s = DesignSpace(TUNED, TUNED_VARS)
    assert [v.log for v in s.variables] == [True, False, True]      # decades -> log
    X = np.array([[500.0, 1200.0, 3e4], [87.7, 0.0, 1e6]])
    np.testing.assert_allclose(s.from_internal(s.to_internal(X)), X, rtol=1e-14)
    np.testing.assert_array_equal(s.from_unit(np.zeros(3)), [87.7, 0.0, 1e3])
    np.testing.assert_allclose(s.from_unit(np.ones(3)), [9475.0, 4000.0, 1e6], rtol=1e-14)
    forced = DesignSpace(TUNED, {"b": (100.0, 200.0, "log"), "c": (1.0, 4000.0, "linear")},
                         {"k1": 3e4})
    assert [v.log for v in forced.variables] == [True, False]


def test_dynamic_space_is_the_same_cars():
    # the (e, p) space and its (b) equivalent give the same RMS values at equal b
    s = DesignSpace("series", {"e": (0.0, 0.1), "c": (0.0, 4000.0), "p": (0.005, 0.03)})
    d = s.dynamic()
    assert d.names == ("c", "b")
    lo, hi = d.bounds[0][1], d.bounds[1][1]
    # eq. (2) at the corners: b(e=0, p=0.03) and b(e=0.1, p=0.005)
    assert lo == pytest.approx(isd.inertance(0.0, 0.03)) and hi == pytest.approx(isd.inertance(0.1, 0.005))
    e, p, c = 0.046, 0.015, 1317.0
    r1 = isd.h2_rms("series", s.full_params([e, c, p])).as_array()
    r2 = isd.h2_rms("series", d.full_params([c, float(isd.inertance(e, p))])).as_array()
    np.testing.assert_allclose(r1, r2, rtol=1e-13)


@pytest.mark.parametrize("variables, params, match", [
    ({"x": (0, 1)}, None, "variables"),
    ({"b": (1, 2), "e": (0, 0.1)}, None, "variables"),
    ({"c": (4000, 0)}, None, "lower > upper"),
    ({"c": (-1, 10)}, None, ">= 0"),
    ({"c": (0, np.nan)}, None, "finite"),
    ({"c": (0, 10, "cubic")}, None, "'log' or 'linear'"),
    ({"c": (0, 10, "log")}, None, "lower > 0"),
    ({"c": (0, 10)}, {"c": 5.0}, "design variable"),
    ({}, None, "non-empty"),
])
def test_bad_design_spaces(variables, params, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        DesignSpace("series", variables, params)


def test_goals_by_hand():
    R = np.array([[0.9, 0.8, 0.95], [1.2, 0.7, 0.9], [np.inf, np.inf, np.inf],
                  [1.0 + FEASIBILITY_TOL / 2, 0.5, 0.5]])
    eq11 = Goal.parse("eq11")
    np.testing.assert_allclose(eq11.value(R), [2.65, 2.8 + 100.0, np.inf, R[3].sum()],
                               rtol=1e-15)
    np.testing.assert_array_equal(eq11.feasible(R), [True, False, False, True])
    w = Goal.parse({"body_acceleration": 2.0, "dynamic_tire_load": 1.0})
    np.testing.assert_allclose(w.value(R[:2]), [2 * 0.9 + 0.95, 2 * 1.2 + 0.9], rtol=1e-15)
    assert np.isposinf(w.value(R[2])) and not np.isnan(w.value(R[2]))
    c = Goal.parse("suspension_working_space")
    np.testing.assert_array_equal(c.value(R[:2]), [0.8, 0.7 + 100.0])   # BA = 1.2 breaks it
    np.testing.assert_array_equal(c.feasible(R[:2]), [True, False])
    np.testing.assert_allclose(c.violation(R[:2]), [0.0, 0.2 - FEASIBILITY_TOL], rtol=1e-12)
    # the paper's combine is eq. (11)
    np.testing.assert_array_equal(UnifiedObjective.combine(R), eq11.value(R))


@pytest.mark.parametrize("spec, match", [("foo", "objective"), ({"x": 1.0}, "objective"),
                                         ({"body_acceleration": -1.0}, "weight"),
                                         ({"body_acceleration": 0.0}, "at least one"),
                                         (3, "objective")])
def test_bad_goals(spec, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        Goal.parse(spec)


def test_pattern_search_finds_a_bound_optimum():
    # minimum outside the cube: the search ends on the face, in all coordinates
    f = lambda U: np.sum((U - np.array([1.3, 0.25])) ** 2, axis=1)
    U, F, n = pattern_search(f, [[0.1, 0.9], [0.5, 0.5]])
    np.testing.assert_allclose(U, [[1.0, 0.25], [1.0, 0.25]], atol=1e-6)


def test_certificate_in_b_c_equals_the_paper_route():
    # the paper's [e, c, p] objective and the same layout in (b, c): one optimum
    paper = isd.certify(UnifiedObjective("series"))
    bc = isd.certify(UnifiedObjective("series", variables={"b": UnifiedObjective("series").b_range,
                                                            "c": (0.0, 4000.0)}))
    assert paper.feasible and bc.feasible
    assert bc.objective == pytest.approx(paper.objective, rel=1e-10)
    assert paper.n_agree >= 2          # more than one start reached it


def _grid_min(objective, n):
    """The least J over a full grid of the design space (an independent, exhaustive route)."""
    space = objective.space
    axes = [np.linspace(0.0, 1.0, n)] * len(space.variables)
    U = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(axes))
    J = objective(space.from_unit(U))
    return float(np.min(J))


@pytest.mark.slow
def test_certificate_is_no_worse_than_an_exhaustive_grid():
    J = UnifiedObjective(TUNED, variables=TUNED_VARS)
    cert = isd.certify(J)
    grid = _grid_min(J, 40)              # 64000 designs
    # the grid is coarse: it can only be worse; a better grid point would expose a miss
    assert cert.objective <= grid + CERTIFY_FATOL
    assert grid - cert.objective < 0.02  # and the grid comes close (a resolution of 1/39)


def test_constrained_goal_against_a_grid():
    # minimize BA with SWS and DTL not worse than passive, in (b, c)
    J = UnifiedObjective("series", variables={"b": B_RANGE, "c": (0.0, 4000.0)},
                         goal="body_acceleration")
    cert = isd.certify(J)
    R = J.ratios(params=cert.params)
    assert cert.feasible and R[1] <= 1 + FEASIBILITY_TOL and R[2] <= 1 + FEASIBILITY_TOL
    assert R[0] == pytest.approx(cert.objective, rel=1e-15)
    b = np.geomspace(*B_RANGE, 400)[:, None]
    c = np.linspace(0.0, 4000.0, 400)[None, :]
    Rg = J.ratios(params={"b": b, "c": c})
    ok = np.all(Rg[..., 1:] <= 1.0, axis=-1)
    assert cert.objective <= Rg[..., 0][ok].min() + 1e-12
    assert Rg[..., 0][ok].min() - cert.objective < 2e-3


@pytest.mark.bitwise
def test_optimize_any_network_with_de():
    res = isd.optimize(TUNED, variables=TUNED_VARS, algorithm="de", seed=0)
    assert res.feasible and sorted(res.params) == ["b", "c", "k1"]
    assert res.gap >= -1e-9 and res.gap < 1e-6           # DE and the certificate agree
    # the reported RMS values are those of h2_rms at result.params
    np.testing.assert_array_equal(res.rms.as_array(), isd.h2_rms(TUNED, res.params).as_array())
    ref = isd.h2_rms("passive").as_array()
    assert res.objective == pytest.approx(np.sum(res.rms.as_array() / ref), rel=1e-14)
    # the tuned structure beats the paper's series layout (atlas finding, by an independent route)
    assert res.objective < isd.certify(UnifiedObjective("series")).objective - 0.1
    assert "DE optimum" in res.summary() and res.equivalent_geometries is None  # b undeclared


def test_optimize_keeps_eccentric_geometry_as_variables():
    res = isd.optimize("series", variables={"e": (0.0, 0.1), "c": (0.0, 4000.0),
                                            "p": (0.005, 0.03)}, algorithm="de", seed=0)
    assert sorted(res.x) == ["b", "c", "e", "p"] and sorted(res.params) == ["c", "e", "p"]
    assert res.x["b"] == pytest.approx(float(isd.inertance(res.x["e"], res.x["p"])), rel=1e-14)
    ep = res.equivalent_geometries
    np.testing.assert_allclose(isd.inertance(ep[:, 0], ep[:, 1]), res.x["b"], rtol=1e-12)


def test_infeasible_goal_is_reported():
    res = isd.optimize("parallel", variables={"b": B_RANGE, "c": (0.0, 4000.0)},
                       algorithm="de", seed=0)
    assert not res.feasible and not res.certificate.feasible
    assert "NOT FEASIBLE" in res.summary() and res.certificate.max_ratio_min > 1


def test_optimize_bad_input():
    with pytest.raises(isd.ParameterError, match="algorithm"):
        isd.optimize("series", algorithm="pso")
    with pytest.raises(isd.ParameterError, match="bounds"):
        isd.optimize("series", variables={"c": (0, 1)}, bounds=([0, 0, 0.005], [0.1, 4000, 0.03]))
    with pytest.raises(isd.ParameterError, match="variables="):
        isd.optimize(TUNED)                  # no [e, c, p] here: variables needed
