import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath.bench.oracle import (
    Reference,
    VisibilityOracle,
    check_path,
    check_paths,
    path_exists,
    shortest_free_length,
    tolerance,
)

SQUARE = np.array([[2.0, -1.0], [4.0, -1.0], [4.0, 1.0], [2.0, 1.0]])


def _frame(outer: float, inner: float) -> list[np.ndarray]:
    """Four walls around the origin: a closed ring with a hole inside."""
    o, i = outer, inner
    return [np.array([[-o, -o], [o, -o], [o, -i], [-o, -i]]),
            np.array([[-o, i], [o, i], [o, o], [-o, o]]),
            np.array([[-o, -o], [-i, -o], [-i, o], [-o, o]]),
            np.array([[i, -o], [o, -o], [o, o], [i, o]])]


def test_check_path_accepts_a_detour_and_names_each_breach():
    ref = Reference([SQUARE])
    start, goal = np.array([0.0, 0.0]), np.array([6.0, 0.0])
    good = np.array([start, [2.0, 1.0], [4.0, 1.0], goal])
    assert check_path(good, start, goal, ref, 0.0) is None
    assert "enters obstacle 0" in check_path(np.array([start, goal]), start, goal, ref, 0.0)
    assert "below the clearance" in check_path(good, start, goal, ref, 0.5)
    assert "not at the start" in check_path(good[1:], start, goal, ref, 0.0)
    assert "not at the goal" in check_path(good[:-1], start, goal, ref, 0.0)
    assert "non-finite" in check_path(np.array([start, [np.nan, 0], goal]), start, goal, ref, 0)


def test_hull_model_reference_fills_the_concavity():
    u_shape = np.array([[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3.0]])
    start, goal = np.array([1.5, 4.0]), np.array([1.5, 2.0])  # into the U's notch
    leg = np.array([start, goal])
    assert check_path(leg, start, goal, Reference([u_shape], "polygon"), 0.0) is None
    assert "enters" in check_path(leg, start, goal, Reference([u_shape], "hull"), 0.0)


def test_visibility_oracle_finds_the_shortest_detour():
    expected = 2 * math.hypot(2.0, 1.0) + 2.0  # over the top corners of the square
    assert shortest_free_length([0, 0], [6, 0], [SQUARE]) == pytest.approx(expected)
    assert VisibilityOracle([SQUARE]).shortest(np.array([0, 5.0]), np.array([6, 5.0])) == 6.0
    assert VisibilityOracle([]).shortest(np.array([0, 0.0]), np.array([3, 4.0])) == 5.0


def test_path_exists_in_and_out_of_a_closed_ring():
    walls = _frame(3.0, 2.0)
    inside, outside = np.array([0.0, 0.0]), np.array([5.0, 5.0])
    assert not path_exists(inside, outside, walls, 0.0)
    assert not path_exists(outside, inside, walls, 0.3)
    assert path_exists(inside, np.array([1.0, 1.0]), walls, 0.5)  # both inside
    assert path_exists(outside, np.array([-5.0, 4.0]), walls, 0.5)


def test_path_exists_through_a_slit_only_when_it_is_wider_than_twice_the_clearance():
    walls = _frame(3.0, 2.0)
    walls[3] = np.array([[2.0, -3.0], [3.0, -3.0], [3.0, -0.25], [2.0, -0.25]])  # right wall,
    walls.append(np.array([[2.0, 0.25], [3.0, 0.25], [3.0, 3.0], [2.0, 3.0]]))   # slit 0.5 wide
    inside, outside = np.array([0.0, 0.0]), np.array([5.0, 0.0])
    assert path_exists(inside, outside, walls, 0.0)
    assert path_exists(inside, outside, walls, 0.2)
    assert not path_exists(inside, outside, walls, 0.3)


def test_path_exists_without_obstacles_and_at_utm_coordinates():
    assert path_exists(np.zeros(2), np.ones(2), [], 0.5)
    utm = np.array([5.0e5, 4.0e6])
    walls = [w * 1e3 + utm for w in _frame(3.0, 2.0)]
    assert not path_exists(utm, utm + 5e3, walls, 100.0)
    assert tolerance(walls) > tolerance([SQUARE])


