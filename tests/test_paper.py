"""The paper's study (isd_control.paper): its data, tables, statements and figures."""

import csv
import json
import os

import numpy as np
import pytest

import isd_control as isd
import isd_control.paper as paper
from isd_control.app import _report

REFERENCE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), os.pardir,
                         "shared", "reference", "paper_tables.json")


@pytest.fixture(scope="module")
def published():
    if not os.path.exists(REFERENCE):
        pytest.skip("shared/reference/paper_tables.json is not beside the repository")
    with open(REFERENCE) as f:
        return json.load(f)


def test_data_module_transcribes_the_paper(published):
    # Every number of paper_data against the independent transcription in
    # shared/reference/paper_tables.json (same source: the paper's Tables 1-5, eq. 11).
    t1 = published["table1_vehicle"]
    for key in ("ms", "mu", "k", "kt"):
        assert paper.TABLE1[key] == t1[key]
    assert (paper.TABLE1["m"], paper.TABLE1["r"]) == (t1["flywheel_mass"], t1["flywheel_radius"])
    for layout, table in (("series", "table2_series_optimum"), ("parallel", "table3_parallel_optimum")):
        ref = published[table]
        d = paper.PAPER_DESIGNS[layout]
        assert (d["e"], d["c"], d["p"]) == (ref["eccentricity"], ref["c"], ref["pitch"])
        assert paper.PAPER_INERTANCE[layout] == ref["b_reported"]
    assert paper.PAPER_TABLE4 == published["table4_rms"]
    keys = {"body_acceleration": "body_acceleration_per_m",
            "suspension_working_space": "suspension_working_space",
            "dynamic_tire_load": "dynamic_tire_load_N_per_m"}
    for name, key in keys.items():
        ref = published["table5_series_peak_gains"][key]
        ours = paper.PAPER_TABLE5[name]
        for col in ("passive", "series", "improvement_percent"):
            assert list(ours[col]) == ref[col], (name, col)
    eq11 = published["optimization_eq_11"]
    assert list(paper.PAPER_BOUNDS[0]) == eq11["lower_bounds"]
    assert list(paper.PAPER_BOUNDS[1]) == eq11["upper_bounds"]
    assert paper.PUNISHMENT == 100.0 and "100" in eq11["punishment"]
    assert paper.GA_POPULATION == eq11["ga_settings"]["population_size"]
    assert paper.GA_STALL_GENERATIONS == eq11["ga_settings"]["stall_generation_limit"]
    assert "-0.111 * (v * z_r + 40 *" in published["road_equation_10"]
    assert (paper.ROAD_CUTOFF, paper.EQ10_NOISE_FACTOR) == (0.111, 40.0)


def test_core_defaults_are_the_data_module_values():
    # the general toolbox reads its defaults from paper_data, it does not retype them
    for layout in ("passive", "series", "parallel"):
        assert dict(isd.get_layout(layout).defaults) == dict(paper.PAPER_DESIGNS[layout])
    assert dict(isd.DEFAULT_VEHICLE) == {k: paper.TABLE1[k] for k in ("ms", "mu", "k", "kt")}
    assert (isd.FLYWHEEL_MASS, isd.FLYWHEEL_RADIUS) == (paper.TABLE1["m"], paper.TABLE1["r"])
    assert isd.RoadModel().cutoff == paper.ROAD_CUTOFF
    lb, ub = isd.UnifiedObjective("series").bounds
    assert lb.tolist() == list(paper.PAPER_BOUNDS[0]) and ub.tolist() == list(paper.PAPER_BOUNDS[1])


def test_paper_objective_is_eq_11_on_the_printed_table_4():
    # eq. (11) by hand on the printed Table 4: series ratios all below 1, no punishment
    t4 = paper.PAPER_TABLE4
    r = [t4["series"][n] / t4["passive"][n] for n in isd.OUTPUTS]
    assert paper.paper_objective("series") == pytest.approx(sum(r), rel=1e-14)
    # parallel: BA and DTL are worse than passive, so the punishment applies
    rp = [t4["parallel"][n] / t4["passive"][n] for n in isd.OUTPUTS]
    assert paper.paper_objective("parallel") == pytest.approx(sum(rp) + 100.0, rel=1e-14)


