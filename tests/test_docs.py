"""Every public function and class documents itself with a doctested example."""

import inspect

import pytest

import isd_control as isd

PUBLIC = [n for n in isd.__all__ if inspect.isfunction(getattr(isd, n)) or
          inspect.isclass(getattr(isd, n))]


@pytest.mark.parametrize("name", PUBLIC)
def test_public_api_has_an_example(name):
    doc = inspect.getdoc(getattr(isd, name)) or ""
    assert doc.strip(), f"{name} has no docstring"
    assert ">>>" in doc, f"{name} has no doctested example"


def test_every_module_has_all():
    import pkgutil
    import importlib
    for mod in pkgutil.iter_modules(isd.__path__):
        if mod.name.startswith("_") or mod.name in ("cli",):
            continue
        m = importlib.import_module(f"isd_control.{mod.name}")
        assert hasattr(m, "__all__"), mod.name
