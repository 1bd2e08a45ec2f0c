"""The two-strip mesh built from several threads, a forked child and a fresh process.

Meshes and planners built at once from many Python threads (the strips share one worker
thread) equal a serial build, in a forked child after the parent used the worker, and in a
fresh interpreter whose kernels are first used from four threads (compiled and plain).
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
import shapely

import igpath
from igpath.navmesh import strips
from igpath.navmesh.mesh import build_navmesh


def _scene(i):
    rng = np.random.default_rng(i)
    polys = [shapely.box(x, y, x + 1, y + 1) for x, y in rng.uniform(0, 8, (5, 2))]
    polys += [shapely.box(x, y, x + 1, y + 1) for x, y in rng.uniform(11, 19, (5, 2))]
    parts = shapely.get_parts(shapely.union_all(polys))
    return np.array(parts, dtype=object), (-1.0, -1.0, 21.0, 21.0)


def _build(i):
    geoms, box = _scene(i)
    m = build_navmesh(geoms, box)
    return m.vertices, m.triangles, m.neighbours, m.free


def test_meshes_built_from_many_threads_equal_a_serial_build(split):
    serial = [_build(i) for i in range(12)]
    assert len(split) == 12
    with ThreadPoolExecutor(max_workers=6) as pool:
        parallel = list(pool.map(_build, list(range(12)) * 3))
    for i, got in enumerate(parallel):
        for a, b in zip(serial[i % 12], got, strict=True):
            assert np.array_equal(a, b)


def _forked_build(i):
    strips.SPLIT_MIN_POINTS = 0
    v, t, n, f = _build(i)
    return v.tolist(), t.tolist()


@pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods(), reason="no fork")
def test_a_forked_child_builds_after_the_parent_used_the_worker(split):
    _build(0)  # the parent's worker thread exists now
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(1) as pool:
        v, t = pool.apply_async(_forked_build, (0,)).get(timeout=60)
    want = _build(0)
    assert np.array_equal(np.array(v), want[0]) and np.array_equal(np.array(t), want[1])


_FRESH = """
import hashlib, sys
from concurrent.futures import ThreadPoolExecutor
import numpy as np
sys.path.insert(0, sys.argv[1])
from igpath.navmesh import strips
import test_strips_threads as T
strips.SPLIT_MIN_POINTS = 0
with ThreadPoolExecutor(max_workers=4) as pool:  # the kernels' first use, from 4 threads
    built = list(pool.map(T._build, range(8)))
h = hashlib.sha256()
for arrays in built:
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
print(h.hexdigest())
"""


@pytest.mark.parametrize("no_numba", ["0", "1"])
def test_a_fresh_process_building_from_threads_equals_this_one(no_numba, split):
    import hashlib
    import os
    import subprocess
    import sys
    from pathlib import Path

    h = hashlib.sha256()
    for i in range(8):
        for a in _build(i):
            h.update(np.ascontiguousarray(a).tobytes())
    env = {**os.environ, "IGPATH_NO_NUMBA": no_numba}
    here = str(Path(__file__).parent)
    out = subprocess.run([sys.executable, "-c", _FRESH, here], env=env, capture_output=True,
                         text=True, timeout=300, check=True)
    assert out.stdout.strip() == h.hexdigest()


def _planned(i):
    geoms, _ = _scene(i)
    env = igpath.Environment(list(geoms), clearance=0.1)
    out = []
    for s, g in [((-0.5, -0.5), (20.5, 20.5)), ((9.5, 0.2), (9.6, 19.9)),
                 ((0.1, 19.9), (19.9, 0.1))]:
        try:
            res = env.plan(s, g, "polyanya", model="polygon", landmarks=4)
        except igpath.InvalidInputError:
            out.append(None)
            continue
        out.append((res.status, res.length, res.path.tolist()))
    return out


def test_planners_prepared_from_many_threads_equal_serial_ones(split):
    serial = [_planned(i) for i in range(8)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(_planned, list(range(8)) * 2))
    assert all(p == serial[i % 8] for i, p in enumerate(parallel))
    assert len(split) >= 8
