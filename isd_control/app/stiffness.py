"""The literature's sweep: each strut structure's optimum against the static stiffness.

For each static stiffness k and each performance index (one output minimized alone, as J1
ride comfort = the RMS body acceleration and J3 tire grip = the RMS dynamic tire load of
Smith & Wang 2004 and Scheibe & Smith 2009), every structure k ∥ X is optimized over its
elements (:func:`isd_control.optimization.atlas.optimize_structure`), and its improvement
is given over the best *conventional* strut k ∥ c at the same k, the way the literature
plots it: 100 (J_conv - J) / J_conv [%].

The car and road come from a :class:`isd_control.Scenario` (or a scenario file of one
scenario); the static stiffness replaces its ``k``.
"""

from dataclasses import dataclass
import math
import os

import numpy as np

from ..errors import ParameterError, ParameterTypeError, check_mapping, check_positive, check_seed
from ..networks.structures import Structure
from ..optimization.atlas import optimize_structure
from ..optimization.envelope import Envelope, Scenario

__all__ = ["StiffnessStudy", "stiffness_study", "stiffness_plot", "LITERATURE_INDICES",
           "LITERATURE_STRUCTURES", "CONVENTIONAL", "WIDE_BOUNDS", "LITERATURE_CAR_FILE"]

#: The literature's indices as outputs minimized alone.
LITERATURE_INDICES = {"J1": "body_acceleration", "J3": "dynamic_tire_load",
                      "J5": "suspension_working_space"}

#: The conventional strut every structure is compared with.
CONVENTIONAL = "k ∥ c"

#: The structures of the literature's figures: the parallel and series inerter and three
#: three-element networks.
LITERATURE_STRUCTURES = (CONVENTIONAL, "k ∥ c ∥ b", "k ∥ (b — c)", "k ∥ (b — (c ∥ k1))",
                         "k ∥ (c — (b ∥ k1))", "k ∥ c1 ∥ (b — c2)")

#: Element ranges wide enough for any passenger car (the atlas's default fits Table 1's:
#: damping up to 4000 N s/m, inertance from 87.7 kg, where the literature's optima reach
#: 7,470 N s/m and 2.6 kg).
WIDE_BOUNDS = {"b": (0.1, 2e4), "c": (0.0, 3e4), "k": (1e2, 1e7)}


@dataclass(frozen=True)
class StiffnessStudy:
    """The result of :func:`isd_control.stiffness_study`.

    Attributes
    ----------
    scenario : Scenario
        The car and road (its ``k`` replaced by each stiffness).
    stiffnesses : tuple of float
        [N/m].
    indices : dict
        Index name -> the output minimized.
    structures : tuple of str
    rows : list of dict
        One per (stiffness, index, structure): ``k`` [N/m], ``index``, ``output``,
        ``structure``, ``value`` (the optimal RMS, SI units), ``improvement_percent`` over
        the conventional strut at that k, ``params`` (the optimal elements, SI units) and
        ``at_bounds``.

    Examples
    --------
    >>> st = stiffness_study([40e3], structures=("k ∥ c", "k ∥ (b — c)"), indices=("J1",))
    >>> [(r["structure"], r["improvement_percent"] >= 0) for r in st.rows]
    [('k ∥ c', True), ('k ∥ (b — c)', True)]
    """

    scenario: Scenario
    stiffnesses: tuple
    indices: dict
    structures: tuple
    rows: list

    def value(self, index, structure, k):
        """The optimal RMS of `index` for `structure` at stiffness `k` [N/m]."""
        for r in self.rows:
            if r["index"] == index and r["structure"] == structure and r["k"] == k:
                return r["value"]
        raise ParameterError("index, structure, k", (index, structure, k), "not in the study")


#: The scenario file of the literature's quarter car, shipped with the package.
LITERATURE_CAR_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                   "literature_car.toml")


def _literature_scenario():
    return Envelope.from_file(LITERATURE_CAR_FILE).scenarios[0]


