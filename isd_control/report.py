"""``isd-control reproduce``: the paper's study recomputed into a self-contained report folder.

The folder gets ``report.md``, every table as CSV and JSON and every figure as
PNG. Each file is written atomically (to a temporary file in the same folder,
then renamed), so an interrupted run never leaves a half-written file; for a
given seed the content is deterministic.
"""

import csv
import io
import json
import os
import sys
import time

import numpy as np

from ._io import atomic_write_bytes, atomic_write_text
from .quarter_car import OUTPUTS

__all__ = ["reproduce", "atomic_write_bytes", "atomic_write_text"]


class _Writer:
    def __init__(self, out, progress):
        self.out, self.progress, self.t0, self.files = out, progress, time.perf_counter(), []

    def say(self, msg):
        if self.progress:
            sys.stderr.write(f"[{time.perf_counter() - self.t0:6.1f} s] {msg}\n")
            sys.stderr.flush()

    def table(self, name, rows):
        """Write rows (list of dicts) as name.csv and name.json."""
        rows = [{k: _plain(v) for k, v in r.items()} for r in rows]
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
        atomic_write_text(os.path.join(self.out, f"{name}.csv"), buf.getvalue())
        atomic_write_text(os.path.join(self.out, f"{name}.json"), json.dumps(rows, indent=1) + "\n")
        self.files += [f"{name}.csv", f"{name}.json"]

    def figure(self, name, fig):
        import matplotlib.pyplot as plt
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=90, metadata={"Software": None})
        plt.close(fig)
        atomic_write_bytes(os.path.join(self.out, f"{name}.png"), buf.getvalue())
        self.files.append(f"{name}.png")
        return f"{name}.png"


def _plain(v):
    if isinstance(v, (np.floating, float)):
        v = float(v)
        return v if np.isfinite(v) else str(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.bool_,)):
        return bool(v)
    return v


def _md_table(rows, cols, fmt=None):
    fmt = fmt or {}
    head = "| " + " | ".join(c for c in cols) + " |\n|" + "---|" * len(cols) + "\n"
    body = ""
    for r in rows:
        cells = []
        for c in cols:
            v = r[c]
            if isinstance(v, float):
                cells.append(format(v, fmt.get(c, ".6g")))
            else:
                cells.append(str(v))
        body += "| " + " | ".join(cells) + " |\n"
    return head + body


