"""The layout of the package: the general toolbox apart from the paper's study."""

import ast
import os
import subprocess
import sys

import pytest

import isd_control as isd
import isd_control.paper as paper

PKG = os.path.dirname(os.path.abspath(isd.__file__))
SOURCES = sorted(os.path.join(d, f) for d, _, files in os.walk(PKG) for f in files
                 if f.endswith(".py"))
#: Every module of the general toolbox (all but the paper's wing), as dotted names under it.
GENERAL = sorted(os.path.splitext(os.path.relpath(p, PKG))[0].replace(os.sep, ".")
                 for p in SOURCES if not os.path.relpath(p, PKG).startswith("paper")
                 and os.path.basename(p) != "__init__.py")


def test_top_level_namespace_is_the_general_toolbox():
    # the only name in both: the default passive damping, a default vehicle constant that the
    # paper's data also states (inferred); everything else of the paper lives in the subpackage
    assert set(isd.__all__) & set(paper.__all__) == {"PASSIVE_DAMPING"}
    for name in ("format_table4", "table5_comparison", "section5_study", "PAPER_DESIGNS",
                 "PUNISHMENT", "PAPER_BOUNDS", "paper_time_figures", "EXTRA_ECCENTRICITIES",
                 "eccentricity_gain_plot", "reproduce", "TABLE1"):
        assert name not in isd.__all__ and not hasattr(isd, name), name
        assert name in paper.__all__, name


def test_no_general_module_imports_the_paper_subpackage():
    code = ("import importlib, sys\n"
            f"for m in {GENERAL!r}:\n"
            "    importlib.import_module('isd_control.' + m)\n"
            "bad = [m for m in sys.modules if m == 'isd_control.paper' or "
            "m.startswith('isd_control.paper.')]\n"
            "print(bad)\n"
            "sys.exit(1 if bad else 0)\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_the_data_module_imports_nothing_of_the_package():
    tree = ast.parse(open(os.path.join(PKG, "paper_data.py")).read())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            assert node.level == 0 and not (node.module or "").startswith("isd_control")
        elif isinstance(node, ast.Import):
            assert not any(a.name.startswith("isd_control") for a in node.names)


def _defined_names(tree):
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                for n in ast.walk(t):
                    if isinstance(n, ast.Attribute):
                        names.add(n.attr)
                    elif isinstance(n, ast.Name):
                        names.add(n.id)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return names


#: Private helper modules, importable inside the package (their names are public).
HELPERS = {"_poly", "_rational", "_io", "_progress"}


@pytest.mark.parametrize("path", SOURCES, ids=[os.path.relpath(p, PKG) for p in SOURCES])
def test_no_module_uses_another_modules_underscore_names(path):
    tree = ast.parse(open(path).read())
    own = _defined_names(tree)
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            for a in node.names:
                assert not (a.name.startswith("_") and not a.name.startswith("__")
                            and a.name not in HELPERS), \
                    f"imports {a.name} from {node.module}"
        elif isinstance(node, ast.Attribute) and node.attr.startswith("_") \
                and not node.attr.startswith("__"):
            base = node.value
            if isinstance(base, ast.Name) and base.id in HELPERS:
                continue
            # an underscore attribute is fine only where this module defines it (own classes)
            assert node.attr in own, f"line {node.lineno}: uses .{node.attr} defined elsewhere"


#: Distinctive values of the paper (Tables 1-4, eq. 10-11) that only paper_data may write.
PAPER_VALUES = {1317.0, 1959.0, 0.046, 0.0064, 0.026, 492.0, 117.0, 22000.0, 190000.0, 320.0,
                0.111, 1.3096, 900.47, 1.2834, 822.61, 3.0559, 1459.12}


def _docstring_nodes(tree):
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                out.add(id(body[0].value))
    return out


@pytest.mark.parametrize("path", SOURCES, ids=[os.path.relpath(p, PKG) for p in SOURCES])
def test_each_paper_value_is_written_once(path):
    if os.path.basename(path) == "paper_data.py":
        return
    tree = ast.parse(open(path).read())
    docs = _docstring_nodes(tree)
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and id(node) not in docs \
                and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            assert float(node.value) not in PAPER_VALUES, \
                f"line {node.lineno}: the paper's value {node.value} written outside paper_data"


def test_the_punishment_is_not_a_bare_literal():
    # eq. (11)'s 100 is read from paper_data wherever J is formed or judged
    for name in (os.path.join("optimization", "objective.py"), os.path.join("optimization", "ga.py"),
                 os.path.join("paper", "tables.py"),
                 os.path.join("paper", "report.py")):
        tree = ast.parse(open(os.path.join(PKG, name)).read())
        docs = _docstring_nodes(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.Compare):
                for c in ast.walk(node):
                    assert not (isinstance(c, ast.Constant) and c.value in (100, 100.0)), \
                        f"{name} line {node.lineno}: compares with a bare 100"
            if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mult):
                for side in (node.left, node.right):
                    if isinstance(side, ast.Constant) and id(side) not in docs \
                            and side.value in (100, 100.0):
                        # percentages are 100 * (ratio); the punishment multiplies a boolean
                        other = node.right if side is node.left else node.left
                        assert not (isinstance(other, ast.Call) and
                                    getattr(other.func, "attr", "") == "any"), \
                            f"{name} line {node.lineno}: punishment as a bare 100"


#: The modules that define vehicles and may ask what type a vehicle is (issue 27: every other
#: module goes through the protocol of isd_control.models.vehicle).
VEHICLE_MODULES = {"vehicle.py", "quarter_car.py", "halfcar.py", "fullcar.py", "layouts.py", "delayed.py"}
VEHICLE_TYPES = {"Vehicle", "QuarterCar", "HalfCar", "RMSResult", "HalfCarRMS"}


