import pytest

from igpath.bench.igp import summarise

from ._judged import check_record, impossible_bar_fails, run

LOOSE_TIME = ("--bar", "igp_median_ms=1000")


def test_igp_quick_end_to_end(tmp_path):
    code, record, summary = run("igp", tmp_path, "--quick", *LOOSE_TIME)
    check_record(code, record, summary, "igp")
    rows = record["results"]["summary"]
    assert {(r["map"], r["method"]) for r in rows} >= {("dense-40", "igp"), ("sparse-100", "igp")}
    assert len(record["results"]["records"]) == 2 * 8 * 4  # 2 maps x 8 targets x 4 methods
    # Timing is loosened here (the machine may be busy); SUCCESS and the ratios are not.
    assert code == 0, summary
    assert "| dense-40 | igp |" in summary


def test_igp_impossible_bar_exits_1(tmp_path):
    impossible_bar_fails("igp", tmp_path, "igp_ratio_median", "0.5", "--quick")


def test_unknown_bar_is_bad_input(tmp_path, capsys):
    from igpath.cli import main

    assert main(["bench", "igp", "--quick", "--out", str(tmp_path), "--bar", "nope=1"]) == 2
    assert "igp_median_ms" in capsys.readouterr().err  # the valid keys are listed


def test_summarise_counts_solvable_success_and_ratios():
    recs = [{"map": "m", "method": "igp", "status": "success", "length": 2.2, "optimum": 2.0,
             "straight": False, "query_s": 1e-3, "planner_s": 5e-4},
            {"map": "m", "method": "igp", "status": "failed", "length": None, "optimum": 1.0,
             "straight": True, "query_s": 3e-3, "planner_s": 1e-3},
            {"map": "m", "method": "igp", "status": "no_path", "length": None, "optimum": None,
             "straight": False, "query_s": 2e-3, "planner_s": 1e-3}]
    (row,) = summarise(recs)
    assert (row["solvable"], row["success"]) == (2, 1)
    assert row["success_pct"] == pytest.approx(50.0)
    assert row["ratio_median"] == pytest.approx(1.1)
    assert row["median_ms"] == pytest.approx(2.0)
