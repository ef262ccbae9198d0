import os

import matplotlib
import pytest

matplotlib.use("Agg")


def pytest_configure(config):
    """Under xdist, one BLAS thread per worker (and per process a test starts): the workers
    already fill the cores, and OpenBLAS's threads, each waiting on the others' core, made
    the run slower. Values are the same either way: the routes that must be bit-identical
    across thread counts run their BLAS on one thread themselves."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(var, "1")
        from threadpoolctl import threadpool_limits
        config._isd_blas_limit = threadpool_limits(limits=1, user_api="blas")


@pytest.fixture(autouse=True)
def _restore_layout_registry():
    """Every test leaves the layout registry as it found it (register_layout is global state)."""
    import isd_control as isd
    before = dict(isd.LAYOUTS)
    yield
    isd.LAYOUTS.clear()
    isd.LAYOUTS.update(before)
