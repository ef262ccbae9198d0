"""``isd-control atlas``: the structure atlas computed, then written as a report folder.

:func:`atlas_summary` turns an :class:`isd_control.optimization.atlas.Atlas` into the report's
findings as data (which structures beat the paper's series layout, by how much in J
and in each RMS value, and which structure really makes each optimum);
:func:`write_atlas_report` renders the atlas into a folder (``report.md``,
``atlas.csv``/``.json``, ``beats_series.csv``/``.json``, the ranking chart, the
schematics of the best networks, ``manifest.json``), built beside the target and
swapped in whole (as ``reproduce``).
"""

import os

import numpy as np

from ..networks.network import Spring, parallel
from ..models.quarter_car import DEFAULT_VEHICLE, OUTPUTS
from ..networks.synthesis import realize
from ._report import check_report_folder, md_table, write_report_folder

__all__ = ["atlas_summary", "write_atlas_report", "atlas_report", "bound_rows"]

_SHORT = {"body_acceleration": "BA", "suspension_working_space": "SWS",
          "dynamic_tire_load": "DTL"}


def _outputs(result):
    """The outputs the atlas's ratios stand for (the quarter car's three, or a vehicle's
    goal outputs)."""
    for e in result.entries:
        return tuple(e.ratios)
    return OUTPUTS


def _short(k):
    return _SHORT.get(k, k)


def atlas_summary(result):
    """The findings of an atlas, as data.

    Parameters
    ----------
    result : Atlas

    Returns
    -------
    dict
        ``series``: the series layout's entry (None below 2 elements); ``beats_series``: rows (dicts) of every
        feasible structure with a lower J, with ``dJ``, the change of each RMS value
        in percent, and the ``effective`` structure (its reduction or group leader);
        ``distinct``: the distinct effective structures among them, best first, each with
        its own optimum and the elements it has beyond the series layout's b and c;
        ``agreement``: the paper layouts in the atlas against the paper-layout
        optimizer; ``control_error``: the largest relative difference to the
        reference route over all finite optima.

    Examples
    --------
    >>> import isd_control as isd
    >>> s = atlas_summary(isd.atlas(2))
    >>> s["series"].name, len(s["agreement"])
    ('k ∥ (b — c)', 2)
    """
    paper = result.paper_layouts
    series = paper.get("series")
    names = {e.name for e in result.entries}

    def row_of(e, effective):
        row = {"name": e.name, "effective": effective, "n_elements": e.n_elements,
               "J": e.objective, "dJ": e.objective - series.objective,
               "dJ_percent": 100 * (e.objective / series.objective - 1)}
        for k in _outputs(result):
            row[f"d{_short(k)}_percent"] = 100 * (e.rms[k] / series.rms[k] - 1)
        row["params"] = "; ".join(f"{k} = {v:.5g}" for k, v in e.params.items())
        kinds = list(e.structure.kinds.values())
        extra = {"k": kinds.count("k"), "c": kinds.count("c") - 1, "b": kinds.count("b") - 1}
        words = {"k": "spring", "c": "damper", "b": "inerter"}
        row["beyond_series"] = ", ".join(
            f"{'+' if n > 0 else ''}{n} {words[k]}{'s' if abs(n) > 1 else ''}"
            for k, n in extra.items() if n) or "same elements, other arrangement"
        return row

    rows = [row_of(e, e.effective)
            for e in (result.better_than(series.name) if series is not None else [])]
    distinct = []
    for r in rows:
        if r["effective"] not in [d["effective"] for d in distinct]:
            own = r["effective"]
            # the effective structure's own optimum, where the atlas holds it
            distinct.append(row_of(result[own], own) if own in names else r)
    agreement = []
    for lay in ("series", "parallel"):
        if lay not in paper or lay not in result.paper_route:     # (a vehicle atlas: none)
            continue
        e, ref = paper[lay], result.paper_route[lay]
        agreement.append({"layout": lay, "structure": e.name, "atlas_J": e.objective,
                          "paper_route_J": ref["J"], "difference": e.objective - ref["J"],
                          "atlas_feasible": e.feasible, "paper_route_feasible": ref["feasible"]})
    errors = [e.control_error for e in result.entries if np.isfinite(e.objective)]
    return {"series": series, "beats_series": rows, "distinct": distinct,
            "agreement": agreement, "control_error": max(errors) if errors else 0.0}


def _networks_figure(result, names):
    import matplotlib.pyplot as plt

    from .schematic import network_plot
    fig, axes = plt.subplots(1, len(names), figsize=(2.3 * len(names), 4.2), squeeze=False)
    for ax, name in zip(axes[0], names):
        e = result[name]
        network_plot(e.structure.strut, ax, title=f"{name}\nJ = {e.objective:.4f}")
    fig.tight_layout()
    return fig


