"""The isd-control command line, called in-process through its entry point (one end-to-end
subprocess test checks the installed console script)."""

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

import isd_control as isd


from isd_control.cli import main

# the installed console script where there is one (as a user runs it), else the module
_SCRIPT = shutil.which("isd-control")
_CMD = [_SCRIPT] if _SCRIPT else [sys.executable, "-m", "isd_control.cli"]


class _Run:
    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


@pytest.fixture
def run(capsys):
    """Call the entry point in-process: exit status, stdout and stderr as a process gives them."""
    def _run(*args, check=False):
        capsys.readouterr()
        try:
            code = main(list(args))
        except SystemExit as exc:         # argparse: --help, usage errors
            code = exc.code if isinstance(exc.code, int) else 1
        out, err = capsys.readouterr()
        if check:
            assert code == 0, err
        return _Run(code, out, err)
    return _run


@pytest.mark.slow
def test_console_script_end_to_end():
    # the one subprocess test: the installed script parses, computes and exits like main()
    proc = subprocess.run(_CMD + ["rms", "series", "--set", "c=1200", "--json"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    ref = isd.h2_rms("series", {"c": 1200.0}).as_dict()
    data = json.loads(proc.stdout)
    for k in isd.OUTPUTS:
        assert data[k] == pytest.approx(ref[k], rel=1e-12)
    bad = subprocess.run(_CMD + ["rms", "series", "--set", "p=0"], capture_output=True, text=True,
                         timeout=300)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and "'p'" in bad.stderr


def test_rms_json_matches_h2_rms(run):
    out = run("rms", "series", "--set", "e=0.046", "c=1317", "p=0.015", "--json", check=True)
    data = json.loads(out.stdout)
    assert list(data) == ["weighting"] + list(isd.OUTPUTS) and data["weighting"] is None
    ref = isd.h2_rms("series", {"e": 0.046, "c": 1317.0, "p": 0.015}).as_dict()
    for k in isd.OUTPUTS:
        assert data[k] == pytest.approx(ref[k], rel=1e-12)


@pytest.mark.parametrize("args, name", [
    (["rms", "series", "--set", "p=0"], "'p'"),
    (["rms", "series", "--set", "p=abc"], "'p'"),
    (["rms", "series", "--set", "zeta=3"], "'zeta'"),
    (["rms", "hydraulic"], "'layout'"),
    (["rms", "series", "--set", "e=0.01", "b=300"], "'b'"),
    (["rms", "passive", "--road-class", "Q"], "--road-class"),
    (["sweep", "series", "--axis", "e=0:0.1:x"], "'e'"),
])
def test_bad_values_exit_2_with_one_line(run, args, name):
    proc = run(*args)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert name in lines[0] and "Traceback" not in proc.stderr
    assert proc.stdout == ""


def test_bad_usage_exits_2_with_one_line(run):
    proc = run("rms")
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    proc = run("frobnicate")
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1


def _subcommands():
    import argparse
    from isd_control.cli import build_parser
    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return list(sub.choices)


@pytest.mark.parametrize("cmd", [[]] + [[c] for c in _subcommands()])
def test_help_everywhere(run, cmd):
    proc = run(*cmd, "--help")
    assert proc.returncode == 0 and "usage: isd-control" in proc.stdout


@pytest.mark.bitwise
def test_peaks_and_sweep_json(run, tmp_path):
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


def test_optimize_json_and_progress_on_stderr(run):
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




@pytest.mark.parametrize("args, name", [
    (["rms", "series", "--set", "e=1e200"], "'e'"),           # inertance overflows float64
    (["rms", "series", "--set", "e=1e308"], "'e'"),
    (["rms", "series", "--set", "p=1e-300"], "'p'"),
    (["rms", "passive", "--set", "c=1e308"], "'c'"),          # outside the supported range
    (["rms", "series", "--set", "c=nan"], "'c'"),
    (["optimize", "series", "--seed", "-1"], "--seed"),
    (["optimize", "passive", "--stall", "5"], "'layout'"),
    (["optimize", "series", "--stall", "0"], "--stall"),
    (["rms", "series", "--set", "p=0.01", "p=0.02"], "'p'"),
    (["sweep", "series", "--axis", "e=0:0.1:3", "--axis", "e=0:0.1:4"], "'e'"),
    (["sweep", "series", "--set", "e=0.01", "--axis", "e=0:0.1:3"], "'e'"),
    (["sweep", "series", "--axis", "e=0:0.1:1000000000"], "'axes'"),
    (["sweep", "series", "--axis", "e=0:0.1:2000", "--axis", "p=0.005:0.03:2000",
      "--axis", "c=0:4000:100"], "'axes'"),
    (["peaks", "passive", "--speed", "-5"], "--speed"),       # peaks take no road options
    (["rms", "passive", "--speed", "-5"], "--speed"),
    (["rms", "passive", "--road-class", "Z"], "--road-class"),
    (["peaks", "passive", "--set", "c=1e308"], "'c'"),
    (["rms", "passive", "--set", "ms=1e-320"], "'ms'"),
])
def test_user_mistakes_exit_2_with_one_line_and_no_traceback(run, args, name):
    proc = run(*args)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_outputs_are_checked_before_computing(run, tmp_path, monkeypatch):
    import isd_control.app.sweeps
    calls = []
    monkeypatch.setattr(isd_control.app.sweeps, "_evaluate_chunk",
                        lambda *a: calls.append(a) or pytest.fail("computed before checking"))
    f = tmp_path / "a_file"
    f.write_text("x")
    for opt in ("--out", "--store"):
        proc = run("sweep", "passive", "--axis", "c=100,200", opt, str(f), "--no-progress")
        assert proc.returncode == 2 and opt.lstrip("-") in proc.stderr and "existing file" in proc.stderr
        proc = run("sweep", "passive", "--axis", "c=100,200", opt, str(f / "sub"), "--no-progress")
        assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert not calls
    proc = run("reproduce", "--out", str(f), "--quick", "--no-progress")
    assert proc.returncode == 2 and "option --out = " in proc.stderr and "existing file" in proc.stderr


def test_an_internal_error_exits_1_with_a_hint_and_traceback_on_request(run, monkeypatch):
    import isd_control.numerics.h2
    def broken(*a, **k):
        raise RuntimeError("a bug")
    monkeypatch.setattr(isd_control.numerics.h2, "h2_rms", broken)
    proc = run("rms", "passive")
    assert proc.returncode == 1
    assert proc.stderr.strip().splitlines() == [
        "isd-control: internal error: RuntimeError: a bug (rerun with --traceback for details, "
        "and please report it)"]
    with pytest.raises(RuntimeError, match="a bug"):
        main(["--traceback", "rms", "passive"])


def test_json_is_strict_with_null_for_unbounded(run):
    for args in (["rms", "passive", "--set", "c=0", "--json"],
                 ["peaks", "passive", "--set", "c=0", "--json"],
                 ["sweep", "passive", "--axis", "c=0,500", "--json", "--no-progress"]):
        out = run(*args, check=True).stdout
        assert "Infinity" not in out and "NaN" not in out
        json.loads(out, parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))
    data = json.loads(run("rms", "passive", "--set", "c=0", "--json").stdout)
    assert data == {"weighting": None, **{k: None for k in isd.OUTPUTS}}
    peaks = json.loads(run("peaks", "passive", "--set", "c=0", "--json").stdout)
    assert peaks["body_acceleration"]["low"]["gain"] is None
    # the undamped car's gain is unbounded at its body mode, which the peak names
    assert peaks["body_acceleration"]["low"]["frequency_hz"] == pytest.approx(
        isd.natural_frequencies("passive", {"c": 0.0})[0], rel=1e-9)


def test_version_and_help_for_every_option(run):
    proc = run("--version")
    assert proc.returncode == 0 and proc.stdout.strip() == f"isd-control {isd.__version__}"
    from isd_control.cli import build_parser
    parser = build_parser()
    subparsers = [a for a in parser._actions if isinstance(a, __import__("argparse")._SubParsersAction)]
    parsers = [parser] + list(subparsers[0].choices.values())
    for p in parsers:
        for action in p._actions:
            if action.dest in ("help", "command"):
                continue
            assert action.help, f"{p.prog}: {action.option_strings or action.dest} has no help"


def test_progress_in_a_log_has_no_carriage_returns(run):
    proc = run("optimize", "series", "--stall", "5", "--seed", "1")
    assert proc.returncode == 0
    assert "\r" not in proc.stderr and "GA series: generation" in proc.stderr


def test_every_subcommand_has_an_example_in_the_readme():
    from pathlib import Path
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    import argparse
    from isd_control.cli import build_parser
    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    helps = {a.dest: a.help for a in sub._choices_actions}
    for cmd in _subcommands():
        if helps[cmd].startswith("deprecated:"):
            # kept one release; the README shows what replaces it
            assert f"isd-control {cmd} " not in readme, cmd
            continue
        assert f"isd-control {cmd} " in readme, cmd


def test_rms_exact_method_and_the_weighted_output_is_labelled_a_w(run):
    exact = json.loads(run("rms", "series", "--method", "exact", "--json", check=True).stdout)
    fast = isd.h2_rms("series").as_dict()
    for k in isd.OUTPUTS:                       # 60-digit reference against the checked fast path
        assert exact[k] == pytest.approx(fast[k], rel=1e-11)
    data = json.loads(run("rms", "series", "--weighting", "Wk", "--json", check=True).stdout)
    assert data["weighting"] == "Wk" and "body_acceleration" not in data
    # a_w against the 60-digit reference and the python-control route (the frequency
    # integral of the weighted gain is checked in test_comfort)
    for method in ("exact", "control"):
        ref = isd.h2_rms("series", weighting="Wk", method=method).body_acceleration
        assert data["a_w"] == pytest.approx(ref, rel=1e-8)
    text = run("rms", "series", "--weighting", "Wk", check=True).stdout
    assert text.startswith("a_w (ISO 2631-1 Wk-weighted body acceleration)")


def test_rms_of_the_half_car_equals_the_exact_route(run):
    data = json.loads(run("rms", "series", "--vehicle", "half", "--rear", "passive", "--set", "front_c=1200", "--json",
                          check=True).stdout)
    # the CLI's default (scipy's Lyapunov solver) against control.lyap (slycot)
    ref = isd.h2_rms(isd.HalfCar("series", "passive"), {"front_c": 1200.0}, method="control")
    for k, v in ref.as_dict().items():
        assert data[k] == pytest.approx(v, rel=1e-9), k
    assert data["delay_s"] == pytest.approx((1.2 + 1.4) / 20.0)     # (lf + lr) / v, defaults
    text = run("rms", "series", "--vehicle", "half", "--rear", "series", "--weighting", "iso", check=True).stdout
    assert "pitch_acceleration" in text and "rad/s^2" in text and "We" in text


def test_rms_of_the_full_car(run):
    # the CLI against the API through control.lyap (a second Lyapunov solver)
    data = json.loads(run("rms", "series", "--vehicle", "full", "--rear", "passive", "--set", "karf=15000", "fl_c=1200",
                          "--coherence", "0.8", "--json", check=True).stdout)
    road = isd.TwoTrackRoad(isd.RoadModel(), 0.8)
    ref = isd.h2_rms(isd.FullCar("series", "passive"), {"karf": 15000.0, "fl_c": 1200.0}, road,
                     method="control")
    for k, v in ref.as_dict().items():
        assert data[k] == pytest.approx(v, rel=1e-8), k
    text = run("rms", "series", "--vehicle", "full", check=True).stdout
    assert "roll_acceleration" in text and "isotropic" in text
    iso = json.loads(run("rms", "series", "--vehicle", "full", "--rear", "series", "--weighting", "iso", "--json",
                         check=True).stdout)
    ref = isd.h2_rms(isd.FullCar("series", "series"), weighting="iso", method="control")
    assert iso["weighting"] == "iso" and iso["roll_acceleration"] == pytest.approx(
        ref.roll_acceleration, rel=1e-8)
    half = run("rms", "parallel", "--vehicle", "half", check=True).stdout
    assert half.startswith("half car, front parallel, rear parallel")
    # the seat: a_v from the seat, roll and pitch by ISO 2631-1's factors (0.63, 0.40 m/rad)
    seat = json.loads(run("rms", "series", "--vehicle", "full", "--rear", "series", "--seat", "suspended", "--weighting",
                          "iso", "--set", "seat_c=800", "--json", check=True).stdout)
    assert seat["seat"] == "suspended" and seat["seat_vibration_total"] == pytest.approx(np.sqrt(
        seat["seat_acceleration"] ** 2 + (0.63 * seat["roll_acceleration"]) ** 2
        + (0.40 * seat["pitch_acceleration"]) ** 2), rel=1e-12)
    for argv, words in ((["rms", "series", "--vehicle", "full", "--rear", "series", "--set", "c=1", "fl_c=2"], "fl_c"),
                        (["rms", "series", "--vehicle", "full", "--rear", "series", "--seat", "rigid", "--set", "seat_y=2"],
                         "seat_y"),
                        (["rms", "series", "--vehicle", "full", "--rear", "series", "--coherence", "partial"], "--coherence"),
                        (["rms", "series", "--vehicle", "full", "--weighting", "Wk"], "--weighting"),
                        (["rms", "series", "--vehicle", "half", "--seat", "rigid"], "--seat"),
                        (["rms", "series", "--rear", "passive"], "--rear"),
                        (["rms", "series", "--vehicle", "half", "--method", "exact"], "--method")):
        r = run(*argv)
        assert r.returncode == 2 and words in r.stderr and "Traceback" not in r.stderr


def test_the_deprecated_vehicle_commands_say_so_and_give_the_same_numbers(run):
    for old, vehicle in (("halfcar", "half"), ("fullcar", "full")):
        was = run(old, "series", "passive", "--set", "front_c=1200", "--json", check=True)
        now = run("rms", "series", "--vehicle", vehicle, "--rear", "passive", "--set",
                  "front_c=1200", "--json", check=True)
        assert json.loads(was.stdout) == json.loads(now.stdout)
        assert f"'isd-control {old}' is deprecated" in was.stderr
        assert f"rms series --rear passive --vehicle {vehicle}" in was.stderr


def test_mc_subcommand_reports_consistent_z_scores(run):
    data = json.loads(run("mc", "series", "--duration", "50", "--replicates", "8", "--seed", "4",
                          "--json", check=True).stdout)
    exact = isd.h2_rms("series", method="exact").as_dict()
    mc = isd.monte_carlo_rms("series", duration=50.0, n_replicates=8, seed=4)
    for k in isd.OUTPUTS:
        row = data[k]
        assert row["analytic"] == pytest.approx(exact[k], rel=1e-11)
        assert row["monte_carlo"] == getattr(mc, k)                  # the same seeded run
        assert row["z"] == pytest.approx((row["monte_carlo"] - row["analytic"])
                                         / row["standard_error"], rel=1e-12)
        assert abs(row["z"]) < 5


def test_comfort_subcommand_against_the_closed_forms(run):
    data = json.loads(run("comfort", "series", "--duration", "600", "--json", check=True).stdout)
    a_w = isd.h2_rms("series", weighting="Wk", method="exact").body_acceleration
    assert data["a_w"] == pytest.approx(a_w, rel=1e-11)
    # Gaussian record: E[VDV^4] = 3 T a_w^4; the standard's estimate 1.4 a_w T^(1/4)
    assert data["vdv_expected"] == pytest.approx((3 * 600.0) ** 0.25 * a_w, rel=1e-12)
    assert data["vdv_estimated"] == pytest.approx(1.4 * a_w * 600.0 ** 0.25, rel=1e-12)
    for band in data["reaction"]:                # Annex C: the bands that contain a_w
        lo, hi = {name: (lo, hi) for name, lo, hi in isd.COMFORT_BANDS}[band]
        assert lo <= a_w <= hi
    assert len(data["reaction"]) == sum(lo <= a_w <= hi for _, lo, hi in isd.COMFORT_BANDS)


def test_weighting_on_peaks_sweep_and_optimize(run):
    pk = json.loads(run("peaks", "series", "--weighting", "Wk", "--json", check=True).stdout)
    ref = isd.frequency_peaks("series", weighting="Wk")["body_acceleration"]
    assert pk["weighting"] == "Wk" and pk["a_w"]["low"]["gain"] == pytest.approx(ref.low.gain)
    sw = json.loads(run("sweep", "series", "--axis", "p=0.005:0.03:5", "--weighting", "Wk",
                        "--json", "--no-progress", check=True).stdout)
    ref = isd.sweep("series", p=np.linspace(0.005, 0.03, 5), weighting="Wk")
    assert sw["minimum"]["a_w"]["value"] == float(np.min(ref["body_acceleration"]))
    # coordinates as the user would write them, not linspace's float noise
    assert sw["minimum"]["a_w"]["at"]["p"] == 0.02375
    text = run("sweep", "series", "--axis", "p=0.005:0.03:5", "--no-progress", check=True).stdout
    assert "00000000" not in text
    opt = json.loads(run("optimize", "series", "--objective", "body_acceleration", "--weighting",
                         "Wk", "--pop", "10", "--stall", "3", "--no-progress", "--json",
                         check=True).stdout)
    assert opt["objective_kind"] == "body_acceleration" and opt["weighting"] == "Wk"
    got = isd.h2_rms("series", opt["params"], weighting="Wk").body_acceleration
    assert opt["rms"]["a_w"] == pytest.approx(got, rel=1e-12)


# -- issue 22 (14) ---------------------------------------------------------------------
@pytest.mark.parametrize("encoding", ["ascii", "latin-1"])
def test_a_stdout_that_cannot_print_unicode_gets_stand_ins(monkeypatch, tmp_path, encoding):
    # with PYTHONIOENCODING=ascii, --help printed a 27-line traceback and atlas exited 1
    # after writing its report: the network names' ∥ and — now print as || and --
    import io
    for argv, expect in [(["--help"], "k || X"),
                         (["atlas", "--max-elements", "1", "--out", str(tmp_path / "a"),
                           "--no-progress"], "best: k || c")]:
        raw = io.BytesIO()
        out = io.TextIOWrapper(raw, encoding=encoding, errors="strict", write_through=True)
        monkeypatch.setattr(sys, "stdout", out)
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
        monkeypatch.undo()
        text = raw.getvalue().decode(encoding)
        assert code == 0 and expect in text, text[-500:]
        if argv[0] == "atlas":                     # the report itself keeps the true names
            assert "∥" in (tmp_path / "a" / "report.md").read_text(encoding="utf-8")


def test_a_repeated_road_axis_value_is_two_equal_points(run, tmp_path):
    # was an internal error (a reshape of one design into the group's rows)
    run("sweep", "series", "--axis", "v=20,20,25", "--out", str(tmp_path / "s"), check=True)
    with np.load(tmp_path / "s" / "sweep.npz") as f:
        ba = f["body_acceleration"]
    assert ba[0] == ba[1] == isd.h2_rms("series").body_acceleration        # the scalar route
    assert ba[2] == isd.h2_rms("series", road=isd.RoadModel(v=25.0)).body_acceleration


@pytest.mark.parametrize("argv, message", [
    # options named as typed, not as the API's keyword
    (["atlas", "--max-elements", "40", "--out", "X"],
     "option --max-elements = 40: must be an integer in [1, 7]"),
    (["optimize", "series", "--pop", "100000000000"], "option --pop = 100000000000"),
    (["reproduce", "--out", ""], "option --out = ''"),
    (["sweep", "series", "--axis", "e=0:0.1:3", "--out", "a\nb"],
     r"option --out = 'a\nb': must not contain control characters"),
    (["sweep", "series", "--axis", "e=0:0.1:3", "--store", "s\tt"], "option --store = "),
    (["reproduce", "--out", "r\nr"], "option --out = 'r\\nr'"),
    # an empty --out or --store was ignored: the sweep ran and wrote nothing
    (["sweep", "series", "--axis", "e=0:0.1:3", "--out", ""], "option --out = ''"),
    (["sweep", "series", "--axis", "e=0:0.1:3", "--store", ""], "option --store = ''"),
])
def test_mistakes_are_one_line_naming_the_option_before_any_work(run, monkeypatch, argv, message):
    import isd_control.app.sweeps as sweeps_mod

    def never(*a, **k):
        raise AssertionError("computed before the check")
    monkeypatch.setattr(sweeps_mod, "_evaluate_chunk", never)
    r = run(*argv)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], r.stderr


