import json
import math

import pytest

from igpath import InvalidInputError
from igpath.bench.records import provenance
from igpath.bench.report import Bar, bar_limits, bars_markdown, read_report, write_report


def test_bar_at_most_and_at_least():
    assert Bar("k", "time", 0.5, 1.0).met
    assert not Bar("k", "time", 1.5, 1.0).met
    assert Bar("k", "share", 100.0, 100.0, at_most=False).met
    assert not Bar("k", "share", 99.0, 100.0, at_most=False).met


def test_a_value_not_measured_misses_its_bar():
    bar = Bar("k", "time", math.nan, 1.0)
    assert not bar.met
    assert "**MISSED**" in bar.line()
    assert bar.as_dict()["value"] is None  # JSON has no NaN


def test_bar_limits_overrides_and_refusals():
    assert bar_limits({"a": 1.0, "b": 2.0}, ["b=0.5"]) == {"a": 1.0, "b": 0.5}
    assert bar_limits({"a": 1.0}, None) == {"a": 1.0}
    for bad in ("c=1", "a", "a=x", "a=nan", "a=inf"):
        with pytest.raises(InvalidInputError, match="--bar"):
            bar_limits({"a": 1.0}, [bad])


def test_write_report_exit_status_files_and_provenance(tmp_path):
    header = provenance(benchmark="igpath bench test", seed=3)
    ok = write_report(tmp_path, "t", header, {"x": [1.0, math.inf]}, [Bar("a", "A", 1, 2)],
                      "Title", "body text")
    assert ok == 0
    record = read_report(tmp_path / "t.json")
    assert record["provenance"]["seed"] == "3"
    assert record["results"] == {"x": [1.0, None]}
    summary = (tmp_path / "summary-t.md").read_text()
    assert summary.startswith("# Title") and "body text" in summary
    assert "Every bar met" in summary
    missed = write_report(tmp_path, "t", header, {}, [Bar("a", "A", 3, 2), Bar("b", "B", 1, 2)],
                          "Title", "")
    assert missed == 1
    assert "1 of 2 bars missed" in (tmp_path / "summary-t.md").read_text()
    assert [b["met"] for b in json.loads((tmp_path / "t.json").read_text())["bars"]] == [
        False, True]


def test_read_report_refuses_what_is_not_a_record(tmp_path):
    with pytest.raises(InvalidInputError, match="no such file"):
        read_report(tmp_path / "missing.json")
    (tmp_path / "x.json").write_text("[1, 2]")
    with pytest.raises(InvalidInputError, match="not a benchmark record"):
        read_report(tmp_path / "x.json")
    (tmp_path / "y.json").write_text("{")
    with pytest.raises(InvalidInputError, match="not a benchmark record"):
        read_report(tmp_path / "y.json")


def test_bars_markdown_lists_every_bar():
    text = bars_markdown([Bar("a", "A", 1, 2, unit="ms"), Bar("b", "B", 5, 2)])
    assert "1 of 2 bars missed" in text
    assert "- A: 1 ms (bar ≤ 2 ms, `a`): met" in text