def bound_rows(result, bounds, realizations=None):
    """Each positive-real bound beside the atlas's best structure of at most its degree.

    Parameters
    ----------
    result : Atlas
    bounds : sequence of PositiveRealBound
        From :func:`isd_control.optimize_positive_real` with the atlas's objective.
    realizations : sequence of Realization, optional
        Their networks (:func:`isd_control.realize`), if already built.

    Returns
    -------
    list of dict
        Per bound: ``degree``, ``bound_J``, ``structure`` (the best feasible atlas structure
        whose X has degree <= the bound's), ``structure_J``, ``gap_percent`` (how much
        higher the structure's J is), the bound's ratios, ``realized`` (method and element
        count of its realization).

    Examples
    --------
    >>> import isd_control as isd
    >>> rows = bound_rows(isd.atlas(2), [isd.optimize_positive_real(degree=1, b_max=0.0, maxiter=40, starts=2)])
    >>> rows[0]["structure"], abs(rows[0]["gap_percent"]) < 1e-6
    ('k ∥ (b — c)', True)
    """
    rows = []
    reals = realizations if realizations is not None else [realize(b.Z) for b in bounds]
    for b, real in zip(bounds, reals):
        cands = [e for e in result.entries if e.feasible and e.structure.degree <= b.degree]
        best = min(cands, key=lambda e: e.objective) if cands else None
        rows.append({
            "degree": b.degree, "bound_J": b.objective, "bound_feasible": b.feasible,
            "structure": None if best is None else best.name,
            "structure_J": None if best is None else best.objective,
            "gap_percent": None if best is None else 100.0 * (best.objective / b.objective - 1),
            **{f"ratio_{k}": v for k, v in b.ratios.items()},
            "inertance_at_infinity": b.inertance,
            "realized": f"{real.method}, {real.n_elements} elements",
            "network": str(real.network)})
    return rows


def _bound_figure(result, bounds, rows, reals):
    import matplotlib.pyplot as plt

    from .schematic import network_plot
    w = 2 * np.pi * np.logspace(-1, 2, 400)
    fig, axes = plt.subplots(2, 1 + len(bounds), figsize=(4.2 + 2.6 * len(bounds), 6.4),
                             squeeze=False, gridspec_kw={"width_ratios": [3] + [2] * len(bounds)})
    mag, ph = axes[0][0], axes[1][0]
    k = DEFAULT_VEHICLE["k"]
    for b, row in zip(bounds, rows):
        Y = np.array([complex(b.admittance(1j * x)) for x in w])
        mag.loglog(w / (2 * np.pi), np.abs(Y), label=f"PR bound, degree {b.degree}")
        ph.semilogx(w / (2 * np.pi), np.degrees(np.angle(Y)))
    shown = {r["structure"] for r in rows if r["structure"]}
    for name in sorted(shown):
        e = result[name]
        Ys = e.structure.strut.admittance({"k": k, **e.params})
        Y = np.array([complex(Ys(1j * x)) for x in w])
        mag.loglog(w / (2 * np.pi), np.abs(Y), "--", label=f"atlas: {name}")
        ph.semilogx(w / (2 * np.pi), np.degrees(np.angle(Y)), "--")
    mag.set_ylabel("|Y| [N s/m]")
    ph.set_ylabel("phase of Y [deg]")
    ph.set_xlabel("frequency [Hz]")
    mag.legend(fontsize=7)
    for j, (b, real) in enumerate(zip(bounds, reals)):
        network_plot(parallel(Spring(k), real.network), axes[0][1 + j],
                     title=f"degree {b.degree}, realized")
        axes[1][1 + j].axis("off")
    fig.tight_layout()
    return fig


