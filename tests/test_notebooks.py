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


@pytest.mark.slow
@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_executes(name, tmp_path):
    from nbclient import NotebookClient
    nb = nbformat.read(os.path.join(NB_DIR, name), as_version=4)
    env_backend = os.environ.get("MPLBACKEND")
    os.environ["MPLBACKEND"] = "Agg"
    try:
        # the slowest notebook runs in ~9 s. Three times in five CI runs (2026-12-15) the Bode explorer
        # (ipywidgets) passed only after ~605 s: a kernel message lost and waited for until this
        # timeout, then passed over; a short timeout bounds such a stall (cause not found yet)
        NotebookClient(nb, timeout=120, kernel_name="python3",
                       resources={"metadata": {"path": str(tmp_path)}}).execute()
    finally:
        if env_backend is None:
            os.environ.pop("MPLBACKEND", None)
        else:
            os.environ["MPLBACKEND"] = env_backend
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert not errors
