"""How the kernels are compiled: without reference counting where numba allows it."""

from __future__ import annotations

import pytest

from igpath.navmesh import jit


def test_compiled_kernels_count_no_references_where_numba_can():
    if not jit.JIT:
        pytest.skip("numba is not installed (or IGPATH_NO_NUMBA): nothing is compiled")
    from numba.core.cpu import CPUTargetOptions

    assert jit._FLAGS.get("_nrt", True) is (not hasattr(CPUTargetOptions, "_nrt"))
    assert jit._FLAGS["cache"] is True and "fastmath" not in jit._FLAGS


@pytest.fixture
def plain_jit(monkeypatch):
    """The jit module as loaded without numba (IGPATH_NO_NUMBA), restored afterwards."""
    import importlib

    monkeypatch.setenv("IGPATH_NO_NUMBA", "1")
    try:
        yield importlib.reload(jit)
    finally:
        monkeypatch.delenv("IGPATH_NO_NUMBA")
        importlib.reload(jit)


def test_without_numba_a_kernel_is_the_function_itself(plain_jit):
    def f(x):
        return x + 1

    assert plain_jit.JIT is False and plain_jit.kernel(f) is f


def test_hot_kernels_are_inlined_and_the_rest_are_not():
    if not jit.JIT:
        pytest.skip("numba is not installed (or IGPATH_NO_NUMBA): nothing is compiled")
    from igpath.navmesh import kernel

    assert kernel._expand.targetoptions.get("inline") == "always"
    assert kernel._push.targetoptions.get("inline") == "always"
    assert "inline" not in kernel._run.targetoptions  # the entry point is called from Python
    assert kernel._run.targetoptions.get("_nrt", False) is jit._FLAGS.get("_nrt", True)


def test_without_numba_an_inlined_kernel_is_the_function_itself(plain_jit):
    def f(x):
        return x + 1

    assert plain_jit.inlined(f) is f
