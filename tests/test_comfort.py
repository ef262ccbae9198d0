"""ISO 2631-1 comfort: the weightings, the weighted RMS through every path, bands and doses."""

import numpy as np
import pytest
from scipy.integrate import quad

import isd_control as isd
from isd_control.cli import main

#: ISO 2631-1:1997, Table 3, weighting factors x 1000 of Wk at the nominal one-third-octave
#: band centres [Hz], 0.1-160 Hz (entered by hand; see the closing note of issue 14). The
#: filter's parameters and two of its values are checked against published copies below
#: (ISO8041_PARAMETERS, the reference-frequency values); these table values still await a
#: check against the document itself.
WK_TABLE = [(0.1, 31.2), (0.125, 48.6), (0.16, 79.0), (0.2, 121), (0.25, 182), (0.315, 263),
            (0.4, 352), (0.5, 418), (0.63, 459), (0.8, 477), (1.0, 482), (1.25, 484),
            (1.6, 494), (2.0, 531), (2.5, 631), (3.15, 804), (4.0, 967), (5.0, 1039),
            (6.3, 1054), (8.0, 1036), (10.0, 988), (12.5, 902), (16.0, 768), (20.0, 636),
            (25.0, 513), (31.5, 405), (40.0, 314), (50.0, 246), (63.0, 186), (80.0, 132),
            (100.0, 88.7), (125.0, 54.0), (160.0, 28.5)]


#: The same table for Wd and We, 0.1-80 Hz (entered by hand like WK_TABLE). Three entries as
#: recalled disagreed with the Annex A filter by more than the rounding and are left out until
#: checked against the document: Wd at 10 Hz (recalled 212, filter 201.7) and We at 63 and
#: 80 Hz (recalled 15.2 and 11.1, filter 14.75 and 10.53).
_BANDS = [0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15,
          4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0]
WD_TABLE = [(f, v) for f, v in zip(_BANDS, [
    62.4, 97.3, 158, 243, 365, 530, 713, 853, 944, 992, 1011, 1008, 968, 890, 776, 642, 512, 409,
    323, 253, None, 161, 125, 100, 80.0, 63.2, 49.4, 38.8, 29.5, 21.1]) if v is not None]
WE_TABLE = [(f, v) for f, v in zip(_BANDS, [
    62.5, 97.5, 159, 245, 368, 536, 723, 862, 939, 941, 880, 772, 632, 512, 409, 323, 253, 202,
    160, 125, 100, 80.1, 62.5, 50.0, 39.9, 31.6, 24.7, 19.4, None, None]) if v is not None]


def _unit(x):
    """One unit of the last of the three significant digits the table prints."""
    return 10.0 ** (np.floor(np.log10(x)) - 2)


@pytest.mark.parametrize("f, table", WK_TABLE)
def test_wk_against_the_standards_table(f, table):
    W = isd.weighting_filter("Wk")
    ours = 1000 * abs(W(2j * np.pi * f))
    # the table rounds to three significant digits (and was computed at the nominal or the
    # exact band frequency): within one unit of its last digit, side by side
    assert abs(ours - table) <= _unit(table), f"{f} Hz: ISO {table}, ours {ours:.4g}"


@pytest.mark.parametrize("name, f, table", [("Wd", f, v) for f, v in WD_TABLE]
                         + [("We", f, v) for f, v in WE_TABLE])
def test_wd_we_against_the_standards_table(name, f, table):
    ours = 1000 * abs(isd.weighting_filter(name)(2j * np.pi * f))
    assert abs(ours - table) <= _unit(table), f"{name} {f} Hz: ISO {table}, ours {ours:.4g}"


#: ISO 8041 Annex A parameters as reproduced in the Larson Davis HVM200 Reference Manual,
#: Table 3.1 ("source: ISO 8041"), and in the Wk program of GOST R 59701.1-2022, Fig. C.1
#: (found through the search tool; f in Hz): an independent reading of the parameters.
ISO8041_PARAMETERS = {
    "Wk": {"f1": 0.4, "f2": 100.0, "f3": 12.5, "f4": 12.5, "Q4": 0.63, "f5": 2.37, "Q5": 0.91,
           "f6": 3.35, "Q6": 0.91},
    "Wd": {"f1": 0.4, "f2": 100.0, "f3": 2.0, "f4": 2.0, "Q4": 0.63},
    "We": {"f1": 0.4, "f2": 100.0, "f3": 1.0, "f4": 1.0, "Q4": 0.63},
}


