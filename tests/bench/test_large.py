import numpy as np
import shapely

from igpath.bench.large import grid_obstacles

from ._judged import check_record, impossible_bar_fails, run


def test_large_quick_end_to_end(tmp_path):
    code, record, summary = run("large", tmp_path, "--quick", "--methods", "astar",
                                "--bar", "igp_median_ms=1000")
    check_record(code, record, summary, "large")
    rows = record["results"]
    assert [r["obstacles"] for r in rows] == [10, 100]
    for r in rows:
        assert r["igp_statuses"] == {"success": 10}
        assert set(r["other"]) == {"astar"}
        assert "error" not in r["other"]["astar"], r["other"]["astar"]
    assert code == 0, summary


def test_large_impossible_bar_exits_1(tmp_path):
    impossible_bar_fails("large", tmp_path, "prepare_s", "0", "--sizes", "10", "--queries",
                         "2", "--methods")


def test_grid_obstacles_are_disjoint_and_seeded():
    obs = grid_obstacles(30, seed=4)
    assert len(obs) == 30
    polys = [shapely.Polygon(o) for o in obs]
    assert all(p.is_valid and p.area > 0 for p in polys)
    assert not any(polys[i].intersects(polys[j]) for i in range(30) for j in range(i + 1, 30))
    assert all(np.array_equal(a, b) for a, b in zip(obs, grid_obstacles(30, seed=4), strict=True))