def stiffness_study(stiffnesses, *, scenario=None, structures=LITERATURE_STRUCTURES,
                    indices=("J1", "J3"), bounds=None, seed=0, progress=False):
    """Each structure's optimum of each index against the static stiffness.

    Parameters
    ----------
    stiffnesses : sequence of float
        Static stiffnesses k [N/m].
    scenario : Scenario, path or None
        The car and road; a path names a TOML/JSON scenario file of one scenario. Default
        the literature's quarter car, read from ``LITERATURE_CAR_FILE``: 250 / 35 kg,
        a 150 kN/m tire, white road velocity of two-sided roughness κ = 5e-7 m³/cycle at
        25 m/s.
    structures : sequence of str
        Structure names (the atlas's); ``CONVENTIONAL`` is always computed (the
        reference).
    indices : sequence of str
        Keys of ``LITERATURE_INDICES`` (``"J1"``, ``"J3"``, ``"J5"``).
    bounds : mapping, optional
        Element ranges by kind (``b`` [kg], ``c`` [N s/m], ``k`` [N/m]); default
        ``WIDE_BOUNDS``.
    seed : int
        Seed of every structure's search.
    progress : bool
        A line on stderr per optimum.

    Returns
    -------
    StiffnessStudy

    Examples
    --------
    >>> st = stiffness_study([60e3], structures=("k ∥ (b — c)",), indices=("J1",))
    >>> round(st.value("J1", "k ∥ c", 60e3), 4), round(st.value("J1", "k ∥ (b — c)", 60e3), 4)
    (1.76, 1.5851)
    """
    if scenario is None:
        scenario = _literature_scenario()
    elif not isinstance(scenario, Scenario):
        env = Envelope.from_file(scenario)
        if len(env.scenarios) != 1:
            raise ParameterError("scenario", scenario, f"holds {len(env.scenarios)} scenarios; "
                                 "the study takes one car and road")
        scenario = env.scenarios[0]
    if isinstance(stiffnesses, (str, bytes)) or np.ndim(stiffnesses) != 1 or not len(stiffnesses):
        raise ParameterTypeError("stiffnesses", stiffnesses, "must be a sequence of N/m values")
    ks = tuple(float(check_positive(f"stiffnesses[{i}]", k, "N/m"))
               for i, k in enumerate(stiffnesses))
    if isinstance(structures, (str, bytes)) or not hasattr(structures, "__iter__"):
        raise ParameterTypeError("structures", structures, "must be a sequence of structure names")
    names = tuple(dict.fromkeys((CONVENTIONAL,) + tuple(structures)))
    found = {}
    for n in names:
        try:
            found[n] = Structure.named(n)
        except ParameterError as exc:
            raise ParameterError("structures", n, exc.allowed) from None
    if isinstance(indices, (str, bytes)) or not hasattr(indices, "__iter__"):
        raise ParameterTypeError("indices", indices, f"must be a sequence of {', '.join(LITERATURE_INDICES)}")
    for i in indices:
        if i not in LITERATURE_INDICES:
            raise ParameterError("indices", i, f"must be one of {', '.join(LITERATURE_INDICES)}")
    chosen = {i: LITERATURE_INDICES[i] for i in indices}
    given = check_mapping("bounds", bounds)
    bounds = dict(WIDE_BOUNDS)
    bounds.update(given)
    seed = check_seed("seed", seed, generator=False)
    from .._progress import Progress
    bar = Progress(progress, "stiffness study")
    rows = []
    for k in ks:
        params = {**scenario.params, "k": k}
        for index, output in chosen.items():
            here = {}
            for name, s in found.items():
                e = optimize_structure(s, objective={output: 1.0}, params=params,
                                       road=scenario.road, bounds=bounds, seed=seed)
                here[name] = e
                bar.update(f"k = {k:g} N/m, {index}, {name}: {e.rms[output]:.6g}")
            conv = here[CONVENTIONAL].rms[output]
            for name, e in here.items():
                v = e.rms[output]
                rows.append({"k": k, "index": index, "output": output, "structure": name,
                             "value": float(v),
                             "improvement_percent": float(100.0 * (conv - v) / conv)
                             if math.isfinite(conv) and conv > 0 else math.nan,
                             "params": dict(e.params),
                             "at_bounds": "; ".join(map(str, e.at_bounds))})
    return StiffnessStudy(scenario, ks, chosen, names, rows)


def stiffness_plot(study, ax=None):
    """The improvement over the conventional strut [%] against the static stiffness, one
    panel per index, one line per structure.

    Parameters
    ----------
    study : StiffnessStudy
    ax : sequence of matplotlib Axes, optional
        One per index.

    Returns
    -------
    fig, axes

    Examples
    --------
    >>> st = stiffness_study([20e3, 60e3], structures=("k ∥ (b — c)",), indices=("J1",))
    >>> fig, axes = stiffness_plot(st)
    >>> len(axes), len(axes[0].lines)
    (1, 1)
    """
    import matplotlib.pyplot as plt
    if not isinstance(study, StiffnessStudy):
        raise ParameterTypeError("study", study, "must be a StiffnessStudy")
    indices = list(study.indices)
    if ax is None:
        fig, axes = plt.subplots(1, len(indices), figsize=(5 * len(indices), 3.6), squeeze=False)
        axes = list(axes[0])
    else:
        axes = list(np.atleast_1d(ax))
        if len(axes) != len(indices):
            raise ParameterError("ax", ax, f"needs one Axes per index ({len(indices)})")
        fig = axes[0].figure
    for a, index in zip(axes, indices):
        for name in study.structures:
            if name == CONVENTIONAL:
                continue
            pts = [(r["k"], r["improvement_percent"]) for r in study.rows
                   if r["index"] == index and r["structure"] == name]
            a.plot([p[0] / 1e3 for p in pts], [p[1] for p in pts], "o-", label=name)
        a.set_xlabel("static stiffness k [kN/m]")
        a.set_ylabel(f"{index} improvement over k ∥ c [%]")
        a.set_title(f"{index}: {study.indices[index].replace('_', ' ')}")
        a.grid(True, alpha=0.3)
    axes[-1].legend(fontsize=8)
    fig.tight_layout()
    return fig, axes
