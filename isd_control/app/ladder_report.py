"""The ladder rendered: a table of the rungs (markdown or text) and its plot.

:func:`isd_control.optimization.ladder.ladder` computes the rungs; this module only
renders them (compute, then render).
"""

from ._report import md_table

__all__ = ["ladder_rows", "ladder_table", "ladder_plot"]

_COLS = ["name", "J", "ratio_body_acceleration", "ratio_suspension_working_space",
         "ratio_dynamic_tire_load", "force_rms", "mean_power", "rms_power", "route"]
_HEADERS = {"name": "suspension", "ratio_body_acceleration": "body acc. ratio",
            "ratio_suspension_working_space": "working space ratio",
            "ratio_dynamic_tire_load": "tire load ratio", "force_rms": "actuator force [N RMS]",
            "mean_power": "mean power [W]", "rms_power": "RMS power [W]"}


def ladder_rows(ladder):
    """The rungs as table rows: J with the semi-active rung's standard error and an
    infeasible rung marked, blank actuator cells for the passive rungs.

    Parameters
    ----------
    ladder : Ladder

    Returns
    -------
    list of dict

    Examples
    --------
    >>> import isd_control as isd
    >>> [r["J"] for r in ladder_rows(isd.ladder(kinds=("passive", "layout")))]
    ['3.0000', '2.8217', '104.6297 (infeasible: a ratio > 1, punished)']
    """
    rows = []
    for r in ladder.rungs:
        row = r.as_dict()
        J = f"{r.J:.4f}"
        if r.J_standard_error is not None:
            J += f" ± {r.J_standard_error:.4f}"
        if not r.feasible:
            J += " (infeasible: a ratio > 1, punished)"
        row["J"] = J
        for k in ("force_rms", "mean_power", "rms_power"):
            row[k] = "" if row[k] is None else f"{row[k]:.4g}"
        rows.append(row)
    return rows


def ladder_table(ladder, *, routes=True):
    """The ladder as a markdown table (one row per rung).

    Parameters
    ----------
    ladder : Ladder
    routes : bool
        With the column of the routes that gave each value.

    Returns
    -------
    str

    Examples
    --------
    >>> import isd_control as isd
    >>> print(ladder_table(isd.ladder(kinds=("passive",)), routes=False).splitlines()[2][:40])
    | passive (c = 1000 N s/m) | 3.0000 | 1.0
    """
    cols = _COLS if routes else _COLS[:-1]
    return md_table(ladder_rows(ladder), cols, {c: ".4f" for c in _COLS[2:5]}, _HEADERS)


def ladder_plot(ladder, ax=None):
    """J of each rung as horizontal bars, the passive car's at 3 marked (a punished rung
    drawn at the plot's edge, hatched).

    Parameters
    ----------
    ladder : Ladder
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    fig, ax

    Examples
    --------
    >>> import isd_control as isd
    >>> fig, ax = ladder_plot(isd.ladder(kinds=("passive", "layout")))
    >>> len(ax.patches)
    3
    """
    import matplotlib.pyplot as plt
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 0.45 * len(ladder.rungs) + 1.2))
    else:
        fig = ax.figure
    feasible = [r.J for r in ladder.rungs if r.feasible]
    top = max(feasible) * 1.05 if feasible else 1.0
    names = [r.name for r in ladder.rungs]
    for i, r in enumerate(ladder.rungs):
        ax.barh(i, min(r.J, top), color="0.8" if not r.feasible else "C0",
                hatch="//" if not r.feasible else None,
                xerr=r.J_standard_error, capsize=3 if r.J_standard_error else 0)
    ax.set_yticks(range(len(names)), names)
    ax.invert_yaxis()
    ax.set_xlim(0, top)
    ax.set_xlabel(f"J ({ladder.goal})")
    fig.tight_layout()
    return fig, ax