TABLE5 = [  # paper Table 5 (shared/reference/paper_tables.json: table5_series_peak_gains)
    ("body_acceleration", "low", 200.709, 143.170, 28.7),
    ("body_acceleration", "high", 611.320, 596.701, 2.4),
    ("suspension_working_space", "low", 2.725, 2.176, 20.1),
    ("suspension_working_space", "high", 2.765, 2.166, 21.7),
    ("dynamic_tire_load", "low", 66565.7, 48330.8, 27.4),
    ("dynamic_tire_load", "high", 554541.0, 450385.0, 18.8),
]


def test_table5_reproduced():
    rows = {(r["response"], r["peak"]): r for r in paper.table5_comparison()}
    print("\nTable 5: response, peak, passive paper/ours, series paper/ours, improvement paper/ours")
    for name, which, p_paper, s_paper, impr in TABLE5:
        r = rows[(name, which)]
        print(f"  {name:25s} {which:4s} {p_paper:10.6g} {r['passive_ours']:10.6g}  "
              f"{s_paper:10.6g} {r['series_ours']:10.6g}  {impr:5.1f} % {r['improvement_ours']:5.1f} %")
        assert r["passive_paper"] == p_paper and r["series_paper"] == s_paper
        # improvement within 2 percentage points, each peak gain within 7 %
        assert abs(r["improvement_ours"] - impr) < 2.0
        assert abs(r["passive_ours"] / p_paper - 1) < 0.07
        assert abs(r["series_ours"] / s_paper - 1) < 0.07
        # our peaks are exact maxima, so never below the paper's
        assert r["passive_ours"] > p_paper and r["series_ours"] > s_paper


def _series_peaks(e):
    pk = isd.frequency_peaks("series", {"e": e, "c": 1317.0, "p": 0.015})   # Table 2 c, p
    return {n: (pk[n].low.gain, pk[n].high.gain) for n in isd.OUTPUTS}


def test_eccentricity_trends_of_section_4_2_above_the_optimum():
    # Paper, section 4.2 (series layout): both body-acceleration peaks grow with e;
    # both working-space peaks fall; the low tire-load peak grows, the high one falls.
    # Checked from the optimum e = 0.046 m to the bound 0.1 m (our extra eccentricities).
    es = [0.046, 0.06, 0.07, 0.085, 0.1]
    pk = [_series_peaks(e) for e in es]

    def series(name, i):
        return np.array([p[name][i] for p in pk])

    assert np.all(np.diff(series("body_acceleration", 0)) > 0)
    assert np.all(np.diff(series("body_acceleration", 1)) > 0)
    assert np.all(np.diff(series("suspension_working_space", 0)) < 0)
    assert np.all(np.diff(series("suspension_working_space", 1)) < 0)
    assert np.all(np.diff(series("dynamic_tire_load", 0)) > 0)
    assert np.all(np.diff(series("dynamic_tire_load", 1)) < 0)


def test_eccentricity_trends_disagree_below_the_optimum():
    # Where the exact model disagrees with the paper's words: below e ~ 0.05 m the
    # low body-acceleration and low tire-load peaks *fall* as e grows.
    low = [_series_peaks(e) for e in (0.0, 0.02, 0.04)]
    assert low[0]["body_acceleration"][0] > low[1]["body_acceleration"][0] > \
        low[2]["body_acceleration"][0]
    assert low[0]["dynamic_tire_load"][0] > low[1]["dynamic_tire_load"][0] > \
        low[2]["dynamic_tire_load"][0]

