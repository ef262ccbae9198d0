"""The benchmark runner stays runnable (no timing is asserted here)."""

import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.mark.slow
def test_benchmark_runner_quick_mode_prints_the_table():
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "run.py"), "--quick"],
                         capture_output=True, text=True, check=True, timeout=300)
    assert "| batch | fast path" in out.stdout
    assert "tf-algebra" in out.stdout


@pytest.mark.slow
def test_monte_carlo_benchmark_quick_mode():
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "montecarlo.py"),
                          "--quick"], capture_output=True, text=True, check=True, timeout=300)
    assert "MC time for 1 % SE" in out.stdout


def test_tf_algebra_baseline_computes_the_same_quantity():
    sys.path.insert(0, os.path.join(ROOT, "benchmarks"))
    try:
        from baselines import tf_algebra_rms
    finally:
        sys.path.pop(0)
    import numpy as np
    import isd_control as isd
    ours = isd.h2_rms("series", {"b": 400.0, "c": 1500.0}).as_array()
    # python-control's TF algebra + minreal loses digits: agreement to 1e-5 only
    np.testing.assert_allclose(tf_algebra_rms(1500.0, 400.0), ours, rtol=1e-5)
