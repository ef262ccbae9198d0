"""The release as a user gets it: metadata, the sdist's contents, and the installed wheel."""

import os
import subprocess
import sys
import sysconfig
import tarfile
import venv
from pathlib import Path

import pytest

import isd_control as isd

ROOT = Path(__file__).resolve().parents[1]


def _pyproject():
    tomllib = pytest.importorskip("tomllib", reason="tomllib is Python 3.11+")
    with open(ROOT / "pyproject.toml", "rb") as f:
        return tomllib.load(f)["project"]


def test_the_metadata_is_complete_and_declares_the_shipped_license():
    meta = _pyproject()
    assert meta["license"] == "BSD-3-Clause" and meta["license-files"] == ["LICENSE"]
    assert (ROOT / "LICENSE").read_text().startswith("BSD 3-Clause License")
    assert meta["authors"] and any("Topic :: Scientific" in c for c in meta["classifiers"])
    # no license classifier beside an SPDX expression (setuptools refuses the pair)
    assert not any(c.startswith("License ::") for c in meta["classifiers"])


def test_the_changelog_has_every_release_and_this_version():
    text = (ROOT / "CHANGELOG.md").read_text()
    for version in ("0.1.0", "0.2.0", isd.__version__):
        assert f"## {version} (" in text, version


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    """sdist, then the wheel built from the sdist (so the sdist is complete enough to build)."""
    out = tmp_path_factory.mktemp("dist")
    log = subprocess.run([sys.executable, "-m", "build", "--outdir", str(out), str(ROOT)],
                         capture_output=True, text=True, timeout=600)
    assert log.returncode == 0, log.stdout[-3000:] + log.stderr[-3000:]
    return out, log.stdout + log.stderr


@pytest.mark.slow
def test_the_build_prints_no_deprecation(dist):
    _, log = dist
    assert "eprecat" not in log, [line for line in log.splitlines() if "eprecat" in line]


@pytest.mark.slow
def test_the_sdist_holds_what_its_tests_use(dist):
    out, _ = dist
    (sdist,) = out.glob("*.tar.gz")
    with tarfile.open(sdist) as tar:
        names = {n.split("/", 1)[1] for n in tar.getnames() if "/" in n}
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    if tracked.returncode != 0:
        pytest.skip("not a git checkout: nothing to compare the sdist with")
    wanted = [f for f in tracked.stdout.splitlines()
              if f.split("/")[0] in ("isd_control", "tests", "notebooks", "benchmarks", "docs")
              or f in ("README.md", "CHANGELOG.md", "LICENSE", "pyproject.toml")]
    missing = [f for f in wanted if f not in names]
    assert not missing, missing


@pytest.mark.slow
def test_the_installed_wheel_runs_outside_the_source_tree(dist, tmp_path):
    out, _ = dist
    (wheel,) = out.glob("*.whl")
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    py = env_dir / ("Scripts" if os.name == "nt" else "bin") / "python"
    subprocess.run([str(py), "-m", "pip", "install", "--no-deps", "--no-index", "-q", str(wheel)],
                   check=True, capture_output=True, timeout=300)
    # then the dependencies from this environment (no download), after the wheel's own
    # site-packages on the path: where this environment has isd_control installed too, the
    # wheel's copy is the one imported (and pip, above, did not see this one)
    child_site = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()"
                                 "['purelib'])"], capture_output=True, text=True, check=True)
    Path(child_site.stdout.strip(), "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    smoke = ("import isd_control as isd, pathlib, sys\n"
             "assert pathlib.Path(isd.__file__).is_relative_to(pathlib.Path(sys.prefix)), "
             "isd.__file__\n"
             "r = isd.h2_rms('series', {'e': 0.046, 'c': 1317, 'p': 0.015})\n"
             "from isd_control.app.stiffness import LITERATURE_CAR_FILE\n"
             "assert isd.Envelope.from_file(LITERATURE_CAR_FILE).scenarios[0].road.cutoff == 0\n"
             "print(isd.__version__, round(r.body_acceleration, 4))\n")
    run = subprocess.run([str(py), "-c", smoke], cwd=tmp_path, capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stderr
    # the value of the source tree (the paper's series design, Table 4 row of README)
    expected = isd.h2_rms("series", {"e": 0.046, "c": 1317, "p": 0.015}).body_acceleration
    assert run.stdout.split() == [isd.__version__, f"{round(expected, 4)}"]
    cli = env_dir / ("Scripts" if os.name == "nt" else "bin") / "isd-control"
    run = subprocess.run([str(cli), "--version"], cwd=tmp_path, capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0 and isd.__version__ in run.stdout, run.stderr