def test_a_warning_is_one_line(run):
    # method=control's AccuracyWarning printed as a raw two-line Python warning
    r = run("rms", "passive", "--set", "c=1e12", "--method", "control", check=True)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("isd-control: warning: method='control'")
    assert lines[0].endswith("(AccuracyWarning)")


def test_realize_prints_a_checked_network_and_refuses_a_non_positive_real_one(run):
    import isd_control as isd
    r = run("realize", "(s^2 + s + 1)/(s^2 + s + 4)", "--json", check=True)
    data = json.loads(r.stdout)
    assert data["method"] == "bridge" and data["n_elements"] == len(data["elements"]) == 7
    # the printed elements rebuilt: the same admittance as the expression, by the API
    again = isd.realize("(s^2 + s + 1)/(s^2 + s + 4)")
    assert [e["value"] for e in data["elements"]] == [
        getattr(el, {isd.Spring: "k", isd.Damper: "c", isd.Inerter: "b"}[type(el)])
        for el in again.network.elements()]
    text = run("realize", "1000 + 22000/s", check=True).stdout
    assert "foster" in text and "Spring(22000.0)" in text
    # a canonical form where it applies (the API's result), a named refusal where it does not
    data = json.loads(run("realize", "22000/s + 1/(s/5000 + 1/300)", "--form", "cauer1", "--json",
                          check=True).stdout)
    assert data["method"] == "cauer1" and data["network"] == str(
        isd.realize("22000/s + 1/(s/5000 + 1/300)", form="cauer1").network)
    r = run("realize", "(s^2 + s + 1)/(s^2 + s + 4)", "--form", "foster1")
    assert r.returncode == 2 and "option --form = 'foster1'" in r.stderr and len(r.stderr.splitlines()) == 1
    for bad, words in (("1/(s - 1)", "right half-plane"), ("x + 1", "rational expression"),
                       ("s^0.5", "integers")):
        r = run("realize", bad)
        assert r.returncode == 2 and words in r.stderr and len(r.stderr.splitlines()) == 1


