"""The shaping-filter road and its ISO 8608 calibration."""

import numpy as np
import pytest
import scipy.signal

import isd_control as isd
from isd_control import RoadModel


def test_iso_gain_value():
    # q = pi n0 sqrt(2 Gq v) ~= 0.444 sqrt(Gq v) (ISO 8608 one-sided spectrum)
    road = RoadModel()
    assert road.noise_gain == pytest.approx(0.4443 * np.sqrt(256e-6 * 20), rel=1e-4)
    assert road.pole == pytest.approx(0.111 * 20)


def test_model_spectrum_tends_to_iso_8608():
    # 2 q^2 / (w^2 + a^2) -> Gq n0^2 v / f^2 once w >> a: the gain is ISO's.
    road = RoadModel()
    f = np.array([5.0, 20.0, 100.0])
    np.testing.assert_allclose(road.psd(f), road.iso_psd(f), rtol=road.pole**2 / (2 * np.pi * 5) ** 2)
    # The low-cut pole a = 0.111 v bends the model below ISO by exactly a^2/(w^2+a^2):
    f = np.linspace(1.0, 10.0, 50)
    w = 2 * np.pi * f
    np.testing.assert_allclose(1 - road.psd(f) / road.iso_psd(f), road.pole**2 / (w**2 + road.pole**2),
                               rtol=1e-12)


def test_paper_eq10_gain_is_ten_times_iso():
    # The printed eq. (10): 0.111 * 40 * sqrt(Gq v); ten times the ISO gain.
    iso, paper = RoadModel(), RoadModel(gain="paper_eq10")
    assert paper.noise_gain / iso.noise_gain == pytest.approx(0.111 * 40 / (np.pi * 0.1 * np.sqrt(2)))
    assert 9.9 < paper.noise_gain / iso.noise_gain < 10.1


@pytest.mark.parametrize("cls, gq", [("A", 16e-6), ("B", 64e-6), ("C", 256e-6), ("D", 1024e-6),
                                     ("E", 4096e-6), ("F", 16384e-6), ("G", 65536e-6),
                                     ("H", 262144e-6)])
def test_iso_classes(cls, gq):
    # ISO 8608 geometric means of Gd(n0), n0 = 0.1 cycle/m
    assert RoadModel.iso8608(cls, v=15.0).gq == pytest.approx(gq)


def test_variance_formula_against_the_filter_h2_norm_and_a_sample():
    road = RoadModel()
    # Var(z_r) = q^2/(2a); the filter's H2 norm by python-control's own route:
    assert road.variance == pytest.approx(
        isd.h2_variance_statespace(*_ss(road.transfer_function()))[0], rel=1e-12)
    t, z = road.sample(2000.0, 0.01, seed=3, n_roads=4)
    # 4 x 2000 s with correlation time 1/a = 0.45 s: ~ 18000 independent samples
    assert np.var(z) == pytest.approx(road.variance, rel=0.05)


def _ss(tf):
    import control
    s = control.ss(tf)
    return s.A, s.B, s.C, s.D


def test_welch_psd_of_a_long_road_matches_the_model_and_iso():
    road = RoadModel()                     # class C, 20 m/s
    dt = 0.005
    # 8000 s in 1024-sample segments: ~3000 averages, ~1.3 % scatter per bin
    _, z = road.sample(8000.0, dt, seed=11)
    f, pxx = scipy.signal.welch(z, fs=1 / dt, nperseg=1024)
    band = (f >= 1.0) & (f <= 10.0)
    # Welch estimate vs the model's own spectrum: within 10 % on 1-10 Hz
    np.testing.assert_allclose(pxx[band], road.psd(f[band]), rtol=0.10)
    # vs ISO 8608: the model itself is a^2/(w^2+a^2) below ISO, 11.1 % at 1 Hz and
    # under 10 % from 1.06 Hz on; so the 10 % check against ISO holds from 1.1 Hz.
    upper = (f >= 1.1) & (f <= 10.0)
    np.testing.assert_allclose(pxx[upper], road.iso_psd(f[upper]), rtol=0.10)


def test_same_seed_same_road():
    a = RoadModel().sample(5.0, 0.01, seed=42)[1]
    b = RoadModel().sample(5.0, 0.01, seed=42)[1]
    c = RoadModel().sample(5.0, 0.01, seed=43)[1]
    assert np.array_equal(a, b) and not np.array_equal(a, c)


@pytest.mark.parametrize("kwargs, name", [
    ({"gq": 0.0}, "gq"), ({"v": -1.0}, "v"), ({"gain": "matlab"}, "gain"),
    ({"v": float("nan")}, "v"), ({"cutoff": -0.1}, "cutoff"),
])
def test_bad_road(kwargs, name):
    with pytest.raises(isd.ParameterError, match=f"'{name}'"):
        RoadModel(**kwargs)


def test_bad_class_and_sampling():
    with pytest.raises(isd.ParameterError, match="road_class"):
        RoadModel.iso8608("Z")
    with pytest.raises(isd.ParameterError, match="'dt'"):
        RoadModel().sample(1.0, 0.0)
