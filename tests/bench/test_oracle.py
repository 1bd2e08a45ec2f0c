import math

import numpy as np
import pytest

from igpath.bench.oracle import (
    Reference,
    VisibilityOracle,
    check_path,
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
