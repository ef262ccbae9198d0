"""The unified objective, the GA, its certification and the Pareto fronts."""

import numpy as np
import pytest

import isd_control as isd
import isd_control.paper as paper
from isd_control import RoadModel, UnifiedObjective
from isd_control.optimization.certificate import CERTIFY_FATOL


def test_objective_by_hand():
    # eq. (11) evaluated from h2_rms directly
    J = UnifiedObjective("series")
    r = isd.h2_rms("series", {"e": 0.046, "c": 1317.0, "p": 0.015}).as_array()   # Table 2
    p = isd.h2_rms("passive", {"c": 1000.0}).as_array()
    assert float(J([0.046, 1317.0, 0.015])) == pytest.approx(np.sum(r / p), rel=1e-14)
    # a punished design: the parallel optimum of Table 3 is worse in BA and DTL
    Jp = UnifiedObjective("parallel")
    rp = isd.h2_rms("parallel").as_array()
    assert float(Jp([0.0064, 1959.0, 0.026])) == pytest.approx(np.sum(rp / p) + 100.0, rel=1e-14)


def test_objective_does_not_depend_on_the_road_noise_scale():
    X = np.array([[0.046, 1317.0, 0.015], [0.02, 800.0, 0.01], [0.09, 3000.0, 0.028]])
    base = UnifiedObjective("series")(X)
    for road in (RoadModel.iso8608("A"), RoadModel.iso8608("F"), RoadModel(gain="paper_eq10")):
        np.testing.assert_allclose(UnifiedObjective("series", road=road)(X), base, rtol=1e-13)
    # but it does depend on the speed (the filter pole 0.111 v)
    assert not np.allclose(UnifiedObjective("series", road=RoadModel(v=35.0))(X), base, rtol=1e-6)


def test_objective_is_inf_never_nan():
    J = UnifiedObjective("series")
    vals = J(np.array([[0.05, 0.0, 0.01], [0.0, 4000.0, 0.03], [0.1, 1e-9, 0.005]]))
    assert not np.any(np.isnan(vals))
    assert np.isposinf(vals[0]) and np.isfinite(vals[1])


@pytest.mark.parametrize("bounds", [
    ([0.0, 0.0], [0.1, 4000.0]),                  # wrong length
    ([0.1, 0.0, 0.005], [0.0, 4000.0, 0.03]),     # lb > ub
    ([0.0, 0.0, 0.0], [0.1, 4000.0, 0.03]),       # p = 0
    ([0.0, np.nan, 0.005], [0.1, 4000.0, 0.03]),
])
def test_bad_bounds(bounds):
    with pytest.raises(isd.ParameterError, match="bounds"):
        UnifiedObjective("series", bounds=bounds)


def test_equivalent_geometries_keep_b():
    ep = isd.equivalent_geometries(600.0)
    assert len(ep) > 10
    np.testing.assert_allclose(isd.inertance(ep[:, 0], ep[:, 1]), 600.0, rtol=1e-12)
    lb, ub = paper.PAPER_BOUNDS
    assert np.all((ep[:, 1] >= lb[2]) & (ep[:, 1] <= ub[2]))
    assert isd.equivalent_geometries(1e6).shape == (0, 2)     # out of reach


#: The pinned GA run of these tests (seed 1, the paper's population 40 and stall 200).
SEED = 1
#: Measured on x86_64 (numpy 2.4, pymoo 0.6.2): GA J - certified J = 2.17e-5 for seed 1
#: (seeds 0-3: 2.2e-5 ... 1.2e-4). A GA guarantees no accuracy: this bounds the pinned run,
#: with room for the last-digit differences of another BLAS or numpy.
PINNED_GAP = 5e-5


@pytest.fixture(scope="module")
def series_run():
    return isd.optimize("series", seed=SEED)


@pytest.mark.slow
def test_ga_series_optimum_is_certified(series_run):
    res = series_run
    cert = res.certificate
    print("\n" + res.summary())
    assert res.feasible and cert.feasible
    # the GA never beats the certificate by more than the certificate's own polish tolerance
    assert res.objective >= cert.objective - CERTIFY_FATOL
    # and the pinned run lands within the measured gap
    assert res.gap < PINNED_GAP
    # both beat the paper's Table 2 design evaluated in the same model
    J_paper = float(UnifiedObjective("series")(paper.design_vector("series")))
    assert res.objective < J_paper
    # the reported RMS values and ratios are consistent with h2_rms at x
    x = res.x
    again = isd.h2_rms("series", {"e": x["e"], "c": x["c"], "p": x["p"]}).as_array()
    np.testing.assert_allclose(res.rms.as_array(), again, rtol=1e-14)
    assert x["b"] == pytest.approx(isd.inertance(x["e"], x["p"]), rel=1e-14)
    # the history is the best J per generation: non-increasing, ending at the optimum
    assert np.all(np.diff(res.history) <= 0) and res.history[-1] == pytest.approx(res.objective)
    # it stopped because of the stall criterion: the last 200 generations did not improve
    assert res.n_generations == len(res.history) >= 200
    assert res.history[-200] - res.history[-1] <= 1e-12
    np.testing.assert_allclose(isd.inertance(res.equivalent_geometries[:, 0],
                                             res.equivalent_geometries[:, 1]), x["b"], rtol=1e-12)


@pytest.mark.slow
def test_same_seed_same_result_and_no_seed_beats_the_certificate(series_run):
    again = isd.optimize("series", seed=SEED, certify_result=False)
    assert again.x == series_run.x and again.objective == series_run.objective
    cert = series_run.certificate.objective
    for seed in (2, 3):
        other = isd.optimize("series", seed=seed, certify_result=False)
        assert other.objective >= cert - CERTIFY_FATOL


@pytest.mark.slow
def test_parallel_layout_has_no_feasible_design():
    res = isd.optimize("parallel", seed=0)
    print("\n" + res.summary())
    assert not res.feasible and not res.certificate.feasible
    assert res.objective > paper.PUNISHMENT
    assert "NOT FEASIBLE" in res.summary() and "no feasible design" in res.summary()
    # independent check: BA grows with b and already exceeds passive at the smallest b
    J = UnifiedObjective("parallel")
    b_min, _ = J.b_range
    r = J.ratios(params={"b": np.array([b_min, 2 * b_min]), "c": np.array([4000.0, 4000.0])})
    assert r[0, 0] > 1.0 and r[1, 0] > r[0, 0]


def test_pareto_front_is_non_dominated_and_plots(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    front = isd.pareto_front("series", pop_size=30, n_generations=25, seed=0)
    F = front.F
    for i in range(len(F)):
        others = np.delete(F, i, axis=0)
        assert not np.any(np.all(others <= F[i], axis=1) & np.any(others < F[i], axis=1))
    np.testing.assert_allclose(
        UnifiedObjective("series").ratios(front.X), F, rtol=1e-12)
    ratios = UnifiedObjective("series").ratios(paper.design_vector("series"))
    fig, axes = isd.pareto_plot(front, {"paper (Table 2)": ratios})
    fig.savefig(tmp_path / "pareto.png")
    assert len(axes) == 3
    matplotlib.pyplot.close(fig)


def test_progress_goes_to_stderr(capsys):
    isd.optimize("series", seed=0, stall_generations=5, certify_result=False, progress=True)
    err = capsys.readouterr().err
    assert "GA series: generation" in err
    isd.optimize("series", seed=0, stall_generations=5, certify_result=False)
    assert capsys.readouterr().err == ""
