"""The paper's figures: time responses (4-6), eccentricity gain plots (7-9), section 5 (10-16).

Each function draws data computed elsewhere (or computes it on request) and
returns the matplotlib objects.
"""

from ..app.plotting import TITLES, UNITS, gain_plot, sweep_plot
from ..errors import ParameterError, check_flag
from ..models.quarter_car import OUTPUTS
from ..numerics.frequency import GAIN_UNITS
from ..numerics.timedomain import simulate
from ..paper_data import PAPER_DESIGNS, PUNISHMENT

__all__ = ["EXTRA_ECCENTRICITIES", "eccentricity_gain_plot", "paper_time_simulation",
           "paper_time_figures", "gain_figure", "section5_figure"]

#: The two extra eccentricities [m] drawn beside the optimum. The paper shows two
#: but does not state them; these are our choice, above the series optimum.
EXTRA_ECCENTRICITIES = (0.07, 0.1)


def eccentricity_gain_plot(layout="series", eccentricities=EXTRA_ECCENTRICITIES, params=None,
                           omega=None, *, hz=True, axes=None):
    """The paper's Figures 7-9: conventional, optimized ISD, and two other eccentricities.

    Parameters
    ----------
    layout : {"series", "parallel"}
        The ISD layout; its other parameters are the paper's optimum (Table 2 or 3)
        unless `params` overrides them.
    eccentricities : sequence of float
        Extra flywheel eccentricities [m] (the paper does not state its two;
        default :data:`EXTRA_ECCENTRICITIES`).
    params : mapping, optional
        Overrides of the ISD design.
    omega, hz, axes
        As for :func:`isd_control.gain_plot`.

    Returns
    -------
    fig, axes
        As for :func:`isd_control.gain_plot`.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> fig, axes = eccentricity_gain_plot("series")
    >>> [line.get_label() for line in axes[0].lines]
    ['conventional', 'ISD, e = 0.046 m (optimum)', 'ISD, e = 0.07 m', 'ISD, e = 0.1 m']
    """
    hz = check_flag("hz", hz)
    if layout not in ("series", "parallel"):
        raise ParameterError("layout", layout, "must be 'series' or 'parallel'")
    design = {**dict(PAPER_DESIGNS[layout]), **dict(params or {})}
    designs = [("conventional", "passive", dict(PAPER_DESIGNS["passive"])),
               (f"ISD, e = {design['e']:g} m{_design_note(layout, design)}", layout, design)]
    designs += [(f"ISD, e = {e:g} m", layout, {**design, "e": e}) for e in eccentricities]
    fig, axes = gain_plot(designs, omega, hz=hz, axes=axes)
    fig.suptitle(f"{layout} layout: gain per unit road displacement", fontsize="medium")
    fig.tight_layout()
    return fig, axes


def _design_note(layout, design):
    """How the paper's design is labelled: its optimum only where it is feasible (the
    parallel layout's Table 3 design is not better than passive: a punished point)."""
    from .tables import design_objective
    if dict(design) != dict(PAPER_DESIGNS[layout]):
        return ""
    table = "Table 2" if layout == "series" else "Table 3"
    if design_objective(layout) < PUNISHMENT:
        return " (optimum)"
    return f" ({table} design, infeasible)"


def paper_time_simulation(duration=10.0, dt=0.005, *, seed=0, road=None):
    """The three paper designs simulated on one road realization (data of Figures 4-6).

    Parameters
    ----------
    duration : float
        Record length [s].
    dt : float
        Sample interval [s].
    seed : int
        Seed of the road realization.
    road : RoadModel, optional

    Returns
    -------
    Simulation
        Labels ``"conventional"``, ``"series ISD"``, ``"parallel ISD"``.

    Examples
    --------
    >>> paper_time_simulation(duration=5.0).labels
    ['conventional', 'series ISD', 'parallel ISD']
    """
    designs = [("conventional", "passive", dict(PAPER_DESIGNS["passive"])),
               ("series ISD", "series", dict(PAPER_DESIGNS["series"])),
               ("parallel ISD", "parallel", dict(PAPER_DESIGNS["parallel"]))]
    return simulate(designs, road, duration, dt, seed=seed)