def _render(result, F, version, top, bounds=()):
    from .plotting import atlas_plot
    s = result.settings
    summ = atlas_summary(result)
    series = summ["series"]
    F.figure("ranking", atlas_plot(result, top=top)[0])
    best = [d["effective"] for d in summ["distinct"]][:top - 1]
    if not best:
        best = [e.name for e in result.entries if e.feasible][:1]
    shown = best + ([series.name] if series is not None and series.name not in best else [])
    F.figure("networks", _networks_figure(result, shown or [result.entries[0].name]))
    table = [e.as_row() for e in result.entries]
    F.table("atlas", table)
    if summ["beats_series"]:
        F.table("beats_series", summ["beats_series"])
    if summ["agreement"]:
        F.table("agreement", summ["agreement"])
    vehicle = s.get("vehicle")
    outputs = _outputs(result)
    where = (f" on the {s['axles']} strut{'s' if s['axles'] == 'both' else ''} of the "
             f"{vehicle}" if vehicle else "")
    md = [f"# Structure atlas: every strut k ∥ X with X of 1 to {s['max_elements']} "
          f"elements{where}",
          "", f"isd_control {version}. Objective: {s['objective']}"
          + ((f", body acceleration ISO 2631-1 weighted {s['weighting']} (at the strut, no seat "
              f"model)" if not vehicle else ", the accelerations ISO 2631-1 weighted")
             if s.get("weighting") else "") + ". "
          + f"{s['structures']} structures (at most {s['max_inerters']} inerter(s)), seed "
          f"{s['seed']}, {s['wall_time_s']:.1f} s on {s['workers']} worker(s).",
          "", "Bounds: " + ", ".join(f"{k} in [{lo:g}, {hi:g}]" for k, (lo, hi) in
                                     s["bounds"].items()) + " (SI units; b from the eccentric "
          "inerter's e and p by eq. 2). Each structure is optimized by differential "
          "evolution and certified by a batched multi-start local search; J and the RMS "
          "values are those of the better of the two; `gap` is global minus certified.", ""]
    md += ["## The answer", ""]
    if series is None:
        md += ["The paper's layouts have two elements besides k: this atlas (1 element) "
               "does not hold them; run it with at least 2 elements to compare.", ""]
    elif summ["beats_series"]:
        b = summ["distinct"][0]
        changes = ", ".join(f"{k.replace('_', ' ')} {b[f'd{_short(k)}_percent']:+.2f} %"
                            for k in outputs)
        md += [f"{len(summ['beats_series'])} structure(s) beat the paper's series layout "
               f"`{series.name}` (J = {series.objective:.5f}) within the same device bounds; "
               f"they come down to {len(summ['distinct'])} distinct structure(s). The best, "
               f"`{b['effective']}`, reaches J = {b['J']:.5f} ({b['dJ_percent']:+.2f} %): "
               f"{changes} against the series layout's optimum.", ""]
        cols = [f"d{_short(k)}_percent" for k in outputs]
        md += [md_table(summ["distinct"], ["effective", "n_elements", "J", "dJ_percent"] + cols
                        + ["beyond_series", "params"],
                        {"J": ".5f", "dJ_percent": "+.2f", **dict.fromkeys(cols, "+.2f")}), ""]
        md += ["Which elements make the difference: each row is the *effective* structure of "
               "its optimum. A structure whose optimum sets a damper or inerter to 0 (an open "
               "circuit, exact) or pushes a spring to its upper bound (nearly rigid, claimed "
               "only where the smaller structure does as well) reduces to the smaller one; "
               "structures with coinciding optima (J, RMS values and strut admittance) are "
               "grouped under their smallest member. All of them: `beats_series.csv`.", ""]
    else:
        md += [f"No structure beats the paper's series layout `{series.name}` "
               f"(J = {series.objective:.5f}) within these bounds.", ""]
    md += ["A large `gap` means the global search missed a feasible set that the "
           "certificate found: for `k ∥ c` it is the single damping c = 1000 N s/m, where "
           "every ratio is 1.", ""] if any(e.gap > 1 for e in result.entries) else []
    md += ["## Both routes agree", ""]
    if summ["agreement"]:
        md += ["The paper's layouts in the atlas against the paper-layout optimizer (its own "
               "variables e, c, p; certified):", "",
               md_table(summ["agreement"], ["layout", "structure", "atlas_J", "paper_route_J",
                                            "difference", "atlas_feasible",
                                            "paper_route_feasible"],
                        {"atlas_J": ".10g", "paper_route_J": ".10g", "difference": ".2e"}), ""]
    md += ["Every finite optimum was re-evaluated through python-control (`method=\"control\"`"
           + (", or the 60-digit exact route where python-control cannot solve the design"
              if not vehicle else ": `control.lyap` on the vehicle's realization")
           + f"): largest relative difference {summ['control_error']:.1e} (the reliability "
           f"work documents 1e-8 for the control route).", ""]
    ratio_cols = [f"ratio_{k}" for k in outputs]
    md += ["## Ranking", "", "![ranking](ranking.png)", "", "![networks](networks.png)", "",
           md_table(table, ["name", "J", "feasible"] + ratio_cols
                    + ["params", "gap", "reduces_to", "group_leader"],
                    {"J": ".5f", **dict.fromkeys(ratio_cols, ".4f"), "gap": ".1e"}), ""]
    if any(not np.isfinite(e.objective) for e in result.entries):
        md += ["Structures without a damper are lossless (the tire is undamped too): every RMS "
               "value is unbounded, J = inf, for any parameters.", ""]
    if bounds:
        reals = [realize(b.Z) for b in bounds]
        rows = bound_rows(result, bounds, reals)
        F.table("bound", rows)
        F.figure("bound", _bound_figure(result, bounds, rows, reals))
        md += ["## The positive-real bound", "",
               "The best strut k/s + Z(s) over *every* positive-real Z of McMillan degree n "
               "(`optimize_positive_real`, the same objective): no network whose X has degree "
               "<= n beats it. Beside each bound, the atlas's best feasible structure of at most "
               "that degree, and how far above the bound it is:", "",
               md_table(rows, ["degree", "bound_J", "structure", "structure_J", "gap_percent",
                               "ratio_body_acceleration", "ratio_suspension_working_space",
                               "ratio_dynamic_tire_load", "realized"],
                        {"bound_J": ".6f", "structure_J": ".6f", "gap_percent": "+.3f",
                         "ratio_body_acceleration": ".4f", "ratio_suspension_working_space": ".4f",
                         "ratio_dynamic_tire_load": ".4f"}), "",
               "Each optimum is realized as springs, dampers and inerters (`realize`; the "
               "network in `bound.csv`). The optimal admittance's Bode magnitude and phase "
               "against the best structure's, and the realized networks:", "",
               "![bound](bound.png)", ""]
    names = sorted(F.files) + ["report.md", "manifest.json"]
    md += ["## Files", ""] + [f"* `{f}`" for f in names] + [""]
    F.write("report.md", "\n".join(md).encode())
    F.manifest({"generator": "isd_control atlas", "version": version,
                "settings": {k: v for k, v in s.items() if k not in ("wall_time_s", "workers")}})


