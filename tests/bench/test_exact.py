import math

from igpath.bench.exact import agreement

from ._judged import check_record, impossible_bar_fails, run

LOOSE_TIME = ("--bar", "anchor_query_ms=1000")


def test_exact_quick_end_to_end(tmp_path):
    code, record, summary = run("exact", tmp_path, "--quick", *LOOSE_TIME)
    check_record(code, record, summary, "exact")
    rows = record["results"]
    assert [r["map"] for r in rows] == ["40x40/25", "n=10"]
    for r in rows:
        v = r["visgraph"]
        assert v["success"] == r["goals"] > 0
        assert v["nodes"] > 0 and v["prepare_ms"] > 0 and r["peak_mb"] > 0
    assert code == 0, summary
    for name in ("extremitypathfinder", "pyvisgraph"):
        version = record["provenance"][name]
        if version != "not installed":  # the bench extra: they ran on the small map
            assert rows[1]["others"][name]["agreement"]["valid"] > 0
            assert f"**{name} {version}**" in summary


def test_exact_impossible_bar_exits_1(tmp_path):
    impossible_bar_fails("exact", tmp_path, "success_pct", "101", "--quick", "--no-others")


def test_agreement_counts_valid_paths_and_shorter_ones():
    a = agreement([2.0, 3.0, math.inf, 1.0], [2.0, None, 5.0, 0.5])
    assert a == {"valid": 2, "invalid": 1, "max_rel_diff": 0.5, "shorter_than_ours": 1}
