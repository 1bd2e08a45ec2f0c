"""The compiled mesh derivations against brute-force oracles written from their definitions."""

from __future__ import annotations

import math
from collections import defaultdict, deque

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from igpath.navmesh import derive, distinct, jit, mesh, order
from igpath.navmesh.derive import components, derive_mesh, renumbered, seed_cells
from igpath.navmesh.mesh import _triangulate, constraints

BOX = (0.0, 0.0, 20.0, 20.0)
STRAIGHT = math.pi * (1 - 1e-9)
#: Vertices whose free angle is this close to ``straight`` may go either way.
FLAT = 1e-9


# --- scenes -----------------------------------------------------------------------------

def _polygons(geom) -> np.ndarray:
    parts = shapely.get_parts(geom)
    return parts[shapely.get_type_id(parts) == 3] if len(parts) else np.empty(0, dtype=object)


@st.composite
def random_polygons(draw):
    """A few boxes and triangles, unioned (obstacles never overlap), maybe with a hole."""
    polys = []
    for _ in range(draw(st.integers(0, 5))):
        x, y = draw(st.floats(1, 15)), draw(st.floats(1, 15))
        w, h = draw(st.floats(0.2, 4)), draw(st.floats(0.2, 4))
        polys.append(shapely.box(x, y, x + w, y + h) if draw(st.booleans())
                     else shapely.Polygon([(x, y), (x + w, y), (x, y + h)]))
    if polys and draw(st.booleans()):
        polys[0] = polys[0].difference(polys[0].centroid.buffer(0.05, quad_segs=1))
    return _polygons(shapely.union_all(polys)) if polys else np.empty(0, dtype=object)


@st.composite
def grid_cells(draw):
    """Unit cells of a 5 x 5 grid, unioned: squares touching at corners (pinches), holes
    touching their shell, and (segmentized) collinear points along the edges."""
    cells = draw(st.sets(st.tuples(st.integers(0, 4), st.integers(0, 4)), max_size=14))
    size = draw(st.sampled_from([1.0, 2.0, 3.0]))
    squares = [shapely.box(2 + i * size, 2 + j * size, 2 + (i + 1) * size, 2 + (j + 1) * size)
               for i, j in sorted(cells)]
    geoms = _polygons(shapely.union_all(squares)) if squares else np.empty(0, dtype=object)
    if len(geoms) and draw(st.booleans()):
        geoms = shapely.segmentize(geoms, draw(st.sampled_from([0.5, size / 2, size / 3])))
    return geoms


def touching_squares():
    return np.array([shapely.box(2, 2, 5, 5), shapely.box(5, 5, 8, 8),
                     shapely.box(8, 2, 11, 5), shapely.box(5, 2, 8, 3)], dtype=object)


def hole_touching_shell():
    shell = [(2, 2), (12, 2), (12, 12), (2, 12)]
    hole = [(2, 7), (7, 4), (10, 7), (7, 10)]  # touches the shell at (2, 7)
    return np.array([shapely.Polygon(shell, [hole])], dtype=object)


def collinear_grid():
    line = [(float(x), 3.0) for x in range(3, 14)]  # eleven collinear points on one side
    poly = shapely.Polygon(line + [(13.0, 9.0), (8.0, 9.0), (8.0, 6.0), (3.0, 6.0)])
    return np.array([poly, shapely.box(14, 14, 16, 16), shapely.box(16, 16, 18, 18)],
                    dtype=object)


FIXED = [touching_squares(), hole_touching_shell(), collinear_grid(), np.empty(0, dtype=object)]
SCENES = st.one_of(random_polygons(), grid_cells(), st.sampled_from(FIXED))


def triangulated(geoms):
    points, edges = constraints(geoms, BOX)
    return _triangulate(points, edges)


# --- oracles ----------------------------------------------------------------------------

def directed_edges(tri):
    """Every triangle side ``(a, b)`` -> the (triangle, side) slots that run it."""
    runs = defaultdict(list)
    for t in range(len(tri)):
        for k in range(3):
            runs[int(tri[t, k]), int(tri[t, (k + 1) % 3])].append((t, k))
    return runs


