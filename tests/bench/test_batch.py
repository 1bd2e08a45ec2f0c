import shapely

from igpath.bench.batch import random_free_queries, summary_table
from igpath.bench.paper import environment_specs, make_environment
from igpath.bench.records import read_csv
from igpath.cli import main


def test_random_free_queries_are_seeded_and_outside_the_covers():
    spec = environment_specs((0.2,))[0]
    env = make_environment(spec, 1, 1)[0]
    a, b = random_free_queries(env, 50, seed=3), random_free_queries(env, 50, seed=3)
    assert a == b and len({q[0] for q in a}) == 50
    union = shapely.union_all([shapely.Polygon(c) for c in env.covers])
    for _, s, g in a:
        assert not union.intersects(shapely.Point(s)) and not union.intersects(shapely.Point(g))


def test_quick_run_writes_csv_and_summary_and_its_verdict_sets_the_exit_code(tmp_path, capsys):
    out = tmp_path / "b"
    code = main(["bench", "batch", "--out", str(out), "--quick", "--queries", "240",
                 "--workers", "1", "--workers", "2"])
    header, rows = read_csv(out / "batch.csv")
    assert header["queries"] == "240" and header["benchmark"] == "igpath bench batch"
    assert {r["config"] for r in rows} == {"loop", "batch-1", "batch-2"}
    assert all(int(r["queries"]) == 120 for r in rows)  # two rounds of the same 120 queries
    # every way plans the same queries with the same answers
    assert len({r["successes"] for r in rows if r["round"] == "0"}) == 1
    summary = (out / "summary-batch.md").read_text()
    assert "| loop |" in summary and "| batch-2 |" in summary
    assert code == (0 if "MISSED" not in summary else 1)
    assert "MISSED" in capsys.readouterr().out or code == 0


def test_summary_verdict_follows_the_bars():
    def rows(loop_ms, one_ms, two_ms):
        return [{"round": 0, "config": c, "workers": w, "per_query_ms": ms,
                 "rows_per_second": 1e3 / ms} for c, w, ms in
                (("loop", 0, loop_ms), ("batch-1", 1, one_ms), ("batch-2", 2, two_ms))]

    assert summary_table(rows(1.0, 1.05, 0.55), 2)[1] is True
    assert summary_table(rows(1.0, 1.2, 0.6), 2)[1] is False  # 20 % overhead
    assert summary_table(rows(1.0, 1.0, 0.7), 2)[1] is False  # 1.43x
    # Ratios are taken within a round: a round where the machine ran twice as slow for
    # every configuration does not move them.
    drifting = rows(1.0, 1.05, 0.55) + [dict(r, round=1, per_query_ms=2 * r["per_query_ms"])
                                        for r in rows(1.0, 1.05, 0.55)]
    table, met = summary_table(drifting, 2)
    assert met is True and "1.91x" in table and "+5.0%" in table
