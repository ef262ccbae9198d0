"""What a Monte Carlo z-score means: its two-sided probability, by closed forms."""

import math

import numpy as np
import pytest

import isd_control as isd
from isd_control.numerics.delayed import delayed_monte_carlo
from isd_control.numerics.mc_stats import Z_NOTE, two_sided_p


@pytest.mark.parametrize("z", [0.0, 0.5, 1.96, -3.22, 6.0])
def test_the_probability_against_closed_forms(z):
    # one degree of freedom: Student's t is Cauchy's law, P(|T| > z) = 1 - (2/π) atan|z|
    assert two_sided_p(z, 2) == pytest.approx(1 - 2 / math.pi * math.atan(abs(z)), rel=1e-12)
    # two: P(|T| > z) = 1 - |z| / sqrt(z² + 2)
    assert two_sided_p(z, 3) == pytest.approx(1 - abs(z) / math.sqrt(z * z + 2), rel=1e-12)
    # many: the normal law's erfc(|z| / sqrt 2) (the t law's approach is O(1/dof))
    assert two_sided_p(z, 10**7) == pytest.approx(math.erfc(abs(z) / math.sqrt(2)), rel=1e-5)


def test_twenty_replicates_judge_a_z_more_leniently_than_the_normal_law():
    # the README's example z = -3.22 (20 replicates): t(19) gives 0.0045, the normal law
    # 0.0013; a reader's "3 sigma" is rarer under the normal law than it is here
    p = two_sided_p(-3.22, 20)
    assert 0.004 < p < 0.005 and p > 3 * math.erfc(3.22 / math.sqrt(2))


def test_the_monte_carlo_results_give_their_probabilities():
    mc = isd.monte_carlo_rms("series", duration=20.0, seed=3, n_replicates=4)
    ref = isd.h2_rms("series")
    p = mc.p_values(ref)
    assert p.shape == (3,) and np.all((0 <= p) & (p <= 1))
    np.testing.assert_allclose(p, [two_sided_p(z, 4) for z in mc.z_scores(ref)], rtol=1e-14)
    car = isd.HalfCar("passive", "passive")
    hc = delayed_monte_carlo(car, duration=10.0, seed=1, n_replicates=3)
    ph = hc.p_values(isd.h2_rms(car))
    assert hc.n_replicates == 3 and set(ph) == set(hc.standard_error)
    assert all(0 <= v <= 1 for v in ph.values())


def test_the_command_line_says_what_z_means(capsys):
    from isd_control.cli import main
    assert main(["mc", "series", "--duration", "20", "--replicates", "4", "--seed", "1"]) == 0
    out = capsys.readouterr().out
    assert out.count("(p = ") == 3 and Z_NOTE in out and "share one road" in out
