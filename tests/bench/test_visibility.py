"""The visibility-graph oracle's solvability answers against its own shortest paths."""

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath.bench.visibility import VisibilityOracle


def _square(x, y, side):
    return np.array([[x, y], [x + side, y], [x + side, y + side], [x, y + side]], dtype=float)


def _frame(outer, inner):
    """Four walls around the origin (they overlap at the corners): a pocket inside."""
    o, i = outer, inner
    return [np.array([[-o, -o], [o, -o], [o, -i], [-o, -i]]),
            np.array([[-o, i], [o, i], [o, o], [-o, o]]),
            np.array([[-o, -o], [-i, -o], [-i, o], [-o, o]]),
            np.array([[i, -o], [o, -o], [o, o], [i, o]])]


def _disjoint_convex(rng, count, scale, offset):
    kept = []
    for centre in rng.uniform(0, 20, (count, 2)):
        hull = shapely.convex_hull(shapely.MultiPoint(centre + rng.uniform(-1.5, 1.5, (8, 2))))
        ring = np.asarray(hull.exterior.coords)[:-1]
        if all(shapely.Polygon(ring).distance(shapely.Polygon(k)) > 0.05 for k in kept):
            kept.append(ring)
    return [np.asarray(offset) + scale * r for r in kept]


def _components_by_search(oracle):
    """The connected components of the full visibility graph (every edge), by search."""
    n = len(oracle.nodes)
    label = [-1] * n
    for s in range(n):
        if label[s] >= 0:
            continue
        label[s], stack = s, [s]
        while stack:
            u = stack.pop()
            for v, _ in oracle.adjacency[u]:
                if label[v] < 0:
                    label[v] = s
                    stack.append(v)
    return label


def _same_partition(a, b):
    pairs = {(int(x), int(y)) for x, y in zip(a, b, strict=True)}
    return len(pairs) == len({x for x, _ in pairs}) == len({y for _, y in pairs})


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 100_000), count=st.sampled_from([1, 4, 12]),
       frame=st.sampled_from([(1.0, (0.0, 0.0)), (1e3, (5e5, 4e6)), (1e-3, (0.0, 0.0))]))
def test_solvable_many_is_where_shortest_many_is_finite(seed, count, frame):
    scale, offset = frame
    rng = np.random.default_rng(seed)
    polygons = _disjoint_convex(rng, count, scale, offset)
    # Walls with a pocket around a point, far from the rest: an end point there sees none.
    polygons += [np.asarray(offset) + scale * (w + 40.0) for w in _frame(3.0, 1.0)]
    union = shapely.union_all([shapely.Polygon(p) for p in polygons])
    ends = [p for p in np.asarray(offset) + scale * rng.uniform(-2, 22, (14, 2))
            if not union.contains(shapely.Point(p))]
    ends += [polygons[0][0], np.asarray(offset) + scale * np.array([40.2, 40.1]),
             np.asarray(offset) + scale * np.array([39.7, 40.5])]
    ends = np.array(ends)
    starts, goals = ends[:-1], ends[1:]
    oracle = VisibilityOracle(polygons)
    solvable = oracle.solvable_many(starts, goals)
    assert np.array_equal(solvable, np.isfinite(oracle.shortest_many(starts, goals)))
    assert solvable[-1] and not solvable[-2]  # in the pocket: to each other, not out
    assert _same_partition(oracle._components(), _components_by_search(oracle))


def test_components_seen_from_a_pocket_with_an_obstacle_inside():
    # A square inside the walls' pocket: its vertices are a second component of the graph,
    # so solvability compares the components each end point sees.
    polygons = _frame(6.0, 4.0) + [_square(-1.0, -1.0, 2.0)]
    oracle = VisibilityOracle(polygons)
    labels = oracle._components()
    assert len(set(labels.tolist())) == 2
    assert _same_partition(labels, _components_by_search(oracle))
    starts = np.array([[-3.0, 0.0], [-3.0, 0.0], [-3.0, 0.0], [10.0, 10.0]])
    goals = np.array([[3.0, 0.0], [10.0, 0.0], [-3.0, 0.5], [-10.0, 8.0]])
    solvable = oracle.solvable_many(starts, goals)
    assert solvable.tolist() == [True, False, True, True]
    assert np.array_equal(solvable, np.isfinite(oracle.shortest_many(starts, goals)))


def test_components_of_far_apart_groups_need_the_long_edges():
    # Each vertex's nearest vertices on other polygons lie in its own group: the first
    # round leaves two pieces, and the long candidate edges join them.
    polygons = [_square(0, 0, 1), _square(2, 0, 1), _square(100, 0, 1), _square(102, 0, 1)]
    oracle = VisibilityOracle(polygons)
    assert len(set(oracle._components().tolist())) == 1
    assert oracle.solvable_many(np.array([[-1.0, 0.5]]), np.array([[104.0, 0.5]])).tolist() == [
        True]


def test_no_polygons_and_equal_end_points():
    starts = np.array([[0.0, 0.0], [1.0, 1.0]])
    goals = np.array([[3.0, 4.0], [1.0, 1.0]])
    assert VisibilityOracle([]).solvable_many(starts, goals).tolist() == [True, True]
    inside = _frame(3.0, 1.0)
    assert VisibilityOracle(inside).solvable_many(np.array([[0.0, 0.0]]),
                                                  np.array([[0.0, 0.0]])).tolist() == [True]
