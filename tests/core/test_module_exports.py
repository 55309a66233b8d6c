"""Every module's `__all__` names only what the module defines, so `from m import *` works."""

from __future__ import annotations

import importlib
import pkgutil

import pytest

import d3dx
import pyd3d9


def _modules():
    for package in (pyd3d9, d3dx):
        yield package.__name__
        for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
            if not info.name.endswith("__main__"):
                yield info.name


@pytest.mark.parametrize("name", sorted(_modules()))
def test_all_names_exist(name):
    module = importlib.import_module(name)
    missing = [n for n in getattr(module, "__all__", ()) if not hasattr(module, n)]
    assert not missing, f"{name}.__all__ names what the module does not define: {missing}"
    namespace: dict = {}
    exec(f"from {name} import *", namespace)
