"""The paper's published numbers, and our values beside them.

Source: "Optimal Design and Dynamic Performance Analysis of Vehicle
Suspension Employing an Eccentric Inerter" (Shock and Vibration), Tables 1-5.
"""

from types import MappingProxyType

from .h2 import h2_rms
from .inerter import inertance
from .quarter_car import OUTPUT_UNITS, OUTPUTS

__all__ = ["PAPER_DESIGNS", "PAPER_TABLE4", "PAPER_TABLE5", "PAPER_INERTANCE",
           "table4_comparison", "format_table4", "table5_comparison", "format_table5",
           "paper_objective", "optimization_tables", "format_optimization_tables",
           "section5_study", "section5_findings", "peak_deficits"]

#: Design parameters: Table 2 (series), Table 3 (parallel); passive c inferred.
PAPER_DESIGNS = MappingProxyType({
    "passive": MappingProxyType({"c": 1000.0}),
    "series": MappingProxyType({"e": 0.046, "c": 1317.0, "p": 0.015}),
    "parallel": MappingProxyType({"e": 0.0064, "c": 1959.0, "p": 0.026}),
})

#: Inertance b [kg] as printed in Tables 2-3 (eq. (2) at the rounded e, p differs).
PAPER_INERTANCE = MappingProxyType({"series": 492.0, "parallel": 117.0})

#: Table 4: RMS body acceleration [m/s²], working space [m], tyre load [N].
PAPER_TABLE4 = MappingProxyType({
    "passive": MappingProxyType({"body_acceleration": 1.3096, "suspension_working_space": 0.0130,
                                 "dynamic_tire_load": 900.47}),
    "series": MappingProxyType({"body_acceleration": 1.2834, "suspension_working_space": 0.0117,
                                "dynamic_tire_load": 822.61}),
    "parallel": MappingProxyType({"body_acceleration": 3.0559, "suspension_working_space": 0.0093,
                                  "dynamic_tire_load": 1459.12}),
})


#: Table 5: (low, high) peak gains per unit road displacement, conventional and
#: series ISD, and the printed improvement [%].
PAPER_TABLE5 = MappingProxyType({
    "body_acceleration": MappingProxyType({"passive": (200.709, 611.320),
                                           "series": (143.170, 596.701),
                                           "improvement_percent": (28.7, 2.4)}),
    "suspension_working_space": MappingProxyType({"passive": (2.725, 2.765),
                                                  "series": (2.176, 2.166),
                                                  "improvement_percent": (20.1, 21.7)}),
    "dynamic_tire_load": MappingProxyType({"passive": (66565.7, 554541.0),
                                           "series": (48330.8, 450385.0),
                                           "improvement_percent": (27.4, 18.8)}),
})


def peak_deficits(rows=None):
    """How far below our exact maxima the paper's Table 5 peaks sit [%], per peak kind.

    Returns
    -------
    dict
        ``{"low": (min, max), "high": (min, max)}`` of 100 (1 - paper/ours) over
        the three responses and both designs.

    Examples
    --------
    >>> d = peak_deficits()
    >>> [round(x, 1) for x in d["low"]], bool(max(map(abs, d["high"])) < 1)
    ([2.1, 6.2], True)
    """
    rows = table5_comparison() if rows is None else rows
    out = {}
    for which in ("low", "high"):
        vals = [100 * (1 - r[f"{d}_paper"] / r[f"{d}_ours"]) for r in rows if r["peak"] == which
                for d in ("passive", "series")]
        out[which] = (min(vals), max(vals))
    return out


