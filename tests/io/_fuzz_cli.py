"""Shared by the fuzz suites of the file readers: write a file, run the CLI, check a refusal."""

from __future__ import annotations

from pathlib import Path

import pytest

from igpath.cli import main


def write_input(tmp_path: Path, name: str, content: str | bytes, suffix: str) -> Path:
    """Write ``content`` (text or raw bytes) to ``tmp_path/name + suffix``."""
    path = tmp_path / f"{name}{suffix}"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


def run_plan(tmp_path: Path, scenario: Path, capsys: pytest.CaptureFixture[str]
             ) -> tuple[int, str, Path]:
    """Run ``igpath plan SCENARIO -o result.json``; return exit code, stderr and the output path."""
    out = tmp_path / "result.json"
    out.unlink(missing_ok=True)
    code = main(["plan", str(scenario), "-o", str(out)])
    return code, capsys.readouterr().err, out


def assert_refused(code: int, err: str, out: Path) -> None:
    """Exit 2, one ``igpath: error: …`` line on stderr, no output file and no temporary file."""
    assert code == 2
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("igpath: error: ") and len(lines[0]) > 16
    assert not out.exists()
    leftovers = [p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}.")]
    assert not leftovers, f"temporary output files left behind: {leftovers}"
