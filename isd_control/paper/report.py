"""``isd-control reproduce``: the paper's study computed as data, then written as a report folder.

:func:`compute_study` returns every result of the study (:class:`PaperStudy`);
:func:`write_report` renders it into a folder: ``report.md``, every table as CSV
and JSON, every figure as PNG, and ``manifest.json`` (settings, seed, package
version and the SHA-256 of every file). The folder is built beside the target
and swapped in at the end, so an interrupted run leaves the previous report
intact and a finished one is never a mix of two runs. For a given seed the
content is deterministic.
"""

import dataclasses
from dataclasses import dataclass
import os

import numpy as np

from .._progress import Progress
from ..app._report import MANIFEST, check_report_folder, md_table, write_report_folder
from ..errors import check_flag
from ..models.comfort import comfort_reaction, vibration_dose
from ..models.quarter_car import OUTPUT_UNITS, OUTPUTS
from ..models.road import RoadModel
from ..numerics.h2 import h2_rms
from ..numerics.mc_stats import Z_NOTE
from ..numerics.loads import element_spectra, strut_loads
from ..numerics.timedomain import monte_carlo_rms
from ..optimization.ga import optimize
from ..optimization.objective import UnifiedObjective
from ..optimization.pareto import pareto_front
from ..paper_data import (PAPER_BOUNDS, PAPER_DESIGNS, PAPER_INERTANCE, PAPER_TABLE4,
                          PASSIVE_DAMPING, PUNISHMENT, TABLE1)
from .figures import gain_figure, paper_time_figures, paper_time_simulation, section5_figure
from .findings import section5_findings, section5_study
from .tables import (design_inertance, design_objective, design_vector, paper_objective,
                     peak_deficits, table4_comparison, table5_comparison)

__all__ = ["PaperStudy", "compute_study", "write_report", "reproduce", "check_report_folder",
           "MANIFEST", "comfort_rows", "load_rows", "vehicle_rows", "COMFORT_EXPOSURE",
           "atlas_erosion", "paper_envelope", "ENVELOPE_LOADS", "ENVELOPE_SPEEDS"]

_LAYOUTS = ("series", "parallel")


@dataclass(frozen=True)
class PaperStudy:
    """Every result of the paper's study, as data (no files, no figures).

    Attributes
    ----------
    settings : dict
        ``quick``, ``seed``, ``n_grid``, ``stall_generations``, ``mc_duration``,
        ``pareto`` sizes.
    table4 : list of dict
        Table 4 rows: layout, response, unit, paper, ours, diff_percent.
    eq10_passive_ba : float
        Passive RMS body acceleration with the printed eq. (10) gain [m/s²].
    optimization : dict
        Per ISD layout, the :class:`isd_control.OptimizationResult`.
    optimization_rows : list of dict
        Tables 2-3 rows (paper, paper design in our model, GA, certificate).
    table5 : list of dict
    monte_carlo : list of dict
        H2 against Monte Carlo with standard errors and z-scores.
    findings : list of dict
        The section 5 statements checked.
    sweeps : dict
        Per ISD layout, the section 5 :class:`isd_control.SweepResult`.
    time_simulation : Simulation
        The three designs on one road (Figures 4-6).
    pareto : dict
        Per ISD layout, ``(ParetoFront, {label: ratios})``.
    comfort : list of dict
        Beyond the paper: per design (passive, series, parallel) the ISO 2631-1 Wk
        weighted a_w at the strut, the Annex C bands, the vibration dose over one hour.
    loads : list of dict
        Beyond the paper: per design the RMS forces of the strut elements, the inerter's
        relative velocity, the flywheel speed and the unbalance force.
    vehicles : list of dict
        Beyond the paper: per design its struts on the half and the full car (with a
        suspended seat), :func:`vehicle_rows`.
    erosion : ErosionStudy or None
        Beyond the paper: the series optimum with a real device
        (:func:`isd_control.erosion_study`; simulated rows unless quick).
    erosion_atlas : ErosionStudy or None
        The same for the atlas's best strut of three elements (``atlas_erosion``; left
        out of a quick run).
    ladder : Ladder or None
        Beyond the paper: every kind of suspension of the paper's car and road on the
        eq. (11) scale (:func:`isd_control.ladder`; left out of a quick run).
    envelope : EnvelopeDesign or None
        Beyond the paper: the series layout's worst-case design over three load cases and
        two speeds, beside each scenario's own optimum (:func:`isd_control.optimize_envelope`).
    literature : StiffnessStudy or None
        Beyond the paper: the literature's quarter car, J1 and J3 optima of the conventional
        strut and the inerter structures against the static stiffness
        (:func:`isd_control.stiffness_study`; left out of a quick run).
    timings : dict
        Seconds spent in each section of :func:`compute_study` (not part of the report:
        its content is deterministic, its time is not).

    Examples
    --------
    >>> st = compute_study(quick=True)                 # doctest: +SKIP
    >>> sorted(st.optimization)                        # doctest: +SKIP
    ['parallel', 'series']
    """

    settings: dict
    table4: list
    eq10_passive_ba: float
    optimization: dict
    optimization_rows: list
    table5: list
    monte_carlo: list
    findings: list
    sweeps: dict
    time_simulation: object
    pareto: dict
    comfort: list = ()
    loads: list = ()
    vehicles: list = ()
    erosion: object = None
    erosion_atlas: object = None
    ladder: object = None
    envelope: object = None
    literature: object = None
    timings: dict = dataclasses.field(default_factory=dict, compare=False)