def table5_comparison():
    """Rows for Table 5: the peak gains, conventional vs series ISD, paper vs ours.

    Returns
    -------
    list of dict
        Keys ``response``, ``peak`` ("low"/"high"), ``frequency_hz_passive``,
        ``frequency_hz_series``, ``passive_paper``, ``passive_ours``,
        ``series_paper``, ``series_ours``, ``improvement_paper``,
        ``improvement_ours`` (percent reduction of the peak).

    Examples
    --------
    >>> rows = table5_comparison()
    >>> r = rows[0]; r["response"], r["peak"], round(r["improvement_ours"], 1)
    ('body_acceleration', 'low', 29.5)
    """
    from .frequency import frequency_peaks
    ours = {lay: frequency_peaks(lay, dict(PAPER_DESIGNS[lay])) for lay in ("passive", "series")}
    rows = []
    for name, published in PAPER_TABLE5.items():
        for i, which in enumerate(("low", "high")):
            p_ours = getattr(ours["passive"][name], which)
            s_ours = getattr(ours["series"][name], which)
            rows.append({
                "response": name, "peak": which,
                "frequency_hz_passive": p_ours.frequency_hz,
                "frequency_hz_series": s_ours.frequency_hz,
                "passive_paper": published["passive"][i], "passive_ours": p_ours.gain,
                "series_paper": published["series"][i], "series_ours": s_ours.gain,
                "improvement_paper": published["improvement_percent"][i],
                "improvement_ours": 100.0 * (1.0 - s_ours.gain / p_ours.gain),
            })
    return rows


def format_table5():
    """Table 5 as fixed-width text, with the note on the paper's low-frequency peaks.

    Examples
    --------
    >>> print(format_table5().splitlines()[1])      # doctest: +NORMALIZE_WHITESPACE
    body_acceleration low 1.295 200.709 212.985 143.17 150.128 28.7% 29.5%
    """
    head = (f"{'response':25s} {'peak':4s} {'f [Hz]':>7s} {'passive paper':>13s} {'ours':>10s} "
            f"{'series paper':>12s} {'ours':>10s} {'impr. paper':>11s} {'ours':>6s}")
    lines = [head]
    rows = table5_comparison()
    for r in rows:
        lines.append(f"{r['response']:25s} {r['peak']:4s} {r['frequency_hz_passive']:7.3f} "
                     f"{r['passive_paper']:13.6g} {r['passive_ours']:10.6g} "
                     f"{r['series_paper']:12.6g} {r['series_ours']:10.6g} "
                     f"{r['improvement_paper']:10.1f}% {r['improvement_ours']:5.1f}%")
    d = peak_deficits(rows)
    lines += ["",
              "Gains per unit road displacement: (m/s^2)/m, m/m, N/m. Our peaks are exact maxima",
              f"of |G(j w)|; the paper's low-frequency peaks sit {d['low'][0]:.1f}-{d['low'][1]:.1f} % "
              f"below them (its high ones {d['high'][0]:.1f}-{d['high'][1]:.1f} %), likely read",
              "from a coarse or estimated response; the improvements agree within 2 percentage points."]
    return "\n".join(lines)


def table4_comparison(road=None):
    """Rows (layout, response, unit, paper, ours, difference in %) for Table 4.

    Parameters
    ----------
    road : RoadModel, optional
        Default: ISO 8608 class C at 20 m/s with the ISO noise gain.

    Returns
    -------
    list of tuple

    Examples
    --------
    >>> rows = table4_comparison()
    >>> rows[0][:4]
    ('passive', 'body_acceleration', 'm/s^2', 1.3096)
    >>> all(abs(r[5]) < 3 for r in rows)
    True
    """
    rows = []
    for layout, published in PAPER_TABLE4.items():
        ours = h2_rms(layout, dict(PAPER_DESIGNS[layout]), road)
        for name in OUTPUTS:
            value = getattr(ours, name)
            rows.append((layout, name, OUTPUT_UNITS[name], published[name], value,
                         100.0 * (value / published[name] - 1.0)))
    return rows


def format_table4(road=None):
    """Table 4 as fixed-width text, the paper's values beside ours.

    Examples
    --------
    >>> print(format_table4().splitlines()[1])      # doctest: +NORMALIZE_WHITESPACE
    passive body_acceleration m/s^2 1.3096 1.32175 +0.93%
    """
    lines = [f"{'layout':9s} {'response':25s} {'unit':6s} {'paper':>10s} {'ours':>10s} {'diff':>8s}"]
    for layout, name, unit, paper, ours, diff in table4_comparison(road):
        lines.append(f"{layout:9s} {name:25s} {unit:6s} {paper:10.6g} {ours:10.6g} {diff:+7.2f}%")
    notes = [
        "",
        "Road: ISO 8608 class C, 20 m/s; shaping filter a = 0.111 v, gain pi n0 sqrt(2 Gq v)",
        "(the paper's printed eq. (10) gain is ten times larger and contradicts this table).",
        "Passive damping c = 1000 N s/m is inferred: the paper does not state it.",
        "Inertance from eq. (2): series b = %.1f kg (paper prints %g), parallel b = %.1f kg "
        "(paper prints %g)." % (inertance(0.046, 0.015), PAPER_INERTANCE["series"],
                                inertance(0.0064, 0.026), PAPER_INERTANCE["parallel"]),
    ]
    return "\n".join(lines + notes)


