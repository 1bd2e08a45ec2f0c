import io

from igpath.bench.records import Progress, path_from_text, path_to_text, read_csv
from igpath.bench.scale import QUICK_COUNTS, QUICK_SIDES, plot_scale, run_scale


def test_quick_scale_run_covers_every_case_and_method(tmp_path):
    csv_path = run_scale(tmp_path, quick=True, stream=io.StringIO())
    header, rows = read_csv(csv_path)
    methods = header["methods"].split(",")
    assert len(rows) == (len(QUICK_COUNTS) + len(QUICK_SIDES)) * len(methods) * 3  # 3 goals
    counts = sorted({int(r["obstacles"]) for r in rows if r["sweep"] == "count"})
    assert len(counts) == len(QUICK_COUNTS) and counts[-1] > counts[0]
    area_rows = [r for r in rows if r["sweep"] == "area"]
    assert sorted({float(r["side"]) for r in area_rows}) == [float(s) for s in QUICK_SIDES]
    igp = [r for r in rows if r["label"] == "igp"]
    assert all(r["status"] == "success" for r in igp)
    png = plot_scale(tmp_path)
    assert png.read_bytes().startswith(b"\x89PNG")
    assert "| obstacles (fixed density) |" in (tmp_path / "summary-scale.md").read_text()


def test_progress_bar_writes_plain_lines_off_a_terminal():
    stream = io.StringIO()
    bar = Progress(20, stream)
    for i in range(20):
        bar.step(f"item {i}")
    lines = stream.getvalue().splitlines()
    assert 2 <= len(lines) <= 12
    assert lines[-1].startswith("[" + "#" * 30 + "] 20/20")


def test_path_text_round_trip_is_exact():
    import numpy as np

    path = np.array([[1.0, 1.0], [0.1 + 0.2, 1 / 3], [-5e-17, 123456.789]])
    np.testing.assert_array_equal(path_from_text(path_to_text(path)), path)
    assert path_from_text("").shape == (0, 2)