def compute_study(*, quick=False, seed=0, progress=False, workers=None):
    """Compute the paper's study: Tables 2-5, Monte Carlo check, section 5, fronts.

    Parameters
    ----------
    quick : bool
        Reduced grids, GA and simulations (for tests); the report says so.
    seed : int
        Seed of the GA, the Pareto fronts and the simulations.
    progress : bool
        Progress lines on stderr.
    workers : int or None
        Processes for the erosion studies' simulations (None: the CPUs this process may
        use); the results are the same for any number.

    Returns
    -------
    PaperStudy

    Examples
    --------
    >>> st = compute_study(quick=True)           # doctest: +SKIP
    >>> st.optimization["parallel"].feasible     # doctest: +SKIP
    False
    """
    quick = check_flag("quick", quick)
    bar = Progress(progress, "reproduce")
    settings = {"quick": bool(quick), "seed": seed, "n_grid": 41 if quick else 201,
                "stall_generations": 20 if quick else 200,
                "mc_duration": 50.0 if quick else 200.0, "mc_replicates": 20,
                "pareto_pop_size": 30 if quick else 100,
                "pareto_generations": 10 if quick else 150, "time_duration": 10.0}
    with bar.section("Table 4: RMS values"):
        table4 = [{"layout": l, "response": n, "unit": u, "paper": p, "ours": o,
                   "diff_percent": d} for l, n, u, p, o, d in table4_comparison()]
        eq10 = h2_rms("passive", road=RoadModel(gain="paper_eq10")).body_acceleration

    results, opt_rows = {}, []
    with bar.section("Tables 2-3: GA optimum and certification"):
        for layout in _LAYOUTS:
            res = optimize(layout, seed=seed, stall_generations=settings["stall_generations"],
                           progress=progress)
            results[layout] = res
            opt_rows += _optimization_rows(layout, res, seed)

    with bar.section("Table 5: frequency-response peaks"):
        table5 = table5_comparison()

    mc_rows = []
    with bar.section("analytic vs Monte Carlo"):
        for layout in PAPER_TABLE4:
            ref = h2_rms(layout)
            mc = monte_carlo_rms(layout, duration=settings["mc_duration"], seed=seed,
                                 n_replicates=settings["mc_replicates"])
            z, pz = mc.z_scores(ref), mc.p_values(ref)
            for i, n in enumerate(OUTPUTS):
                mc_rows.append({"layout": layout, "response": n, "unit": OUTPUT_UNITS[n],
                                "h2": ref.as_array()[i],
                                "monte_carlo": mc.as_array()[i],
                                "standard_error": mc.standard_error.as_array()[i], "z": z[i],
                                "p_two_sided": pz[i]})

    with bar.section("section 5 sweeps and findings"):
        findings = section5_findings()
        sweeps = {lay: section5_study(lay, n=settings["n_grid"]) for lay in _LAYOUTS}
        sim = paper_time_simulation(duration=settings["time_duration"], seed=seed)

    fronts = {}
    with bar.section("Pareto fronts (NSGA-II)"):
        for layout in _LAYOUTS:
            front = pareto_front(layout, pop_size=settings["pareto_pop_size"],
                                 n_generations=settings["pareto_generations"], seed=seed,
                                 progress=progress)
            obj = UnifiedObjective(layout)
            ga = results[layout]
            ga_label = "our GA optimum" if ga.feasible else "our GA's best (infeasible)"
            fronts[layout] = (front, {"paper design": obj.ratios(design_vector(layout)),
                                      ga_label: np.array(list(ga.ratios.values()))})
    with bar.section("beyond the paper: ISO 2631-1 comfort and device loads"):
        comfort, loads = comfort_rows(), load_rows()
    with bar.section("beyond the paper: the half and full car"):
        vehicles = vehicle_rows()
    from ..app.erosion import erosion_study
    with bar.section("beyond the paper: real devices (the erosion study)"):
        erosion = erosion_study(monte_carlo=not quick, seed=seed, progress=progress,
                                workers=workers)
    erosion_atlas = None
    if not quick:
        with bar.section("beyond the paper: the atlas's best strut with a real device"):
            erosion_atlas = atlas_erosion(seed=seed, progress=progress, workers=workers)
    rungs = None
    if not quick:
        from ..optimization.ladder import ladder
        with bar.section("beyond the paper: the ladder, passive to active with preview"):
            rungs = ladder(seed=seed)
    with bar.section("beyond the paper: one strut for the envelope"):
        envelope = paper_envelope(seed=seed)
    literature = None
    if not quick:
        from ..app.stiffness import stiffness_study
        with bar.section("beyond the paper: the literature's car against the static stiffness"):
            literature = stiffness_study(LITERATURE_STIFFNESSES, seed=seed)
    return PaperStudy(settings, table4, float(eq10), results, opt_rows, table5, mc_rows, findings,
                      sweeps, sim, fronts, comfort, loads, vehicles, erosion, erosion_atlas,
                      rungs, envelope, literature, dict(bar.timings))


#: The static stiffnesses of the literature's figures [N/m].
LITERATURE_STIFFNESSES = (10e3, 20e3, 40e3, 60e3, 80e3, 100e3, 120e3)


#: The envelope of the report: Table 1's car with its driver alone (40 kg less), at its
#: design load (Table 1's sprung mass) and loaded (100 kg more), at a town and a motorway
#: speed on the class C road.
ENVELOPE_LOADS = {"empty": TABLE1["ms"] - 40.0, "design": TABLE1["ms"],
                  "loaded": TABLE1["ms"] + 100.0}
ENVELOPE_SPEEDS = (15.0, 30.0)


