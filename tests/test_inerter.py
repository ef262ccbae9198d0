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


def _flywheel_kinetic_energy(m, r, e, omega, n=400):
    """Kinetic energy of a uniform disc of mass m, radius r whose centre sits at distance e from
    the spin axis, by midpoint quadrature over its area (no parallel-axis theorem used)."""
    rho = (np.arange(n) + 0.5) / n * r                  # polar grid about the disc's centre
    phi = (np.arange(n) + 0.5) / n * 2 * np.pi
    R, PHI = np.meshgrid(rho, phi, indexing="ij")
    dA = R * (r / n) * (2 * np.pi / n)
    dist2 = (e + R * np.cos(PHI)) ** 2 + (R * np.sin(PHI)) ** 2     # squared distance to the axis
    return 0.5 * omega**2 * np.sum(m / (np.pi * r**2) * dist2 * dA)


@pytest.mark.parametrize("e, p", [(0.0, 0.01), (0.046, 0.015), (0.1, 0.005)])
def test_inertance_is_the_kinetic_energy_of_the_spun_flywheel(e, p):
    # Independent route: a relative velocity v spins the screw at 2 pi v / p; the inerter's
    # energy b v^2 / 2 is the flywheel's kinetic energy, integrated over its mass.
    v = 1.0
    E = _flywheel_kinetic_energy(0.4, 0.1, e, 2 * np.pi * v / p)
    inr = isd.EccentricInerter(e=e, p=p)
    # midpoint quadrature of a quadratic integrand: error O(1/n^2) ~ 1e-6 at n = 400
    assert inr.inertance == pytest.approx(2 * E / v**2, rel=1e-5)
    assert inr.moment_of_inertia * (2 * np.pi * v / p) ** 2 / 2 == pytest.approx(E, rel=1e-5)


def test_broadcasting():
    b = isd.inertance(np.linspace(0, 0.1, 3)[:, None], np.array([0.01, 0.02]))
    assert b.shape == (3, 2)
    assert b[1, 0] == isd.inertance(0.05, 0.01)


@pytest.mark.parametrize("kwargs, name", [
    ({"e": -0.01, "p": 0.01}, "e"), ({"e": 0.01, "p": 0.0}, "p"),
    ({"e": 0.01, "p": 0.01, "m": 0.0}, "m"), ({"e": 0.01, "p": float("nan")}, "p"),
    ({"e": 0.01, "p": 0.01, "r": -1.0}, "r"),
])
def test_bad_geometry(kwargs, name):
    with pytest.raises(isd.ParameterError, match=f"'{name}'"):
        isd.inertance(**kwargs)