def paper_objective(layout):
    """J implied by the paper's own Table 4 for a layout (eq. 11 with its printed RMS values).

    Examples
    --------
    >>> round(paper_objective("series"), 4), round(paper_objective("parallel"), 2)
    (2.7935, 104.67)
    """
    import numpy as np
    ratios = np.array([PAPER_TABLE4[layout][n] / PAPER_TABLE4["passive"][n] for n in OUTPUTS])
    return float(ratios.sum() + 100.0 * np.any(ratios > 1.0))


def optimization_tables(seed=0, progress=False, stall_generations=200):
    """Tables 2-3 re-derived: the paper's optimum, ours (GA) and the certified one.

    Parameters
    ----------
    seed : int
        Seed of the GA runs.
    progress : bool
        Progress lines on stderr.
    stall_generations : int
        GA stop criterion (the paper: 200).

    Returns
    -------
    dict of str to dict
        Per layout (``"series"``, ``"parallel"``): ``paper`` (e, c, p, b as
        printed, b by eq. (2), J implied by Table 4, J of the paper's design in
        our model), ``ga`` (an :class:`OptimizationResult`), ``certificate``.

    Examples
    --------
    >>> t = optimization_tables(seed=0, stall_generations=20)
    >>> t["series"]["ga"].feasible, t["parallel"]["certificate"].feasible
    (True, False)
    """
    from .optimization import UnifiedObjective, optimize
    out = {}
    for layout in ("series", "parallel"):
        d = PAPER_DESIGNS[layout]
        J_ours = float(UnifiedObjective(layout)([d["e"], d["c"], d["p"]]))
        res = optimize(layout, seed=seed, progress=progress, stall_generations=stall_generations)
        out[layout] = {
            "paper": {"e": d["e"], "c": d["c"], "p": d["p"], "b_printed": PAPER_INERTANCE[layout],
                      "b_eq2": inertance(d["e"], d["p"]), "J_table4": paper_objective(layout),
                      "J_our_model": J_ours},
            "ga": res, "certificate": res.certificate}
    return out


def format_optimization_tables(tables):
    """Tables 2-3 as text: paper, paper's design in our model, our GA, certified.

    Examples
    --------
    >>> text = format_optimization_tables(optimization_tables(stall_generations=10))
    >>> "certified (grid + polish)" in text
    True
    """
    lines = [f"{'layout':9s} {'source':27s} {'e [m]':>8s} {'c [N s/m]':>10s} {'p [m]':>7s} "
             f"{'b [kg]':>8s} {'J':>9s}  feasible"]
    for layout, t in tables.items():
        p, ga, cert = t["paper"], t["ga"], t["certificate"]
        lines.append(f"{layout:9s} {'paper (printed)':27s} {p['e']:8.4g} {p['c']:10.5g} "
                     f"{p['p']:7.4g} {p['b_printed']:8.4g} {p['J_table4']:9.5g}  "
                     f"{'yes' if p['J_table4'] < 100 else 'no'}  (J from Table 4)")
        lines.append(f"{'':9s} {'paper design, our model':27s} {p['e']:8.4g} {p['c']:10.5g} "
                     f"{p['p']:7.4g} {p['b_eq2']:8.4g} {p['J_our_model']:9.5g}  "
                     f"{'yes' if p['J_our_model'] < 100 else 'no'}")
        x = ga.x
        lines.append(f"{'':9s} {'our GA (pymoo, seed %s)' % ga.seed:27s} {x['e']:8.4g} {x['c']:10.5g} "
                     f"{x['p']:7.4g} {x['b']:8.4g} {ga.objective:9.5g}  "
                     f"{'yes' if ga.feasible else 'no'}")
        if cert is not None:
            lines.append(f"{'':9s} {'certified (grid + polish)':27s} {'':>8s} {cert.c:10.5g} "
                         f"{'':>7s} {cert.b:8.4g} {cert.objective:9.5g}  "
                         f"{'yes' if cert.feasible else 'no'}")
    lines += ["",
              "Only b enters the dynamics: every (e, p) on the curve b(e, p) = b is the same optimum.",
              "J = BA/BA_p + SWS/SWS_p + DTL/DTL_p + 100 if any ratio > 1 (eq. 11); passive c = 1000."]
    return "\n".join(lines)


