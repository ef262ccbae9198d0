"""Frequency responses, peaks (Table 5), eccentricity trends and the gain plots."""

import numpy as np
import pytest

import isd_control as isd

LAYOUTS = ["passive", "series", "parallel"]


@pytest.mark.parametrize("layout", LAYOUTS)
def test_response_equals_the_python_control_system(layout):
    sys = isd.get_layout(layout).system(input="displacement")
    w = np.array([0.3, 5.0, 8.0, 40.0, 70.0, 500.0])
    fr = isd.frequency_response(layout, omega=w)
    for i, name in enumerate(isd.OUTPUTS):
        np.testing.assert_allclose(fr.response[name], sys(1j * w)[i, 0], rtol=1e-10)
    # Hz option: the same curve
    fr_hz = isd.frequency_response(layout, omega=w / (2 * np.pi), hz=True)
    np.testing.assert_allclose(fr_hz.omega, w, rtol=1e-15)
    frd = fr.to_frd()
    assert frd.noutputs == 3 and frd.ninputs == 1


def test_batched_frequency_response():
    fr = isd.frequency_response("series", {"c": np.array([800.0, 1317.0, 3000.0])},
                                omega=np.linspace(1, 100, 7))
    assert fr.gain["body_acceleration"].shape == (3, 7)
    single = isd.frequency_response("series", {"c": 3000.0}, omega=np.linspace(1, 100, 7))
    np.testing.assert_allclose(fr.gain["dynamic_tire_load"][2], single.gain["dynamic_tire_load"][0]
                               if single.gain["dynamic_tire_load"].ndim == 2
                               else single.gain["dynamic_tire_load"], rtol=1e-14)


def test_natural_frequencies_of_the_two_mass_car():
    # det(K - w^2 M) = 0 with M = diag(ms, mu), K = [[k, -k], [-k, k + kt]] (Table 1)
    ms, mu, k, kt = 320.0, 45.0, 22000.0, 190000.0
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(np.diag([ms, mu]),
                                                    [[k, -k], [-k, k + kt]])).real)
    np.testing.assert_allclose(isd.natural_frequencies("passive"), np.sqrt(lam) / (2 * np.pi),
                               rtol=1e-12)
    # the series branch carries no force without its damper: same modes
    np.testing.assert_allclose(isd.natural_frequencies("series"),
                               isd.natural_frequencies("passive"), rtol=1e-12)
    # a parallel inerter b couples the masses: M = [[ms+b, -b], [-b, mu+b]]
    b = isd.inertance(0.0064, 0.026)
    M = np.array([[ms + b, -b], [-b, mu + b]])
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(M, [[k, -k], [-k, k + kt]])).real)
    np.testing.assert_allclose(isd.natural_frequencies("parallel"), np.sqrt(lam) / (2 * np.pi),
                               rtol=1e-12)


@pytest.mark.parametrize("layout", LAYOUTS)
def test_peaks_are_the_maxima_of_a_dense_evaluation(layout):
    car = isd.get_layout(layout)
    tfs = car.transfer_functions()
    peaks = isd.frequency_peaks(layout)
    f = np.logspace(np.log10(0.05), np.log10(200.0), 10**6)
    split = np.sqrt(np.prod(isd.natural_frequencies(layout)[[0, -1]]))
    for name in isd.OUTPUTS:
        G = tfs[name]
        g = np.abs(np.polyval(G.num[0][0], 2j * np.pi * f) / np.polyval(G.den[0][0], 2j * np.pi * f))
        for band, pk in ((f < split, peaks[name].low), (f >= split, peaks[name].high)):
            assert pk.is_local_maximum
            # the dense curve's maximum near the peak (within +-20 % in frequency)
            near = band & (f > pk.frequency_hz / 1.2) & (f < pk.frequency_hz * 1.2)
            i = np.argmax(np.where(near, g, -np.inf))
            assert near[i - 1] and near[i + 1]                   # an interior maximum
            assert pk.gain >= g[i] * (1 - 1e-14)                  # a true maximum
            assert pk.gain == pytest.approx(g[i], rel=1e-6)
            assert pk.frequency_hz == pytest.approx(f[i], rel=1e-5)


def test_peaks_tend_to_the_undamped_modes_for_light_damping():
    fn = isd.natural_frequencies("passive")
    shifts = []
    for c in (30.0, 300.0, 1000.0):
        pk = isd.frequency_peaks("passive", {"c": c})
        shifts.append(max(abs(pk[n].low.frequency_hz / fn[0] - 1) for n in isd.OUTPUTS))
        # wheel hop: with more damping the strut locks and the peak moves off
        # sqrt((k+kt)/mu) by a few per cent at most for these c
        assert all(abs(pk[n].high.frequency_hz / fn[1] - 1) < 0.05 for n in isd.OUTPUTS)
    assert shifts[0] < 0.002              # c = 30 N s/m: damping ratio ~0.6 %
    assert shifts[0] < shifts[1] < shifts[2] < 0.05


