"""The kernels work where numba cannot write its cache, and can be switched off."""

import os
import stat
import subprocess
import sys
from pathlib import Path

from igpath import kernels

SRC = str(Path(__file__).resolve().parents[2] / "src")

_PROBE = (
    "import numpy as np, igpath\n"
    "from igpath import kernels\n"
    "env = igpath.Environment([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0)\n"
    "res = env.plan((0, 0), (6, 0), 'igp')\n"
    "print(kernels.enabled(), env.workspace.covers().pack is not None, res.status.name,"
    " round(res.length, 9))\n"
)


def _run(env_extra, cwd):
    env = {**os.environ, "PYTHONPATH": SRC, **env_extra}
    return subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True,
                          env=env, cwd=cwd, timeout=600, check=False)


def test_read_only_cache_dir_still_works(tmp_path):
    cache = tmp_path / "cache"
    cache.mkdir()
    cache.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        proc = _run({"NUMBA_CACHE_DIR": str(cache)}, tmp_path)
    finally:
        cache.chmod(stat.S_IRWXU)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["True", "True", "SUCCESS", "6.472135955"]


def test_unusable_cache_dir_still_works(tmp_path):
    # Below a regular file no folder can be made, not even by root (who ignores chmod).
    blocker = tmp_path / "file"
    blocker.write_text("")
    proc = _run({"NUMBA_CACHE_DIR": str(blocker / "cache")}, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["True", "True", "SUCCESS", "6.472135955"]


def test_kernel_compiles_without_a_cache_when_numba_refuses_one(monkeypatch):
    import numba

    from igpath.kernels.compile import kernel

    real = numba.njit
    calls = []

    def njit(*args, cache=False, **kw):
        calls.append(cache)
        if cache:
            raise RuntimeError("cannot cache function 'f': no locator available for file")
        return real(*args, cache=cache, **kw)

    monkeypatch.setattr(numba, "njit", njit)

    def add(x, y):
        return x + y

    compiled = kernel(add)
    assert calls == [True, False]
    assert compiled(2.0, 3.5) == 5.5


def test_switched_off_by_the_environment(tmp_path):
    # Off: nothing is packed for the kernels (and numba is not needed to plan).
    proc = _run({"IGPATH_KERNELS": "0"}, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["False", "False", "SUCCESS", "6.472135955"]


def test_use_restores_the_previous_state():
    before = kernels.enabled()
    with kernels.use(False):
        assert not kernels.enabled()
        with kernels.use(True):
            assert kernels.enabled() == kernels.available()
    assert kernels.enabled() == before


def test_leaf_kernel_compiles_without_reference_counting():
    import numpy as np

    from igpath.kernels.compile import leaf_kernel

    def total(a, lo, hi):
        s = 0.0
        for i in range(lo, hi):
            s += a[i]
        return s

    compiled = leaf_kernel(total)
    assert compiled.targetoptions.get("_nrt") is False
    a = np.arange(10.0)
    a.flags.writeable = False
    assert compiled(a, 2, 7) == total(a, 2, 7) == 20.0


def test_leaf_kernel_falls_back_without_a_cache_and_without_the_option(monkeypatch):
    import numba

    from igpath.kernels import compile as kc

    real = numba.njit
    calls = []

    def njit(*args, cache=False, **kw):
        calls.append((cache, "_nrt" in kw))
        if cache:
            raise RuntimeError("cannot cache function 'f': no locator available for file")
        return real(*args, cache=cache, **kw)

    monkeypatch.setattr(numba, "njit", njit)

    def add(x, y):
        return x + y

    assert kc.leaf_kernel(add)(2.0, 3.5) == 5.5
    assert calls == [(True, True), (False, True)]
    calls.clear()
    monkeypatch.setattr(kc, "_knows_nrt_option", lambda: False)  # a numba without it
    assert kc.leaf_kernel(add)(2.0, 3.5) == 5.5
    assert calls == [(True, False), (False, False)]
