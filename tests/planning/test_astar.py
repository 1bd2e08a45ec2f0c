import heapq
import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import igpath
from igpath import InvalidInputError, PlanStatus
from igpath.errors import PlanningFailure
from igpath.generate import random_obstacles
from igpath.planning.astar import _octile_heuristic, rasterize
from igpath.planning.base import Deadline, PlanningTimeout

SQ2 = math.sqrt(2)


# -- oracles written out plainly -------------------------------------------------------------
def brute_blocked(env, grid):
    """Cell-by-cell rasterisation: a cell is blocked if its closed square meets a cover."""
    rows, cols = grid.shape
    covers = [shapely.Polygon(v) for v in env.planning_obstacles().vertices]
    out = np.zeros((rows, cols), dtype=bool)
    for r in range(rows):
        for c in range(cols):
            x0 = grid.origin[0] + c * grid.resolution
            y0 = grid.origin[1] + r * grid.resolution
            cell = shapely.box(x0, y0, x0 + grid.resolution, y0 + grid.resolution)
            out[r, c] = any(cell.intersects(p) for p in covers)
    return out


def holding_cells(grid, p):
    rows, cols = grid.shape
    res = grid.resolution
    out = []
    for r in range(rows):
        for c in range(cols):
            x0 = grid.origin[0] + c * res
            y0 = grid.origin[1] + r * res
            tol = 1e-9 * res
            if x0 - tol <= p[0] <= x0 + res + tol and y0 - tol <= p[1] <= y0 + res + tol:
                out.append((r, c))
    return out


def centre(grid, r, c):
    return grid.origin + grid.resolution * (np.array([c, r]) + 0.5)


def dijkstra_length(grid, start, goal):
    """Textbook Dijkstra on the 8-connected free cells without corner cutting.

    Sources are the free cells holding the start (cost: distance start → centre); the answer
    adds the distance from a free cell holding the goal to the goal.
    """
    blocked = grid.blocked
    rows, cols = blocked.shape
    res = grid.resolution
    dist = {}
    heap = []
    for r, c in holding_cells(grid, start):
        if not blocked[r, c]:
            d = float(np.linalg.norm(start - centre(grid, r, c)))
            heapq.heappush(heap, (d, r, c))
    done = set()
    while heap:
        d, r, c = heapq.heappop(heap)
        if (r, c) in done:
            continue
        done.add((r, c))
        dist[(r, c)] = d
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                if dr == dc == 0:
                    continue
                nr, nc = r + dr, c + dc
                if not (0 <= nr < rows and 0 <= nc < cols) or blocked[nr, nc]:
                    continue
                if dr and dc and (blocked[r + dr, c] or blocked[r, c + dc]):
                    continue
                step = res * (SQ2 if dr and dc else 1.0)
                heapq.heappush(heap, (d + step, nr, nc))
    best = math.inf
    for r, c in holding_cells(grid, goal):
        if (r, c) in dist:
            best = min(best, dist[(r, c)] + float(np.linalg.norm(goal - centre(grid, r, c))))
    return best


def enters_any(path, env):
    line = shapely.LineString(path)
    return any(shapely.relate_pattern(line, shapely.Polygon(c), "T********") for c in env.covers)


# -- unit pieces ------------------------------------------------------------------------------
def test_octile_heuristic_matches_the_two_move_decomposition():
    width, res = 40, 0.5
    one = _octile_heuristic([(20, 20)], width, res)
    two = _octile_heuristic([(20, 20), (0, 0)], width, res)
    for dr, dc in [(0, 0), (3, 0), (0, -4), (2, 5), (-7, -7)]:
        diag = min(abs(dr), abs(dc))
        straight = max(abs(dr), abs(dc)) - diag
        cell = (20 + dr) * width + (20 + dc)
        assert one(cell) == pytest.approx(res * (straight + SQ2 * diag))
        assert two(cell) <= one(cell)  # the nearer of two targets