# -- the fast paths against plain all-pairs brute force ---------------------------------------
def _check_path_all_pairs(path, start, goal, reference, clearance, excused=(0, 0)):
    """check_path written out plainly: every leg against every obstacle."""
    path = np.asarray(path, dtype=np.float64)
    if not np.array_equal(path[0], start) or not np.array_equal(path[-1], goal):
        return "ends"
    tol = max(reference.tol, tolerance(path, start, goal))
    legs = [shapely.LineString([a, b]) if not np.array_equal(a, b) else shapely.Point(a)
            for a, b in zip(path[:-1], path[1:], strict=True)]
    with np.errstate(divide="ignore", invalid="ignore"):
        dist = np.array([[shapely.distance(leg, p) for p in reference.polys] for leg in legs])
    short = dist < max(clearance - tol - 1e-9 * clearance, 0.0)
    short[:excused[0]] = False
    short[len(short) - excused[1]:] = False
    for leg, k in zip(*np.nonzero(short), strict=True):
        return f"leg {leg} {path[leg].tolist()} -> {path[leg + 1].tolist()} is {dist[leg, k]!r}"
    for leg, k in zip(*np.nonzero(dist == 0.0), strict=True):
        core = reference.cores[k]
        if not core.is_empty and shapely.intersects(legs[leg], core):
            return f"leg {leg} {path[leg].tolist()} -> {path[leg + 1].tolist()} enters {k}"
    return None


def _random_convex(rng, count, scale=1.0, offset=(0.0, 0.0)):
    out = []
    for centre in rng.uniform(0, 20, (count, 2)):
        pts = centre + rng.uniform(-1.5, 1.5, (8, 2))
        hull = shapely.convex_hull(shapely.MultiPoint(pts))
        ring = np.asarray(hull.exterior.coords)[:-1]
        out.append(np.asarray(offset) + scale * ring)
    return out


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 100_000), clearance=st.sampled_from([0.0, 0.3, 1.0]),
       frame=st.sampled_from([(1.0, (0.0, 0.0)), (1e3, (5e5, 4e6)), (1e-3, (0.0, 0.0))]))
def test_check_path_names_the_same_breach_as_the_all_pairs_check(seed, clearance, frame):
    scale, offset = frame
    rng = np.random.default_rng(seed)
    rings = _random_convex(rng, 6, scale, offset)
    ref = Reference(rings)
    corners = np.vstack(rings)
    for _ in range(4):
        # Waypoints on obstacle corners (legs along edges and through corners), random
        # points, and a repeated waypoint (a leg of length zero).
        pts = [corners[rng.integers(len(corners))] if rng.uniform() < 0.5
               else np.asarray(offset) + scale * rng.uniform(-2, 22, 2) for _ in range(5)]
        pts.insert(2, pts[2])
        path = np.array(pts)
        excused = (int(rng.integers(0, 2)), int(rng.integers(0, 2)))
        fast = check_path(path, path[0], path[-1], ref, clearance * scale, excused)
        slow = _check_path_all_pairs(path, path[0], path[-1], ref, clearance * scale, excused)
        assert (fast is None) == (slow is None), (fast, slow)
        if fast is not None:
            assert fast.split(" is ")[0].split(" enters ")[0] == \
                slow.split(" is ")[0].split(" enters ")[0]


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 100_000), clearance=st.sampled_from([0.0, 0.5]))
def test_check_paths_gives_each_path_the_verdict_of_check_path(seed, clearance):
    rng = np.random.default_rng(seed)
    rings = _random_convex(rng, 6)
    ref = Reference(rings)
    corners = np.vstack(rings)
    paths = []
    for _ in range(12):
        n = int(rng.integers(2, 6))
        paths.append(np.array([corners[rng.integers(len(corners))] if rng.uniform() < 0.4
                               else rng.uniform(-2, 22, 2) for _ in range(n)]))
    paths.append(np.array([[0.0, 0.0], [np.nan, 1.0], [3.0, 3.0]]))  # a bad path among them
    paths.append(np.array([[-5.0, 30.0], [10.0, 35.0], [25.0, 30.0]]))  # far above them all
    starts = [p[0] for p in paths]
    goals = [p[-1] for p in paths]
    goals[3] = goals[3] + 1.0  # a path that does not end at its goal
    one_by_one = [check_path(p, a, b, ref, clearance, (1, 0))
                  for p, a, b in zip(paths, starts, goals, strict=True)]
    assert check_paths(paths, starts, goals, ref, clearance, (1, 0)) == one_by_one
    assert any(v is None for v in one_by_one) and any(v is not None for v in one_by_one)


