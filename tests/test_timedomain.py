"""Random-road simulation, Monte Carlo RMS against the analytic H2 values."""

import numpy as np
import pytest

import isd_control as isd

LAYOUTS = ["passive", "series", "parallel"]


@pytest.mark.parametrize("layout", LAYOUTS)
def test_monte_carlo_within_4_standard_errors_of_h2(layout):
    ref = isd.h2_rms(layout)                 # the paper's designs (Tables 2-3)
    mc = isd.monte_carlo_rms(layout, duration=200.0, dt=0.01, seed=7, n_replicates=20)
    z = mc.z_scores(ref)
    print(f"\n{layout}: MC {mc.as_array()} +- {mc.standard_error.as_array()}, "
          f"H2 {ref.as_array()}, z = {z}")
    assert np.all(np.abs(z) < 4)
    assert np.all(mc.standard_error.as_array() / ref.as_array() < 0.02)


@pytest.mark.slow
def test_standard_errors_are_calibrated():
    # over repeated seeds the z-scores (estimate - exact) / SE have a spread near 1
    # (t with 9 degrees of freedom: sd 1.13); 40 seeds x 3 responses x 2 layouts
    z = []
    for layout in ("passive", "series"):
        ref = isd.h2_rms(layout)
        for seed in range(40):
            mc = isd.monte_carlo_rms(layout, duration=40.0, dt=0.02, seed=seed, n_replicates=10)
            z.append(mc.z_scores(ref))
    z = np.array(z)
    sd = z.std(axis=0, ddof=1)
    print("\nz-score spread per response:", sd, "mean:", z.mean(axis=0))
    assert np.all((sd > 0.75) & (sd < 1.5))
    assert np.all(np.abs(z.mean(axis=0)) < 0.5)


def test_exact_at_a_coarse_step():
    # The exact discretization has no step-size bias: dt = 0.25 s (far beyond the
    # wheel-hop period of 0.09 s) still estimates the stationary RMS.
    ref = isd.h2_rms("series")
    mc = isd.monte_carlo_rms("series", duration=1000.0, dt=0.25, seed=3, n_replicates=10)
    assert np.all(np.abs(mc.z_scores(ref)) < 4)


def test_same_seed_same_result():
    a = isd.monte_carlo_rms("parallel", duration=30.0, seed=5, n_replicates=4)
    b = isd.monte_carlo_rms("parallel", duration=30.0, seed=5, n_replicates=4)
    c = isd.monte_carlo_rms("parallel", duration=30.0, seed=6, n_replicates=4)
    assert a == b and a.as_array().tolist() != c.as_array().tolist()


def test_designs_share_one_road():
    sim = isd.simulate(["passive", "series", ("passive again", "passive"),
                        ("stiff", "passive", {"c": 3000.0})], duration=30.0, dt=0.002, seed=2)
    assert sim.labels == ["passive", "series", "passive again", "stiff"]
    # the same design under two labels sees the same road: the same record (with a road drawn
    # per design they would differ by about their RMS). Not bit for bit: two identical blocks make
    # the joint noise covariance singular, and its square root (eigh) is exact only to about
    # sqrt(eps) ~ 1e-8 relative, amplified by the recursion to ~3e-6 of the RMS (measured).
    for name in isd.OUTPUTS:
        a, b = sim.outputs["passive again"][name], sim.outputs["passive"][name]
        assert np.abs(a - b).max() < 1e-4 * np.sqrt(np.mean(b**2)), name
    # and every design responds to the road that is returned: the deterministic response of
    # each design to sim.zr (first-order hold, from rest) matches its record once the start-up
    # transient has died out (t > 10 s, five time constants of the body mode). The hold
    # linearizes a rough (nowhere differentiable) road between samples: measured RMS error
    # 1-4 % of the record's RMS at dt = 2 ms; against an unrelated road it is ~136 %.
    late = sim.t > 10.0
    for label, layout, params in [("series", "series", None), ("stiff", "passive", {"c": 3000.0})]:
        y = isd.road_response(layout, params, sim.t, sim.zr)
        for name in isd.OUTPUTS:
            rec = sim.outputs[label][name][late]
            err = np.sqrt(np.mean((y[name][late] - rec) ** 2) / np.mean(rec**2))
            assert err < 0.06, (label, name, err)
    road = isd.RoadModel()
    long = isd.simulate(["passive"], duration=2000.0, dt=0.05, seed=4)
    assert np.var(long.zr) == pytest.approx(road.variance, rel=0.1)


def test_road_response_matches_the_frequency_response():
    # a slow sinusoidal road: the steady-state amplitude is |G(j w)| (time vs frequency domain)
    f = 1.3                                            # near the body mode [Hz]
    t = np.arange(0, 40.0, 0.002)
    zr = 0.01 * np.sin(2 * np.pi * f * t)
    y = isd.road_response("series", None, t, zr)
    gain = isd.frequency_response("series", omega=[f], hz=True).gain
    tail = t > 30.0                                     # transient gone (slowest tau ~ 2 s)
    for name in isd.OUTPUTS:
        amp = 0.5 * (y[name][tail].max() - y[name][tail].min())
        assert amp == pytest.approx(0.01 * float(np.squeeze(gain[name])), rel=2e-3)


@pytest.mark.parametrize("kwargs, name", [
    ({"dt": 0.0}, "dt"), ({"dt": -0.01}, "dt"), ({"duration": 0.5}, "duration"),
    ({"duration": float("nan")}, "duration"), ({"dt": float("nan")}, "dt"),
    ({"n_replicates": 1}, "n_replicates"),
])
def test_bad_input(kwargs, name):
    with pytest.raises(isd.ParameterError, match=f"'{name}'") as err:
        isd.monte_carlo_rms("passive", **kwargs)
    assert isinstance(err.value, ValueError)


def test_unstable_design_is_refused():
    with pytest.raises(isd.ParameterError, match="stable"):
        isd.monte_carlo_rms("passive", {"c": 0.0})


def test_time_response_plot_headless(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    fig, axes = isd.time_response_plot(isd.simulate(["passive", "parallel"], duration=5.0, seed=0))
    assert len(axes) == 3 and len(axes[2].lines) == 2
    fig.savefig(tmp_path / "time.png")
    assert (tmp_path / "time.png").stat().st_size > 10_000
    matplotlib.pyplot.close("all")


def test_designs_as_a_dict_of_layout_and_params():
    sim = isd.simulate({"soft": ("passive", {"c": 500.0}), "series": "series"},
                       duration=20.0, seed=0)
    assert sim.labels == ["soft", "series"]