def test_bound_json_is_the_api_result(run):
    from isd_control.optimization.bound import optimize_positive_real
    r = run("bound", "--degree", "1", "--b-max", "0", "--starts", "2", "--json", "--no-progress",
            check=True)
    data = json.loads(r.stdout)
    res = optimize_positive_real(degree=1, b_max=0.0, starts=2)
    assert data["objective"] == res.objective and data["feasible"] is True
    assert data["realization"]["error"] <= 1e-10 and data["inertance_at_infinity"] == 0.0
    # which start won and every start's J, as the API says (JSON floats round-trip exactly)
    assert data["search"]["start"] == res.start
    assert data["search"]["outcomes"] == dict(res.outcomes)
    r = run("bound", "--degree", "0")
    assert r.returncode == 2 and "--degree" in r.stderr


def test_set_with_no_pairs_is_a_usage_error(capsys):
    # issue 38: "--set" with nothing after it was accepted as no parameters
    with pytest.raises(SystemExit) as err:
        main(["rms", "series", "--set"])
    assert err.value.code == 2 and "--set" in capsys.readouterr().err


def test_a_broadcast_error_names_the_keys_given(capsys):
    # the user passed e (and c); the message named the b they make
    assert main(["sweep", "series", "--axis", "e=0:0.1:3", "--no-progress"]) == 0
    capsys.readouterr()
    with pytest.raises(isd.ParameterError) as err:
        isd.h2_rms("series", {"e": [0.01, 0.02], "c": [1000.0, 1100.0, 1200.0]})
    assert "'e': (2,)" in str(err.value) and "'b'" not in str(err.value)


