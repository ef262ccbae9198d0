"""An interactive explorer of any layout in a notebook: sliders, live RMS values, gain plots.

:func:`explore` builds an ipywidgets app over a layout's design space (one slider per
design variable, logarithmic where the range spans a decade), showing on every move the
RMS values, their ratios to the passive vehicle, the objective J and feasibility (eq. 11 by
default, any :class:`isd_control.Goal`), the ISO 2631-1 weighted body acceleration a_w when
asked, and the gains against the passive vehicle. The computation is apart from the
widgets: :func:`explorer_state` returns the read-outs as data (the widgets show exactly
that), :func:`explorer_gains` the curves.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, check_choice, check_mapping
from ..models.inerter import inertance
from ..models.layouts import as_vehicle
from ..networks.network import Damper, Inerter, Spring
from ..numerics.frequency import frequency_response
from ..numerics.h2 import h2_rms
from ..optimization.atlas import DEFAULT_ATLAS_BOUNDS
from ..optimization.objective import UnifiedObjective

__all__ = ["explore", "Explorer", "ExplorerState", "explorer_state", "explorer_gains",
           "default_variables"]

#: The frequencies of the explorer's gain plots [Hz].
FREQUENCIES_HZ = np.geomspace(0.3, 30.0, 240)


def default_variables(layout, by="geometry"):
    """The ranges an explorer (or an optimization) of a layout starts from.

    The paper's layouts (a damper ``c`` and one eccentric inerter) take the paper's
    [e, c, p] bounds; any other strut its own elements but the main spring ``k`` (part of
    the vehicle), by kind: springs and dampers over the atlas's ranges
    (:data:`isd_control.optimization.atlas.DEFAULT_ATLAS_BOUNDS`), an eccentric inerter by
    its geometry e and p, any other inerter over the inertances the paper's geometry
    reaches. A vehicle of several struts (the half car) varies the names its struts share,
    tied (one value for both axles).

    Parameters
    ----------
    layout : str, Network or Vehicle
    by : {"geometry", "inertance"}
        An eccentric inerter by its geometry e, p [m], or by its inertance b [kg] over the
        range that geometry reaches.

    Returns
    -------
    dict
        Name -> (lower, upper) in SI units.

    Examples
    --------
    >>> default_variables("series")
    {'e': (0.0, 0.1), 'c': (0.0, 4000.0), 'p': (0.005, 0.03)}
    >>> default_variables("series", by="inertance")
    {'b': (87.72981689857211, 9474.820225045787), 'c': (0.0, 4000.0)}
    >>> default_variables("passive")
    {'c': (0.0, 4000.0)}
    """
    car = as_vehicle(layout)
    check_choice("by", by, ("geometry", "inertance"))
    # eq. (2) at the corners of the paper's geometry bounds (Table 1 flywheel)
    (e_lo, e_hi), (p_lo, p_hi) = DEFAULT_ATLAS_BOUNDS["e"], DEFAULT_ATLAS_BOUNDS["p"]
    b_range = (inertance(e_lo, p_hi), inertance(e_hi, p_lo))
    kinds = {Spring: "k", Damper: "c", Inerter: "b"}
    out = {}
    for prefix, qc in car.struts:
        for el in qc.strut.elements():
            name = el.symbol
            if name is None or name == "k" or name in out:
                continue
            kind = kinds[type(el)]
            if kind == "b" and name in qc.eccentric and len(car.struts) == 1 and \
                    by == "geometry":
                e_key, p_key = qc.geometry[name][:2]
                out[e_key], out[p_key] = DEFAULT_ATLAS_BOUNDS["e"], DEFAULT_ATLAS_BOUNDS["p"]
            else:
                out[name] = tuple(float(x) for x in (b_range if kind == "b"
                                                     else DEFAULT_ATLAS_BOUNDS[kind]))
    if len(car.struts) == 1 and set(out) >= {"e", "c", "p"} and len(out) == 3:
        out = {"e": out["e"], "c": out["c"], "p": out["p"]}       # the paper's order
    return out


@dataclass(frozen=True)
class ExplorerState:
    """What an explorer shows for one design.

    Attributes
    ----------
    design : dict
        The design variables' values [SI units].
    rms : dict
        Output -> RMS value (:func:`isd_control.h2_rms` at the design).
    ratios : dict
        Goal output -> RMS over the passive vehicle's.
    objective : float
        J of the explorer's goal (inf where unbounded).
    feasible : bool
    weighted : float or None
        The ISO 2631-1 weighted body acceleration a_w [m/s²] when a weighting was asked.
    """

    design: dict
    rms: dict
    ratios: dict
    objective: float
    feasible: bool
    weighted: object = None


def explorer_state(objective, design, weighting=None):
    """The read-outs of an explorer at `design`.

    Parameters
    ----------
    objective : UnifiedObjective
        Its vehicle, fixed parameters, road and goal.
    design : mapping
        Values of the objective's design variables.
    weighting : {None, "Wk", "Wd", "We"}
        Also the weighted body acceleration a_w (the quarter car).

    Returns
    -------
    ExplorerState

    Examples
    --------
    >>> obj = UnifiedObjective("series")
    >>> s = explorer_state(obj, {"e": 0.046, "c": 1317.0, "p": 0.015}, weighting="Wk")
    >>> round(s.rms["body_acceleration"], 4), round(s.objective, 4), s.feasible
    (1.3067, 2.8217, True)
    """
    design = {k: float(v) for k, v in check_mapping("design", design).items()}
    car = objective.layout
    params = {**objective.params, **design}
    rms = h2_rms(car, params, objective.road)
    judged = objective.assess(params=design)
    weighted = None
    if weighting is not None:
        weighted = float(h2_rms(car, params, objective.road, weighting=weighting).body_acceleration)
    return ExplorerState(design, {k: float(v) for k, v in rms.as_dict().items()},
                         dict(zip(objective.outputs, map(float, np.ravel(judged.ratios)))),
                         float(judged.J), bool(judged.feasible), weighted)


def explorer_gains(objective, design, frequency_hz=FREQUENCIES_HZ):
    """Gains per unit road displacement of the design and of the passive vehicle.

    Parameters
    ----------
    objective : UnifiedObjective
    design : mapping
    frequency_hz : array_like
        [Hz].

    Returns
    -------
    dict
        Output -> (design's gains, passive gains), for the first three goal outputs.
    """
    car = objective.layout
    passive, passive_params = car.passive_counterpart(objective.params)
    params = {**objective.params, **{k: float(v) for k, v in design.items()}}
    g = _gains(car, params, frequency_hz)
    p = _gains(as_vehicle(passive), passive_params, frequency_hz)
    return {k: (g[k], p[k]) for k in car.goal_outputs[:3]}


def _gains(car, params, frequency_hz):
    """Output -> gain per unit road displacement of one vehicle at `frequency_hz` [Hz]."""
    return frequency_response(car, params, np.asarray(frequency_hz, dtype=float), hz=True).gain


def _widgets():
    try:
        import ipywidgets
    except ImportError:
        raise ModuleNotFoundError("explore needs ipywidgets (and a notebook): "
                                  "pip install 'isd_control[notebook]'") from None
    return ipywidgets


class Explorer:
    """The widgets of :func:`explore` (displayed as its ``widget``).

    Parameters
    ----------
    objective : UnifiedObjective
        The vehicle, its fixed parameters, the road, the goal and the design space (one
        slider per variable).
    start : mapping, optional
        Starting values of the sliders (default the middle of each range, geometric where
        logarithmic).
    weighting : {None, "Wk", "Wd", "We"}
        Also show the weighted body acceleration a_w.
    plot : bool
        Draw the gains against the passive vehicle.

    Attributes
    ----------
    objective : UnifiedObjective
    sliders : dict
        Design variable -> its slider.
    state : ExplorerState
        The read-outs at the sliders' values (updated on every move).
    readout : ipywidgets.HTML
    design_text : ipywidgets.Text
        The current design as a Python dict (filled by the copy button).
    widget : ipywidgets.VBox

    Examples
    --------
    >>> ex = Explorer(UnifiedObjective("passive", variables={"c": (100.0, 4000.0)}), plot=False)
    >>> type(ex.sliders["c"]).__name__, ex.sliders["c"].value == (100.0 * 4000.0) ** 0.5
    ('FloatLogSlider', True)
    >>> ex.state.rms == h2_rms("passive", {"c": ex.sliders["c"].value}).as_dict()
    True
    """

    def __init__(self, objective, *, start=None, weighting=None, plot=True):
        w = _widgets()
        self.objective, self.weighting = objective, weighting
        self.sliders = {}
        start = dict(start or {})
        for v in objective.space.variables:
            mid = float(np.sqrt(v.lower * v.upper)) if v.log else 0.5 * (v.lower + v.upper)
            first = float(start.get(v.name, mid))
            if v.log:
                s = w.FloatLogSlider(value=first, base=10, min=np.log10(v.lower),
                                     max=np.log10(v.upper), step=0.01, description=v.name,
                                     continuous_update=True, readout_format=".4g")
            else:
                s = w.FloatSlider(value=first, min=v.lower, max=v.upper,
                                  step=(v.upper - v.lower) / 400, description=v.name,
                                  continuous_update=True, readout_format=".4g")
            s.observe(self._moved, names="value")
            self.sliders[v.name] = s
        self.readout = w.HTML()
        self.design_text = w.Text(description="design", layout=w.Layout(width="95%"))
        copy = w.Button(description="copy design", tooltip="the current design as a dict")
        copy.on_click(lambda _: self._copy())
        self.plot = w.Output() if plot else None
        self._figure = None
        parts = [w.VBox(list(self.sliders.values())), self.readout, w.HBox([copy]),
                 self.design_text]
        if self.plot is not None:
            parts.append(self.plot)
        self.widget = w.VBox(parts)
        self.update()

    @property
    def design(self):
        """dict: the sliders' current values."""
        return {k: float(s.value) for k, s in self.sliders.items()}

    def _moved(self, change):
        self.update()

    def _copy(self):
        self.design_text.value = repr({k: float(f"{v:.6g}") for k, v in self.design.items()})

    def update(self):
        """Recompute the read-outs (and redraw the gains) at the sliders' values."""
        self.state = explorer_state(self.objective, self.design, self.weighting)
        self.readout.value = _render(self.state, self.objective.layout.output_units)
        if self.plot is not None:
            self._redraw()

    def _redraw(self):
        from matplotlib.figure import Figure
        if self._figure is None:
            gains = explorer_gains(self.objective, self.design)
            from matplotlib.ticker import FuncFormatter, NullLocator
            plain = FuncFormatter(lambda v, _: f"{v:g}")      # no mathtext to lay out
            # a fixed layout and no minor tick labels: a redraw is then a quarter of the cost
            # (benchmarks/explore.py), the inline display renders the figure on every move
            fig = Figure(figsize=(9.0, 2.6), dpi=72)
            axes = np.atleast_1d(fig.subplots(1, len(gains)))
            fig.subplots_adjust(left=0.07, right=0.99, bottom=0.2, top=0.88, wspace=0.3)
            self._lines = {}
            for ax, (name, (g, p)) in zip(axes, gains.items()):
                ax.loglog(FREQUENCIES_HZ, p, color="0.6", label="passive")
                (line,) = ax.loglog(FREQUENCIES_HZ, g, label="design")
                self._lines[name] = line
                for axis in (ax.xaxis, ax.yaxis):
                    axis.set_minor_locator(NullLocator())
                    axis.set_major_formatter(plain)
                ax.set_title(name.replace("_", " "), fontsize=9)
                ax.set_xlabel("frequency [Hz]", fontsize=8)
            axes[0].legend(fontsize=8)
            self._figure = fig
        else:
            # the passive curves stay as drawn: only the design's gains are recomputed
            obj = self.objective
            design = _gains(obj.layout, {**obj.params, **self.design}, FREQUENCIES_HZ)
            for name, line in self._lines.items():
                line.set_ydata(design[name])
                line.axes.relim()
                line.axes.autoscale_view()
        from IPython.display import display
        with self.plot:
            self.plot.clear_output(wait=True)
            display(self._figure)

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)