def paper_envelope(seed=0):
    """The series layout's worst-case (min-max) design over :data:`ENVELOPE_LOADS` x
    :data:`ENVELOPE_SPEEDS`, its inertance b and damping c varied (only b enters the
    dynamics), beside each scenario's own optimum.

    Parameters
    ----------
    seed : int
        Of the differential evolution.

    Returns
    -------
    EnvelopeDesign

    Examples
    --------
    >>> res = paper_envelope()
    >>> len(res.per_scenario), all(res.feasible.values())
    (6, True)
    """
    from ..optimization.envelope import Envelope, optimize_envelope
    env = Envelope.grid(loads=ENVELOPE_LOADS, speeds=ENVELOPE_SPEEDS)
    return optimize_envelope("series", env, kind="worst", seed=seed,
                             variables={"b": (50.0, 5000.0), "c": (0.0, 4000.0)})


def _optimization_rows(layout, res, seed):
    """Tables 2-3's rows of one layout: the paper's, its design in our model, our GA, the
    certificate."""
    d = PAPER_DESIGNS[layout]
    cert = res.certificate
    J_paper, J_ours = paper_objective(layout), design_objective(layout)
    return [
        {"layout": layout, "source": "paper (printed; J from its Table 4)", "e": d["e"],
         "c": d["c"], "p": d["p"], "b": PAPER_INERTANCE[layout], "J": J_paper,
         "feasible": J_paper < PUNISHMENT},
        {"layout": layout, "source": "paper design in our model", "e": d["e"], "c": d["c"],
         "p": d["p"], "b": design_inertance(layout), "J": J_ours,
         "feasible": J_ours < PUNISHMENT},
        {"layout": layout, "source": f"our GA (pymoo, seed {seed})", "e": res.x["e"],
         "c": res.x["c"], "p": res.x["p"], "b": res.x["b"], "J": res.objective,
         "feasible": res.feasible},
        {"layout": layout, "source": "certified (multi-start local search)", "e": "",
         "c": cert.params["c"], "p": "", "b": cert.params["b"], "J": cert.objective,
         "feasible": cert.feasible},
    ]


#: The units of the report's table columns (CSV headers, markdown headers, the manifest);
#: a table whose rows mix units has a ``unit`` column instead.
TABLE_UNITS = {
    "tables2_3_optimum": {"e": "m", "c": "N s/m", "p": "m", "b": "kg"},
    "table5_peaks": {"frequency_hz_passive": "Hz", "frequency_hz_series": "Hz",
                     "improvement_paper": "%", "improvement_ours": "%"},
    "device_loads": {"spring_force": "N", "damper_force": "N", "damper_velocity": "m/s",
                     "inerter_force": "N", "inerter_velocity": "m/s", "flywheel_speed": "rad/s",
                     "flywheel_speed_rpm": "rpm", "unbalance_force": "N"},
    "comfort_iso2631": {"ba_rms": "m/s^2", "ba_vs_passive_percent": "%", "a_w_Wk": "m/s^2",
                        "a_w_vs_passive_percent": "%", "vdv_1h_expected": "m/s^1.75",
                        "vdv_1h_estimated": "m/s^1.75"},
    "vehicles": {"heave": "m/s^2", "pitch": "rad/s^2", "roll": "rad/s^2",
                 "front_tire_load": "N", "seat_a_w": "m/s^2", "seat_a_v": "m/s^2",
                 **{f"{k}_vs_passive_percent": "%" for k in ("heave", "pitch", "roll",
                                                             "front_tire_load", "seat_a_v")}},
    "table4_rms": {"diff_percent": "%"},
}


def _headers(table, extra=None):
    """Markdown headers with the units of `table`'s columns (and `extra` headers)."""
    out = {k: f"{k} [{u}]" for k, u in TABLE_UNITS.get(table, {}).items()}
    out.update(extra or {})
    return out


#: Exposure of the vibration dose in the report [s].
COMFORT_EXPOSURE = 3600.0


def load_rows():
    """The paper's designs' loads on the strut and on the device (:func:`isd_control.strut_loads`).

    Returns
    -------
    list of dict
        ``layout``, RMS spring, damper and inerter forces [N], the inerter's RMS
        relative velocity [m/s], flywheel speed [rad/s, rpm] and unbalance force [N]
        (empty for the passive car).

    Examples
    --------
    >>> [round(r["flywheel_speed_rpm"]) for r in load_rows()[1:]]
    [121, 509]
    """
    rows = []
    for layout in ("passive", "series", "parallel"):
        ld = strut_loads(layout)
        row = {"layout": layout, "spring_force": ld["k"].force, "damper_force": ld["c"].force,
               "damper_velocity": ld["c"].velocity}
        if "b" in ld:
            b = ld["b"]
            row.update(inerter_force=b.force, inerter_velocity=b.velocity,
                       flywheel_speed=b.flywheel_speed, flywheel_speed_rpm=b.flywheel_speed_rpm,
                       unbalance_force=b.unbalance_force)
        else:
            row.update(inerter_force="", inerter_velocity="", flywheel_speed="",
                       flywheel_speed_rpm="", unbalance_force="")
        rows.append(row)
    return rows