@pytest.mark.parametrize("layout", ["series", "parallel"])
def test_eccentricity_gain_plot_like_figures_7_to_9(layout, tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    fig, axes = paper.eccentricity_gain_plot(layout)
    assert all(len(ax.lines) == 2 + len(paper.EXTRA_ECCENTRICITIES) for ax in axes)
    # the optimum line is the layout's Table 2/3 design
    fr = isd.frequency_response(layout)
    x, y = axes[1].lines[1].get_data()
    np.testing.assert_allclose(y, fr.gain["suspension_working_space"], rtol=1e-12)
    fig.savefig(tmp_path / "fig.png")
    matplotlib.pyplot.close(fig)

def test_section5_statements():
    found = {f["statement"]: f for f in paper.section5_findings()}
    for f in found.values():
        print(f"\n  {'agrees' if f['agrees'] else 'DISAGREES'}: {f['statement']} -- {f['detail']}")
    assert found["series: RMS body acceleration is lowest for b in [200, 1000] kg"]["agrees"]
    assert found["series: RMS working space falls as b grows"]["agrees"]
    assert found["parallel: RMS body acceleration grows with b"]["agrees"]
    assert found["parallel: RMS tire load grows with b"]["agrees"]
    # where the exact model disagrees with the paper's words (recorded, see README):
    assert not found["series: RMS tire load falls as b grows"]["agrees"]       # turns at ~7400 kg
    assert not found["parallel: RMS working space declines as b grows, range below 0.01 m"]["agrees"]

def test_section5_sweep_and_figures(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    res = paper.section5_study("series", n=41)
    # the optimum of the sweep for body acceleration: b within [200, 1000] kg
    best = res.argmin("body_acceleration")
    assert 200 <= isd.inertance(best["e"], best["p"]) <= 1000
    # b grows with e and falls with p (Figure 10, eq. 2)
    assert np.all(np.diff(res["b"], axis=0) > 0) and np.all(np.diff(res["b"], axis=1) < 0)
    for name, kind in (("b", "surface"), ("body_acceleration", "contour")):
        fig, ax = isd.sweep_plot(res, name, kind=kind, mark={"e": 0.046, "p": 0.015})
        fig.savefig(tmp_path / f"{name}.png")
        matplotlib.pyplot.close(fig)
    with pytest.raises(isd.ParameterError, match="kind"):
        isd.sweep_plot(res, "b", kind="pie")

def test_paper_time_figures_headless(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    figs = paper.paper_time_figures(duration=5.0, seed=1)
    assert sorted(figs) == ["figure_4", "figure_5", "figure_6"]
    for fig, axes in figs.values():
        assert len(axes) == 2 and all(len(ax.lines) == 2 for ax in axes)
    fig, _ = figs["figure_4"]
    fig.savefig(tmp_path / "fig4.png")
    assert (tmp_path / "fig4.png").stat().st_size > 10_000
    matplotlib.pyplot.close("all")


def test_bad_layout_for_the_eccentricity_figure():
    with pytest.raises(isd.ParameterError, match="'layout'"):
        paper.eccentricity_gain_plot("passive")


# --- the reproduce report ------------------------------------------------------------

def _digest(folder, names):
    import hashlib
    return {n: hashlib.sha256((folder / n).read_bytes()).hexdigest() for n in names}


@pytest.mark.slow
def test_reproduce_end_to_end_quick_deterministic_and_verified(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    paper.reproduce(a, quick=True)
    files = sorted(os.listdir(a))
    for t in ("table4_rms", "tables2_3_optimum", "table5_peaks", "monte_carlo_check",
              "section5_findings", "comfort_iso2631", "device_loads", "vehicles", "erosion",
              "envelope_regret"):
        assert f"{t}.csv" in files and f"{t}.json" in files
    for num in range(4, 17):
        assert any(f.startswith(f"figure_{num:02d}") and f.endswith(".png") for f in files), num
    assert not [f for f in os.listdir(tmp_path) if f.startswith(".")]     # nothing left beside
    report = (a / "report.md").read_text()
    for needle in ("Road gain", "Passive damping", "no feasible design", "Table 4", "Table 5",
                   "Monte Carlo", "paper", "ours", "Ride comfort by ISO 2631-1",
                   "the series design worsens the weighted a_w",
                   "Loads on the strut and on the device",
                   "The paper's designs on the half and full car",
                   "A real device: the erosion of the series benefit", "erosion.png",
                   "the ladder, passive to active with preview",
                   "One strut for the envelope"):
        assert needle in report
    rows = json.loads((a / "table4_rms.json").read_text())
    assert all(abs(r["diff_percent"]) < 3 for r in rows)
    # the manifest lists every other file with its hash, and the settings
    manifest = json.loads((a / "manifest.json").read_text())
    assert sorted(manifest["files"]) == sorted(set(files) - {"manifest.json"})
    assert manifest["files"] == _digest(a, manifest["files"])
    assert manifest["settings"]["quick"] is True and manifest["version"] == isd.__version__
    # deterministic for a given seed: same tables and report (recomputed whole; the figures,
    # checked above and in tests/test_figures.py, are not drawn to PNG a second time)
    import matplotlib.pyplot as plt

    def unrendered(self, name, fig):
        plt.close(fig)
        self.write(f"{name}.png", b"")
        return f"{name}.png"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(_report.ReportFolder, "figure", unrendered)
        paper.reproduce(b, quick=True)
    texts = [f for f in files if f.endswith((".csv", ".json", ".md")) and f != "manifest.json"]
    assert _digest(a, texts) == _digest(b, texts)


@pytest.fixture(scope="module")
def quick_study():
    return paper.compute_study(quick=True)


def test_interrupted_report_leaves_the_previous_one_intact(tmp_path, monkeypatch, quick_study):
    out = tmp_path / "report"
    from isd_control.app._report import write_report_folder

    def previous(F):                                        # a previous report of ours
        F.write("report.md", b"previous report")
        F.manifest({"generator": "isd_control"})
    write_report_folder(out, previous)
    import isd_control.paper.report as rep

    def boom(*args, **kwargs):
        raise KeyboardInterrupt("killed mid-run")
    monkeypatch.setattr(rep, "gain_figure", boom)          # dies after the time figures
    with pytest.raises(KeyboardInterrupt):
        paper.write_report(quick_study, out)
    assert (out / "report.md").read_text() == "previous report"
    assert sorted(os.listdir(out)) == ["manifest.json", "report.md"]
    assert sorted(os.listdir(tmp_path)) == ["report"]       # the half-built folder is gone


@pytest.mark.parametrize("make", ["file", "foreign folder"])
def test_report_refuses_a_target_that_is_not_a_report(tmp_path, make):
    out = tmp_path / "out"
    if make == "file":
        out.write_text("not a folder")
    else:
        out.mkdir()
        (out / "thesis.tex").write_text("precious")
    with pytest.raises(isd.ParameterError, match="'out'"):
        paper.reproduce(out, quick=True)                   # refused before computing anything
    assert out.exists() and (out.is_file() or (out / "thesis.tex").read_text() == "precious")


def test_a_killed_runs_half_built_folder_is_removed(tmp_path, quick_study, monkeypatch):
    # what kill -9 leaves: a building folder of a pid that no longer exists
    dead = tmp_path / ".report.building-999999999-abc"
    dead.mkdir()
    (dead / "figure_04_time.png").write_bytes(b"half")
    live = tmp_path / f".report.building-{os.getpid()}-xyz"       # a concurrent live run
    live.mkdir()
    import isd_control.paper.report as rep
    monkeypatch.setattr(rep, "gain_figure", lambda *a: (_ for _ in ()).throw(KeyboardInterrupt()))
    with pytest.raises(KeyboardInterrupt):
        paper.write_report(quick_study, tmp_path / "report")
    assert not dead.exists() and live.exists()


def test_a_report_folder_may_be_new_and_nested(tmp_path):
    # the target's parents need not exist yet; they are created below the nearest one
    from isd_control.paper.report import check_report_folder
    assert check_report_folder(tmp_path / "a" / "b" / "report") == str(tmp_path / "a" / "b" / "report")
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(isd.ParameterError, match="'out'"):
        check_report_folder(f / "report")            # below a file: nothing can be made


def test_comfort_rows_by_independent_routes():
    # the weighted a_w of each design: the control route and the VDV identity E[VDV^4] = 3 T a_w^4
    for row in paper.comfort_rows():
        ref = isd.h2_rms(row["layout"], weighting="Wk", method="control").body_acceleration
        assert row["a_w_Wk"] == pytest.approx(ref, rel=1e-9)
        assert row["vdv_1h_expected"] ** 4 == pytest.approx(3 * 3600.0 * ref ** 4, rel=1e-9)
        assert row["bands"].split(" / ") == list(isd.comfort_reaction(ref))


def test_load_rows_by_force_balance():
    # series: the inerter and the damper carry one force; parallel: one velocity, and the
    # flywheel speed is 2 pi v / p at the paper's pitch
    rows = {r["layout"]: r for r in paper.load_rows()}
    assert rows["series"]["inerter_force"] == pytest.approx(rows["series"]["damper_force"], rel=1e-12)
    par = rows["parallel"]
    assert par["inerter_velocity"] == pytest.approx(par["damper_velocity"], rel=1e-12)
    import math
    p = paper.PAPER_DESIGNS["parallel"]["p"]
    assert par["flywheel_speed"] == pytest.approx(2 * math.pi * par["inerter_velocity"] / p, rel=1e-14)


@pytest.mark.parametrize("target", ["", "   ", ".", ".."])
def test_the_working_directory_is_never_a_report_target(tmp_path, monkeypatch, target):
    # issue 22 (1): "--out ''" resolved to the working directory and wiped it
    from isd_control.paper.report import check_report_folder
    work = tmp_path / "work"
    work.mkdir()
    (work / "thesis.tex").write_text("mine")
    monkeypatch.chdir(work)
    with pytest.raises(isd.ParameterError, match="'out'"):
        check_report_folder(target)
    from isd_control.cli import main
    assert main(["reproduce", "--quick", "--no-progress", "--out", target]) == 2
    assert (work / "thesis.tex").read_text() == "mine"


@pytest.mark.slow
def test_a_kill_between_the_renames_keeps_the_previous_report(tmp_path, quick_study):
    # issue 22 (3): killed after moving the old report aside and before moving the new one in,
    # only the ".old" copy is left; the next run restores it, and a failing run keeps it
    out = tmp_path / "report"
    paper.write_report(quick_study, out)
    manifest = (out / "manifest.json").read_text()
    aside = tmp_path / ".report.old-999999999-abc"
    out.rename(aside)                                   # the state a kill -9 leaves
    import isd_control.paper.report as rep

    def boom(*a, **k):
        raise KeyboardInterrupt
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(rep, "gain_figure", boom)
        with pytest.raises(KeyboardInterrupt):
            paper.write_report(quick_study, out)
    assert (out / "manifest.json").read_text() == manifest and not aside.exists()


def test_vehicle_rows_by_a_second_lyapunov_solver_and_the_standards_factors():
    # each row against python-control's Lyapunov solution (control.lyap) on the same vehicle,
    # and the seat's a_v from its weighted seat, roll and pitch by ISO 2631-1 8.2.2's seated
    # factors (roll 0.63, pitch 0.40 m/rad; typed here from the standard, not the module's)
    rows = paper.vehicle_rows()
    assert [r["vehicle"] for r in rows] == ["half car"] * 3 + ["full car"] * 3
    for r in rows:
        car = (isd.HalfCar(r["layout"], r["layout"]) if r["vehicle"] == "half car"
               else isd.FullCar(r["layout"], r["layout"], seat="suspended"))
        ref = isd.h2_rms(car, method="control")
        assert r["heave"] == pytest.approx(ref.heave_acceleration, rel=1e-8)
        if r["vehicle"] == "full car":
            w = isd.h2_rms(car, weighting="iso", method="control")
            assert r["seat_a_w"] == pytest.approx(w.seat_acceleration, rel=1e-8)
            assert r["seat_a_v"] == pytest.approx(np.sqrt(w.seat_acceleration ** 2 + (
                0.63 * w.roll_acceleration) ** 2 + (0.40 * w.pitch_acceleration) ** 2), rel=1e-8)
    series = rows[4]
    assert series["roll_vs_passive_percent"] > 0 > series["seat_a_v_vs_passive_percent"]


@pytest.mark.slow
def test_the_report_section_on_the_atlas_strut_with_a_real_device():
    # the full report's erosion of the atlas's best strut of three elements (left out of a
    # quick run): its ideal row is that strut's own H2, found again by its name among the
    # enumerated networks; the section renders its rows
    from types import SimpleNamespace
    from isd_control.paper import report
    st = report.atlas_erosion(monte_carlo=False)
    s = next(x for x in isd.enumerate_networks(3) if x.name == st.layout)
    params = {k: st.params[k] for k in s.parameters}
    ideal = isd.h2_rms(isd.QuarterCar(s.strut, params)).as_dict()
    f0 = st.table("friction")[0]
    assert f0["value"] == 0.0
    for k in isd.OUTPUTS:
        assert f0[f"ratio_{k}"] * st.passive[k] == pytest.approx(ideal[k], rel=1e-12)
    lines = "\n".join(report._atlas_erosion_section(SimpleNamespace(erosion_atlas=st),
                                                    {"erosion_atlas": "erosion_atlas.png"}))
    assert st.layout in lines and "erosion_atlas.png" in lines
    assert lines.count("| friction |") == len(st.table("friction"))


@pytest.mark.slow
def test_the_full_reports_every_table_is_written_and_verified(tmp_path, quick_study):
    # issue 38: the full report died writing the erosion table (its simulated rows carry
    # standard errors its first, linearized row lacks: csv took the columns from the first
    # row); the quick run, which the tests ran, leaves those rows out. Here every section of
    # the full report is rendered, its erosion studies with simulated rows (short records),
    # and the folder verified by the verifier users run
    import dataclasses
    from isd_control.app.verify import verify_report
    series = isd.erosion_study(friction=(0.0, 60.0), coupling=(1e5,), backlash=(1e-3,),
                               stop_travel=(0.02,), duration=1.0, dt=1e-3, n_replicates=2)
    # (the atlas strut's section renders the same kind of study: its rows reused, renamed)
    atlas_strut = dataclasses.replace(series, layout="k ∥ (b — (c ∥ k1))")
    # the ladder's section with rungs of each shape (an exact one, a simulated one with its
    # standard error, an active one with force and power), computed cheaply
    passive = isd.h2_rms("passive").as_dict()
    a = isd.active_suspension("passive", weights={k: 1.0 for k in isd.OUTPUTS})
    rung = lambda kind, name, rms, **kw: isd.Rung(  # noqa: E731
        kind, name, sum(rms[k] / passive[k] for k in isd.OUTPUTS),
        {k: rms[k] / passive[k] for k in isd.OUTPUTS}, rms, "a route", **kw)
    lad = isd.Ladder((rung("passive", "passive", passive),
                      rung("semi-active", "semi", isd.h2_rms("series").as_dict(),
                           J_standard_error=0.01),
                      rung("active", "active", a.rms, force_rms=a.force_rms[0],
                           mean_power=a.mean_power[0], rms_power=a.rms_power[0])),
                     "eq. (11)", {}, isd.RoadModel())
    # the literature's stiffness section, on one stiffness and one structure
    literature = isd.stiffness_study([60e3], structures=("k ∥ (b — c)",), indices=("J1",))
    study = dataclasses.replace(quick_study, erosion=series, erosion_atlas=atlas_strut,
                                ladder=lad, literature=literature)
    path = paper.write_report(study, tmp_path / "full")
    check = verify_report(os.path.dirname(path))
    assert check.ok, check.problems
    for name in ("erosion", "erosion_atlas"):
        rows = list(csv.DictReader(open(tmp_path / "full" / f"{name}.csv")))
        # every row keeps every column: the simulated ones their standard errors, the
        # others empty cells there (and JSON nulls)
        assert {r["route"] for r in rows} == {"linearized", "exact", "monte carlo"}
        for r in rows:
            assert (r["se_body_acceleration"] != "") == (r["route"] == "monte carlo")
        js = json.loads((tmp_path / "full" / f"{name}.json").read_text())
        assert all(("se_body_acceleration" in r) for r in js)
    report = (tmp_path / "full" / "report.md").read_text()
    assert "The atlas's best strut of three elements with a real device" in report
    assert "ladder.png" in report and "actuator force [N RMS]" in report
    rows = list(csv.DictReader(open(tmp_path / "full" / "ladder.csv")))
    assert [r["kind"] for r in rows] == ["passive", "semi-active", "active"]
    assert rows[0]["force_rms [N]"] == "" and float(rows[2]["force_rms [N]"]) > 0
    assert "p_two_sided" in report and "share one road" in report
    assert "literature_stiffness.png" in report
    rows = json.loads((tmp_path / "full" / "literature_stiffness.json").read_text())
    assert [r["structure"] for r in rows] == ["k ∥ c", "k ∥ (b — c)"]
    assert rows[1]["value"] == literature.rows[1]["value"]


def test_the_envelope_section_is_its_regret_table_recomputed(tmp_path, quick_study):
    # the report's envelope rows against h2_rms alone: each design's J in each scenario is
    # eq. (11) on the ratios to that scenario's passive car (c = 1000 N s/m), and the
    # worst-case design is no worse in its worst case than any scenario's own optimum
    from isd_control.optimization.envelope import regret_table
    res = quick_study.envelope
    assert set(res.envelope.names) == {f"{n}, {v:g} m/s" for n in paper.report.ENVELOPE_LOADS
                                       for v in paper.report.ENVELOPE_SPEEDS}
    rows = regret_table(res)
    for s_ in res.envelope.scenarios:
        r = (isd.h2_rms("series", {**s_.params, **res.x}, s_.road).as_array()
             / isd.h2_rms("passive", {**s_.params, "c": 1000.0}, s_.road).as_array())
        J = r.sum() + (100.0 if np.any(r > 1 + 1e-9) else 0.0)
        assert rows[0][s_.name] == pytest.approx(J, rel=1e-12)
    # Nelder-Mead ends within ~1e-9 of the min-max J
    assert all(rows[0]["worst"] <= r["worst"] + 1e-8 for r in rows[1:])
    out = tmp_path / "report"
    paper.write_report(quick_study, out)
    written = json.loads((out / "envelope_regret.json").read_text())
    assert [w["design"] for w in written] == [r["design"] for r in rows]
    assert written[0]["worst"] == rows[0]["worst"]
    assert "One strut for the envelope" in (out / "report.md").read_text()
