"""igpath bench pathcheck: the run's files, the identity check, the bars."""

from igpath.bench.pathcheck import BARS, _summary
from igpath.bench.records import read_csv
from igpath.cli import main


def test_bench_pathcheck_small(tmp_path, capsys):
    code = main(["bench", "pathcheck", "--out", str(tmp_path), "--sizes", "300",
                 "--queries", "2", "--repeats", "1"])
    printed = capsys.readouterr().out
    assert code == 0  # no bar at 300 obstacles; the kernels' verdicts equal GEOS's
    assert "identical to GEOS: yes" in printed
    header, rows = read_csv(tmp_path / "pathcheck.csv")
    assert header["benchmark"] == "igpath bench pathcheck" and "load_average" in header
    assert len(rows) == 2 and all(r["identical"] == "True" for r in rows)
    assert all(float(r["check_ms"]) > 0 and float(r["legs_geos_ms"]) > 0 for r in rows)
    summary = (tmp_path / "summary-pathcheck.md").read_text()
    assert summary.startswith("- igpath:") and "| obstacles |" in summary


def _row(count, ms, identical=True):
    return {"obstacles": count, "query": 0, "legs": 100, "check_ms": ms, "check_geos_ms": 10 * ms,
            "legs_ms": 0.1, "legs_geos_ms": 1.0, "clearance": 0.5, "identical": identical}


def test_the_bars_and_the_identity_are_judged():
    bar = BARS[10_000]
    _, verdicts, missed = _summary([_row(10_000, bar / 2)], [10_000])
    assert missed == 0 and "met" in verdicts[0]
    _, verdicts, missed = _summary([_row(10_000, bar * 2)], [10_000])
    assert missed == 1 and "MISSED" in verdicts[0]
    _, verdicts, missed = _summary([_row(10_000, bar / 2, identical=False)], [10_000])
    assert missed == 1 and "NO" in verdicts[0]
    _, verdicts, missed = _summary([], [10_000])
    assert missed == 1