@pytest.mark.parametrize("resolution", [1.0, 0.5, 0.7])
def test_rasterize_matches_cell_by_cell_intersection(resolution):
    obstacles = random_obstacles(16, 8, seed=4, radius=(1.0, 2.5))
    env = igpath.Environment(obstacles, clearance=0.3, bounds=[0, 0, 16, 16])
    grid = env.planner("astar", resolution=resolution).grid
    assert grid is not None
    np.testing.assert_array_equal(grid.blocked, brute_blocked(env, grid))
    assert grid.blocked.any() and not grid.blocked.all()


def test_rasterize_with_no_obstacles_is_all_free():
    env = igpath.Environment([], bounds=[0, 0, 5, 5])
    res = env.plan((0.5, 0.5), (4.5, 3.5), "astar")
    assert res.success
    # Diagonal first, then straight: 3 diagonal moves and 1 straight one between centres.
    assert res.length == pytest.approx(3 * SQ2 + 1)
    assert rasterize(env.planning_obstacles(), np.zeros(2), 1.0, (5, 5)).sum() == 0


# -- the oracle: lengths equal a textbook Dijkstra on the same grid ---------------------------
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), res=st.sampled_from([1.0, 0.5]),
       gx=st.floats(2, 19), gy=st.floats(2, 19))
def test_length_equals_grid_dijkstra(seed, res, gx, gy):
    obstacles = random_obstacles(20, 10, seed=seed, radius=(1.0, 2.5))
    env = igpath.Environment(obstacles, clearance=0.5, bounds=[0, 0, 20, 20])
    goal = np.array([gx, gy])
    try:
        env.check_endpoint(goal, "goal")
    except InvalidInputError:
        return  # the generator's goal fell in an obstacle: not a query
    planner = env.planner("astar", resolution=res)
    result = env.plan((1, 1), goal, "astar", resolution=res)
    grid = planner.grid
    expected = dijkstra_length(grid, env.to_local(np.array([1.0, 1.0])), env.to_local(goal))
    if math.isinf(expected):
        assert result.status in (PlanStatus.NO_PATH, PlanStatus.FAILED)
    else:
        assert result.status is PlanStatus.SUCCESS, result.message
        assert result.length == pytest.approx(expected, rel=1e-9)
        reverse = env.plan(goal, (1, 1), "astar", resolution=res)
        assert reverse.length == pytest.approx(expected, rel=1e-9)


def test_start_on_a_cell_corner_uses_any_free_cell_holding_it():
    # (1, 1) is a corner of four unit cells; the obstacle blocks the one up and to the right.
    square = [(1.2, 1.2), (1.8, 1.2), (1.8, 1.8), (1.2, 1.8)]
    env = igpath.Environment([square], clearance=0.0, bounds=[0, 0, 6, 6])
    res = env.plan((1, 1), (4.5, 0.5), "astar")
    assert res.success
    grid = env.planner("astar").grid
    expected = dijkstra_length(grid, env.to_local(np.array([1.0, 1.0])),
                               env.to_local(np.array([4.5, 0.5])))
    assert res.length == pytest.approx(expected)
    # Through the free cell below the corner: 0.707 to (1.5, 0.5), then 3 straight moves.
    assert res.length == pytest.approx(math.sqrt(0.5) + 3.0)


# -- every path collision-free ----------------------------------------------------------------
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), res=st.sampled_from([1.0, 0.5, 0.3]),
       clearance=st.sampled_from([0.0, 0.5]), bounded=st.booleans())
