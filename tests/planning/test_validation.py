"""check_path: the verdict every planner's output gets before it reaches a user."""

import math

import numpy as np
import pytest
import shapely

from igpath.geometry.inflation import inflate_convex
from igpath.obstacles import ObstacleSet, convex_covers
from igpath.planning.validation import check_path

S, T = np.array([0.0, 0.0]), np.array([10.0, 0.0])


@pytest.fixture
def box():
    hulls, sources = convex_covers([shapely.box(4, -1, 6, 1)])
    return ObstacleSet.from_convex(hulls, sources)


@pytest.fixture
def grown(box):
    return ObstacleSet.from_convex([inflate_convex(box.vertices[0], 0.5)], box.sources)


def test_good_path(box):
    path = np.array([S, [4, -1], [6, -1], T])
    verdict = check_path(path, S, T, box, box, 0.0)
    assert verdict.ok and verdict.reason == ""
    assert verdict.min_clearance == 0.0


def test_leg_through_an_obstacle_names_leg_and_obstacle(box):
    path = np.array([S, [5, 3], [5, -3], T])
    verdict = check_path(path, S, T, box, box, 0.0)
    assert not verdict.ok
    assert verdict.reason.startswith("leg 1 (5, 3) -> (5, -3) enters obstacle 0")


@pytest.mark.parametrize(
    "path, reason",
    [
        (np.array([[1.0, 0.0], [5.0, 3.0], T]), "does not begin at the start"),
        (np.array([S, [5.0, 3.0], [9.0, 0.0]]), "does not end at the goal"),
        (np.array([S]), "shape"),
        (np.array([S, [np.nan, 1.0], T]), "non-finite"),
        (np.zeros((3, 3)), "shape"),
    ],
)
def test_malformed_paths(box, path, reason):
    verdict = check_path(path, S, T, box, box, 0.0)
    assert not verdict.ok and reason in verdict.reason


def test_clearance_promise(box, grown):
    # Around the grown obstacle's corners: at least 0.5 from the original everywhere.
    ring = grown.vertices[0]
    low = ring[ring[:, 1] < -1.4]
    path = np.array([S, *low[np.argsort(low[:, 0])], T])
    verdict = check_path(path, S, T, grown, box, 0.5)
    assert verdict.ok, verdict.reason
    assert verdict.min_clearance == pytest.approx(
        shapely.box(4, -1, 6, 1).distance(shapely.LineString(path)))
    # Hugging the original: no leg enters it, but the promise is broken.
    tight = np.array([S, [4, -1.2], [6, -1.2], T])
    verdict = check_path(tight, S, T, box, box, 0.5)
    assert not verdict.ok and "clearance 0.191565 is below the promised 0.5" in verdict.reason


def test_point_path_and_no_obstacles():
    empty = ObstacleSet.from_convex([], [])
    verdict = check_path(np.array([S, S]), S, S, empty, empty, 0.5)
    assert verdict.ok and verdict.min_clearance == math.inf