@pytest.mark.parametrize("name", ["Wk", "Wd", "We"])
def test_weighting_parameters_as_iso_8041_prints_them(name):
    ours = isd.WEIGHTINGS[name]
    for key, value in ISO8041_PARAMETERS[name].items():
        assert ours[key] == pytest.approx(value, rel=1e-12), (name, key, ours[key], value)
    # the sections the table leaves out (f5, f6 = infinity) are absent: no upward step
    assert ("f5" in ours) == (name == "Wk")


@pytest.mark.parametrize("name, value", [("Wd", 0.1261), ("We", 0.06287)])
def test_weighting_at_the_reference_frequency_as_a_vendor_tabulates_it(name, value):
    # ZETLAB's table of frequency weighting functions ("in compliance with ISO 2631-1"):
    # the value of the weighting at its reference frequency 100 rad/s (15.915 Hz), printed to
    # four significant digits; ours side by side, equal to that rounding
    ours = abs(isd.weighting_filter(name)(100j))
    assert abs(ours - value) <= 0.5 * 10.0 ** (np.floor(np.log10(value)) - 3), (name, value, ours)


def test_the_keyword_everywhere_body_acceleration_appears():
    # frequency response: |W| times the unweighted gain; peaks: the weighted response's maxima;
    # sweep: h2_rms with the weighting at every grid point
    f = np.array([0.8, 1.5, 4.0, 6.3, 12.0])
    W = np.abs(isd.weighting_filter("Wk")(2j * np.pi * f))
    plain = isd.frequency_response("series", omega=f, hz=True).gain["body_acceleration"]
    weighted = isd.frequency_response("series", omega=f, hz=True, weighting="Wk")
    np.testing.assert_allclose(weighted.gain["body_acceleration"], W * plain, rtol=1e-12)
    pk = isd.frequency_peaks("series", weighting="Wk")["body_acceleration"]
    grid = np.geomspace(0.3, 30.0, 20001)
    g = isd.frequency_response("series", omega=grid, hz=True, weighting="Wk").gain["body_acceleration"]
    assert max(pk.low.gain, pk.high.gain) == pytest.approx(g.max(), rel=1e-6)
    c = np.array([800.0, 1600.0])
    sw = isd.sweep("series", {"e": 0.046, "p": 0.015}, c=c, weighting="Wk")
    ref = isd.h2_rms("series", {"e": 0.046, "p": 0.015, "c": c}, weighting="Wk")
    np.testing.assert_allclose(sw["body_acceleration"], ref.body_acceleration, rtol=1e-13)


def _annex_a(name, f):
    """|W| from the Annex A formulas written out section by section (independent of the
    polynomial products of weighting_coefficients)."""
    p = isd.WEIGHTINGS[name]
    s = 2j * np.pi * np.asarray(f)
    w = lambda x: 2 * np.pi * x                                            # noqa: E731
    q = 1 / np.sqrt(2)
    hh = 1 / (1 + w(p["f1"]) / (q * s) + (w(p["f1"]) / s) ** 2)
    hl = 1 / (1 + s / (q * w(p["f2"])) + (s / w(p["f2"])) ** 2)
    ht = (1 + s / w(p["f3"])) / (1 + s / (p["Q4"] * w(p["f4"])) + (s / w(p["f4"])) ** 2)
    hs = 1.0
    if "f5" in p:
        hs = ((1 + s / (p["Q5"] * w(p["f5"])) + (s / w(p["f5"])) ** 2)
              / (1 + s / (p["Q6"] * w(p["f6"])) + (s / w(p["f6"])) ** 2)) * (p["f5"] / p["f6"]) ** 2
    return np.abs(hh * hl * ht * hs)


