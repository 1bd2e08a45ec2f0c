import pytest

from ._judged import check_record, impossible_bar_fails, run

LOOSE_TIME = ("--bar", "time_ratio_median=1000")


def test_fairness_quick_end_to_end(tmp_path):
    pytest.importorskip("pathfinding")
    code, record, summary = run("fairness", tmp_path, "--quick", *LOOSE_TIME)
    check_record(code, record, summary, "fairness")
    rows = record["results"]
    assert rows, "some queries were compared"
    for r in rows:
        assert r["igpath_length"] == pytest.approx(r["pathfinding_length"], rel=1e-9)
        assert r["igpath_ms"] > 0 and r["pathfinding_ms"] > 0
    assert record["provenance"]["pathfinding"] != "not installed"
    assert code == 0, summary


def test_fairness_impossible_bar_exits_1(tmp_path):
    pytest.importorskip("pathfinding")
    impossible_bar_fails("fairness", tmp_path, "time_ratio_median", "0", "--quick")


def test_without_pathfinding_nothing_is_measured_and_the_run_fails(tmp_path, monkeypatch):
    from importlib import metadata

    from igpath.bench import fairness

    def missing(name):
        raise metadata.PackageNotFoundError(name)

    monkeypatch.setattr(fairness.metadata, "version", missing)
    code, record, summary = run("fairness", tmp_path, "--quick")
    assert code == 1
    assert record["results"] == [] and record["provenance"]["pathfinding"] == "not installed"
    assert "pathfinding is not installed" in summary
