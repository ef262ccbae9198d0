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


def test_bad_input():
    with pytest.raises(isd.ParameterError, match="'omega'"):
        isd.frequency_response("passive", omega=[-1.0, 2.0])
    with pytest.raises(isd.ParameterTypeError, match="designs"):
        isd.gain_plot([("only a label",)])


@pytest.mark.parametrize("layout, params", [("passive", {"c": 0.0}), ("series", {"c": 0.0})])
def test_the_undamped_car_has_unbounded_peaks_at_its_natural_frequencies(layout, params):
    # poles on the imaginary axis: the gain is infinite there, whatever the grid
    fn = isd.natural_frequencies(layout, params)
    for n_grid in (500, 4000):
        pk = isd.frequency_peaks(layout, params, n_grid=n_grid)
        for pair in pk.values():
            assert pair.low.gain == np.inf and pair.high.gain == np.inf
            assert pair.low.frequency_hz == pytest.approx(fn[0], rel=1e-9)
            assert pair.high.frequency_hz == pytest.approx(fn[-1], rel=1e-9)
    # the limit: lightly damped peaks grow without bound as c -> 0
    g = [isd.frequency_peaks(layout, {"c": c})["body_acceleration"].low.gain for c in (100.0, 10.0, 1.0)]
    assert g[0] < g[1] < g[2]