TABLE5 = [  # paper Table 5 (shared/reference/paper_tables.json: table5_series_peak_gains)
    ("body_acceleration", "low", 200.709, 143.170, 28.7),
    ("body_acceleration", "high", 611.320, 596.701, 2.4),
    ("suspension_working_space", "low", 2.725, 2.176, 20.1),
    ("suspension_working_space", "high", 2.765, 2.166, 21.7),
    ("dynamic_tire_load", "low", 66565.7, 48330.8, 27.4),
    ("dynamic_tire_load", "high", 554541.0, 450385.0, 18.8),
]


def test_table5_reproduced():
    rows = {(r["response"], r["peak"]): r for r in isd.table5_comparison()}
    print("\nTable 5: response, peak, passive paper/ours, series paper/ours, improvement paper/ours")
    for name, which, p_paper, s_paper, impr in TABLE5:
        r = rows[(name, which)]
        print(f"  {name:25s} {which:4s} {p_paper:10.6g} {r['passive_ours']:10.6g}  "
              f"{s_paper:10.6g} {r['series_ours']:10.6g}  {impr:5.1f} % {r['improvement_ours']:5.1f} %")
        assert r["passive_paper"] == p_paper and r["series_paper"] == s_paper
        # improvement within 2 percentage points, each peak gain within 7 %
        assert abs(r["improvement_ours"] - impr) < 2.0
        assert abs(r["passive_ours"] / p_paper - 1) < 0.07
        assert abs(r["series_ours"] / s_paper - 1) < 0.07
        # our peaks are exact maxima, so never below the paper's
        assert r["passive_ours"] > p_paper and r["series_ours"] > s_paper


def _series_peaks(e):
    pk = isd.frequency_peaks("series", {"e": e, "c": 1317.0, "p": 0.015})   # Table 2 c, p
    return {n: (pk[n].low.gain, pk[n].high.gain) for n in isd.OUTPUTS}


def test_eccentricity_trends_of_section_4_2_above_the_optimum():
    # Paper, section 4.2 (series layout): both body-acceleration peaks grow with e;
    # both working-space peaks fall; the low tyre-load peak grows, the high one falls.
    # Checked from the optimum e = 0.046 m to the bound 0.1 m (our extra eccentricities).
    es = [0.046, 0.06, 0.07, 0.085, 0.1]
    pk = [_series_peaks(e) for e in es]

    def series(name, i):
        return np.array([p[name][i] for p in pk])

    assert np.all(np.diff(series("body_acceleration", 0)) > 0)
    assert np.all(np.diff(series("body_acceleration", 1)) > 0)
    assert np.all(np.diff(series("suspension_working_space", 0)) < 0)
    assert np.all(np.diff(series("suspension_working_space", 1)) < 0)
    assert np.all(np.diff(series("dynamic_tire_load", 0)) > 0)
    assert np.all(np.diff(series("dynamic_tire_load", 1)) < 0)


def test_eccentricity_trends_disagree_below_the_optimum():
    # Where the exact model disagrees with the paper's words: below e ~ 0.05 m the
    # low body-acceleration and low tyre-load peaks *fall* as e grows.
    low = [_series_peaks(e) for e in (0.0, 0.02, 0.04)]
    assert low[0]["body_acceleration"][0] > low[1]["body_acceleration"][0] > \
        low[2]["body_acceleration"][0]
    assert low[0]["dynamic_tire_load"][0] > low[1]["dynamic_tire_load"][0] > \
        low[2]["dynamic_tire_load"][0]


def test_gain_plot_headless(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    fig, axes = isd.gain_plot([("conventional", "passive"), ("series ISD", "series"),
                               ("parallel ISD", "parallel", {"c": 2500.0})])
    assert len(axes) == 3
    assert all(len(ax.lines) == 3 for ax in axes)
    assert axes[0].get_xscale() == "log"
    out = tmp_path / "gain.png"
    fig.savefig(out)
    assert out.stat().st_size > 10_000
    matplotlib.pyplot.close(fig)


@pytest.mark.parametrize("layout", ["series", "parallel"])
def test_eccentricity_gain_plot_like_figures_7_to_9(layout, tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    fig, axes = isd.eccentricity_gain_plot(layout)
    assert all(len(ax.lines) == 2 + len(isd.EXTRA_ECCENTRICITIES) for ax in axes)
    # the optimum line is the layout's Table 2/3 design
    fr = isd.frequency_response(layout)
    x, y = axes[1].lines[1].get_data()
    np.testing.assert_allclose(y, fr.gain["suspension_working_space"], rtol=1e-12)
    fig.savefig(tmp_path / "fig.png")
    matplotlib.pyplot.close(fig)


def test_bad_input():
    with pytest.raises(isd.ParameterError, match="'omega'"):
        isd.frequency_response("passive", omega=[-1.0, 2.0])
    with pytest.raises(isd.ParameterError, match="'layout'"):
        isd.eccentricity_gain_plot("passive")
    with pytest.raises(isd.ParameterTypeError, match="designs"):
        isd.gain_plot([("only a label",)])
