from ._judged import check_record, impossible_bar_fails, run


def test_geo_quick_end_to_end(tmp_path):
    code, record, summary = run("geo", tmp_path, "--quick")
    check_record(code, record, summary, "geo")
    rows = record["results"]
    assert [r["extent_km"] for r in rows] == [5, 50]
    for r in rows:
        assert r["status"] == "success"
        assert r["clearance_bound_m"] >= 30.0
        assert 0 <= r["scale_minus_1"] < 1e-4
    assert code == 0, summary


def test_geo_impossible_bar_exits_1(tmp_path):
    impossible_bar_fails("geo", tmp_path, "clearance_margin_m", "1000", "--quick")
