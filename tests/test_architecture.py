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
GENERAL = sorted(os.path.splitext(f)[0] for f in os.listdir(PKG)
                 if f.endswith(".py") and f != "__init__.py")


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
HELPERS = {"_poly", "_io", "_progress"}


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
    for name in ("objective.py", "ga.py", os.path.join("paper", "tables.py"),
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
#: module goes through the protocol of isd_control.vehicle).
VEHICLE_MODULES = {"vehicle.py", "quarter_car.py", "halfcar.py", "layouts.py", "delayed.py"}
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