def test_realize_names_what_was_typed(capsys):
    assert main(["realize", "1400 s^2"]) == 2
    err = capsys.readouterr().err
    assert "'1400 s^2'" in err and "((" not in err
    assert main(["realize", "22000/s + 1/(1/(540*s) + 1/1400)"]) == 0
    assert "Inerter(540.0)" in capsys.readouterr().out


def test_sweep_out_replaces_only_its_own_file_and_checks_before_computing(run, tmp_path):
    # issue 40: --out overwrote a foreign sweep.npz, and a folder in its place failed only
    # after the sweep, naming a temporary file
    argv = ("sweep", "passive", "--axis", "c=500:1500:3", "--no-progress", "--out")
    out = tmp_path / "a"
    run(*argv, str(out), check=True)
    first = (out / "sweep.npz").read_bytes()
    run(*argv, str(out), check=True)                     # ours: replaced
    assert (out / "sweep.npz").read_bytes() == first     # (the same sweep, the same bytes)
    foreign = tmp_path / "b"
    foreign.mkdir()
    np.savez(foreign / "sweep.npz", mine=np.arange(3))
    mine = (foreign / "sweep.npz").read_bytes()
    r = run(*argv, str(foreign))
    assert r.returncode == 2 and "did not write" in r.stderr and "Traceback" not in r.stderr
    assert (foreign / "sweep.npz").read_bytes() == mine
    folder = tmp_path / "c"
    (folder / "sweep.npz").mkdir(parents=True)
    r = run("sweep", "passive", "--axis", "c=500:1500:3000", "--no-progress", "--out", str(folder))
    assert r.returncode == 2 and "not a regular file" in r.stderr and ".tmp" not in r.stderr
    assert "minimum" not in r.stdout                     # refused before the sweep ran