def _brute_shortest(start, goal, polygons):
    """All vertex pairs and the end points tested with GEOS, then textbook Dijkstra."""
    nodes = [np.asarray(start, float), np.asarray(goal, float)] + [v for p in polygons for v in p]
    geoms = [shapely.Polygon(p) for p in polygons]

    def free(p, q):
        if np.array_equal(p, q):
            return True
        line = shapely.LineString([p, q])
        return not any(shapely.relate_pattern(line, g, "T********") for g in geoms)

    n = len(nodes)
    dist = [math.inf] * n
    dist[0] = 0.0
    done = [False] * n
    for _ in range(n):
        u = min((i for i in range(n) if not done[i]), key=lambda i: dist[i])
        if dist[u] == math.inf:
            break
        done[u] = True
        for v in range(n):
            if not done[v] and free(nodes[u], nodes[v]):
                dist[v] = min(dist[v], dist[u] + float(np.hypot(*(nodes[v] - nodes[u]))))
    return dist[1]


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 100_000))
def test_the_visibility_oracle_agrees_with_all_pairs_brute_force(seed):
    rng = np.random.default_rng(seed)
    rings = [r for r in _random_convex(rng, 8) if r is not None]
    # Keep them pairwise disjoint (the oracle's promise).
    kept = []
    for r in rings:
        if all(shapely.Polygon(r).distance(shapely.Polygon(k)) > 0.05 for k in kept):
            kept.append(r)
    oracle = VisibilityOracle(kept)
    union = shapely.union_all([shapely.Polygon(r) for r in kept])
    ends = [p for p in rng.uniform(-2, 22, (12, 2)) if not union.contains(shapely.Point(p))]
    ends += [kept[0][0]]  # a query from an obstacle's corner
    starts, goals = np.array(ends[:-1]), np.array(ends[1:])
    many = oracle.shortest_many(starts, goals)
    for s, g, length in zip(starts, goals, many, strict=True):
        assert length == pytest.approx(_brute_shortest(s, g, kept), rel=1e-12)
        assert oracle.shortest(s, g) == length


def test_check_paths_describes_odd_paths_among_usual_ones():
    ref = Reference([SQUARE])
    good = np.array([[0.0, 5.0], [6.0, 5.0]])
    through = np.array([[0.0, 0.0], [6.0, 0.0]])
    paths = [good, np.array([[0.0, 5.0]]), np.array([1.0, 2.0, 3.0]), good, good, through,
             good.astype(np.int64)]
    starts = [good[0], good[0], good[0], [0.0, 5.0], np.array([0.0, 5.0, 0.0]), through[0],
              np.array([0, 5])]
    goals = [good[-1], good[-1], good[-1], good[-1], good[-1], through[-1], good[-1]]
    verdicts = check_paths(paths, starts, goals, ref, 0.0)
    assert verdicts[0] is None and verdicts[3] is None and verdicts[6] is None
    assert verdicts[1] == "path has shape (1, 2)"
    assert verdicts[2] == "path has shape (3,)"
    assert verdicts[4].startswith("path begins at [0.0, 5.0], not at the start")
    assert verdicts[5].startswith("leg 0 [0.0, 0.0] -> [6.0, 0.0] enters obstacle 0")
    assert verdicts == [check_path(p, a, b, ref, 0.0)
                        for p, a, b in zip(paths, starts, goals, strict=True)]
    with pytest.raises(ValueError, match="differ in number"):
        check_paths(paths, starts[:-1], goals, ref, 0.0)
