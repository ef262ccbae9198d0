"""The notebooks execute from top to bottom (so they cannot rot), and are committed clean."""

import os

import nbformat
import pytest

NB_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "notebooks")
NOTEBOOKS = sorted(f for f in os.listdir(NB_DIR) if f.endswith(".ipynb"))


def _code(nb):
    """The code cells as Python (IPython magics dropped)."""
    return "\n".join("\n".join(l for l in c.source.splitlines() if not l.lstrip().startswith("%"))
                     for c in nb.cells if c.cell_type == "code")


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_uses_only_public_names(name):
    # every isd.X / paper.X a notebook uses is exported (catches a renamed or moved API before
    # the slow execution test does), and the general namespace is not used for the paper's study
    import ast
    import isd_control
    import isd_control.paper
    nb = nbformat.read(os.path.join(NB_DIR, name), as_version=4)
    tree = ast.parse(_code(nb))
    aliases = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name in ("isd_control", "isd_control.paper"):
                    aliases[a.asname or a.name] = a.name
    assert aliases, f"{name} does not import isd_control"
    modules = {"isd_control": isd_control, "isd_control.paper": isd_control.paper}
    used = [(aliases[n.value.id], n.attr) for n in ast.walk(tree)
            if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name) and n.value.id in aliases]
    assert used
    for mod, attr in used:
        assert attr in modules[mod].__all__, f"{name}: {mod}.{attr} is not public"


def test_readme_describes_every_notebook():
    with open(os.path.join(os.path.dirname(NB_DIR), "README.md")) as f:
        readme = f.read()
    assert NOTEBOOKS
    for name in NOTEBOOKS:
        assert name in readme, f"README does not name {name}"


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_committed_without_outputs(name):
    nb = nbformat.read(os.path.join(NB_DIR, name), as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert not cell.outputs and cell.execution_count is None, name


def test_the_documentation_build_executes_every_notebook():
    # the notebooks are executed once in CI, by the documentation build (.ci/run runs the
    # README's set-up commands, the build among them): myst-nb runs each copied notebook
    # afresh and a notebook that raises fails the build (-W). Executing them here as well
    # doubled 110 s of the README's test run on a 2-core machine; this checks that the
    # build still does it, for every notebook
    import ast
    root = os.path.dirname(NB_DIR)
    src = open(os.path.join(root, "docs", "conf.py"), encoding="utf-8").read()
    conf = {}                                  # its plain settings, read without running it
    for node in ast.parse(src).body:
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Name):
            try:
                conf[node.targets[0].id] = ast.literal_eval(node.value)
            except ValueError:
                pass
    assert conf["nb_execution_mode"] == "force" and conf["nb_execution_raise_on_error"] is True
    assert conf["nb_execution_timeout"] >= 60 and "myst_nb" in conf["extensions"]
    assert "_notebooks()" in src                        # copied into the site at every build
    with open(os.path.join(root, ".ci", "run"), encoding="utf-8") as f:
        assert "readme_commands.py" in f.read()         # CI runs the README's build command
    with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
        assert "python -m sphinx -W" in f.read()