def vehicle_rows():
    """The paper's designs at every strut of the half car and of the full car (isotropic
    two-track road, a suspended driver's seat, illustrative bodies), class C at 20 m/s.

    Returns
    -------
    list of dict
        Per vehicle and design: ``vehicle``, ``layout``, RMS heave [m/s²], pitch and roll
        [rad/s²] (roll: the full car), the front tire load [N], each against the passive
        vehicle [%], and for the full car the seat's ISO 2631-1 a_w (Wk) and vibration total
        value a_v [m/s²] with a_v against passive [%].

    Examples
    --------
    >>> rows = vehicle_rows()
    >>> [(r["vehicle"], r["layout"]) for r in rows][:4]
    [('half car', 'passive'), ('half car', 'series'), ('half car', 'parallel'), ('full car', 'passive')]
    """
    from ..models.fullcar import FullCar
    from ..models.halfcar import HalfCar
    rows = []
    for kind, make in (("half car", lambda lay: HalfCar(lay, lay)),
                       ("full car", lambda lay: FullCar(lay, lay, seat="suspended"))):
        base = None
        for layout in ("passive", "series", "parallel"):
            car = make(layout)
            r = h2_rms(car)
            row = {"vehicle": kind, "layout": layout, "heave": r.heave_acceleration,
                   "pitch": r.pitch_acceleration,
                   "roll": getattr(r, "roll_acceleration", ""),
                   "front_tire_load": getattr(r, "front_dynamic_tire_load", None)
                   or getattr(r, "fl_dynamic_tire_load")}
            if kind == "full car":
                w = h2_rms(car, weighting="iso")
                row.update(seat_a_w=w.seat_acceleration, seat_a_v=w.seat_vibration_total)
            else:
                row.update(seat_a_w="", seat_a_v="")
            base = row if base is None else base
            for k in ("heave", "pitch", "roll", "front_tire_load", "seat_a_v"):
                row[f"{k}_vs_passive_percent"] = ("" if row[k] == "" else
                                                  100 * (row[k] / base[k] - 1))
            rows.append(row)
    return rows


def comfort_rows():
    """The paper's designs judged by ISO 2631-1 (Wk at the strut, no seat model).

    Returns
    -------
    list of dict
        ``layout``, unweighted and weighted RMS body acceleration [m/s²], each
        against passive [%], the Annex C bands, the vibration dose over one hour
        (exact Gaussian and the standard's estimate) [m/s^1.75].

    Examples
    --------
    >>> [r["layout"] for r in comfort_rows()]
    ['passive', 'series', 'parallel']
    """
    rows = []
    plain_p = h2_rms("passive").body_acceleration
    weighted_p = h2_rms("passive", weighting="Wk").body_acceleration
    for layout in ("passive", "series", "parallel"):
        plain = h2_rms(layout).body_acceleration
        a_w = h2_rms(layout, weighting="Wk").body_acceleration
        dose = vibration_dose(a_w, COMFORT_EXPOSURE)
        rows.append({"layout": layout, "ba_rms": plain,
                     "ba_vs_passive_percent": 100 * (plain / plain_p - 1), "a_w_Wk": a_w,
                     "a_w_vs_passive_percent": 100 * (a_w / weighted_p - 1),
                     "bands": " / ".join(comfort_reaction(a_w)),
                     "vdv_1h_expected": dose.expected, "vdv_1h_estimated": dose.estimated})
    return rows


def write_report(study, out):
    """Render a :class:`PaperStudy` into the folder `out`, replacing it whole.

    Parameters
    ----------
    study : PaperStudy
    out : str or path
        Report folder: created, or replaced if it holds a previous report.

    Returns
    -------
    str
        Path of ``report.md``.

    Examples
    --------
    >>> write_report(compute_study(quick=True), "report")   # doctest: +SKIP
    '.../report/report.md'
    """
    from .._version import __version__
    out = write_report_folder(out, lambda F: _render(study, F, __version__))
    return os.path.join(out, "report.md")