def test_paths_are_collision_free_on_random_scenarios(seed, res, clearance, bounded):
    sc = igpath.generate.random_scenario(25, 12, seed, goals=3, clearance=clearance,
                                         radius=(1.0, 3.0))
    env = igpath.Environment(sc.obstacles, clearance=clearance,
                             bounds=sc.bounds if bounded else None)
    for goal in sc.goals:
        result = env.plan(sc.start, goal, "astar", resolution=res)
        assert "invalid path" not in result.message
        if result.success:
            assert not enters_any(result.path, env)
            assert result.min_clearance >= clearance * (1 - 1e-7)
            np.testing.assert_array_equal(result.path[0], sc.start)
            np.testing.assert_array_equal(result.path[-1], goal)
        else:
            assert result.status in (PlanStatus.FAILED, PlanStatus.NO_PATH)
            assert "blocked grid cell" in result.message or result.status is PlanStatus.NO_PATH


def test_collinear_cell_centres_are_dropped():
    env = igpath.Environment([], bounds=[0, 0, 10, 3])
    res = env.plan((0.5, 1.5), (9.5, 1.5), "astar")
    assert res.path.tolist() == [[0.5, 1.5], [9.5, 1.5]]
    assert res.stats["grid_waypoints"] == 10


def test_no_corner_cutting_between_diagonal_blocks():
    # Two unit squares meeting only diagonally at (2, 2): the diagonal move between the free
    # cells at (1.5, 2.5) and (2.5, 1.5) would pass their shared corner, so it is not taken.
    a = [(1.1, 1.1), (1.9, 1.1), (1.9, 1.9), (1.1, 1.9)]
    b = [(2.1, 2.1), (2.9, 2.1), (2.9, 2.9), (2.1, 2.9)]
    env = igpath.Environment([a, b], clearance=0.0, bounds=[0, 0, 4, 4])
    res = env.plan((1.5, 2.5), (2.5, 1.5), "astar")
    assert res.success
    assert res.length > SQ2 + 1e-9
    assert res.length == pytest.approx(dijkstra_length(
        env.planner("astar").grid, env.to_local(np.array([1.5, 2.5])),
        env.to_local(np.array([2.5, 1.5]))))


# -- failure statuses -------------------------------------------------------------------------
def test_start_in_a_blocked_cell_fails_with_the_reason():
    square = [(2, 2), (4, 2), (4, 4), (2, 4)]
    env = igpath.Environment([square], clearance=0.0, bounds=[0, 0, 10, 10])
    res = env.plan((1.9, 3.0), (8, 8), "astar")  # the cell [1, 2] x [3, 4] touches the square
    assert res.status is PlanStatus.FAILED
    assert res.message.startswith("start (1.9, 3)")
    assert "blocked grid cell" in res.message and "obstacle 0" in res.message
    fine = env.plan((1.9, 3.0), (8, 8), "astar", resolution=0.05)
    assert fine.success


def test_goal_in_a_blocked_cell_fails_with_the_reason():
    square = [(2, 2), (4, 2), (4, 4), (2, 4)]
    env = igpath.Environment([square], clearance=0.0, bounds=[0, 0, 10, 10])
    res = env.plan((8, 8), (4.5, 3.0), "astar")
    assert res.status is PlanStatus.FAILED
    assert res.message.startswith("goal (4.5, 3)")


def test_no_path_on_the_grid_when_gaps_are_narrower_than_a_cell():
    # A room of four walls with 0.4-wide gaps: free in the plane, closed on the unit grid.
    walls = [[(2, 2), (8, 2), (8, 2.8), (2, 2.8)], [(2, 8.6), (8, 8.6), (8, 9.4), (2, 9.4)],
             [(1.2, 3.2), (1.6, 3.2), (1.6, 8.2), (1.2, 8.2)],
             [(8.4, 3.2), (8.8, 3.2), (8.8, 8.2), (8.4, 8.2)]]
    env = igpath.Environment(walls, clearance=0.0, bounds=[0, 0, 10, 11])
    res = env.plan((0.5, 0.5), (5.5, 5.5), "astar")
    assert res.status is PlanStatus.NO_PATH
    assert "no path on the 10x11 grid" in res.message
    assert env.plan((0.5, 0.5), (5.5, 5.5), "igp").success


