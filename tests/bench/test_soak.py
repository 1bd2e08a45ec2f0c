import numpy as np

from igpath.bench.soak import BARS, BASELINE, FULL_SIZE, SPEEDUP, make_scenario

from ._judged import check_record, impossible_bar_fails, run

SMALL = ("--queries", "40", "--scenarios", "2")


def test_soak_end_to_end(tmp_path, capsys):
    code, record, summary = run("soak", tmp_path, *SMALL)
    check_record(code, record, summary, "soak")
    r = record["results"]
    methods = record["provenance"]["methods"].split(",")
    assert r["queries_run"] == sum(sum(s.values()) for s in r["statuses"].values())
    assert r["queries_run"] >= 40
    assert set(r["statuses"]) == set(methods)
    assert r["solvable"] + r["unsolvable"] == r["queries_run"] // len(methods)
    assert {b["key"] for b in record["bars"]} == {
        "invalid_paths", "exceptions", "igp_failed_on_solvable", "visgraph_failed_on_solvable"}
    assert code == 0, summary  # the library's promises hold on these seeded scenarios
    assert "| igp |" in capsys.readouterr().out
    # A small run states its time and that the time bar judges the full run only.
    assert r["speedup_vs_baseline"] is None and r["baseline"] == BASELINE
    assert "judges the full run (100,000 queries on 200 scenarios) only" in summary
    # The uncounted warm-up is timed apart and said so.
    assert r["warm_up_seconds"] > 0 and "Warm-up before the timed loop" in summary


def test_the_time_bar_is_the_recorded_baseline_five_times_faster():
    assert BASELINE == {"seconds": 345.7, "revision": "8e89e04", "queries": 100_000}
    assert SPEEDUP == 5.0 and BARS["seconds"] == 69.1
    assert FULL_SIZE == (BASELINE["queries"], 200)


def test_a_run_given_a_time_bar_is_judged_on_its_time(tmp_path):
    # No run takes less than no time; an ample bar is met.
    impossible_bar_fails("soak", tmp_path / "a", "seconds", "0", "--queries", "8",
                         "--scenarios", "1")
    code, record, summary = run("soak", tmp_path / "b", "--queries", "8", "--scenarios", "1",
                                "--bar", "seconds=600")
    check_record(code, record, summary, "soak")
    bar = next(b for b in record["bars"] if b["key"] == "seconds")
    assert bar["met"] and bar["limit"] == 600 and bar["value"] == record["results"]["seconds"]
    assert "345.7 s at 8e89e04" in bar["what"]


def test_soak_with_an_impossible_bar_exits_1(tmp_path):
    # No run has fewer than zero exceptions.
    impossible_bar_fails("soak", tmp_path, "exceptions", "-1", "--queries", "8", "--scenarios", "1")


def test_scenarios_are_seeded():
    a, b = make_scenario(4, 7), make_scenario(4, 7)
    assert a["clearance"] == b["clearance"] and a["bounds"] == b["bounds"]
    assert all(np.array_equal(p, q) for p, q in zip(a["obstacles"], b["obstacles"], strict=True))
    other = make_scenario(5, 7)
    assert (other["bounds"], other["count"]) != (a["bounds"], a["count"])


def test_a_planner_that_cuts_through_obstacles_is_caught(tmp_path, monkeypatch):
    import types

    from igpath.bench import soak
    from igpath.planning.base import PlanStatus

    class Sloppy(soak.Environment):
        """Every method answers the straight line, through whatever is in the way."""

        def plan(self, start, goal, method=None, **kwargs):
            path = np.vstack([np.asarray(start, float), np.asarray(goal, float)])
            return types.SimpleNamespace(status=PlanStatus.SUCCESS, path=path)

    monkeypatch.setattr(soak, "Environment", Sloppy)
    code = soak.run_soak(tmp_path, queries=50, scenarios=2)
    record = __import__("json").loads((tmp_path / "soak.json").read_text(encoding="utf-8"))
    r = record["results"]
    assert code == 1
    assert r["invalid_count"] > 0
    assert all("enters obstacle" in x or "below the clearance" in x for x in r["invalid"])
    assert r["invalid_count"] <= r["queries_run"]
