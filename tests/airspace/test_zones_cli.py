"""``igpath zones``: the table, the options, exit codes; also through ``python -m igpath``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from zone_data import ed269_doc, ed269_feature
from zones_cli import assert_refused, run_zones

from igpath.airspace.cli import parse_at

ROOT = Path(__file__).parents[2]
EXAMPLE = ROOT / "examples" / "ed269-example.json"
EXAMPLE_318 = ROOT / "examples" / "ed318-example.geojson"


def _line(out: str, key: str) -> str:
    return next(ln for ln in out.splitlines() if ln.startswith(key + " "))


def test_the_readme_example(capsys) -> None:
    code, out, err = run_zones(EXAMPLE, capsys, "--at", "2026-06-20T12:00:00Z",
                               "--authorised", "EXA0004", "--home-amsl", "25",
                               "--altitude", "40")
    assert code == 0 and err == ""
    assert out.splitlines()[0].startswith(f"{EXAMPLE}: ED269, 7 zones")
    assert "avoided" in _line(out, "EXA0001")
    assert "ignored" in _line(out, "EXA0002/1") and "above the flight band 0–40 m" in _line(
        out, "EXA0002/1")
    assert "authorised (EXA0004)" in _line(out, "EXA0004")
    assert "restriction NO_RESTRICTION" in _line(out, "EXA0005")
    assert "0–127.4 m" in _line(out, "EXA0006")
    assert "not active at 2026-06-20T12:00:00Z" in _line(out, "EXA0007")
    assert out.splitlines()[-1] == ("avoided 4 of 8 volumes (4 zones); ignored 4 (1 altitude, "
                                    "1 authorised, 1 no restriction, 1 not active)")


def test_the_decisions_as_geojson(tmp_path: Path, capsys) -> None:
    out_path = tmp_path / "zones.geojson"
    code, out, _ = run_zones(EXAMPLE, capsys, "--altitude", "40", "-o", str(out_path))
    assert code == 0 and out.splitlines()[-1] == f"wrote {out_path}"
    data = json.loads(out_path.read_text())
    assert len(data["features"]) == 8 and data["band_m"] == [0.0, 40.0]
    assert [f["properties"]["avoided"] for f in data["features"]].count(False) == 2


def test_without_options_everything_that_could_apply_is_avoided(capsys) -> None:
    code, out, _ = run_zones(EXAMPLE, capsys)
    assert code == 0
    assert "note: AMSL ceilings taken as unlimited: no home AMSL given (--home-amsl)" in out
    assert out.splitlines()[-1].startswith("avoided 7 of 8 volumes")


def test_the_american_spelling_and_repeats(capsys) -> None:
    code, out, _ = run_zones(EXAMPLE_318, capsys, "--authorized", "EXA0004", "--authorised",
                             "EXA0001", "--format", "ed318")
    assert code == 0
    assert "authorised (EXA0001)" in _line(out, "EXA0001")
    assert "authorised (EXA0004)" in _line(out, "EXA0004")


def test_tidying_is_reported(tmp_path: Path, capsys) -> None:
    path = tmp_path / "dup.json"
    path.write_text(json.dumps(ed269_doc(ed269_feature("DUP0001"), ed269_feature("DUP0001"))))
    code, out, _ = run_zones(path, capsys)
    assert code == 0 and "DUP0001#2" in out
    assert "read: feature 1 (DUP0001#2 'zone DUP0001 (2)'): identifier 'DUP0001' is used by 2" \
        in out


@pytest.mark.parametrize("options", [
    ("--at", "2026-06-20"), ("--at", "noon"), ("--home-amsl", "nan"), ("--home-amsl", "high"),
    ("--altitude", "-5"), ("--altitude", "inf"), ("--format", "ed999"), ("--authorised",)])
def test_bad_options_exit_2_with_one_line(capsys, options: tuple[str, ...]) -> None:
    try:
        code, out, err = run_zones(EXAMPLE, capsys, *options)
    except SystemExit as exc:  # argparse's own usage errors
        captured = capsys.readouterr()
        code, out, err = int(exc.code), captured.out, captured.err
    assert_refused(code, out, err)


def test_bad_files_exit_2_with_one_line_and_write_nothing(tmp_path: Path, capsys) -> None:
    bad = ed269_doc(ed269_feature(volumes=[{"uomDimensions": "KM"}]))
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    written = tmp_path / "zones.geojson"
    for path in (tmp_path / "bad.json", tmp_path / "missing.json",
                 ROOT / "examples" / "heathrow-illustrative.geojson"):
        code, out, err = run_zones(path, capsys, "-o", str(written))
        assert_refused(code, out, err, written)
        assert str(path) in err


@pytest.mark.parametrize("target", ["zones.kml", "no-such-folder/zones.geojson"])
def test_bad_outputs_are_refused_before_reading(tmp_path: Path, capsys, target: str) -> None:
    code, out, err = run_zones(tmp_path / "missing.json", capsys, "-o", str(tmp_path / target))
    assert_refused(code, out, err, tmp_path / target if "/" not in target else None)
    assert target in err and "missing.json" not in err


def test_the_at_option() -> None:
    assert parse_at("2022-06-18T22:00:00+02:00").utcoffset().total_seconds() == 7200


def test_python_m_igpath_zones(tmp_path: Path) -> None:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    run = subprocess.run([sys.executable, "-m", "igpath", "zones", str(EXAMPLE), "--at",
                          "2026-06-22T23:00:00Z"], capture_output=True, text=True, env=env,
                         cwd=tmp_path, check=False)
    assert run.returncode == 0, run.stderr
    assert "avoided" in _line(run.stdout, "EXA0007")  # Monday night works
    assert "not active" in _line(run.stdout, "EXA0003")  # weekend afternoons only
    assert list(tmp_path.iterdir()) == []  # writes nothing