def adjacency_oracle(tri, free):
    runs = directed_edges(tri)
    adjacent = np.full(tri.shape, -1)
    edge = np.full(tri.shape, -1)
    for t in range(len(tri)):
        for k in range(3):
            a, b = int(tri[t, k]), int(tri[t, (k + 1) % 3])
            assert len(runs[a, b]) == 1  # a valid triangulation runs each side once
            other = runs.get((b, a), [])
            assert len(other) <= 1
            if other and free[t] and free[other[0][0]]:
                adjacent[t, k], edge[t, k] = other[0]
    return adjacent, edge


def corner_angle(xy, tri, t, k):
    v, a, b = xy[tri[t, k]], xy[tri[t, (k + 1) % 3]], xy[tri[t, (k + 2) % 3]]
    u, w = a - v, b - v
    return math.atan2(abs(u[0] * w[1] - u[1] * w[0]), u[0] * w[0] + u[1] * w[1])


def free_angles(xy, tri, free):
    total = np.zeros(len(xy))
    for t in np.flatnonzero(free):
        for k in range(3):
            total[tri[t, k]] += corner_angle(xy, tri, t, k)
    return total


def fans_at(v, tri, free, adjacent):
    """Flood the free triangles at ``v`` through their shared free sides at ``v``."""
    at = [t for t in np.flatnonzero(free) if v in tri[t]]
    fans, seen = [], set()
    for t0 in at:
        if t0 in seen:
            continue
        fan, todo = [], [t0]
        seen.add(t0)
        while todo:
            t = todo.pop()
            fan.append(t)
            for k in range(3):
                n = adjacent[t, k]
                if v in (tri[t, k], tri[t, (k + 1) % 3]) and n >= 0 and n not in seen:
                    seen.add(n)
                    todo.append(n)
        fans.append(fan)
    return fans


def closed(fan, v, tri, adjacent):
    """Whether the fan goes all the way around ``v`` (both its sides at v are free)."""
    return all(adjacent[t, k] >= 0 for t in fan for k in range(3)
               if v in (tri[t, k], tri[t, (k + 1) % 3]))


def boundary_sides(v, fan, tri, adjacent):
    """The fan's sides at ``v`` without a free neighbour: out of v (v -> a) and into it."""
    out, into = [], []
    for t in fan:
        for k in range(3):
            a, b = int(tri[t, k]), int(tri[t, (k + 1) % 3])
            if adjacent[t, k] < 0 and a == v:
                out.append(b)
            elif adjacent[t, k] < 0 and b == v:
                into.append(a)
    return out, into


def component_oracle(tri, free):
    """BFS over the free triangles, joined when they share a vertex."""
    at = defaultdict(list)
    for t in np.flatnonzero(free):
        for v in tri[t]:
            at[int(v)].append(int(t))
    label = np.full(len(tri), -1)
    for t0 in np.flatnonzero(free):
        if label[t0] >= 0:
            continue
        members, todo, seen = [], deque([int(t0)]), {int(t0)}
        while todo:
            t = todo.popleft()
            members.append(t)
            for v in tri[t]:
                for n in at[int(v)]:
                    if n not in seen:
                        seen.add(n)
                        todo.append(n)
        label[members] = min(int(v) for t in members for v in tri[t])
    return label


# --- derive_mesh ------------------------------------------------------------------------

