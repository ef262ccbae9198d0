import matplotlib
import pytest

matplotlib.use("Agg")


@pytest.fixture(autouse=True)
def _restore_layout_registry():
    """Every test leaves the layout registry as it found it (register_layout is global state)."""
    import isd_control as isd
    before = dict(isd.LAYOUTS)
    yield
    isd.LAYOUTS.clear()
    isd.LAYOUTS.update(before)
