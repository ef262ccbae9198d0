"""The isd-control command line and the reproduction report."""

import hashlib
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import isd_control as isd


# the installed console script where there is one (as a user runs it), else the module
_SCRIPT = shutil.which("isd-control")
_CMD = [_SCRIPT] if _SCRIPT else [sys.executable, "-m", "isd_control.cli"]


def run(*args, check=False):
    proc = subprocess.run(_CMD + list(args), capture_output=True, text=True, timeout=600)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_rms_json_matches_h2_rms():
    out = run("rms", "series", "--set", "e=0.046", "c=1317", "p=0.015", "--json", check=True)
    data = json.loads(out.stdout)
    assert list(data) == list(isd.OUTPUTS)
    ref = isd.h2_rms("series", {"e": 0.046, "c": 1317.0, "p": 0.015}).as_dict()
    for k in isd.OUTPUTS:
        assert data[k] == pytest.approx(ref[k], rel=1e-12)


@pytest.mark.parametrize("args, name", [
    (["rms", "series", "--set", "p=0"], "'p'"),
    (["rms", "series", "--set", "p=abc"], "'p'"),
    (["rms", "series", "--set", "zeta=3"], "'zeta'"),
    (["rms", "hydraulic"], "'layout'"),
    (["rms", "series", "--set", "e=0.01", "b=300"], "'b'"),
    (["rms", "passive", "--road-class", "Q"], "'road_class'"),
    (["sweep", "series", "--axis", "e=0:0.1:x"], "'e'"),
])
def test_bad_values_exit_2_with_one_line(args, name):
    proc = run(*args)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert name in lines[0] and "Traceback" not in proc.stderr
    assert proc.stdout == ""


def test_bad_usage_exits_2_with_one_line():
    proc = run("rms")
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    proc = run("frobnicate")
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("cmd", [[], ["reproduce"], ["rms"], ["peaks"], ["optimize"], ["sweep"]])
def test_help_everywhere(cmd):
    proc = run(*cmd, "--help")
    assert proc.returncode == 0 and "usage: isd-control" in proc.stdout


def test_peaks_and_sweep_json(tmp_path):
    out = json.loads(run("peaks", "passive", "--json", check=True).stdout)
    ref = isd.frequency_peaks("passive")
    assert out["body_acceleration"]["low"]["gain"] == pytest.approx(ref["body_acceleration"].low.gain)
    out = json.loads(run("sweep", "series", "--set", "c=1317", "--axis", "e=0:0.1:11",
                         "--axis", "p=0.005,0.015,0.03", "--json", "--no-progress",
                         "--out", str(tmp_path), check=True).stdout)
    assert out["shape"] == [11, 3]
    with np.load(tmp_path / "sweep.npz") as z:
        np.testing.assert_allclose(z["coord_e"], np.linspace(0, 0.1, 11))
        ref = isd.sweep("series", {"c": 1317.0}, e=np.linspace(0, 0.1, 11), p=[0.005, 0.015, 0.03])
        np.testing.assert_array_equal(z["body_acceleration"], ref["body_acceleration"])


def test_optimize_json_and_progress_on_stderr():
    proc = run("optimize", "series", "--stall", "10", "--seed", "3", "--json", check=True)
    data = json.loads(proc.stdout)
    assert data["feasible"] and data["certificate"]["feasible"]
    assert "GA series: generation" in proc.stderr


def test_console_script_is_registered():
    from importlib import metadata
    try:
        dist = metadata.distribution("isd_control")
    except metadata.PackageNotFoundError:
        pytest.skip("package not installed (running from a source tree)")
    names = [ep.name for ep in dist.entry_points if ep.group == "console_scripts"]
    assert "isd-control" in names


def _digest(folder, names):
    return {n: hashlib.sha256((folder / n).read_bytes()).hexdigest() for n in names}


@pytest.mark.slow
def test_reproduce_end_to_end_quick_and_deterministic(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    run("reproduce", "--out", str(a), "--quick", "--no-progress", check=True)
    files = sorted(os.listdir(a))
    for t in ("table4_rms", "tables2_3_optimum", "table5_peaks", "monte_carlo_check",
              "section5_findings"):
        assert f"{t}.csv" in files and f"{t}.json" in files
    for num in range(4, 17):
        assert any(f.startswith(f"figure_{num:02d}") and f.endswith(".png") for f in files), num
    assert not [f for f in files if f.startswith(".tmp")]
    report = (a / "report.md").read_text()
    for needle in ("Road gain", "Passive damping", "no feasible design", "Table 4", "Table 5",
                   "Monte Carlo", "paper", "ours"):
        assert needle in report
    rows = json.loads((a / "table4_rms.json").read_text())
    assert all(abs(r["diff_percent"]) < 3 for r in rows)
    # deterministic for a given seed: same tables and report
    run("reproduce", "--out", str(b), "--quick", "--no-progress", check=True)
    texts = [f for f in files if f.endswith((".csv", ".json", ".md"))]
    assert _digest(a, texts) == _digest(b, texts)