def _render(study, F, version):
    s = study.settings
    figs = {}
    for key, (fig, _) in paper_time_figures(sim=study.time_simulation).items():
        figs[key] = F.figure(f"{key.replace('figure_', 'figure_0')}_time", fig)
    for num, name in zip((7, 8, 9), OUTPUTS):
        figs[f"figure_{num}"] = F.figure(f"figure_0{num}_gain", gain_figure(name)[0])
    figs["figure_10"] = F.figure("figure_10_inertance", section5_figure(study.sweeps["series"],
                                                                          "b")[0])
    for layout, start in (("series", 11), ("parallel", 14)):
        for k, name in enumerate(OUTPUTS):
            fig, _ = section5_figure(study.sweeps[layout], name)
            figs[f"figure_{start + k}"] = F.figure(f"figure_{start + k}_{layout}_{name}", fig)
    pareto_files = {}
    for layout, (front, points) in study.pareto.items():
        from ..app.plotting import pareto_plot
        pareto_files[layout] = F.figure(f"pareto_{layout}", pareto_plot(front, points)[0])

    F.table("table4_rms", study.table4, TABLE_UNITS.get("table4_rms"))
    F.table("tables2_3_optimum", study.optimization_rows, TABLE_UNITS.get("tables2_3_optimum"))
    F.table("table5_peaks", study.table5, TABLE_UNITS.get("table5_peaks"))
    F.table("monte_carlo_check", study.monte_carlo)
    F.table("section5_findings", study.findings)
    if study.loads:
        F.table("device_loads", list(study.loads), TABLE_UNITS["device_loads"])
        from ..app.plotting import load_spectrum_plot
        figs["loads"] = F.figure("device_force_spectra",
                                 load_spectrum_plot(element_spectra("series"))[0])
    if study.vehicles:
        F.table("vehicles", list(study.vehicles), TABLE_UNITS["vehicles"])
    if study.erosion is not None:
        F.table("erosion", list(study.erosion.rows))
        from ..app.erosion import erosion_plot
        figs["erosion"] = F.figure("erosion", erosion_plot(study.erosion)[0])
    if study.erosion_atlas is not None:
        F.table("erosion_atlas", list(study.erosion_atlas.rows))
        from ..app.erosion import erosion_plot
        figs["erosion_atlas"] = F.figure("erosion_atlas", erosion_plot(study.erosion_atlas)[0])
    if study.comfort:
        F.table("comfort_iso2631", list(study.comfort), TABLE_UNITS["comfort_iso2631"])
        from ..app.plotting import weighting_plot
        figs["comfort"] = F.figure("comfort_wk_gain", weighting_plot(
            [("passive", "passive"), ("series", "series"), ("parallel", "parallel")])[0])

    ser, par = study.optimization["series"], study.optimization["parallel"]
    deficit = peak_deficits(study.table5)
    lb, ub = PAPER_BOUNDS
    md = ["# The eccentric-inerter paper, recomputed by isd_control", "",
          f"Settings: seed {s['seed']}; {'QUICK (reduced) run' if s['quick'] else 'full run'}; "
          f"road ISO 8608 class C at 20 m/s, filter pole 0.111 v, ISO noise gain; "
          f"Table 1 vehicle; passive c = {PASSIVE_DAMPING:g} N s/m (inferred). "
          f"isd_control {version}.", "", "## Findings", "",
          f"* **Road gain.** The printed eq. (10) gain 0.111·40·√(Gq v) is ten times the ISO 8608 "
          f"gain π n0 √(2 Gq v): with it the passive body acceleration would be "
          f"{study.eq10_passive_ba:.2f} m/s² instead of the paper's "
          f"{PAPER_TABLE4['passive']['body_acceleration']}. With the ISO gain (and the paper's "
          f"pole 0.111 v) all nine Table 4 values are reproduced within "
          f"{max(abs(r['diff_percent']) for r in study.table4):.1f} %.",
          f"* **Passive damping.** The paper does not state it; c = {PASSIVE_DAMPING:g} N s/m "
          "reproduces the passive row within 2 % and is used throughout (inferred).",
          f"* **Inertance.** Eq. (2) at the rounded Table 2-3 values gives b = "
          f"{design_inertance('series'):.1f} and {design_inertance('parallel'):.1f} kg (printed: "
          f"{PAPER_INERTANCE['series']:g}, {PAPER_INERTANCE['parallel']:g}).",
          f"* **Series optimum.** Our GA: J = {ser.objective:.5f} at b = {ser.x['b']:.0f} kg, "
          f"c = {ser.x['c']:.0f} N s/m; certified J = {ser.certificate.objective:.5f} "
          f"(gap {ser.gap:.1e}); the paper's Table 4 implies J = {paper_objective('series'):.4f} "
          f"and its design gives {design_objective('series'):.4f} in our model. Only b matters: "
          "the optimum is a curve in (e, p).",
          f"* **Parallel layout: no feasible design.** Within the bounds no parallel design beats "
          f"the passive car in all three RMS values (best worst-case ratio "
          f"{par.certificate.max_ratio_min:.3f}); the GA returns a punished point, J = "
          f"{par.objective:.2f}, as does the paper's Table 3 (J = {paper_objective('parallel'):.2f}).",
          "* **Peaks (Table 5).** Ours are exact maxima; the paper's low-frequency peaks lie "
          f"{deficit['low'][0]:.1f}-{deficit['low'][1]:.1f} % below them, the high ones "
          f"{deficit['high'][0]:.1f}-{deficit['high'][1]:.1f} %; all improvements agree within "
          f"{max(abs(r['improvement_ours'] - r['improvement_paper']) for r in study.table5):.1f} "
          "points.",
          "* **Section 5 statements:** " + "; ".join(
              f"{'agrees' if f['agrees'] else 'DISAGREES'}: {f['statement']} ({f['detail']})"
              for f in study.findings) + ".",
          "", "## Table 4: RMS values", "",
          md_table(study.table4, ["layout", "response", "unit", "paper", "ours", "diff_percent"],
                    {"diff_percent": "+.2f"}, _headers("table4_rms")),
          f"## Tables 2-3: optimum (eq. 11; lb = {list(lb)}, ub = {list(ub)})", "",
          md_table(study.optimization_rows, ["layout", "source", "e", "c", "p", "b", "J",
                                              "feasible"], None, _headers("tables2_3_optimum")),
          "## Table 5: peak gains per unit road displacement", "",
          md_table(study.table5, ["response", "peak", "unit", "frequency_hz_passive", "passive_paper",
                                   "passive_ours", "series_paper", "series_ours",
                                   "improvement_paper", "improvement_ours"],
                    {"frequency_hz_passive": ".3f", "improvement_ours": ".1f"},
                    {"frequency_hz_passive": "frequency, passive [Hz]",
                     "improvement_paper": "improvement, paper [%]",
                     "improvement_ours": "improvement, ours [%]"}),
          "The paper's peaks are below our exact maxima at low frequency, likely read from a coarse "
          "or estimated response.", "",
          "## Analytic vs Monte Carlo", "",
          md_table(study.monte_carlo, ["layout", "response", "unit", "h2", "monte_carlo",
                                        "standard_error", "z", "p_two_sided"],
                   {"z": "+.2f", "p_two_sided": ".2g"}),
          f"{Z_NOTE[0].upper()}{Z_NOTE[1:]}.", "",
          "## Section 5 statements", "",
          md_table(study.findings, ["statement", "agrees", "detail"]),
          ] + _comfort_section(study, figs) + _ladder_section(study, F) + _envelope_section(
              study, F) + _literature_section(study, F) + ["## Figures", ""]
    captions = {4: "body acceleration, time domain", 5: "suspension working space, time domain",
                6: "dynamic tire load, time domain", 7: "body acceleration gain",
                8: "working space gain", 9: "tire load gain", 10: "inertance b(e, p)",
                11: "series: RMS body acceleration", 12: "series: RMS working space",
                13: "series: RMS tire load", 14: "parallel: RMS body acceleration",
                15: "parallel: RMS working space", 16: "parallel: RMS tire load"}
    for num in range(4, 17):
        md += [f"### Figure {num}: {captions[num]}", "", f"![Figure {num}]({figs[f'figure_{num}']})",
               ""]
    md += ["### The three-way trade-off (NSGA-II Pareto fronts)", ""]
    for layout, f in pareto_files.items():
        md += [f"![Pareto front, {layout}]({f})", ""]
    names = sorted(F.files) + ["report.md", MANIFEST]
    md += ["## Files", ""] + [f"* `{f}`" for f in names] + [""]
    F.write("report.md", "\n".join(md).encode())
    F.manifest({"generator": "isd_control", "version": version, "settings": s})