def reproduce(out, *, quick=False, seed=0, progress=False):
    """Recompute the paper's tables and figures into the folder `out`.

    Parameters
    ----------
    out : str or path
        Report folder (created if needed).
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
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from . import paper
    from .frequency import GAIN_UNITS
    from .h2 import h2_rms
    from .inerter import inertance
    from .optimization import UnifiedObjective, optimize, pareto_front
    from .plotting import (gain_plot, pareto_plot, paper_time_figures, sweep_plot, TITLES,
                           EXTRA_ECCENTRICITIES)
    from .road import RoadModel
    from .timedomain import monte_carlo_rms

    out = os.fspath(out)
    os.makedirs(out, exist_ok=True)
    W = _Writer(out, progress)
    n_grid = 41 if quick else 201
    stall = 20 if quick else 200
    md = ["# The eccentric-inerter paper, recomputed by isd_control", ""]
    md += [f"Settings: seed {seed}; {'QUICK (reduced) run' if quick else 'full run'}; "
           f"road ISO 8608 class C at 20 m/s, filter pole 0.111 v, ISO noise gain; "
           f"Table 1 vehicle; passive c = 1000 N s/m (inferred).", ""]

    # --- Table 4 -------------------------------------------------------------------
    W.say("Table 4: RMS values")
    rows = [{"layout": l, "response": n, "unit": u, "paper": p, "ours": o, "diff_percent": d}
            for l, n, u, p, o, d in paper.table4_comparison()]
    W.table("table4_rms", rows)
    eq10 = h2_rms("passive", road=RoadModel(gain="paper_eq10")).body_acceleration

    # --- Tables 2-3 ----------------------------------------------------------------
    W.say("Tables 2-3: GA optimum and certification")
    opt_rows, results = [], {}
    for layout in ("series", "parallel"):
        d = paper.PAPER_DESIGNS[layout]
        res = optimize(layout, seed=seed, stall_generations=stall)
        results[layout] = res
        cert = res.certificate
        J_ours_at_paper = float(UnifiedObjective(layout)([d["e"], d["c"], d["p"]]))
        opt_rows += [
            {"layout": layout, "source": "paper (printed; J from its Table 4)", "e": d["e"],
             "c": d["c"], "p": d["p"], "b": paper.PAPER_INERTANCE[layout],
             "J": paper.paper_objective(layout), "feasible": paper.paper_objective(layout) < 100},
            {"layout": layout, "source": "paper design in our model", "e": d["e"], "c": d["c"],
             "p": d["p"], "b": inertance(d["e"], d["p"]), "J": J_ours_at_paper,
             "feasible": J_ours_at_paper < 100},
            {"layout": layout, "source": f"our GA (pymoo, seed {seed})", "e": res.x["e"],
             "c": res.x["c"], "p": res.x["p"], "b": res.x["b"], "J": res.objective,
             "feasible": res.feasible},
            {"layout": layout, "source": "certified (grid + polish)", "e": "", "c": cert.c,
             "p": "", "b": cert.b, "J": cert.objective, "feasible": cert.feasible},
        ]
    W.table("tables2_3_optimum", opt_rows)

    # --- Table 5 -------------------------------------------------------------------
    W.say("Table 5: frequency-response peaks")
    t5 = paper.table5_comparison()
    deficit = paper.peak_deficits(t5)
    W.table("table5_peaks", t5)

    # --- Monte Carlo check --------------------------------------------------------
    W.say("analytic vs Monte Carlo")
    mc_rows = []
    for layout in ("passive", "series", "parallel"):
        ref = h2_rms(layout)
        mc = monte_carlo_rms(layout, duration=50.0 if quick else 200.0, seed=seed,
                             n_replicates=20)
        z = mc.z_scores(ref)
        for i, n in enumerate(OUTPUTS):
            mc_rows.append({"layout": layout, "response": n, "h2": ref.as_array()[i],
                            "monte_carlo": mc.as_array()[i],
                            "standard_error": mc.standard_error.as_array()[i], "z": z[i]})
    W.table("monte_carlo_check", mc_rows)

    # --- Section 5 ------------------------------------------------------------------
    W.say("section 5 sweeps and findings")
    findings = paper.section5_findings()
    W.table("section5_findings", findings)
    sweeps = {lay: paper.section5_study(lay, n=n_grid) for lay in ("series", "parallel")}

    # --- Figures ---------------------------------------------------------------------
    W.say("figures")
    figs = {}
    for key, (fig, _) in paper_time_figures(duration=10.0, seed=seed).items():
        figs[key] = W.figure(f"{key.replace('figure_', 'figure_0')}_time", fig)
    for num, name in zip((7, 8, 9), OUTPUTS):
        fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
        for ax, layout, tag in zip(axes, ("series", "parallel"), ("(a)", "(b)")):
            design = dict(paper.PAPER_DESIGNS[layout])
            designs = [("conventional", "passive", dict(paper.PAPER_DESIGNS["passive"])),
                       (f"ISD e = {design['e']:g} m (optimum)", layout, design)]
            designs += [(f"ISD e = {e:g} m", layout, {**design, "e": e}) for e in EXTRA_ECCENTRICITIES]
            gain_plot(designs, axes=[ax], responses=[name])
            ax.set_title(f"{tag} {layout} layout: {TITLES[name].lower()} [{GAIN_UNITS[name]}]",
                         fontsize="small")
        figs[f"figure_{num}"] = W.figure(f"figure_0{num}_gain", fig)
    fig, _ = sweep_plot(sweeps["series"], "b", kind="surface",
                        mark={"e": 0.046, "p": 0.015, "label": "Table 2"})
    figs["figure_10"] = W.figure("figure_10_inertance", fig)
    for layout, start in (("series", 11), ("parallel", 14)):
        d = paper.PAPER_DESIGNS[layout]
        for k, name in enumerate(OUTPUTS):
            fig, _ = sweep_plot(sweeps[layout], name, kind="surface",
                                mark={"e": d["e"], "p": d["p"], "label": "paper optimum"})
            figs[f"figure_{start + k}"] = W.figure(f"figure_{start + k}_{layout}_{name}", fig)
    W.say("Pareto fronts (NSGA-II)")
    pareto_files = {}
    for layout in ("series", "parallel"):
        front = pareto_front(layout, pop_size=30 if quick else 100,
                             n_generations=10 if quick else 150, seed=seed)
        d = paper.PAPER_DESIGNS[layout]
        obj = UnifiedObjective(layout)
        pts = {"paper design": obj.ratios([d["e"], d["c"], d["p"]]),
               "our GA optimum": np.array(list(results[layout].ratios.values()))}
        fig, _ = pareto_plot(front, pts)
        pareto_files[layout] = W.figure(f"pareto_{layout}", fig)

    # --- report.md --------------------------------------------------------------------
    md += ["## Findings", ""]
    ser, par = results["series"], results["parallel"]
    md += [
        f"* **Road gain.** The printed eq. (10) gain 0.111·40·√(Gq v) is ten times the ISO 8608 "
        f"gain π n0 √(2 Gq v): with it the passive body acceleration would be {eq10:.2f} m/s² "
        f"instead of the paper's 1.3096. With the ISO gain (and the paper's pole 0.111 v) all nine "
        f"Table 4 values are reproduced within "
        f"{max(abs(r['diff_percent']) for r in rows):.1f} %.",
        "* **Passive damping.** The paper does not state it; c = 1000 N s/m reproduces the passive "
        "row within 2 % and is used throughout (inferred).",
        f"* **Inertance.** Eq. (2) at the rounded Table 2-3 values gives b = "
        f"{inertance(0.046, 0.015):.1f} and {inertance(0.0064, 0.026):.1f} kg (printed: 492, 117).",
        f"* **Series optimum.** Our GA: J = {ser.objective:.5f} at b = {ser.x['b']:.0f} kg, "
        f"c = {ser.x['c']:.0f} N s/m; certified J = {ser.certificate.objective:.5f} "
        f"(gap {ser.gap:.1e}); the paper's Table 4 implies J = {paper.paper_objective('series'):.4f} "
        f"and its design gives {float(UnifiedObjective('series')([0.046, 1317.0, 0.015])):.4f} in our "
        "model. Only b matters: the optimum is a curve in (e, p).",
        f"* **Parallel layout: no feasible design.** Within the bounds no parallel design beats the "
        f"passive car in all three RMS values (best worst-case ratio "
        f"{par.certificate.max_ratio_min:.3f}); the GA returns a punished point, J = "
        f"{par.objective:.2f}, as does the paper's Table 3 (J = {paper.paper_objective('parallel'):.2f}).",
        "* **Peaks (Table 5).** Ours are exact maxima; the paper's low-frequency peaks lie "
        f"{deficit['low'][0]:.1f}-{deficit['low'][1]:.1f} % below them, the high ones "
        f"{deficit['high'][0]:.1f}-{deficit['high'][1]:.1f} %; all improvements agree within "
        f"{max(abs(r['improvement_ours'] - r['improvement_paper']) for r in t5):.1f} points.",
        "* **Section 5 statements:** " + "; ".join(
            f"{'agrees' if f['agrees'] else 'DISAGREES'}: {f['statement']} ({f['detail']})"
            for f in findings) + ".",
        "", "## Table 4: RMS values", "",
        _md_table(rows, ["layout", "response", "unit", "paper", "ours", "diff_percent"],
                  {"diff_percent": "+.2f"}),
        "## Tables 2-3: optimum (eq. 11; lb = [0, 0, 0.005], ub = [0.1, 4000, 0.03])", "",
        _md_table(opt_rows, ["layout", "source", "e", "c", "p", "b", "J", "feasible"]),
        "## Table 5: peak gains per unit road displacement", "",
        _md_table(t5, ["response", "peak", "frequency_hz_passive", "passive_paper", "passive_ours",
                       "series_paper", "series_ours", "improvement_paper", "improvement_ours"],
                  {"frequency_hz_passive": ".3f", "improvement_ours": ".1f"}),
        "The paper's peaks are below our exact maxima at low frequency, likely read from a coarse "
        "or estimated response.", "",
        "## Analytic vs Monte Carlo", "",
        _md_table(mc_rows, ["layout", "response", "h2", "monte_carlo", "standard_error", "z"],
                  {"z": "+.2f"}),
        "## Section 5 statements", "",
        _md_table(findings, ["statement", "agrees", "detail"]),
        "## Figures", "",
    ]
    captions = {4: "body acceleration, time domain", 5: "suspension working space, time domain",
                6: "dynamic tire load, time domain", 7: "body acceleration gain",
                8: "working space gain", 9: "tire load gain", 10: "inertance b(e, p)",
                11: "series: RMS body acceleration", 12: "series: RMS working space",
                13: "series: RMS tire load", 14: "parallel: RMS body acceleration",
                15: "parallel: RMS working space", 16: "parallel: RMS tire load"}
    for num in range(4, 17):
        md += [f"### Figure {num}: {captions[num]}", "", f"![Figure {num}]({figs[f'figure_{num}']})", ""]
    md += ["### The three-way trade-off (NSGA-II Pareto fronts)", ""]
    for layout, f in pareto_files.items():
        md += [f"![Pareto front, {layout}]({f})", ""]
    md += ["## Files", ""] + [f"* `{f}`" for f in W.files] + [""]
    path = os.path.join(out, "report.md")
    atomic_write_text(path, "\n".join(md))
    W.say(f"done: {path}")
    return path