def check_derived(xy, tri, nb, free, straight):
    d = derive_mesh(xy, tri, nb, free, straight)
    adjacent, edge = adjacency_oracle(tri, free)
    assert np.array_equal(d["adjacent"], adjacent)
    assert np.array_equal(d["adjacent_edge"], edge)

    start, order = d["start"], d["order"]
    assert start[0] == 0 and start[-1] == 3 * len(tri) and len(order) == 3 * len(tri)
    for v in range(len(xy)):
        slots = [3 * t + k for t in range(len(tri)) for k in range(3) if tri[t, k] == v]
        assert order[start[v]:start[v + 1]].tolist() == slots

    angles = free_angles(xy, tri, free)
    sure = np.abs(angles - straight) > FLAT
    assert np.array_equal(d["corner"][sure], (angles > straight)[sure])

    for v in range(len(xy)):
        fans = fans_at(v, tri, free, adjacent)
        open_fans = [f for f in fans if not closed(f, v, tri, adjacent)]
        assert d["fans"][v] == len(open_fans), v
        if not open_fans:  # no free space, or free all around: no boundary side at v
            assert d["wedge"][v].tolist() == [-1, -1], v
        elif len(fans) == 1:
            out, into = boundary_sides(v, fans[0], tri, adjacent)
            assert len(out) == 1 and len(into) == 1
            assert d["wedge"][v].tolist() == [out[0], into[0]], v
            # The fan sweeps counter-clockwise from the side to w0 to the side to w1.
            p, q = xy[out[0]] - xy[v], xy[into[0]] - xy[v]
            sweep = (math.atan2(q[1], q[0]) - math.atan2(p[1], p[0])) % (2 * math.pi)
            assert abs(sweep - angles[v]) < 1e-9 or abs(sweep + 2 * math.pi - angles[v]) < 1e-9

    assert np.array_equal(d["component"], component_oracle(tri, free))
    return d


@given(SCENES)
def test_derive_mesh_against_oracles(geoms):
    check_derived(*triangulated(geoms), STRAIGHT)


@given(st.sampled_from(FIXED[:3]) | random_polygons() | grid_cells(),
       st.floats(math.pi * (1 - 1e-7), math.pi * (1 - 1e-13)))
def test_corner_follows_any_straight_just_below_pi(geoms, straight):
    check_derived(*triangulated(geoms), straight)


def test_the_fixed_scenes_hold_what_they_are_for():
    """Guard the oracles against vacuity: pinches, a hole's own component, flat vertices."""
    d = check_derived(*triangulated(touching_squares()), STRAIGHT)
    assert (d["fans"] >= 2).sum() >= 2  # (5, 5) and (8, 5) at least
    xy, tri, nb, free = triangulated(hole_touching_shell())
    d = check_derived(xy, tri, nb, free, STRAIGHT)
    # The hole's free space meets the outside at the pinch: one component through a vertex.
    assert len(set(d["component"][free].tolist())) == 1
    pinch = np.flatnonzero((xy == [2.0, 7.0]).all(axis=1))
    assert d["fans"][pinch].tolist() == [2]
    xy, tri, nb, free = triangulated(collinear_grid())
    d = check_derived(xy, tri, nb, free, STRAIGHT)
    flat = np.flatnonzero((xy[:, 1] == 3.0) & (xy[:, 0] > 3) & (xy[:, 0] < 13))
    # A straight angle is above ``straight`` (pi less a slack): flat vertices are corners.
    assert len(flat) == 9 and d["corner"][flat].all()


@pytest.mark.parametrize("bend", [-1e-5, -2e-6, -5e-7, -1e-8, 1e-8, 5e-7, 2e-6, 1e-5])
def test_nearly_flat_vertices_either_side_of_the_unclear_band(bend):
    """A vertex bent off a straight side by ``bend`` radians (reflex when negative): on
    both sides of the wedge test's 1e-6 band the corner is the angle sum's answer."""
    # The obstacle lies below A - V - B; the free angle at V is pi - bend.
    far = (8.0 + 3.0 * math.cos(bend), 5.0 + 3.0 * math.sin(bend))
    poly = shapely.Polygon([(5.0, 2.0), (11.0, 2.0), far, (8.0, 5.0), (5.0, 5.0)])
    xy, tri, nb, free = triangulated(np.array([poly], dtype=object))
    d = check_derived(xy, tri, nb, free, STRAIGHT)
    (v,) = np.flatnonzero((xy == [8.0, 5.0]).all(axis=1))
    angle = free_angles(xy, tri, free)[v]
    assert angle == pytest.approx(math.pi - bend, abs=1e-12)
    assert d["corner"][v] == (bend < 0)


