"""igpath bench speed: the run's files, the identity check, the bars."""

import importlib.util
import math

import pytest

from igpath.bench.records import read_csv
from igpath.bench.speed import _mismatches, _summary, grid_obstacles
from igpath.cli import main


def test_bench_speed_without_the_grid_planners_says_what_to_install(tmp_path, capsys,
                                                                     monkeypatch):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "pyastar2d" else real(name, *a))
    assert main(["bench", "speed", "--quick", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "pyastar2d" in err and "[bench]" in err and not (tmp_path / "o").exists()


def test_bench_speed_quick(tmp_path, capsys):
    pytest.importorskip("pyastar2d", reason="the bench extra is not installed")
    pytest.importorskip("skimage", reason="the bench extra is not installed")
    code = main(["bench", "speed", "--quick", "--out", str(tmp_path), "--targets", "2"])
    printed = capsys.readouterr().out
    assert code in (0, 1)  # 1: a bar missed (they are ambitious), never a crash
    assert "identical to GEOS runs (status, length to 1e-12): yes" in printed
    header, rows = read_csv(tmp_path / "speed.csv")
    assert header["benchmark"] == "igpath bench speed" and float(header["path_check_us_geos"]) > 0
    labels = {r["label"] for r in rows}
    assert {"igp", "igp-geos", "visgraph", "visgraph-geos", "pyastar2d", "skimage-mcp"} <= labels
    assert {r["map"] for r in rows} == {"dense-40", "sparse-100"}
    assert all(r["status"] == "success" for r in rows if r["label"].startswith("igp"))


def _row(label, status="success", length=10.0, ms=1.0, m="dense-40"):
    return {"map": m, "seed": 0, "query": 0, "label": label, "status": status,
            "length": length, "median_ms": ms}


def test_a_kernel_run_that_differs_is_reported_and_fails():
    rows = [_row("igp", length=10.0), _row("igp-geos", length=10.0 * (1 + 1e-9))]
    assert len(_mismatches(rows)) == 1
    assert _mismatches([_row("igp"), _row("igp-geos", length=10.0 * (1 + 1e-14))]) == []
    summary, missed = _summary(rows + [_row("visgraph-geos")], {"kernels": 1.0, "geos": 2.0},
                               _mismatches(rows))
    assert "NO, 1 differ" in summary and missed >= 1


def test_bars_are_judged():
    rows = [_row("igp", ms=0.1), _row("visgraph", ms=0.2), _row("visgraph-geos", ms=0.3)]
    summary, missed = _summary(rows, {"kernels": 20.0, "geos": 50.0}, [])
    assert "≤ 0.15 ms: met" in summary and "≤ 0.1 ms: MISSED" in summary
    assert "bar ≤ 30 µs: met" in summary and missed == 1


def test_grid_obstacles_are_seeded_and_one_per_cell():
    a, b = grid_obstacles(30, 4), grid_obstacles(30, 4)
    assert len(a) == 30 and all((x == y).all() for x, y in zip(a, b, strict=True))
    centres = [p.mean(axis=0) for p in a]
    assert all(math.floor(c[0] / 10) == k % 6 for k, c in enumerate(centres))
