"""Sphinx configuration of the isd_control documentation.

Build (from the repository root, after ``pip install ".[docs]"``)::

    python -m sphinx -W --keep-going -b html docs docs/_build/html

Three parts of the site are generated at build time from the installed package, so they
cannot drift from it: the API reference (one page per name of ``isd_control.__all__`` and
``isd_control.paper.__all__``, grouped by layer), the command-line reference (each
subcommand's ``--help``, from the parser itself) and the executed notebooks (copied from
``notebooks/`` and run by myst-nb; a notebook that fails fails the build). At the end the
build checks that every public name has its page, and every documented method of a
public class its entry there.
"""

import os
import shutil
import sys
import warnings

import isd_control
import isd_control.paper

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

project = "isd_control"
author = "the isd_control developers"
copyright = "2026, " + author
release = version = isd_control.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "**.ipynb_checkpoints"]
templates_path = ["_templates"]

html_theme = "pydata_sphinx_theme"
html_title = f"isd_control {release}"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}

autosummary_generate = True
autodoc_default_options = {}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_timeout = 300
nb_merge_streams = True
suppress_warnings = ["myst.header"]

# Every cross-reference must resolve (a renamed name fails the build), except those into
# numpy, scipy, python-control and matplotlib: their inventories are not available offline
# (no intersphinx on a machine without internet), so their names are shown plain.
nitpicky = True
nitpick_ignore_regex = [(r"py:.*", r"(numpy|scipy|control|matplotlib|ipywidgets)(\..*)?")]

#: The layers of the package (docs/architecture.md), in the order of the API reference.
LAYERS = (("networks", "Networks: springs, dampers, inerters, positive-real test, synthesis, structures"),
          ("models", "Models: the inerter, roads, comfort, vehicles, layouts"),
          ("numerics", "Numerics: RMS values, frequency responses, simulation, loads"),
          ("optimization", "Optimization: design spaces, objectives, search, the atlas"),
          ("app", "Application: sweeps, reports, plots"),
          ("", "Foundation: errors and version"))


#: Module-level names the API reference documents beside the namespace's (referenced from
#: the public docstrings).
BUILDING_BLOCKS = (
    "isd_control.models.vehicle.Vehicle", "isd_control.models.vehicle.Description",
    "isd_control.models.vehicle.Strut", "isd_control.models.vehicle.Tire",
    "isd_control.models.vehicle.Output", "isd_control.models.vehicle.assemble",
    "isd_control.models.vehicle.cancel_common_s",
    "isd_control.models.halfcar.HALF_CAR_GOAL_OUTPUTS",
    "isd_control.models.halfcar.half_car_polynomials",
    "isd_control.networks.structures.ordered_parts",
    "isd_control.numerics.recursion.variances_checked",
    "isd_control.numerics.recursion.variance_from_polynomials",
    "isd_control.numerics.recursion.COND_SAFE", "isd_control.numerics.recursion.ERROR_TOL",
    "isd_control.numerics.recursion.MARGIN_TOL", "isd_control.numerics.exact.variance_exact",
    "isd_control.numerics.pipeline.WIDE_FLOAT", "isd_control.numerics.streaming.stream_outputs",
    "isd_control.numerics.streaming.STREAM_CHUNK", "isd_control.numerics.streaming.STREAM_OVERLAP",
    "isd_control.optimization.design.LOG_SPAN", "isd_control.optimization.objective.FEASIBILITY_TOL",
    "isd_control.optimization.objective.LoadKey", "isd_control.optimization.objective.parse_limit",
    "isd_control.optimization.atlas.DEFAULT_ATLAS_BOUNDS",
    "isd_control.optimization.atlas.AtlasSettings", "isd_control.optimization.atlas.AtBound",
    "isd_control.optimization.atlas.optimize_structure",
    "isd_control.optimization.bound.MAX_DEGREE", "isd_control.optimization.fit.PASSIVITY_TOL", "isd_control.networks.synthesis.MATCH_RANGE",
    "isd_control.networks.synthesis.REALIZATION_RTOL", "isd_control.networks.positive_real.parse_admittance", "isd_control.optimization.bound.B_MAX_LIMIT", "isd_control.networks.positive_real.exact_admittance",
    "isd_control.app.schematic.NetworkLayout", "isd_control.app.explore.default_variables",
    "isd_control.app.explore.explorer_state", "isd_control.app.explore.explorer_gains",
    "isd_control.app.explore.ExplorerState",
)


def _layer_of(obj):
    module = getattr(obj, "__module__", None) or ""
    parts = module.split(".")
    return parts[1] if len(parts) > 2 and parts[0] == "isd_control" else ""


def _write(path, text):
    """Write a generated page only when it changes (Sphinx then rebuilds only what did)."""
    old = open(path, encoding="utf-8").read() if os.path.exists(path) else None
    if old != text:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)


