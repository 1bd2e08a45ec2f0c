"""Shared by the airspace CLI tests: run ``igpath zones`` and check a refusal."""

from __future__ import annotations

from pathlib import Path

import pytest

from igpath.cli import main


def run_zones(path: Path | str, capsys: pytest.CaptureFixture[str], *options: str
              ) -> tuple[int, str, str]:
    """Run ``igpath zones PATH OPTIONS``; return the exit code, stdout and stderr."""
    code = main(["zones", str(path), *options])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def assert_refused(code: int, out: str, err: str, written: Path | None = None) -> None:
    """Exit 2, one ``igpath…: error: …`` line on stderr, nothing on stdout, no file left."""
    assert code == 2
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("igpath") and ": error: " in lines[0]
    assert out == ""
    if written is not None:
        assert not written.exists()
        leftovers = [p.name for p in written.parent.iterdir()
                     if p.name.startswith(f".{written.name}.")]
        assert not leftovers, f"temporary output files left behind: {leftovers}"