def test_envelope_from_a_file_is_the_api_result(run, tmp_path):
    # the command line's envelope is optimize_envelope's on the same file: the same design
    # and J to the last digit JSON carries
    from isd_control.optimization.envelope import Envelope, optimize_envelope
    path = tmp_path / "env.toml"
    path.write_text('[[scenario]]\nname = "town"\nroad = { road_class = "C", v = 12.0 }\n\n'
                    '[[scenario]]\nname = "loaded"\nparams = { ms = 420.0 }\n', encoding="utf-8")
    r = run("envelope", str(path), "--vary", "b=50:5000", "c=0:4000", "--json", check=True)
    data = json.loads(r.stdout)
    res = optimize_envelope("series", Envelope.from_file(path),
                            variables={"b": (50.0, 5000.0), "c": (0.0, 4000.0)})
    assert data["design"] == res.x and data["objective"] == res.objective
    assert [row["design"] for row in data["table"]] == ["robust (worst)", "own optimum of town",
                                                        "own optimum of loaded"]
    for bad, words in ((["--vary", "b=50"], "--vary"), ([str(tmp_path / "no.toml")], "read"),
                       ([str(path), "--loads", "a=300"], "--loads"),
                       (["--loads", "loaded"], "--loads loaded=420")):
        r = run("envelope", *bad)
        assert r.returncode == 2 and words in r.stderr and len(r.stderr.splitlines()) == 1, r.stderr
