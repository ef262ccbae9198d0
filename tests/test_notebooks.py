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


#: Executes one notebook in a fresh kernel and prints its error outputs as JSON. The kernel
#: talks over IPC sockets under the test's own folder: with TCP, two xdist workers starting
#: kernels at once can be handed the same free ports between choosing and binding them.
_EXECUTE = r"""
import json, os, sys
import nbformat
from jupyter_client.manager import KernelManager
from nbclient import NotebookClient
path, workdir = sys.argv[1], sys.argv[2]
nb = nbformat.read(path, as_version=4)
km = KernelManager(kernel_name="python3", transport="ipc", ip=os.path.join(workdir, "kernel"))
NotebookClient(nb, km=km, timeout=60, resources={"metadata": {"path": workdir}}).execute()
print(json.dumps([o.get("ename", "") + ": " + o.get("evalue", "")
                  for c in nb.cells if c.cell_type == "code" for o in c.outputs
                  if o.output_type == "error"]))
"""

#: Wall-clock bound of one notebook's run [s]; the slowest takes ~9 s alone, ~15 s under load.
NOTEBOOK_WALL = 90


@pytest.mark.slow
@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_executes(name, tmp_path):
    import json
    import subprocess
    import sys
    env = dict(os.environ, MPLBACKEND="Agg")
    # Three times in six full runs (2026-12-15) a notebook passed only after a stall as long as
    # the cell timeout (a kernel message lost: not reproduced alone). A run beyond
    # NOTEBOOK_WALL is killed and run once more in a fresh kernel; a second stall fails.
    for attempt in (1, 2):
        work = tmp_path / f"run{attempt}"
        work.mkdir()
        try:
            out = subprocess.run([sys.executable, "-c", _EXECUTE,
                                  os.path.join(NB_DIR, name), str(work)],
                                 capture_output=True, text=True, env=env, timeout=NOTEBOOK_WALL)
            break
        except subprocess.TimeoutExpired:
            if attempt == 2:
                pytest.fail(f"{name} stalled twice beyond {NOTEBOOK_WALL} s")
    assert out.returncode == 0, out.stderr[-3000:]
    errors = json.loads(out.stdout.strip().splitlines()[-1])
    assert not errors, errors