@pytest.mark.parametrize("path", SOURCES, ids=[os.path.relpath(p, PKG) for p in SOURCES])
def test_no_vehicle_type_check_outside_the_vehicle_modules(path):
    if os.path.basename(path) in VEHICLE_MODULES:
        return
    tree = ast.parse(open(path).read())
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") in ("isinstance", "type") \
                and len(node.args) == 2:
            names = {n.id if isinstance(n, ast.Name) else getattr(n, "attr", "")
                     for n in ast.walk(node.args[1])}
            assert not names & VEHICLE_TYPES, f"line {node.lineno}: isinstance of a vehicle"
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "hasattr" \
                and isinstance(node.args[1], ast.Constant) \
                and node.args[1].value in ("tied_names", "strut", "front", "rear"):
            raise AssertionError(f"line {node.lineno}: a vehicle told apart by hasattr")


# -- layers (issue 27) ---------------------------------------------------------------------

#: The layers, lowest first: a module imports only from its own layer or those below.
#: The foundation is the package's top-level helpers; the command line sits above everything
#: (it runs the paper's reproduction on request).
LAYERS = ("foundation", "networks", "models", "numerics", "optimization", "app", "paper", "cli")


def _layer(module):
    """The layer of a module given as a dotted name under isd_control."""
    parts = module.split(".")
    if parts[0] in LAYERS:
        return LAYERS.index(parts[0])
    if parts[0] in ("cli", "__main__"):
        return LAYERS.index("cli")
    return LAYERS.index("foundation")


def _imports(path, text=None):
    """(line, imported module as a dotted name under isd_control) for every import of the
    package in a source file (or `text` as if it were that file), at module level or inside
    functions alike."""
    rel = os.path.splitext(os.path.relpath(path, PKG))[0].split(os.sep)
    package = rel[:-1]
    out = []
    for node in ast.walk(ast.parse(open(path).read() if text is None else text)):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - (node.level - 1)]
                if node.module:
                    out.append((node.lineno, ".".join(base + node.module.split("."))))
                else:
                    out += [(node.lineno, ".".join(base + [a.name])) for a in node.names]
            elif (node.module or "").startswith("isd_control"):
                mod = node.module.split(".")[1:]
                if mod:
                    out.append((node.lineno, ".".join(mod)))
                else:
                    out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.Import):
            out += [(node.lineno, ".".join(a.name.split(".")[1:])) for a in node.names
                    if a.name.startswith("isd_control.")]
    return out


def _module_name(path):
    return os.path.splitext(os.path.relpath(path, PKG))[0].replace(os.sep, ".")


def _upward(path, text=None):
    me = _module_name(path)
    return [f"line {line}: {me} ({LAYERS[_layer(me)]}) imports {t} ({LAYERS[_layer(t)]})"
            for line, t in _imports(path, text) if _layer(t) > _layer(me)]


@pytest.mark.parametrize("path", SOURCES, ids=[os.path.relpath(p, PKG) for p in SOURCES])
def test_imports_only_go_down_the_layers(path):
    if _module_name(path) == "__init__":
        return                                   # the namespace re-exports every layer
    assert not _upward(path)


def _import_graph():
    graph = {}
    for path in SOURCES:
        me = _module_name(path)
        if not me.endswith("__init__"):
            graph[me] = {t for _, t in _imports(path)}
    modules = set(graph)
    # a target that is a name inside a module (from . import x): its module
    return {me: {t if t in modules else t.rsplit(".", 1)[0] for t in ts} & modules
            for me, ts in graph.items()}


def _circle(graph):
    """One import circle of `graph` (module -> imported modules) as a list, or None."""
    state = {}

    def visit(node, stack):
        state[node] = "open"
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt, stack + [nxt])
                if found:
                    return found
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node, [node])
            if found:
                return found
    return None


def test_the_package_has_no_import_circle():
    graph = _import_graph()
    assert len(graph) > 40                      # (the walk saw the package)
    assert _circle(graph) is None, " -> ".join(_circle(graph))


def test_the_layer_checks_can_fail():
    # an upward import and a circle, made up, are caught
    models = os.path.join(PKG, "models", "vehicle.py")
    assert _upward(models, "def f():\n    from ..numerics.h2 import h2_rms\n")
    assert not _upward(models, "from ..errors import ParameterError\nfrom . import layouts\n")
    # the network theory knows no vehicle
    networks = os.path.join(PKG, "networks", "structures.py")
    assert _upward(networks, "from ..models.quarter_car import QuarterCar\n")
    assert not _upward(networks, "from .network import Spring\n")
    assert _circle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _circle({"a": {"b"}, "b": {"c"}, "c": set()}) is None


def test_the_architecture_page_names_every_module_where_it_is():
    # docs/architecture.md is kept true when modules move: its table names each module of
    # the package once, in its layer, and names no module that does not exist
    page = open(os.path.join(os.path.dirname(PKG), "docs", "architecture.md"),
                encoding="utf-8").read()
    rows = [line.split("|")[1:3] for line in page.splitlines()
            if line.startswith("| ") and line.count("`") >= 2 and "|" in line[2:]]
    named = {}
    for layer, module in rows:
        layer, module = layer.strip(), module.strip().strip("`")
        if layer in LAYERS:
            named[module.replace("/", ".")] = layer
    actual = {}
    for path in SOURCES:
        me = _module_name(path)
        if me.endswith("__init__") or me == "__main__":
            continue
        parts = me.split(".")
        actual[me if parts[0] == "paper" else parts[-1]] = LAYERS[_layer(me)]
    assert named == actual
