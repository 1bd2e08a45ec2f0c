"""igpath bench threed: the city, the run's files, the bars."""

import math

import numpy as np
import shapely

from igpath.bench.records import read_csv
from igpath.bench.threed import CLEARANCE, LABELS, city_prisms, summary
from igpath.cli import main


def test_city_buildings_keep_more_than_twice_the_clearance_apart():
    prisms, lots = city_prisms(200, seed=3)
    assert len(prisms) == 200 and lots * lots >= 200
    geoms = [p.footprint for p in prisms]
    tree = shapely.STRtree(geoms)
    left, right = tree.query(geoms, predicate="dwithin", distance=2 * CLEARANCE)
    assert np.all(left == right)  # no two footprints within 2α: no cover merges
    tops = {p.top for p in prisms}
    assert len(tops) > 3 and all(math.isfinite(t) for t in tops)


def test_bench_threed_quick(tmp_path, capsys):
    code = main(["bench", "threed", "--quick", "--out", str(tmp_path), "--queries", "3"])
    printed = capsys.readouterr().out
    # The speed bar depends on the machine's load: the exit status must agree with the verdict.
    assert code == (1 if "MISSED" in printed else 0)
    assert "| layered |" in printed and "bar: every 3-D query succeeds: met" in printed
    header, rows = read_csv(tmp_path / "threed.csv")
    assert header["prisms"] == "120" and header["benchmark"] == "igpath bench threed"
    assert [r["label"] for r in rows] == list(LABELS) * 3
    assert (tmp_path / "threed.md").read_text().startswith("# igpath bench threed")


def test_summary_reports_a_missed_bar():
    header = {"igpath": "0", "shapely": "2", "python": "3", "processor": "x", "cpus": "1",
              "revision": "r", "seed": "1", "prisms": "2", "lots": "2x2", "repeats": "1"}
    rows = [{"label": lab, "status": "success", "cost": 10.0, "length": 10.0,
             "climbs_over": 0, "median_query_s": 0.001, "first_query_s": 0.01}
            for lab in LABELS]
    rows[-1]["cost"] = 11.0  # layered dearer than single-level: the model's promise broken
    text, ok = summary(rows, header)
    assert not ok and "single-level (visgraph) cost on every query: MISSED" in text
