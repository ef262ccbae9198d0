"""The eccentric inerter, eq. (1)-(2) of the paper."""

import numpy as np
import pytest

import isd_control as isd


def test_centred_flywheel_is_a_solid_disc():
    # e = 0: I = m r^2 / 2, b = I (2 pi / p)^2 (ball-screw inerter, Smith 2002)
    m, r, p = 0.4, 0.1, 0.01
    assert isd.inertance(0.0, p, m, r) == pytest.approx(0.5 * m * r**2 * (2 * np.pi / p) ** 2,
                                                       rel=1e-15)


def test_parallel_axis_theorem_and_pitch_scaling():
    # b grows by m e^2 (2 pi/p)^2 and scales as 1/p^2 (eq. 2).
    b0 = isd.inertance(0.0, 0.02)
    b1 = isd.inertance(0.05, 0.02)
    assert b1 - b0 == pytest.approx(0.4 * 0.05**2 * (2 * np.pi / 0.02) ** 2, rel=1e-12)
    assert isd.inertance(0.05, 0.01) == pytest.approx(4 * b1, rel=1e-14)


@pytest.mark.parametrize("e, p, printed", [
    # paper Table 2 and Table 3: printed b for the rounded e and p
    (0.046, 0.015, 492.0),
    (0.0064, 0.026, 117.0),
])
def test_rounded_table_values_differ_from_eq2(e, p, printed):
    b = isd.inertance(e, p)
    print(f"e={e} p={p}: eq.(2) b = {b:.2f} kg, paper prints {printed} kg")
    # eq. (2) at the rounded e, p is 1.5 % (Table 2) / 0.6 % (Table 3) above the print:
    assert 0.0 < b / printed - 1.0 < 0.02


def test_dataclass_and_broadcasting():
    inr = isd.EccentricInerter(e=0.046, p=0.015)
    assert inr.inertance == isd.inertance(0.046, 0.015)
    assert inr.moment_of_inertia == pytest.approx(0.5 * 0.4 * 0.01 + 0.4 * 0.046**2)
    b = isd.inertance(np.linspace(0, 0.1, 3)[:, None], np.array([0.01, 0.02]))
    assert b.shape == (3, 2)


@pytest.mark.parametrize("kwargs, name", [
    ({"e": -0.01, "p": 0.01}, "e"), ({"e": 0.01, "p": 0.0}, "p"),
    ({"e": 0.01, "p": 0.01, "m": 0.0}, "m"), ({"e": 0.01, "p": float("nan")}, "p"),
    ({"e": 0.01, "p": 0.01, "r": -1.0}, "r"),
])
def test_bad_geometry(kwargs, name):
    with pytest.raises(isd.ParameterError, match=f"'{name}'"):
        isd.inertance(**kwargs)