def test_deadline_is_checked_in_the_search():
    wall = [(10, 3), (11, 3), (11, 197), (10, 197)]
    env = igpath.Environment([wall], clearance=0.0, bounds=[0, 0, 200, 200])
    planner = env.planner("astar")
    start, goal = env.to_local(np.array([5.5, 100.5])), env.to_local(np.array([15.5, 100.5]))
    with pytest.raises(PlanningTimeout):
        planner.query(start, goal, Deadline(0.0))
    res = env.plan((5.5, 100.5), (15.5, 100.5), "astar", time_limit=1e-6)
    assert res.status is PlanStatus.TIMEOUT
    # The interrupted searches leave no state behind: the next query is whole and optimal.
    again = env.plan((5.5, 100.5), (15.5, 100.5), "astar")
    assert again.success
    assert again.length == pytest.approx(dijkstra_length(planner.grid, start, goal))


@pytest.mark.parametrize("bad", [0, -1.0, math.inf, math.nan, "fine"])
def test_bad_resolution_is_invalid_input(bad):
    env = igpath.Environment([], bounds=[0, 0, 5, 5])
    with pytest.raises(InvalidInputError, match="resolution"):
        env.plan((1, 1), (4, 4), "astar", resolution=bad)


def test_without_bounds_the_grid_grows_to_hold_the_query():
    square = [(2, 2), (4, 2), (4, 4), (2, 4)]
    env = igpath.Environment([square], clearance=0.0)
    planner = env.planner("astar")
    first = planner.grid.extent
    res = env.plan((-20.25, 3.0), (30.25, 3.0), "astar")
    assert res.success and not enters_any(res.path, env)
    grown = planner.grid.extent
    assert grown[0] < first[0] and grown[2] > first[2]
    assert env.plan((0.5, 0.5), (5.5, 5.5), "astar").success
    assert planner.grid.extent == grown  # reused, not rebuilt


def test_grid_is_prepared_once_per_planner():
    env = igpath.Environment(random_obstacles(20, 6, seed=1), bounds=[0, 0, 20, 20])
    planner = env.planner("astar", resolution=0.5)
    grid = planner.grid
    env.plan((1, 1), (18, 18), "astar", resolution=0.5)
    assert env.planner("astar", resolution=0.5) is planner and planner.grid is grid


def test_without_bounds_or_obstacles_the_grid_is_built_for_the_query():
    env = igpath.Environment([])
    res = env.plan((0.5, 0.5), (3.5, 0.5), "astar")
    assert res.success and res.length == pytest.approx(3.0)


def test_a_grid_too_large_is_refused():
    # Not the user's bad input: the planner cannot be prepared for this workspace.
    big = igpath.Environment([], bounds=[0, 0, 1e4, 1e4])
    with pytest.raises(PlanningFailure, match="coarser resolution"):
        big.planner("astar", resolution=0.1)
    refused = big.plan((1, 1), (2, 2), "astar", resolution=0.1)
    assert refused.status is PlanStatus.FAILED and "coarser resolution" in refused.message
    env = igpath.Environment([[(0, 0), (1, 0), (1, 1)]], clearance=0.0)
    res = env.plan((-5e3, 0.5), (5e3, 0.5), "astar", resolution=0.01)
    assert res.status is PlanStatus.FAILED and "coarser resolution" in res.message


@pytest.mark.parametrize("side, res", [(10.0, 0.3), (3.3, 0.1), (7.0, 0.7)])
def test_goal_on_the_far_corner_of_the_bounds_is_held_by_the_grid(side, res):
    env = igpath.Environment([], bounds=[0, 0, side, side])
    result = env.plan((0, 0), (side, side), "astar", resolution=res)
    assert result.success, result.message
    xmin, ymin, xmax, ymax = env.planner("astar", resolution=res).grid.extent
    assert xmax >= side - env.origin[0] and ymax >= side - env.origin[1]