def _render(state, units):
    rows = "".join(f"<tr><td>{k.replace('_', ' ')}</td><td>{v:.5g} {units.get(k, '')}</td>"
                   f"<td>{state.ratios[k]:.4f}</td></tr>" if k in state.ratios else
                   f"<tr><td>{k.replace('_', ' ')}</td><td>{v:.5g} {units.get(k, '')}</td>"
                   "<td></td></tr>" for k, v in state.rms.items())
    extra = "" if state.weighted is None else \
        f"<p>weighted body acceleration a_w = {state.weighted:.5g} m/s^2</p>"
    return (f"<table><tr><th>output</th><th>RMS</th><th>ratio to passive</th></tr>{rows}"
            f"</table><p>J = {state.objective:.5g} ({'feasible' if state.feasible else 'infeasible'})"
            f"</p>{extra}")


def explore(layout, params=None, *, vehicle=None, weighting=None, variables=None, goal=None,
            road=None, by="geometry", plot=True):
    """An interactive explorer of a layout's designs (ipywidgets, in a notebook).

    Parameters
    ----------
    layout : str, Network or Vehicle
        A registered layout, any strut network, a :class:`isd_control.QuarterCar` or a
        :class:`isd_control.HalfCar`.
    params : mapping, optional
        Starting values of the design variables (the sliders start there).
    vehicle : mapping, optional
        Fixed vehicle parameters (``ms, mu, k, kt``; the half car's body, flywheel ``m, r``).
    weighting : {None, "Wk", "Wd", "We"}
        Also show the ISO 2631-1 weighted body acceleration a_w.
    variables : mapping, optional
        Name -> (lower, upper) [SI]; default :func:`.default_variables`.
    goal : str or mapping, optional
        The objective's goal (:class:`isd_control.Goal`); default eq. (11).
    road : RoadModel, optional
    by : {"geometry", "inertance"}
        Without `variables`: an eccentric inerter's sliders are its geometry e and p, or its
        inertance b (:func:`.default_variables`).
    plot : bool
        Draw the gains against the passive vehicle (False: read-outs only).

    Returns
    -------
    Explorer
        Displayed as its widgets.

    Examples
    --------
    >>> ex = explore("series", {"c": 1317.0}, plot=False)
    >>> ex.sliders["c"].value = 1500.0          # what a slider move does
    >>> round(ex.state.rms["body_acceleration"], 4) == round(
    ...     float(h2_rms("series", ex.design).body_acceleration), 4)
    True
    """
    car = as_vehicle(layout)
    start = check_mapping("params", params)
    fixed = check_mapping("vehicle", vehicle)
    variables = default_variables(car, by) if variables is None else check_mapping("variables",
                                                                                  variables)
    for name in start:
        if name not in variables:
            raise ParameterError("params", name, "starting values are for the design "
                                 f"variables: {', '.join(variables)}")
    objective = UnifiedObjective(car, fixed, road=road, variables=variables, goal=goal)
    for name, v in start.items():
        lo, hi = variables[name][:2]
        if not lo <= float(v) <= hi:
            raise ParameterError(name, v, f"must be within its range [{lo:g}, {hi:g}]")
    return Explorer(objective, start=start, weighting=weighting, plot=plot)