def _comfort_section(study, figs):
    if not study.comfort:
        return []
    rows = {r["layout"]: r for r in study.comfort}
    from ..numerics.frequency import frequency_response
    f = np.geomspace(0.5, 10.0, 400)
    ratio = (frequency_response("series", omega=f, hz=True).gain["body_acceleration"]
             / frequency_response("passive", omega=f, hz=True).gain["body_acceleration"])
    band = (f >= 4.0) & (f <= 8.0)
    low = f <= 2.0
    verdict = []
    for lay in ("series", "parallel"):
        r = rows[lay]
        better = r["a_w_vs_passive_percent"] < 0
        verdict.append(f"the {lay} design {'improves' if better else 'worsens'} the weighted "
                       f"a_w by {abs(r['a_w_vs_passive_percent']):.1f} % "
                       f"(unweighted body acceleration: {r['ba_vs_passive_percent']:+.1f} %)")
    return ["## Ride comfort by ISO 2631-1 (beyond the paper)", "",
            "The body acceleration at the strut (no seat model) weighted by Wk (ISO 2631-1 "
            "Annex A), exactly: the filter appended to the model. Against the passive car, "
            + "; ".join(verdict) + ". The weighting moves the emphasis to 4-8 Hz: there the "
            f"series design's body-acceleration gain is {100 * (ratio[band].min() - 1):+.0f} to "
            f"{100 * (ratio[band].max() - 1):+.0f} % against passive, while below 2 Hz (the body "
            f"resonance, which Wk weighs about half) it is down to {100 * (ratio[low].min() - 1):+.0f} "
            "%. Bands: ISO 2631-1 Annex C (they "
            f"overlap); vibration dose over {COMFORT_EXPOSURE / 3600:g} h: the exact Gaussian "
            "value (3T)^(1/4) a_w and the standard's estimate 1.4 a_w T^(1/4).", "",
            md_table(list(study.comfort), ["layout", "ba_rms", "ba_vs_passive_percent", "a_w_Wk",
                                           "a_w_vs_passive_percent", "bands", "vdv_1h_expected",
                                           "vdv_1h_estimated"],
                     {"ba_vs_passive_percent": "+.2f", "a_w_vs_passive_percent": "+.2f",
                      "ba_rms": ".4f", "a_w_Wk": ".4f", "vdv_1h_expected": ".3f",
                      "vdv_1h_estimated": ".3f"}, _headers("comfort_iso2631")), "",
            f"![Wk and the body-acceleration gains]({figs['comfort']})", ""] + _loads_section(
                study, figs) + _vehicles_section(study) + _erosion_section(study, figs)


def _ladder_section(study, F):
    from ..app.ladder_report import ladder_plot, ladder_rows, ladder_table
    lad = study.ladder
    if lad is None:
        return ["## Beyond the paper: the ladder, passive to active with preview", "",
                "Left out of a quick run (it runs the atlas, the bound of each degree and a "
                "simulation): `isd-control ladder --quick` computes a reduced one.", ""]
    F.table("ladder", lad.rows(), {"force_rms": "N", "mean_power": "W", "rms_power": "W"})
    fig = F.figure("ladder", ladder_plot(lad)[0])
    quick = ""
    return ["## Beyond the paper: the ladder, passive to active with preview", "",
            f"Every kind of suspension of the paper's car on its road, on the eq. (11) scale"
            f"{quick}: how much the inerter layouts, the best structure, the best passive strut "
            "of each degree, a semi-active damper and an ideal actuator each take off the "
            "passive car's J = 3. The active rungs need the actuator force and power beside "
            "them (a negative mean power: the actuator takes energy out on average).", "",
            ladder_table(lad, routes=False), "",
            "Routes:", ""] + [f"* {r['name']}: {r['route']}" for r in ladder_rows(lad)] + [
            "", f"![The ladder]({fig})", ""]


