"""bench navmesh's extremitypathfinder side: its checked paths agree with polyanya's."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from igpath import Environment
from igpath.bench.epf import measure_epf
from igpath.options import ObstacleModel

pytest.importorskip("extremitypathfinder")


def test_extremitypathfinder_finds_polyanyas_lengths_on_a_small_city():
    model = ObstacleModel.POLYGON
    boxes = [[(2, 2), (4, 2), (4, 6), (2, 6)], [(6, 0), (8, 0), (8, 4), (6, 4)],
             [(5, 6), (9, 6), (9, 7), (7, 7), (7, 9), (5, 9)]]  # the last one concave
    env = Environment(boxes, clearance=0.25, bounds=(0, 0, 10, 10))
    pairs = [(np.array([0.5, 0.5]), np.array([9.5, 9.5])),
             (np.array([0.5, 9.5]), np.array([9.5, 0.5]))]
    ours = [env.plan(s, g, "polyanya", model=model).length for s, g in pairs]
    r = measure_epf(env, model, pairs, ours, 0.25)
    assert r["epf_valid"] == "2/2"
    assert r["epf_max_rel_diff"] <= 1e-9
    assert r["epf_prepare_s"] >= 0 and r["epf_query_ms"] > 0


def test_a_goal_in_a_closed_courtyard_gives_no_valid_path():
    model = ObstacleModel.POLYGON
    courtyard = shapely.Polygon([(2, 2), (8, 2), (8, 8), (2, 8)],
                                [[(4, 4), (6, 4), (6, 6), (4, 6)]])
    env = Environment([courtyard], clearance=0, bounds=(0, 0, 10, 10))
    pairs = [(np.array([1.0, 1.0]), np.array([5.0, 5.0]))]
    assert not env.plan(*pairs[0], "polyanya", model=model).success
    r = measure_epf(env, model, pairs, [math.inf], 0.0)
    assert r["epf_valid"] == "0/1" and math.isnan(r["epf_max_rel_diff"])