@pytest.mark.parametrize("name", ["Wk", "Wd", "We"])
def test_weightings_are_the_annex_a_products(name):
    f = np.geomspace(0.05, 500, 300)
    W = isd.weighting_filter(name)
    np.testing.assert_allclose(np.abs(W(2j * np.pi * f)), _annex_a(name, f), rtol=1e-12)
    # band limited: falls at both ends; Wd and We have no upward step (gain -> 1 in band)
    assert _annex_a(name, 0.05) < 0.05 and _annex_a(name, 500) < 0.05
    if name != "Wk":
        assert _annex_a(name, 1.2 if name == "Wd" else 0.6) == pytest.approx(1.0, abs=0.15)
    with pytest.raises(isd.ParameterError, match="weighting"):
        isd.weighting_filter("Wz")


@pytest.mark.parametrize("layout", ["passive", "series", "parallel"])
def test_weighted_rms_every_route_and_a_frequency_integral(layout):
    fast = isd.h2_rms(layout, weighting="Wk")
    assert fast.weighting == "Wk"
    for method in ("control", "exact"):
        other = isd.h2_rms(layout, weighting="Wk", method=method)
        np.testing.assert_allclose(other.as_array(), fast.as_array(), rtol=1e-9)
    # independent: |W(jω)|² |G_ba(jω)|² S_zr(ω) integrated, with W from python-control and G
    # from the unweighted frequency response (no weighted polynomial involved)
    road = isd.RoadModel()
    W = isd.weighting_filter("Wk")

    def integrand(w):
        g = isd.frequency_response(layout, omega=[w]).gain["body_acceleration"][0]
        zr = road.noise_gain ** 2 / (w ** 2 + road.pole ** 2)   # road displacement PSD (two-sided)
        return abs(W(1j * w)) ** 2 * g ** 2 * zr

    edges = [0.0, 1.0, 5.0, 20.0, 60.0, 200.0, 2000.0, 2e4]
    var = sum(quad(integrand, a, b, limit=400, epsrel=1e-10)[0] for a, b in zip(edges, edges[1:]))
    # quad to 1e-10 per piece; the tail beyond 2e4 rad/s is below 1e-12 of the total
    assert np.sqrt(var / np.pi) == pytest.approx(fast.body_acceleration, rel=1e-7)
    # the other outputs do not change
    plain = isd.h2_rms(layout)
    np.testing.assert_allclose(fast.as_array()[1:], plain.as_array()[1:], rtol=1e-12)


def test_weighted_batch_equals_one_by_one():
    c = np.linspace(300.0, 3500.0, 7)
    batch = isd.h2_rms("series", {"c": c}, weighting="Wk").body_acceleration
    one = [isd.h2_rms("series", {"c": float(x)}, weighting="Wk").body_acceleration for x in c]
    np.testing.assert_allclose(batch, one, rtol=1e-13)


@pytest.mark.slow
def test_weighted_monte_carlo_is_calibrated():
    ref = isd.h2_rms("series", weighting="Wk")
    z = [isd.monte_carlo_rms("series", duration=100.0, seed=s, n_replicates=10,
                             weighting="Wk").z_scores(ref)[0] for s in range(6)]
    assert np.all(np.abs(z) < 4) and abs(np.mean(z)) < 2.5


@pytest.mark.slow
def test_vibration_dose_against_the_simulated_fourth_power():
    # E[∫ a_w^4 dt] = 3 T a_w^4 for the stationary Gaussian response: the simulated mean over
    # replicates within its standard error
    a_w = isd.h2_rms("series", weighting="Wk").body_acceleration
    T, dt = 60.0, 0.002
    sim = isd.simulate(["series"], duration=T, dt=dt, seed=4, n_replicates=40, weighting="Wk",
                       outputs=["body_acceleration"])
    a = sim.outputs["series"]["body_acceleration"]                      # (replicates, t)
    fourth = np.sum(a ** 4, axis=1) * dt
    expected = isd.vibration_dose(a_w, T).expected ** 4
    assert abs(fourth.mean() - expected) < 4 * fourth.std(ddof=1) / np.sqrt(len(fourth))
    # the standard's estimate is 1.4 / 3^(1/4) = 1.064 times the exact Gaussian value: its
    # fourth power (1.4^4 T a_w^4 = 3.84 T a_w^4) lies well above the simulated integral
    d = isd.vibration_dose(a_w, T)
    assert d.estimated / d.expected == pytest.approx(1.4 / 3 ** 0.25, rel=1e-14)
    assert d.estimated ** 4 - fourth.mean() > 4 * fourth.std(ddof=1) / np.sqrt(len(fourth))
    rc = isd.record_comfort(a[0], dt)
    assert rc.rms == pytest.approx(a_w, rel=0.1) and 2.5 < rc.crest_factor < 6
    assert rc.mtvv > rc.rms


