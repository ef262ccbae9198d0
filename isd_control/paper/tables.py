"""The paper's tables recomputed and set beside the published values (Tables 2-5).

Source: "Optimal Design and Dynamic Performance Analysis of Vehicle
Suspension Employing an Eccentric Inerter" (Shock and Vibration); the
published values are in :mod:`isd_control.paper_data`.
"""

import numpy as np

from ..models.inerter import inertance
from ..models.quarter_car import OUTPUT_UNITS, OUTPUTS
from ..numerics.frequency import GAIN_UNITS, frequency_peaks
from ..numerics.h2 import h2_rms
from ..optimization.ga import optimize
from ..optimization.objective import UnifiedObjective
from ..paper_data import (GA_STALL_GENERATIONS, PAPER_DESIGNS, PAPER_INERTANCE, PAPER_TABLE4,
                          PAPER_TABLE5, PASSIVE_DAMPING, PUNISHMENT, TABLE1)

__all__ = ["design_inertance", "design_objective", "design_vector", "peak_deficits",
           "table5_comparison", "format_table5", "table4_comparison", "format_table4",
           "paper_objective", "optimization_tables", "format_optimization_tables"]


def design_vector(layout):
    """The paper's design X = [e, c, p] of an ISD layout (Table 2 or 3).

    Parameters
    ----------
    layout : {"series", "parallel"}

    Returns
    -------
    list of float
        e [m], c [N s/m], p [m].

    Examples
    --------
    >>> design_vector("series")
    [0.046, 1317.0, 0.015]
    """
    d = PAPER_DESIGNS[layout]
    return [d["e"], d["c"], d["p"]]


def design_inertance(layout):
    """Inertance b [kg] of the paper's design by eq. (2) (not the printed value).

    Parameters
    ----------
    layout : {"series", "parallel"}

    Examples
    --------
    >>> round(design_inertance("series"), 1), round(design_inertance("parallel"), 1)
    (499.4, 117.8)
    """
    d = PAPER_DESIGNS[layout]
    return float(inertance(d["e"], d["p"], TABLE1["m"], TABLE1["r"]))


def design_objective(layout):
    """J of eq. (11) at the paper's design, evaluated in our model.

    Parameters
    ----------
    layout : {"series", "parallel"}

    Examples
    --------
    >>> round(design_objective("series"), 4)
    2.8217
    """
    return float(UnifiedObjective(layout)(design_vector(layout)))


def peak_deficits(rows=None):
    """How far below our exact maxima the paper's Table 5 peaks sit [%], per peak kind.

    Parameters
    ----------
    rows : list of dict, optional
        Output of :func:`table5_comparison` (computed when omitted).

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
    ours = {lay: frequency_peaks(lay, dict(PAPER_DESIGNS[lay])) for lay in ("passive", "series")}
    rows = []
    for name, published in PAPER_TABLE5.items():
        for i, which in enumerate(("low", "high")):
            p_ours = getattr(ours["passive"][name], which)
            s_ours = getattr(ours["series"][name], which)
            rows.append({
                "response": name, "peak": which, "unit": GAIN_UNITS[name],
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

    Parameters
    ----------
    road : RoadModel, optional
        Default: ISO 8608 class C at 20 m/s with the ISO noise gain.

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
        "(paper prints %g)." % (design_inertance("series"), PAPER_INERTANCE["series"],
                                design_inertance("parallel"), PAPER_INERTANCE["parallel"]),
    ]
    return "\n".join(lines + notes)


def paper_objective(layout):
    """J implied by the paper's own Table 4 for a layout (eq. 11 with its printed RMS values).

    Parameters
    ----------
    layout : {"series", "parallel"}

    Examples
    --------
    >>> round(paper_objective("series"), 4), round(paper_objective("parallel"), 2)
    (2.7935, 104.67)
    """
    ratios = np.array([PAPER_TABLE4[layout][n] / PAPER_TABLE4["passive"][n] for n in OUTPUTS])
    return float(UnifiedObjective.combine(ratios))


def optimization_tables(seed=0, progress=False, stall_generations=GA_STALL_GENERATIONS):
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
        our model), ``ga`` (an :class:`isd_control.OptimizationResult`), ``certificate``.

    Examples
    --------
    >>> t = optimization_tables(seed=0, stall_generations=20)
    >>> t["series"]["ga"].feasible, t["parallel"]["certificate"].feasible
    (True, False)
    """
    out = {}
    for layout in ("series", "parallel"):
        d = PAPER_DESIGNS[layout]
        J_ours = design_objective(layout)
        res = optimize(layout, seed=seed, progress=progress, stall_generations=stall_generations)
        out[layout] = {
            "paper": {"e": d["e"], "c": d["c"], "p": d["p"], "b_printed": PAPER_INERTANCE[layout],
                      "b_eq2": design_inertance(layout), "J_table4": paper_objective(layout),
                      "J_our_model": J_ours},
            "ga": res, "certificate": res.certificate}
    return out


def format_optimization_tables(tables):
    """Tables 2-3 as text: paper, paper's design in our model, our GA, certified.

    Parameters
    ----------
    tables : dict
        Output of :func:`optimization_tables`.

    Examples
    --------
    >>> text = format_optimization_tables(optimization_tables(stall_generations=10))
    >>> "certified (multi-start)" in text
    True
    """
    lines = [f"{'layout':9s} {'source':27s} {'e [m]':>8s} {'c [N s/m]':>10s} {'p [m]':>7s} "
             f"{'b [kg]':>8s} {'J':>9s}  feasible"]
    for layout, t in tables.items():
        p, ga, cert = t["paper"], t["ga"], t["certificate"]
        lines.append(f"{layout:9s} {'paper (printed)':27s} {p['e']:8.4g} {p['c']:10.5g} "
                     f"{p['p']:7.4g} {p['b_printed']:8.4g} {p['J_table4']:9.5g}  "
                     f"{'yes' if p['J_table4'] < PUNISHMENT else 'no'}  (J from Table 4)")
        lines.append(f"{'':9s} {'paper design, our model':27s} {p['e']:8.4g} {p['c']:10.5g} "
                     f"{p['p']:7.4g} {p['b_eq2']:8.4g} {p['J_our_model']:9.5g}  "
                     f"{'yes' if p['J_our_model'] < PUNISHMENT else 'no'}")
        x = ga.x
        lines.append(f"{'':9s} {'our GA (pymoo, seed %s)' % ga.seed:27s} {x['e']:8.4g} {x['c']:10.5g} "
                     f"{x['p']:7.4g} {x['b']:8.4g} {ga.objective:9.5g}  "
                     f"{'yes' if ga.feasible else 'no'}")
        if cert is not None:
            lines.append(f"{'':9s} {'certified (multi-start)':27s} {'':>8s} "
                         f"{cert.params['c']:10.5g} {'':>7s} {cert.params['b']:8.4g} "
                         f"{cert.objective:9.5g}  "
                         f"{'yes' if cert.feasible else 'no'}")
    lines += ["",
              "Only b enters the dynamics: every (e, p) on the curve b(e, p) = b is the same optimum.",
              f"J = BA/BA_p + SWS/SWS_p + DTL/DTL_p + {PUNISHMENT:g} if any ratio > 1 (eq. 11); "
              f"passive c = {PASSIVE_DAMPING:g}."]
    return "\n".join(lines)