def test_derive_mesh_without_triangles_and_with_a_lone_vertex():
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [5.0, 5.0]])
    tri = np.array([[0, 1, 2], [1, 3, 2]], dtype=np.int64)
    nb = np.array([[-1, 1, -1], [-1, -1, 0]], dtype=np.int64)
    for free in ([True, True], [True, False], [False, False]):
        d = check_derived(xy, tri, nb, np.array(free), STRAIGHT)
        assert d["fans"][4] == 0 and d["wedge"][4].tolist() == [-1, -1] and not d["corner"][4]
    d = derive_mesh(xy, np.empty((0, 3), dtype=np.int64), np.empty((0, 3), dtype=np.int64),
                    np.empty(0, dtype=np.bool_), STRAIGHT)
    assert d["start"].tolist() == [0] * 6 and len(d["order"]) == 0
    assert not d["corner"].any() and (d["fans"] == 0).all() and (d["wedge"] == -1).all()


# --- components -------------------------------------------------------------------------

@st.composite
def graphs(draw):
    n = draw(st.integers(0, 30))
    if n == 0:
        return 0, [], []
    edges = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)),
                          max_size=40))
    return n, [e[0] for e in edges], [e[1] for e in edges]


@given(graphs())
def test_components_against_bfs(graph):
    n, u, v = graph
    near = defaultdict(set)
    for a, b in zip(u, v, strict=True):
        near[a].add(b)
        near[b].add(a)
    want = [-1] * n
    for s in range(n):  # ascending: a component is first reached from its least node
        if want[s] >= 0:
            continue
        todo = deque([s])
        want[s] = s
        while todo:
            x = todo.popleft()
            for y in near[x]:
                if want[y] < 0:
                    want[y] = s
                    todo.append(y)
    got = components(n, np.array(u, dtype=np.int64), np.array(v, dtype=np.int64))
    assert got.tolist() == want


# --- seed_cells -------------------------------------------------------------------------

def centroids(xy, tri):
    return xy[tri].mean(axis=1)


@given(SCENES, st.sampled_from([BOX, (0.0, 0.0, 10.0, 10.0), (3.0, 5.0, 9.0, 17.0),
                                (-50.0, -50.0, -40.0, -40.0)]))
def test_seed_cells(geoms, box):
    xy, tri, _, _ = triangulated(geoms)
    side, seeds = seed_cells(xy, tri, box)
    c = centroids(xy, tri)
    inside = ((c[:, 0] >= box[0]) & (c[:, 0] <= box[2]) & (c[:, 1] >= box[1])
              & (c[:, 1] <= box[3]))
    count = max(int(inside.sum()), 1)
    assert side >= 1 and len(seeds) == side * side
    assert side == 1 or side * side <= count / 2 < (side + 1) ** 2  # about two a cell
    if not inside.any():
        assert (seeds == -1).all()
        return
    assert ((seeds >= 0) & (seeds < len(tri))).all()
    w, h = (box[2] - box[0]) / side, (box[3] - box[1]) / side
    eps = 1e-9 * max(w, h)
    filled, unclear = [], []
    for cell in range(side * side):
        cx, cy = cell % side, cell // side
        x0, y0 = box[0] + cx * w, box[1] + cy * h
        near = inside & (c[:, 0] >= x0 - eps) & (c[:, 0] <= x0 + w + eps) & (
            c[:, 1] >= y0 - eps) & (c[:, 1] <= y0 + h + eps)
        strict = inside & (c[:, 0] > x0 + eps) & (c[:, 0] < x0 + w - eps) & (
            c[:, 1] > y0 + eps) & (c[:, 1] < y0 + h - eps)
        if strict.any():  # filled: the last triangle whose centroid lies in the cell
            s = seeds[cell]
            assert near[s] and s >= np.flatnonzero(strict).max()
            filled.append(cell)
        elif near.any():
            unclear.append(cell)  # only centroids on the cell's sides: either way
    empty = [cell for cell in range(side * side) if cell not in filled and cell not in unclear]
    for cell in empty:  # an empty cell takes the next filled cell's seed, the last one's at the end
        later = [f for f in filled + unclear if f > cell]
        if later and min(later) in filled:
            assert seeds[cell] == seeds[min(later)]
        elif not later and filled and max(filled + unclear) in filled:
            assert seeds[cell] == seeds[max(filled)]


