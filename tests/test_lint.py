"""The lint the pre-commit hook runs, run by the suite: ruff with pyproject.toml's rules
(pyflakes': unused and undefined names, redefinitions; syntax errors) over the package, the
tests, the benchmarks and CI's scripts."""

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_ruff_finds_nothing():
    r = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "isd_control",
                        "tests", "benchmarks", ".ci"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_ruff_would_catch_an_unused_import(tmp_path):
    # the check can fail: the same configuration on a file with an unused import
    bad = tmp_path / "bad.py"
    bad.write_text("import os\n")
    r = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "--config",
                        str(ROOT / "pyproject.toml"), str(bad)], capture_output=True, text=True)
    assert r.returncode == 1 and "F401" in r.stdout


def test_the_pre_commit_hook_runs_the_same_lint():
    config = (ROOT / ".pre-commit-config.yaml").read_text()
    assert "entry: python -m ruff check" in config and "language: system" in config