def _envelope_section(study, F):
    from ..optimization.envelope import regret_table
    res = study.envelope
    if res is None:
        return []
    rows = regret_table(res)
    F.table("envelope_regret", rows)
    names = list(res.envelope.names)
    broken = len(res.broken_elsewhere)
    where = max(res.regret, key=res.regret.get)
    return ["## One strut for the envelope (beyond the paper)", "",
            "The series layout (its inertance b and damping c) for Table 1's car empty, at its "
            "design load and loaded, at two speeds on the class C road; in each scenario J is "
            "eq. (11) against that scenario's own passive car. Each row is a design, its J in "
            f"every scenario: {broken} of the {len(names)} scenarios' own optima are worse "
            "than passive somewhere else (J above 100: each sits on the edge of its own "
            "constraints, and the edge moves with the load and the speed). The worst-case "
            f"design (b = {res.x['b']:.1f} kg, c = {res.x['c']:.0f} N s/m) is feasible in "
            f"every scenario; its largest regret, {res.regret[where]:.3f} in J, is in "
            f"'{where}'.", "",
            md_table(rows, ["design"] + names + ["worst", "max_regret"],
                     {n: ".4f" for n in names + ["worst", "max_regret"]}), ""]


def _literature_section(study, F):
    from ..app.stiffness import CONVENTIONAL, stiffness_plot
    st = study.literature
    head = ["## The literature's quarter car against the static stiffness (beyond the paper)", ""]
    if st is None:
        return head + ["Left out of a quick run (84 optimizations): "
                       "`isd.stiffness_study(...)` computes it.", ""]
    rows = [{**{k: v for k, v in r.items() if k != "params"},
             "params": "; ".join(f"{k} = {v:.6g}" for k, v in r["params"].items())}
            for r in st.rows]
    F.table("literature_stiffness", rows, {"k": "N/m"})
    fig = F.figure("literature_stiffness", stiffness_plot(st)[0])
    sc = st.scenario
    wide = [{"k [kN/m]": f"{k / 1e3:g}", **{
        f"{i} {n}": next(r["improvement_percent"] for r in st.rows if r["k"] == k
                         and r["index"] == i and r["structure"] == n)
        for i in st.indices for n in st.structures if n != CONVENTIONAL}} for k in st.stiffnesses]
    cols = list(wide[0])
    return head + [
        f"The quarter car of Smith & Wang (2004) and Scheibe & Smith (2009), read from the "
        f"scenario file the package ships ({sc.params['ms']:g} / {sc.params['mu']:g} kg, a "
        f"{sc.params['kt'] / 1e3:g} kN/m tire, white road velocity at {sc.road.v:g} m/s). For "
        "each static stiffness, each structure is optimized for J1 (the RMS body "
        "acceleration) and for J3 (the RMS dynamic tire load) alone, over wide element "
        "ranges; the improvement over the best conventional strut k ∥ c at the same "
        "stiffness [%] (the literature's measure; a structure that holds k ∥ c only at a "
        "limit outside the ranges can be slightly below 0, its `at_bounds` says so):", "",
        md_table(wide, cols, {c: ".2f" for c in cols[1:]}), "",
        f"![Improvement against the static stiffness]({fig})", ""]


def _erosion_section(study, figs):
    st = study.erosion
    if st is None:
        return []
    rows = [{**r, "value": r["value"]} for r in st.rows]
    simulated = any(r["route"] == "monte carlo" for r in rows)
    return ["## A real device: the erosion of the series benefit (beyond the paper)", "",
            "The paper's series optimum against the passive car as its inerter rubs (Coulomb "
            "friction: statistical linearization on the exact H2 route"
            + (", and simulated" if simulated else "") + "), couples to its flywheel through a "
            "finite stiffness (exact: the network k ∥ (b — k_c — c))"
            + (", has backlash across that coupling and meets end stops (simulated: RK4, "
               "the ±2 standard errors drawn)" if simulated else "; the simulated rows "
               "(backlash, end stops) are left out of a quick run") + ". The body-acceleration "
            f"benefit is gone at {st.vanishing_friction:.0f} N of friction.", "",
            md_table(rows, ["parameter", "value", "unit", "route", "ratio_body_acceleration",
                            "ratio_suspension_working_space", "ratio_dynamic_tire_load"],
                     {"value": ".4g", "ratio_body_acceleration": ".4f",
                      "ratio_suspension_working_space": ".4f",
                      "ratio_dynamic_tire_load": ".4f"}), "",
            f"![The erosion study]({figs['erosion']})", ""] + _atlas_erosion_section(study, figs)


def _atlas_erosion_section(study, figs):
    st = study.erosion_atlas
    if st is None:
        return ["The same study of the atlas's best strut of three elements is left out of a "
                "quick run (it runs the atlas).", ""]
    benefit = ("it has no body-acceleration benefit to lose (its optimum sits at the passive "
               "car's body acceleration and wins eq. (11) by working space and tire load)"
               if st.vanishing_friction == 0 else
               f"its body-acceleration benefit is gone at {st.vanishing_friction:.0f} N")
    return ["### The atlas's best strut of three elements with a real device", "",
            f"The atlas's best strut of up to three elements for eq. (11), `{st.layout}` "
            f"({', '.join(f'{k} = {v:.4g}' for k, v in st.params.items() if k not in ('ms', 'mu', 'kt'))}),"
            " with the device on its inerter (friction linearized, the coupling exact, the "
            f"rest simulated on its node equations): {benefit}.", "",
            md_table([dict(r) for r in st.rows],
                     ["parameter", "value", "unit", "route", "ratio_body_acceleration",
                      "ratio_suspension_working_space", "ratio_dynamic_tire_load"],
                     {"value": ".4g", "ratio_body_acceleration": ".4f",
                      "ratio_suspension_working_space": ".4f",
                      "ratio_dynamic_tire_load": ".4f"}), "",
            f"![The erosion study of the atlas's strut]({figs['erosion_atlas']})", ""]