def section5_study(layout, n=201, *, store=None, client=None, progress=False):
    """The paper's section 5 sweep: e in [0, 0.1] m x p in [0.005, 0.03] m, c of Table 2 or 3.

    Returns
    -------
    SweepResult
        With ``b`` (Figure 10) and the three RMS surfaces (Figures 11-16).

    Examples
    --------
    >>> res = section5_study("series", n=11)
    >>> res.shape, round(float(res["b"].max()))                 # b at e = 0.1, p = 0.005 [kg]
    ((11, 11), 9475)
    """
    import numpy as np
    from .sweeps import sweep
    return sweep(layout, {"c": PAPER_DESIGNS[layout]["c"]}, e=np.linspace(0.0, 0.1, n),
                 p=np.linspace(0.005, 0.03, n), store=store, client=client, progress=progress)


def section5_findings():
    """The paper's section 5 statements, checked on the exact model.

    Each statement is checked along b (only b matters at fixed c) over the
    inertances reachable in the paper's bounds, and on the (e, p) sweeps.

    Returns
    -------
    list of dict
        ``statement``, ``agrees`` (bool) and ``detail`` (what the model gives).

    Examples
    --------
    >>> [f["agrees"] for f in section5_findings()]
    [True, True, False, True, True, False]
    """
    import numpy as np
    from .optimization import UnifiedObjective
    b_lo, b_hi = UnifiedObjective("series").b_range
    b = np.geomspace(b_lo, b_hi, 400)
    out = []
    r = h2_rms("series", {"b": b, "c": PAPER_DESIGNS["series"]["c"]}).as_array()
    b_min = b[np.argmin(r[:, 0])]
    out.append({"statement": "series: RMS body acceleration is lowest for b in [200, 1000] kg",
                "agrees": bool(200 <= b_min <= 1000),
                "detail": f"minimum at b = {b_min:.0f} kg (c = 1317 N s/m)"})
    for i, name in ((1, "working space"), (2, "tire load")):
        d = np.diff(r[:, i])
        turn = b[np.argmin(r[:, i])]
        out.append({"statement": f"series: RMS {name} falls as b grows",
                    "agrees": bool(np.all(d < 0)),
                    "detail": ("falls over the whole range" if np.all(d < 0) else
                               f"falls up to b = {turn:.0f} kg, then rises slightly "
                               f"({r[np.argmin(r[:, i]), i]:.6g} -> {r[-1, i]:.6g})")
                              + f", b in [{b_lo:.1f}, {b_hi:.0f}] kg"})
    rp = h2_rms("parallel", {"b": b, "c": PAPER_DESIGNS["parallel"]["c"]}).as_array()
    for i, name in ((0, "body acceleration"), (2, "tire load")):
        out.append({"statement": f"parallel: RMS {name} grows with b",
                    "agrees": bool(np.all(np.diff(rp[:, i]) > 0)),
                    "detail": f"{rp[0, i]:.4g} at b = {b_lo:.1f} kg to {rp[-1, i]:.4g} at "
                              f"b = {b_hi:.0f} kg"})
    d = np.diff(rp[:, 1])
    out.append({"statement": "parallel: RMS working space declines as b grows, range below 0.01 m",
                "agrees": bool(np.all(d < 0) and rp[:, 1].max() < 0.01),
                "detail": f"{'grows' if np.all(d > 0) else 'varies'} from {rp[0, 1]:.5f} to "
                          f"{rp[-1, 1]:.5f} m (below 0.01 m: {bool(rp[:, 1].max() < 0.01)})"})
    return out
