"""Bode gain plots of the three responses (the paper's Figures 7-9).

Compute and draw are kept apart: :func:`isd_control.frequency_response`
returns the data, the functions here draw it and return the matplotlib
objects for further styling. They work headless (Agg) and in a notebook.
"""

import numpy as np

from .errors import ParameterError, ParameterTypeError
from .frequency import GAIN_UNITS, frequency_response
from .paper import PAPER_DESIGNS
from .quarter_car import OUTPUTS

__all__ = ["gain_plot", "eccentricity_gain_plot", "EXTRA_ECCENTRICITIES", "TITLES"]

#: Axis titles of the three responses.
TITLES = {"body_acceleration": "Body acceleration", "suspension_working_space":
          "Suspension working space", "dynamic_tire_load": "Dynamic tire load"}

#: The two extra eccentricities [m] drawn beside the optimum. The paper shows two
#: but does not state them; these are our choice, above the series optimum.
EXTRA_ECCENTRICITIES = (0.07, 0.1)


def _designs(designs):
    if isinstance(designs, dict):
        designs = [(label, *spec) for label, spec in designs.items()]
    out = []
    for d in designs:
        if not isinstance(d, (tuple, list)) or len(d) not in (2, 3):
            raise ParameterTypeError("designs", d, "each design is (label, layout) or "
                                     "(label, layout, params)")
        label, layout, params = (tuple(d) + (None,))[:3]
        out.append((str(label), layout, params))
    if not out:
        raise ParameterError("designs", designs, "needs at least one design")
    return out


def gain_plot(designs, omega=None, *, hz=True, axes=None, responses=OUTPUTS, logy=False,
              **line_kwargs):
    """Gain of each response per unit road displacement, several designs overlaid.

    Parameters
    ----------
    designs : sequence of (label, layout[, params]) or dict label -> (layout, params)
        The designs to draw; layouts and params as for :func:`isd_control.h2_rms`.
    omega : array_like, optional
        Frequency grid, in Hz when `hz` (default 0.1-100 Hz, 1000 points) or rad/s.
    hz : bool
        Frequency axis (and `omega`) in Hz (default, as in the paper) or rad/s.
    axes : sequence of matplotlib Axes, optional
        One per response; new figure when omitted.
    responses : sequence of str
        Which of :data:`isd_control.OUTPUTS` to draw.
    logy : bool
        Logarithmic gain axis.
    **line_kwargs
        Passed to every ``Axes.plot`` call.

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of Axes
        One per response.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> fig, axes = gain_plot([("passive", "passive"), ("series", "series")])
    >>> len(axes), len(axes[0].lines)
    (3, 2)
    """
    import matplotlib.pyplot as plt
    designs = _designs(designs)
    for r in responses:
        if r not in OUTPUTS:
            raise ParameterError("responses", r, f"must be among {OUTPUTS}")
    if axes is None:
        fig, axes = plt.subplots(len(responses), 1, figsize=(7, 2.6 * len(responses)),
                                 sharex=True, squeeze=False)
        axes = axes[:, 0]
    else:
        axes = np.atleast_1d(np.asarray(axes, dtype=object))
        if axes.size != len(responses):
            raise ParameterError("axes", axes.size, f"needs {len(responses)} axes")
        fig = axes[0].figure
    for label, layout, params in designs:
        fr = frequency_response(layout, params, omega, hz=hz)
        x = fr.frequency_hz if hz else fr.omega
        for ax, name in zip(axes, responses):
            ax.plot(x, fr.gain[name], label=label, **line_kwargs)
    for ax, name in zip(axes, responses):
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        ax.set_ylabel(f"gain [{GAIN_UNITS[name]}]")
        ax.set_title(TITLES[name])
        ax.grid(True, which="both", alpha=0.3)
    axes[-1].set_xlabel("frequency [Hz]" if hz else "angular frequency [rad/s]")
    axes[0].legend(loc="best", fontsize="small")
    fig.tight_layout()
    return fig, axes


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
        As for :func:`gain_plot`.

    Returns
    -------
    fig, axes
        As for :func:`gain_plot`.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> fig, axes = eccentricity_gain_plot("series")
    >>> [line.get_label() for line in axes[0].lines]
    ['conventional', 'ISD, e = 0.046 m (optimum)', 'ISD, e = 0.07 m', 'ISD, e = 0.1 m']
    """
    if layout not in ("series", "parallel"):
        raise ParameterError("layout", layout, "must be 'series' or 'parallel'")
    design = {**dict(PAPER_DESIGNS[layout]), **dict(params or {})}
    designs = [("conventional", "passive", dict(PAPER_DESIGNS["passive"])),
               (f"ISD, e = {design['e']:g} m (optimum)", layout, design)]
    designs += [(f"ISD, e = {e:g} m", layout, {**design, "e": e}) for e in eccentricities]
    fig, axes = gain_plot(designs, omega, hz=hz, axes=axes)
    fig.suptitle(f"{layout} layout: gain per unit road displacement", fontsize="medium")
    fig.tight_layout()
    return fig, axes
