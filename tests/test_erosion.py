"""The erosion study: its routes against each other and their limits."""

import pytest

import isd_control as isd
from isd_control.app.erosion import erosion_plot, erosion_study
from isd_control.numerics.devices import Device
from isd_control.numerics.nonlinear import nonlinear_monte_carlo


def test_the_exact_and_linearized_rows_reach_their_limits():
    # friction 0 is the ideal series design, a coupling of 1e12 N/m a rigid one (the exact
    # network k ∥ (b — k_c — c) against the layout's own H2), and the vanishing friction is
    # where the linearized body acceleration equals the passive car's
    st = erosion_study(monte_carlo=False, friction=(0.0, 60.0), coupling=(1e12,))
    passive, ideal = st.passive, st.ideal
    f0 = st.table("friction")[0]
    for k in isd.OUTPUTS:
        assert f0[f"ratio_{k}"] == pytest.approx(ideal[k] / passive[k], rel=1e-12)
        assert st.table("coupling")[0][f"ratio_{k}"] == pytest.approx(ideal[k] / passive[k],
                                                                    rel=1e-6)
    lin = isd.linearized_friction(device=Device(friction=st.vanishing_friction))
    assert lin.rms.body_acceleration == pytest.approx(passive["body_acceleration"], rel=1e-5)
    assert 0 < st.vanishing_friction < 60.0 < 1e3     # the benefit is gone at 60 N


@pytest.mark.slow
def test_the_coupling_spring_simulated_is_the_exact_network():
    # the nonlinear simulation with a linear coupling spring (no backlash) against the exact
    # network's H2: z-scores of the Monte Carlo
    kc = 1e5
    st = erosion_study(monte_carlo=False, friction=(), coupling=(kc,))
    mc = nonlinear_monte_carlo("series", device=Device(coupling=kc), duration=12.0, dt=1e-3,
                               seed=6, n_replicates=8)
    row = st.table("coupling")[0]
    for k in isd.OUTPUTS:
        want = row[f"ratio_{k}"] * st.passive[k]
        assert abs(mc.__dict__[k][0] - want) < 4 * mc.standard_error[k][0], k


def test_the_monte_carlo_rows_and_the_plot():
    st = erosion_study(friction=(80.0,), coupling=(1e5,), backlash=(1e-3,),
                       stop_travel=(0.012,), duration=1.5, dt=1e-3, n_replicates=2)
    mc = [r for r in st.rows if r["route"] == "monte carlo"]
    assert [r["parameter"] for r in mc] == ["friction", "backlash", "stop_travel"]
    assert all(r["se_body_acceleration"] > 0 for r in mc)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = erosion_plot(st)
    assert len(axes) == 4 and axes[0].get_ylabel().startswith("RMS ratio")
    plt.close(fig)
    with pytest.raises(isd.ParameterError, match="friction"):
        erosion_study(friction="much", monte_carlo=False)
    with pytest.raises(isd.ParameterError, match="coupling"):
        erosion_study(coupling=(-1.0,), monte_carlo=False)


@pytest.mark.slow
def test_designing_for_the_rubbing_inerter():
    # without friction the search finds the ideal optimum of eq. (11) over (b, c) that the
    # certificate finds (another search on another route: 1e-4); with 40 N the paper's
    # series design breaks the constraints, a re-optimized one does not, and the simulation
    # of that design agrees with its linearization (3 %, as above)
    from isd_control.app.erosion import design_for_friction
    lo, hi = isd.UnifiedObjective("series").b_range
    cert = isd.certify(isd.UnifiedObjective("series", variables={"b": (lo, hi), "c": (0.0, 4000.0)}))
    d0 = design_for_friction(0.0, bounds={"b": (200.0, 1500.0), "c": (500.0, 3000.0)}, n_grid=5)
    assert d0.objective == pytest.approx(cert.objective, rel=1e-4)
    d = design_for_friction(40.0, bounds={"b": (300.0, 1200.0), "c": (900.0, 1800.0)}, n_grid=6)
    assert d.feasible and d.paper_objective > 100 > d.objective
    mc = nonlinear_monte_carlo("series", d.params, Device(friction=40.0), duration=14.0, dt=1e-3,
                               seed=2, n_replicates=8)
    passive = isd.h2_rms("passive")
    for k in isd.OUTPUTS:
        assert mc.__dict__[k][0] / getattr(passive, k) == pytest.approx(d.ratios[k], rel=0.03), k
    with pytest.raises(isd.ParameterError, match="friction"):
        design_for_friction(-1.0)
    with pytest.raises(isd.ParameterError, match="bounds"):
        design_for_friction(10.0, bounds={"k": (1.0, 2.0)})


def test_the_study_of_a_strut_with_two_inerters():
    # any strut: the friction linearized on each inerter, the coupling exact in series with
    # each. Limits: friction 0 and a coupling of 1e12 N/m are the ideal strut (its own H2,
    # computed on the original network); at 50 N the row is the equivalent network built by
    # hand, each inerter beside its own c_eq (the per-inerter fixed point)
    net = isd.parallel(isd.Spring(), isd.series(isd.Inerter("b1"), isd.Damper()),
                       isd.series(isd.Inerter("b2"), isd.Damper("c2")))
    car = isd.QuarterCar(net, {"b1": 300.0, "b2": 100.0, "c2": 2000.0}, "two inerters")
    st = erosion_study(layout=car, monte_carlo=False, friction=(0.0, 50.0), coupling=(1e12,))
    ideal = isd.h2_rms(car).as_dict()
    f0, f50 = st.table("friction")
    for k in isd.OUTPUTS:
        assert f0[f"ratio_{k}"] * st.passive[k] == pytest.approx(ideal[k], rel=1e-12)
        assert st.table("coupling")[0][f"ratio_{k}"] * st.passive[k] == pytest.approx(
            ideal[k], rel=1e-6)
    (ce1, _), (ce2, _) = isd.linearized_friction(device=Device(friction=50.0),
                                                 layout=car).per_inerter
    by_hand = isd.parallel(
        isd.Spring(), isd.series(isd.parallel(isd.Inerter(300.0), isd.Damper(ce1)), isd.Damper()),
        isd.series(isd.parallel(isd.Inerter(100.0), isd.Damper(ce2)), isd.Damper(2000.0)))
    want = isd.h2_rms(by_hand).as_dict()
    for k in isd.OUTPUTS:
        assert f50[f"ratio_{k}"] * st.passive[k] == pytest.approx(want[k], rel=1e-12)
    assert ce1 != pytest.approx(ce2, rel=0.1)        # each inerter at its own velocity
    assert st.layout == "two inerters"


@pytest.mark.slow
def test_the_simulations_in_worker_processes_give_the_same_rows():
    # reproduce runs the erosion simulations in processes: each is seeded on its own, so the
    # rows are the same bit for bit as in this process, in the same order
    kw = dict(friction=(0.0,), coupling=(1e5,), backlash=(1e-3,), stop_travel=(0.02,),
              duration=0.5, dt=1e-3, n_replicates=2)
    here, pooled = erosion_study(**kw, workers=1), erosion_study(**kw, workers=2)
    assert pooled.rows == here.rows and len(here.rows) == 5
    with pytest.raises(isd.ParameterError, match="workers"):
        erosion_study(**kw, workers=0)
    with pytest.raises(isd.ParameterTypeError, match="monte_carlo"):
        erosion_study(monte_carlo="no")               # a string is no yes