def write_atlas_report(result, out, *, top=8, bounds=()):
    """Render an atlas into the folder `out`, replacing it whole.

    Parameters
    ----------
    result : Atlas
    out : str or path
        Report folder: created, or replaced if it holds a previous report.
    top : int
        Structures drawn in the ranking chart and the schematics.
    bounds : sequence of PositiveRealBound
        Positive-real bounds for the same objective (:func:`isd_control.optimize_positive_real`):
        a section compares each with the atlas's best structure of its degree.

    Returns
    -------
    str
        Path of ``report.md``.

    Examples
    --------
    >>> import isd_control as isd, tempfile, os
    >>> path = write_atlas_report(isd.atlas(1), os.path.join(tempfile.mkdtemp(), "atlas"))
    >>> os.path.basename(path)
    'report.md'
    """
    from .._version import __version__
    out = write_report_folder(out, lambda F: _render(result, F, __version__, int(top), tuple(bounds)))
    return os.path.join(out, "report.md")


def atlas_report(out, max_elements=4, *, bound_degrees=(), bound_search=None, **kwargs):
    """Compute the atlas (:func:`isd_control.atlas`) and write its report into `out`.

    The folder is checked before any computing.

    Parameters
    ----------
    out : str or path
    max_elements : int
    bound_degrees : sequence of int
        Degrees of positive-real bounds to compute for the same objective and add to the
        report (:func:`isd_control.optimize_positive_real`, with the atlas's seed).
    bound_search : mapping, optional
        Further keywords of the bounds' search (``maxiter``, ``popsize``, ``starts``, ``b_max``).
    **kwargs
        Passed to :func:`isd_control.atlas`.

    Returns
    -------
    Atlas, str
        The atlas and the path of ``report.md``.

    Examples
    --------
    >>> import tempfile, os
    >>> result, path = atlas_report(os.path.join(tempfile.mkdtemp(), "atlas"), max_elements=1)
    >>> result.settings["structures"], os.path.basename(path)
    (2, 'report.md')
    """
    from ..errors import ParameterError, check_count
    from ..optimization.atlas import atlas
    from ..optimization.bound import optimize_positive_real
    check_report_folder(out)
    degrees = [check_count("bound_degrees", d, 1) for d in bound_degrees]
    if degrees and kwargs.get("limits"):
        raise ParameterError("bound_degrees", tuple(bound_degrees), "cannot be given with load "
                             "limits: the positive-real bound does not take limits= yet")
    if degrees and kwargs.get("vehicle") is not None:
        raise ParameterError("bound_degrees", tuple(bound_degrees), "cannot be given with "
                             "vehicle=: the positive-real bound is the quarter car's")
    result = atlas(max_elements, **kwargs)
    same = {k: kwargs[k] for k in ("objective", "params", "road", "seed", "weighting", "progress")
            if k in kwargs}
    if "params" in same:
        same["params"] = {k: v for k, v in (same["params"] or {}).items() if k in DEFAULT_VEHICLE}
    from ..errors import check_mapping
    extra = check_mapping("bound_search", bound_search)
    # each bound starts from the atlas's own optima: never above a structure it holds
    bounds = [optimize_positive_real(degree=d, **{"atlas": result, **same, **extra})
              for d in degrees]
    return result, write_atlas_report(result, out, bounds=bounds)
