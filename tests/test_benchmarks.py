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


@pytest.mark.slow
def test_scaling_benchmark_quick_mode(tmp_path):
    png = tmp_path / "scaling.png"
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "scaling.py"), "--quick",
                          "--plot", str(png)], capture_output=True, text=True, check=True,
                         timeout=600)
    assert "| elements | states |" in out.stdout and "ratio to floor" in out.stdout
    assert png.stat().st_size > 10_000


def test_the_old_monte_carlo_loop_estimates_the_same_rms():
    # the baseline is a baseline of the same quantity: within 5 standard errors of H2
    sys.path.insert(0, os.path.join(ROOT, "benchmarks"))
    try:
        from baselines import loop_monte_carlo, lyapunov_rms
    finally:
        sys.path.pop(0)
    import numpy as np
    import isd_control as isd
    ref = isd.h2_rms("series").as_array()
    np.testing.assert_allclose(lyapunov_rms("series"), ref, rtol=1e-9)
    mc = isd.monte_carlo_rms("series", duration=100.0, seed=2)
    old = loop_monte_carlo("series", duration=100.0, seed=2)
    assert np.all(np.abs(old - ref) < 5 * mc.standard_error.as_array())


@pytest.mark.slow
def test_half_car_benchmark_runs():
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "halfcar.py"), "--quick"],
                         capture_output=True, text=True, check=True, timeout=300)
    assert "frequency integral (baseline)" in out.stdout
    assert "| full car | eigenbasis, batch of 10^3, 1 thread |" in out.stdout


@pytest.mark.slow
def test_atlas_benchmark_quick_mode():
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "atlas.py"), "--quick"],
                         capture_output=True, text=True, check=True, timeout=600)
    # the table and the one-process line; the Dask run's bit-identity is test_atlas.py's
    assert "| elements of X | structures |" in out.stdout
    assert "atlas up to 2 elements, 1 process: 6 structures" in out.stdout


@pytest.mark.slow
def test_the_explorer_benchmark_runs():
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "explore.py"),
                          "--reps", "2"], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.count(" ms |") >= 6 and "half car" in out.stdout


@pytest.mark.slow
def test_the_ab_benchmark_compares_two_trees():
    # this tree against its own commit: both imported (checked by the script), values equal
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "ab.py"), "--baseline",
                          "HEAD", "--rounds", "1", "--quick"], capture_output=True, text=True,
                         timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    rows = [line for line in out.stdout.splitlines() if line.startswith("| h2_rms")]
    assert len(rows) == 1 and all(r.endswith("| identical |") for r in rows), out.stdout


def _docs_tables():
    sys.path.insert(0, os.path.join(ROOT, "benchmarks"))
    try:
        import docs_tables
    finally:
        sys.path.pop(0)
    return docs_tables


def test_the_performance_page_is_generated_with_the_machine_named():
    docs_tables = _docs_tables()
    with open(os.path.join(ROOT, "docs", "performance.md"), encoding="utf-8") as f:
        page = f.read()
    for name, command in docs_tables.SECTIONS.items():
        body = page.split(f"<!-- begin {name} -->\n", 1)[1].split(f"<!-- end {name} -->", 1)[0]
        # one table per CPU kind, each written by the script: its command, a date and the
        # machine (of that kind) head it
        assert body.startswith("<!-- cpu "), (name, body[:80])
        for block in body.split("<!-- cpu ")[1:]:
            kind, text = block.split(" -->\n", 1)
            first = text.splitlines()[0]
            assert text.startswith(f"`{command}`, 20"), (name, text[:80])
            assert " cores" in first and "numpy " in first, name
            model, simd = kind.rsplit(" (", 1)
            assert f"on {model} (" in first and simd.rstrip(")") in first, (name, kind)
            assert "|---" in text, name                   # a table


def test_write_section_replaces_only_its_own_section(tmp_path):
    docs_tables = _docs_tables()
    page = tmp_path / "perf.md"
    docs_tables.write_section(page, "run", "| a |\n|---|\n| 1 |")
    docs_tables.write_section(page, "halfcar", "| b |\n|---|\n| 2 |")
    docs_tables.write_section(page, "run", "| a |\n|---|\n| 3 |")
    text = page.read_text()
    assert "| 3 |" in text and "| 1 |" not in text and "| 2 |" in text
    # another CPU kind's table beside this one's, each replaced only by its own kind
    docs_tables.write_section(page, "run", "| a |\n|---|\n| 4 |", cpu="Other CPU (AVX-512)")
    docs_tables.write_section(page, "run", "| a |\n|---|\n| 5 |")
    run = page.read_text().split("<!-- begin run -->")[1].split("<!-- end run -->")[0]
    assert "| 4 |" in run and "| 5 |" in run and "| 3 |" not in run
    assert run.count("<!-- cpu ") == 2 and "<!-- cpu Other CPU (AVX-512) -->" in run
    assert not list(tmp_path.glob("*.tmp-*"))           # written beside, then renamed
    with pytest.raises(ValueError, match="section"):
        docs_tables.write_section(page, "nope", "x")


def test_the_readme_types_no_timing_by_hand():
    import re
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
        readme = f.read()
    timings = re.findall(r"\d[\d.,]*\s*(?:µs|us|ms)\b|\d[\d.,]*\s*s (?:per|in all)|\d+x\b", readme)
    assert not timings, timings


@pytest.mark.slow
def test_nonlinear_benchmark_runs():
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "nonlinear.py"), "--quick"],
                         capture_output=True, text=True, check=True, timeout=300)
    assert "| linear streaming Monte Carlo (baseline) |" in out.stdout
    assert "| nonlinear RK4, friction 75 N | 16 x 8 |" in out.stdout


@pytest.mark.slow
def test_the_ladder_benchmark_runs():
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "active.py"),
                          "--quick"], capture_output=True, text=True, check=True, timeout=300)
    assert "| passive car, h2_rms (baseline)" in out.stdout and "preview" in out.stdout
