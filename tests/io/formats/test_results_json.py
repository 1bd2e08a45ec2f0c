"""The .json results writer, plain and geographic."""

import json

import numpy as np

import igpath
from igpath.io import PlanOutput, write_output
from igpath.io.mission import GeoMission


def test_plain_results(tmp_path):
    res = igpath.plan((0, 0), (10, 0), [[(4, -1), (6, -1), (6, 1), (4, 1)]])
    path = tmp_path / "r.json"
    write_output(path, PlanOutput([res], [np.array([10.0, 0.0])], np.zeros(2), []))
    data = json.loads(path.read_text())
    assert data["start"] == [0.0, 0.0]
    (entry,) = data["results"]
    assert entry["status"] == "success" and entry["path"] == res.path.tolist()
    assert "path_lonlat" not in entry and "start_lonlat" not in data


def test_geographic_results_carry_lonlat_and_the_projection(planned, tmp_path):
    sc, res = planned
    mission = GeoMission(res.lonlat, sc.zones, altitude=50.0)
    out = PlanOutput([res.result], [np.zeros(2)], np.zeros(2), [],
                     extra={"projection": {"lon0": -0.46, "lat0": 51.47}}, geo=mission)
    path = tmp_path / "r.json"
    write_output(path, out)
    data = json.loads(path.read_text())
    assert data["start_lonlat"] == res.lonlat[0].tolist()
    assert data["goal_lonlat"] == res.lonlat[-1].tolist()
    assert data["projection"] == {"lon0": -0.46, "lat0": 51.47}
    lonlat = np.array(data["results"][0]["path_lonlat"])
    np.testing.assert_array_equal(lonlat[:, :2], res.lonlat)
    np.testing.assert_array_equal(lonlat[:, 2], 50.0)
