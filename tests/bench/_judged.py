"""Run a judged ``igpath bench`` subcommand end to end and check what it wrote."""

from __future__ import annotations

import json
from pathlib import Path

from igpath.cli import main

#: Provenance fields every record carries (igpath.bench.records.provenance).
PROVENANCE = ("igpath", "numpy", "shapely", "geos", "python", "platform", "host", "cpus",
              "date_utc", "revision", "command", "load_average", "benchmark")


def run(name: str, out: Path, *args: str) -> tuple[int, dict, str]:
    """``igpath bench <name> --out OUT ARGS``: exit status, the JSON record, the summary."""
    code = main(["bench", name, "--out", str(out), *args])
    record = json.loads((out / f"{name}.json").read_text(encoding="utf-8"))
    summary = (out / f"summary-{name}.md").read_text(encoding="utf-8")
    return code, record, summary


def check_record(code: int, record: dict, summary: str, name: str) -> None:
    """The record's provenance, bars and verdict agree with each other and with the exit."""
    prov = record["provenance"]
    missing = [k for k in PROVENANCE if not prov.get(k)]
    assert not missing, f"provenance lacks {missing}"
    assert prov["benchmark"] == f"igpath bench {name}"
    assert record["bars"], "a judged benchmark states its bars"
    for bar in record["bars"]:
        assert {"key", "what", "value", "limit", "met"} <= bar.keys()
        assert f"`{bar['key']}`" in summary
    assert code == (0 if all(b["met"] for b in record["bars"]) else 1)
    assert summary.startswith("# ") and "## Bars" in summary


def impossible_bar_fails(name: str, out: Path, key: str, value: str, *args: str) -> None:
    """A bar no run can meet makes the subcommand exit 1 and names the bar as missed."""
    code, record, summary = run(name, out, *args, "--bar", f"{key}={value}")
    assert code == 1
    missed = [b for b in record["bars"] if not b["met"]]
    assert any(b["key"] == key for b in missed), missed
    assert "**MISSED**" in summary