def _api_pages():
    """api/index.rst: every public name, grouped by the layer that defines it."""
    os.makedirs(os.path.join(HERE, "api"), exist_ok=True)
    # autosummary writes api/generated/ afresh: a page of a name no longer listed would stay
    shutil.rmtree(os.path.join(HERE, "api", "generated"), ignore_errors=True)
    groups = {key: [] for key, _ in LAYERS}
    deprecated = []
    for name in isd_control.__all__:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", DeprecationWarning)
            obj = getattr(isd_control, name)
        if caught or (getattr(obj, "__doc__", None) or "").startswith("Deprecated"):
            deprecated.append(name)                 # an alias kept one release: listed apart
            continue
        layer = _layer_of(obj) if callable(obj) else ""
        groups.setdefault(layer, []).append(name)
    lines = ["API reference", "=============", "",
             "Every public name of :mod:`isd_control` (the general toolbox) and of",
             ":mod:`isd_control.paper` (the paper's study), one page each, generated from",
             "their docstrings. Functions and classes are grouped by the layer that defines",
             "them; data (constants and tables) are listed with the foundation.", ""]
    lines += [".. module:: isd_control", ""]
    for key, title in LAYERS:
        names = groups.get(key) or []
        if not names:
            continue
        lines += [title, "-" * len(title), "", ".. autosummary::", "   :toctree: generated/",
                  ""]
        lines += [f"   {n}" for n in names] + [""]
    if deprecated:
        title = "Deprecated aliases (kept one release)"
        lines += [title, "-" * len(title), "",
                  ":func:`h2_rms`, :func:`frequency_response` and :func:`monte_carlo_rms` take every",
                  "vehicle; these names warn (``DeprecationWarning``) and give the same numbers.", "",
                  ".. autosummary::", "   :toctree: generated/", ""]
        lines += [f"   {n}" for n in deprecated] + [""]
    title = "The paper's study: isd_control.paper"
    lines += [title, "-" * len(title), "", ".. module:: isd_control.paper", "",
              ".. autosummary::", "   :toctree: generated/", ""]
    lines += [f"   {n}" for n in isd_control.paper.__all__] + [""]
    lines += ["Building blocks", "---------------", "",
              "Public names of the layers' modules that the namespace does not re-export:",
              ":doc:`blocks`.", "", ".. toctree::", "   :hidden:", "", "   blocks", ""]
    blocks = ["Building blocks, by module", "==========================", "",
              "Public names of the layers' modules that the namespace does not re-export",
              "(the vehicle protocol and its assembly, pieces of the pipeline and the atlas),",
              "under their modules' names.", "", ".. autosummary::", "   :toctree: generated/", ""]
    blocks += [f"   {n}" for n in BUILDING_BLOCKS] + [""]
    _write(os.path.join(HERE, "api", "blocks.rst"), "\n".join(blocks))
    _write(os.path.join(HERE, "api", "index.rst"), "\n".join(lines))


def _cli_page():
    """cli.md: the command line's help, subcommand by subcommand, from the parser itself."""
    import argparse
    from isd_control.cli import build_parser
    parser = build_parser()
    out = ["# The command line", "",
           "Generated from the parser of `isd-control` at build time (`isd-control --help`).",
           "", "```text", parser.format_help().rstrip(), "```", ""]
    for action in parser._actions:                       # the subcommands' parsers
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                out += [f"## `isd-control {name}`", "", "```text",
                        sub.format_help().rstrip(), "```", ""]
    _write(os.path.join(HERE, "cli.md"), "\n".join(out))


def _notebooks():
    """notebooks/: the repository's notebooks, copied to be executed by myst-nb."""
    dest = os.path.join(HERE, "notebooks")
    os.makedirs(dest, exist_ok=True)
    src = os.path.join(ROOT, "notebooks")
    names = sorted(f for f in os.listdir(src) if f.endswith(".ipynb"))
    for name in names:
        target = os.path.join(dest, name)
        data = open(os.path.join(src, name), "rb").read()
        if not os.path.exists(target) or open(target, "rb").read() != data:
            shutil.copyfile(os.path.join(src, name), target)
    lines = ["# Notebooks", "",
             "The repository's notebooks, executed when this site was built.", "",
             "```{toctree}", ":maxdepth: 1", ""] + [n[:-len(".ipynb")] for n in names] + ["```", ""]
    _write(os.path.join(dest, "index.md"), "\n".join(lines))


def _documented_members(cls):
    """The public methods and properties a class defines itself, with a docstring."""
    for name, value in vars(cls).items():
        if name.startswith("_") or not (callable(value) or isinstance(value, property)
                                        or isinstance(value, (staticmethod, classmethod))):
            continue
        if isinstance(value, type) or not getattr(value, "__doc__", None):
            continue
        yield name


def _check_every_name_has_a_page(app, exception):
    if exception is not None or app.builder.name != "html":
        return
    missing = []
    for mod, names in (("isd_control", isd_control.__all__),
                       ("isd_control.paper", isd_control.paper.__all__)):
        for n in names:
            page = os.path.join(app.outdir, "api", "generated", f"{mod}.{n}.html")
            if not os.path.exists(page):
                missing.append(f"{mod}.{n}")
                continue
            obj = getattr(sys.modules[mod], n)
            if isinstance(obj, type):                    # and each documented method its entry
                html = open(page, encoding="utf-8").read()
                missing += [f"{mod}.{n}.{m}" for m in _documented_members(obj)
                            if f'id="{mod}.{n}.{m}"' not in html]
    if missing:
        raise RuntimeError("no API page for " + ", ".join(missing))


def setup(app):
    _api_pages()
    _cli_page()
    _notebooks()
    app.connect("build-finished", _check_every_name_has_a_page)