# --- renumbered -------------------------------------------------------------------------

@given(SCENES, st.booleans(), st.randoms(use_true_random=False))
def test_renumbered_is_the_arrays_mapped_through_the_ranks(geoms, keep, rnd):
    xy, tri, nb, free = triangulated(geoms)
    d = derive_mesh(xy, tri, nb, free, STRAIGHT)
    n = len(xy)
    perm = None if keep else np.array(rnd.sample(range(n), n), dtype=np.int64)
    v_rank, t_rank, rxy, rtri, radj, redge, rcorner, rwedge = renumbered(
        xy, tri, free, d["adjacent"], d["adjacent_edge"], d["corner"], d["wedge"], perm)
    assert v_rank[-1] == -1 and t_rank[-1] == -1
    assert sorted(v_rank[:-1].tolist()) == list(range(n))
    if perm is not None:
        assert v_rank[perm].tolist() == list(range(n))
    else:
        assert v_rank[:-1].tolist() == list(range(n))
    free_ids = np.flatnonzero(free)
    assert (t_rank[:-1][~free] == -1).all()
    assert sorted(t_rank[free_ids].tolist()) == list(range(len(free_ids)))
    for v in range(n):
        r = v_rank[v]
        assert rxy[r].tolist() == xy[v].tolist()
        assert rcorner[r] == d["corner"][v]
        assert rwedge[r].tolist() == [v_rank[w] if w >= 0 else -1 for w in d["wedge"][v]]
    for t in free_ids:
        r = t_rank[t]
        assert rtri[r].tolist() == [v_rank[x] for x in tri[t]]
        assert radj[r].tolist() == [t_rank[a] if a >= 0 else -1 for a in d["adjacent"][t]]
        assert redge[r].tolist() == d["adjacent_edge"][t].tolist()
    first = rtri.min(axis=1) if len(rtri) else rtri
    if perm is None:
        assert t_rank[free_ids].tolist() == list(range(len(free_ids)))
    else:  # a free triangle goes where its first vertex in the new order is
        assert (np.diff(first) >= 0).all()


# --- compiled against plain Python ------------------------------------------------------

def _plain(monkeypatch):
    """Swap every compiled kernel of the modules below for its plain-Python function."""
    for module in (derive, distinct, mesh, order):
        for name in dir(module):
            f = getattr(module, name)
            if hasattr(f, "py_func"):
                monkeypatch.setattr(module, name, f.py_func)


def _outputs(xy, tri, nb, free, geoms):
    d = derive_mesh(xy, tri, nb, free, STRAIGHT)
    rng = np.random.default_rng(3)
    out = [d[key] for key in sorted(d)]
    out += list(seed_cells(xy, tri, BOX)[1:])
    out += list(renumbered(xy, tri, free, d["adjacent"], d["adjacent_edge"], d["corner"],
                           d["wedge"], rng.permutation(len(xy))))
    out += list(components(len(xy), tri[:, 0], tri[:, 1]))
    points, edges = constraints(geoms, BOX)
    out += [points, edges, *mesh.cdt(points, edges)[1:]]
    out.append(order.morton_order(xy))
    out.append(order.morton_order(xy[tri].mean(axis=1)))
    return out


@pytest.mark.parametrize("geoms", FIXED[:3])
def test_compiled_and_plain_python_agree(geoms, monkeypatch):
    if not jit.JIT:
        pytest.skip("numba is not installed (or IGPATH_NO_NUMBA): nothing is compiled")
    xy, tri, nb, free = triangulated(geoms)
    compiled = _outputs(xy, tri, nb, free, geoms)
    _plain(monkeypatch)
    assert not hasattr(derive._derive, "py_func") and not hasattr(order._keys, "py_func")
    plain = _outputs(xy, tri, nb, free, geoms)
    assert len(plain) == len(compiled)
    for a, b in zip(compiled, plain, strict=True):
        assert np.array_equal(a, b)
