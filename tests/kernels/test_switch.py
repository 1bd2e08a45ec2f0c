import importlib

import pytest

from igpath import kernels
from igpath.kernels import switch


def test_kernel_module_imports_once_and_returns_the_module():
    if not kernels.available():
        pytest.skip("numba cannot be imported here")
    first = kernels.kernel_module("pathcheck")
    assert first is importlib.import_module("igpath.kernels.pathcheck")
    assert kernels.kernel_module("pathcheck") is first
    assert switch._MODULES["pathcheck"] is first
    with pytest.raises(ModuleNotFoundError):
        kernels.kernel_module("no_such_kernels")