def paper_time_figures(duration=10.0, dt=0.005, *, seed=0, road=None, sim=None):
    """The paper's Figures 4-6: time responses, (a) passive vs series, (b) passive vs parallel.

    All three designs (Tables 2-3, passive c = 1000 N s/m) run on the same
    road realization.

    Parameters
    ----------
    duration : float
        Record length [s].
    dt : float
        Sample interval [s].
    seed : int
        Seed of the road realization.
    road : RoadModel, optional
    sim : Simulation, optional
        A result of :func:`paper_time_simulation` to draw (then the other
        arguments are not used).

    Returns
    -------
    dict
        ``{"figure_4": (fig, axes), "figure_5": ..., "figure_6": ...}`` for body
        acceleration, working space and tire load; ``axes`` has panels (a), (b).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> figs = paper_time_figures(duration=5.0)
    >>> sorted(figs)
    ['figure_4', 'figure_5', 'figure_6']
    """
    import matplotlib.pyplot as plt
    if sim is None:
        sim = paper_time_simulation(duration, dt, seed=seed, road=road)
    out = {}
    for num, name in zip((4, 5, 6), OUTPUTS):
        fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
        for ax, other, tag in zip(axes, ("series ISD", "parallel ISD"), ("(a)", "(b)")):
            for lab in ("conventional", other):
                ax.plot(sim.t, sim.outputs[lab][name], label=lab, lw=0.8)
            ax.set_title(f"{tag} conventional vs {other}", fontsize="small")
            ax.set_ylabel(f"{TITLES[name].lower()} [{UNITS[name]}]", fontsize="small")
            ax.grid(True, alpha=0.3)
            ax.legend(loc="upper right", fontsize="small")
        axes[-1].set_xlabel("time [s]")
        fig.suptitle(f"Figure {num}: {TITLES[name].lower()} in the time domain", fontsize="medium")
        fig.tight_layout()
        out[f"figure_{num}"] = (fig, axes)
    return out


def gain_figure(response, eccentricities=EXTRA_ECCENTRICITIES, omega=None):
    """One of Figures 7-9: the gain of `response`, (a) series and (b) parallel layout.

    Each panel: the conventional car, the paper's ISD optimum and the ISD
    layout at the extra eccentricities.

    Parameters
    ----------
    response : str
        One of :data:`isd_control.OUTPUTS` (7: body acceleration, 8: working
        space, 9: tire load).
    eccentricities : sequence of float
        Extra eccentricities [m].
    omega : array_like, optional
        Frequency grid [Hz].

    Returns
    -------
    fig, axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> fig, axes = gain_figure("body_acceleration")
    >>> len(axes), len(axes[1].lines)
    (2, 4)
    """
    import matplotlib.pyplot as plt
    if response not in OUTPUTS:
        raise ParameterError("response", response, f"must be one of {OUTPUTS}")
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    for ax, layout, tag in zip(axes, ("series", "parallel"), ("(a)", "(b)")):
        design = dict(PAPER_DESIGNS[layout])
        designs = [("conventional", "passive", dict(PAPER_DESIGNS["passive"])),
                   (f"ISD e = {design['e']:g} m{_design_note(layout, design)}", layout, design)]
        designs += [(f"ISD e = {e:g} m", layout, {**design, "e": e}) for e in eccentricities]
        gain_plot(designs, omega, axes=[ax], responses=[response])
        ax.set_title(f"{tag} {layout} layout: {TITLES[response].lower()} "
                     f"[{GAIN_UNITS[response]}]", fontsize="small")
    fig.tight_layout()
    return fig, axes


def section5_figure(result, name):
    """One of Figures 10-16: a section 5 sweep as a surface, the paper's design marked.

    Parameters
    ----------
    result : SweepResult
        From :func:`isd_control.paper.section5_study`.
    name : str
        ``"b"`` (Figure 10) or one of :data:`isd_control.OUTPUTS`.

    Returns
    -------
    fig, ax

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from isd_control.paper import section5_study
    >>> fig, ax = section5_figure(section5_study("series", n=6), "b")
    """
    d = PAPER_DESIGNS[result.layout]
    note = _design_note(result.layout, d).strip(" ()")
    return sweep_plot(result, name, kind="surface",
                      mark={"e": d["e"], "p": d["p"], "label": f"paper design ({note})"})