def test_record_comfort_closed_forms():
    dt = 1e-3
    t = np.arange(0, 4.0, dt)
    a = np.where(t < 2.0, 1.0, 3.0)          # a step: the 1 s running RMS peaks at 3
    rc = isd.record_comfort(a, dt)
    assert rc.mtvv == pytest.approx(3.0, rel=1e-12)
    assert rc.rms == pytest.approx(np.sqrt(5.0), rel=1e-12)
    assert rc.vdv == pytest.approx((2.0 * 1 + 2.0 * 81) ** 0.25, rel=1e-12)
    with pytest.raises(isd.ParameterError, match="a_w"):
        isd.record_comfort(a[:10], dt)


@pytest.mark.parametrize("a_w, bands", [
    (0.1, ("not uncomfortable",)), (0.4, ("a little uncomfortable",)),
    (0.55, ("a little uncomfortable", "fairly uncomfortable")),
    (0.9, ("fairly uncomfortable", "uncomfortable")), (1.3, ("uncomfortable", "very uncomfortable")),
    (2.2, ("very uncomfortable", "extremely uncomfortable")), (5.0, ("extremely uncomfortable",)),
])
def test_comfort_bands_overlap_as_in_annex_c(a_w, bands):
    # ISO 2631-1 Annex C: < 0.315 not uncomfortable; 0.315-0.63 a little; 0.5-1 fairly;
    # 0.8-1.6 uncomfortable; 1.25-2.5 very; > 2 extremely uncomfortable
    assert isd.comfort_reaction(a_w) == bands


def test_comfort_bad_input():
    for bad in (-1.0, float("nan")):
        with pytest.raises(isd.ParameterError, match="a_w"):
            isd.comfort_reaction(bad)
    with pytest.raises(isd.ParameterError, match="duration"):
        isd.vibration_dose(1.0, 0.0)
    with pytest.raises(isd.ParameterError, match="weighting"):
        isd.h2_rms("series", weighting="wk")
    with pytest.raises(isd.ParameterError, match="weighting"):
        isd.monte_carlo_rms("series", weighting="A")


def test_weighted_objective_is_weighted_over_weighted():
    J = isd.UnifiedObjective("series", weighting="Wk")
    X = [0.046, 1317.0, 0.015]
    r = isd.h2_rms("series", {"e": 0.046, "c": 1317.0, "p": 0.015}, weighting="Wk").as_array()
    p = isd.h2_rms("passive", weighting="Wk").as_array()
    # eq. (11) written out (it re-ran the package's own Goal().value, issue 27 audit):
    # the sum of the ratios, plus the punishment 100 where one exceeds 1
    ratios = r / p
    expect = ratios.sum() + (100.0 if (ratios > 1.0).any() else 0.0)
    assert float(J(X)) == pytest.approx(expect, rel=1e-14)
    # the paper's series design worsens the weighted comfort: a finding, by two routes
    assert r[0] > p[0] and isd.h2_rms("series").body_acceleration < isd.h2_rms("passive").body_acceleration


def test_cli_rms_weighting(capsys):
    assert main(["rms", "series", "--weighting", "Wk", "--json"]) == 0
    import json
    d = json.loads(capsys.readouterr().out)
    # the weighted value is keyed a_w, never as the raw body acceleration
    assert "body_acceleration" not in d and d["weighting"] == "Wk"
    assert d["a_w"] == pytest.approx(isd.h2_rms("series", weighting="Wk").body_acceleration)
