"""The documentation says what the code does: every public function and class documents each
of its parameters (numpydoc) and carries a doctested example, and every module has __all__."""

import doctest
import importlib
import inspect
import pkgutil

import pytest

import isd_control as isd
import isd_control.paper as paper


def _public(mod):
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)      # the deprecated aliases too
        objs = [(n, getattr(mod, n)) for n in mod.__all__]
    return [(f"{mod.__name__}.{n}", obj) for n, obj in objs
            if inspect.isfunction(obj) or inspect.isclass(obj)]


PUBLIC = _public(isd) + _public(paper)


def documented_names(doc, section):
    """Names listed in a numpydoc section ("Parameters", "Attributes") of a docstring."""
    lines = inspect.cleandoc(doc or "").splitlines()
    names, inside = [], False
    for i, line in enumerate(lines):
        underline = i + 1 < len(lines) and lines[i + 1].strip() and set(lines[i + 1].strip()) == {"-"}
        if line.strip() == section and underline:
            inside = True
            continue
        if not inside or not line.strip() or set(line.strip()) == {"-"}:
            continue
        if not line.startswith(" "):
            if underline:
                break                                       # the next section
            names += [n.strip().lstrip("*") for n in line.split(" : ")[0].split(",")]
    return names


def test_the_section_parser_reads_numpydoc():
    doc = """Summary.

    Parameters
    ----------
    a, b : float
        Two.
    *args
        More.
    c : int

    Returns
    -------
    x : float
    """
    assert documented_names(doc, "Parameters") == ["a", "b", "args", "c"]
    assert documented_names(doc, "Attributes") == []


def _signature(obj):
    return [p.name for p in inspect.signature(obj).parameters.values()
            if p.name not in ("self", "cls")]


@pytest.mark.parametrize("name, obj", PUBLIC, ids=[n for n, _ in PUBLIC])
def test_every_parameter_is_documented(name, obj):
    doc = inspect.getdoc(obj) or ""
    params = _signature(obj)
    documented = documented_names(doc, "Parameters")
    if inspect.isclass(obj) and not documented:
        documented = documented_names(doc, "Attributes")      # dataclasses, named tuples
    assert set(documented) == set(params), \
        f"{name}: documents {documented}, signature has {params}"


#: Examples shown but not run by the doctests, because they compute the whole paper study
#: (seconds to minutes); what they show is run in tests/test_paper.py (the report tests).
SHOWN_NOT_RUN = {"isd_control.paper.PaperStudy", "isd_control.paper.compute_study",
                 "isd_control.paper.write_report", "isd_control.paper.reproduce"}


@pytest.mark.parametrize("name, obj", PUBLIC, ids=[n for n, _ in PUBLIC])
def test_every_public_name_has_a_doctest_example(name, obj):
    # the examples are run by pytest --doctest-modules; here: each public object has some,
    # and they run (are not skipped) unless listed above
    tests = doctest.DocTestFinder(recurse=False).find(obj, name)
    examples = [ex for t in tests for ex in t.examples]
    assert examples, f"{name} has no doctested example"
    run = [ex for ex in examples if not ex.options.get(doctest.SKIP)]
    assert bool(run) != (name in SHOWN_NOT_RUN), f"{name}: examples run = {bool(run)}"


def _modules():
    """Every public module of the package, the layers' subpackages walked (not the layers
    themselves: a layer's __init__ only describes it)."""
    out = []
    for mod in pkgutil.walk_packages(isd.__path__, "isd_control."):
        leaf = mod.name.rsplit(".", 1)[1]
        if not leaf.startswith("_") and leaf != "cli" and (not mod.ispkg or leaf == "paper"):
            out.append(mod.name)
    return out


@pytest.mark.parametrize("modname", _modules())
def test_every_module_has_all_and_it_is_true(modname):
    m = importlib.import_module(modname)
    assert hasattr(m, "__all__"), modname
    for n in m.__all__:
        assert hasattr(m, n), f"{modname}.__all__ names {n}, which it does not define"