def atlas_erosion(*, seed=0, monte_carlo=True, progress=False, workers=1):
    """The erosion study of the atlas's best strut of up to three elements for eq. (11).

    Parameters
    ----------
    seed : int
        Of the atlas and the simulations.
    monte_carlo : bool
        Also simulate (:func:`isd_control.erosion_study`).
    progress : bool
        Progress lines on stderr (the atlas's structures, the simulations).
    workers : int or None
        Processes for the simulations (:func:`isd_control.erosion_study`).

    Returns
    -------
    ErosionStudy

    Examples
    --------
    >>> st = atlas_erosion(monte_carlo=False)             # doctest: +SKIP
    >>> st.layout                                         # doctest: +SKIP
    'k ∥ (b — (c ∥ k1))'
    """
    from ..app.erosion import erosion_study
    from ..models.quarter_car import QuarterCar
    from ..optimization.atlas import atlas
    best = atlas(3, seed=seed, progress=progress).entries[0]
    car = QuarterCar(best.structure.strut, best.params, best.name)
    return erosion_study(layout=car, monte_carlo=monte_carlo, seed=seed, progress=progress,
                         workers=workers)


def _vehicles_section(study):
    from ..models.fullcar import SEAT_FACTORS
    if not study.vehicles:
        return []
    full = {r["layout"]: r for r in study.vehicles if r["vehicle"] == "full car"}
    s = full["series"]
    return ["## The paper's designs on the half and full car (beyond the paper)", "",
            "Each design at every strut of the half car (the rear road the front one a "
            "wheelbase later, exactly) and of the full car (roll, the two tracks of an "
            "isotropic road, a suspended driver's seat), illustrative bodies from Table 1 "
            "(`HALF_CAR_DEFAULTS`, `FULL_CAR_DEFAULTS`, `SEAT_DEFAULTS`). The seat's a_w is ISO "
            "2631-1 Wk-weighted and a_v its vibration total value with the seated factors "
            f"(roll {SEAT_FACTORS['roll_acceleration']:g}, pitch "
            f"{SEAT_FACTORS['pitch_acceleration']:g} m/rad). On the full car the series design "
            "changes heave "
            f"by {s['heave_vs_passive_percent']:+.1f} %, roll by "
            f"{s['roll_vs_passive_percent']:+.1f} % and the driver's a_v by "
            f"{s['seat_a_v_vs_passive_percent']:+.1f} %.", "",
            md_table(list(study.vehicles), ["vehicle", "layout", "heave", "heave_vs_passive_percent",
                                            "pitch", "roll", "roll_vs_passive_percent",
                                            "front_tire_load", "front_tire_load_vs_passive_percent",
                                            "seat_a_w", "seat_a_v", "seat_a_v_vs_passive_percent"],
                     {"heave": ".4f", "pitch": ".4f", "roll": ".4f", "front_tire_load": ".1f",
                      "seat_a_w": ".4f", "seat_a_v": ".4f",
                      **{k: "+.2f" for k in ("heave_vs_passive_percent", "roll_vs_passive_percent",
                                             "front_tire_load_vs_passive_percent",
                                             "seat_a_v_vs_passive_percent")}}, _headers("vehicles")), ""]


def _loads_section(study, figs):
    if not study.loads:
        return []
    rows = {r["layout"]: r for r in study.loads}
    s = rows["series"]
    return ["## Loads on the strut and on the device (beyond the paper)", "",
            "RMS force through every element and the inerter's relative velocity under the "
            "class C road at 20 m/s, exact (further outputs of the same model); the flywheel "
            "turns at ω = 2π v/p and its eccentric mass feels m e ω² and m e dω/dt. In the "
            f"series design the inerter and the damper carry one force ({s['inerter_force']:.0f} "
            f"N RMS) and the flywheel turns at {s['flywheel_speed_rpm']:.0f} rpm RMS; along the "
            "curve of equal b the dynamics stay, the flywheel speed scales as 1/p.", "",
            md_table(list(study.loads), ["layout", "spring_force", "damper_force",
                                         "damper_velocity", "inerter_force", "inerter_velocity",
                                         "flywheel_speed", "flywheel_speed_rpm",
                                         "unbalance_force"],
                     {"spring_force": ".1f", "damper_force": ".1f", "damper_velocity": ".4f",
                      "inerter_force": ".1f", "inerter_velocity": ".4f", "flywheel_speed": ".2f",
                      "flywheel_speed_rpm": ".0f", "unbalance_force": ".2f"}, _headers("device_loads")), "",
            f"![Force spectra of the series strut]({figs['loads']})", ""]


def reproduce(out, *, quick=False, seed=0, progress=False):
    """Recompute the paper's tables and figures into the folder `out`.

    Parameters
    ----------
    out : str or path
        Report folder: created, or replaced whole if it holds a previous report.
    quick : bool
        Reduced grids, GA and simulations (for tests); the report says so.
    seed : int
        Seed of the GA, the Pareto fronts and the simulations.
    progress : bool
        Progress lines on stderr.

    Returns
    -------
    str
        Path of ``report.md``.

    Examples
    --------
    >>> reproduce("report", quick=True)                  # doctest: +SKIP
    '.../report/report.md'
    """
    quick = check_flag("quick", quick)
    check_report_folder(out)          # before hours of computing, not after
    study = compute_study(quick=quick, seed=seed, progress=progress)
    bar = Progress(progress, "reproduce")
    bar.timings = dict(study.timings)
    bar.t0 -= sum(study.timings.values())            # "elapsed" counts the study's time too
    with bar.section("rendering the report"):
        path = write_report(study, out)
    bar.log(bar.summary())
    bar.log(f"done: {path}")
    return path
