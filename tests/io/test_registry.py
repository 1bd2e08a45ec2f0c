"""The format registry: writers by suffix, readers by suffix or content, found on their own."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from igpath import InvalidInputError
from igpath.io import registry
from igpath.io.geojson import GeoScenario
from igpath.io.mission import GeoMission
from igpath.io.results import PlanOutput
from igpath.scenario import Scenario

SRC = Path(__file__).parents[2] / "src"
ROUTE = np.array([[-0.50, 51.40], [-0.49, 51.41]])


def test_write_output_works_with_nothing_else_imported(tmp_path):
    code = (
        "import sys, numpy as np, igpath.io\n"
        "from igpath.io.mission import GeoMission\n"
        "assert not any(m.startswith('igpath.io.formats') for m in sys.modules)\n"
        "m = GeoMission(np.array([[-0.5, 51.4], [-0.49, 51.41]]))\n"
        "igpath.io.write_output(sys.argv[1], igpath.io.PlanOutput([], [], np.zeros(2), [], "
        "geo=m))\n")
    out = tmp_path / "x.plan"
    proc = subprocess.run([sys.executable, "-c", code, str(out)], capture_output=True,
                          text=True, check=False, env={"PYTHONPATH": str(SRC)})
    assert proc.returncode == 0, proc.stderr
    assert json.loads(out.read_text())["fileType"] == "Plan"


def test_every_builtin_writer_says_whether_it_needs_lonlat():
    assert registry.available_outputs() == [".geojson", ".html", ".json", ".kml", ".plan",
                                            ".waypoints"]
    geographic = {s: registry.WRITERS[s].geographic for s in registry.available_outputs()}
    assert geographic == {".geojson": True, ".html": True, ".json": False, ".kml": True,
                          ".plan": True, ".waypoints": True}
    assert all(registry.WRITERS[s].description for s in geographic)


@pytest.mark.parametrize(("name", "geographic", "reason"), [
    ("m.xyz", True, r"unknown output suffix '.xyz'; choose one of .geojson, .html, .json"),
    ("m.plan", False, r".plan output needs a geographic scenario"),
    ("missing/m.json", False, "the folder does not exist"),
])
def test_check_output_refuses_before_planning(tmp_path, name, geographic, reason):
    with pytest.raises(InvalidInputError, match=reason):
        registry.check_output(tmp_path / name, geographic=geographic)


def test_check_output_is_case_blind_and_returns_the_writer(tmp_path):
    assert registry.check_output(tmp_path / "M.PLAN", geographic=True).suffix == ".plan"


@pytest.mark.parametrize("suffix", [".plan", ".waypoints", ".geojson", ".kml", ".html"])
def test_geographic_writers_refuse_a_plain_plan_and_write_nothing(tmp_path, suffix):
    with pytest.raises(InvalidInputError, match="need a geographic scenario"):
        registry.write_output(tmp_path / f"m{suffix}", PlanOutput([], [], np.zeros(2), []))
    assert list(tmp_path.iterdir()) == []


def test_a_new_writer_is_one_decorator(tmp_path, monkeypatch):
    monkeypatch.setattr(registry, "WRITERS", dict(registry.WRITERS))

    @registry.register_writer(".txt", geographic=True)
    def write_text(path, output):
        """Waypoint count as text."""
        Path(path).write_text(str(len(output.geo.route)))

    out = tmp_path / "n.txt"
    registry.write_output(out, PlanOutput([], [], np.zeros(2), [], geo=GeoMission(ROUTE)))
    assert out.read_text() == "2"
    assert registry.WRITERS[".txt"].description == "Waypoint count as text."


def _write(tmp_path, name, data):
    path = tmp_path / name
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return path


def test_readers_by_suffix(tmp_path):
    native = _write(tmp_path, "s.json", {"start": [0, 0], "goal": [5, 0], "obstacles": []})
    zones = _write(tmp_path, "z.geojson", {"type": "FeatureCollection", "features": []})
    other = _write(tmp_path, "s.scenario", {"start": [0, 0], "goal": [5, 0], "obstacles": []})
    assert registry.reader_for(native).name == "scenario-json"
    assert registry.reader_for(zones).name == "geojson" and registry.reader_for(zones).geographic
    assert registry.reader_for(other).name == registry.FALLBACK_READER
    assert isinstance(registry.read_input(native), Scenario)
    assert isinstance(registry.read_input(zones), GeoScenario)


def test_readers_sharing_a_suffix_are_told_apart_by_content(tmp_path, monkeypatch):
    monkeypatch.setattr(registry, "READERS", dict(registry.READERS))
    registry._load_builtin()

    @registry.register_reader("marked", (".json",), geographic=True,
                              claims=lambda doc: isinstance(doc, dict) and "marked" in doc)
    def read_marked(path):
        return "marked"

    marked = _write(tmp_path, "a.json", {"marked": 1})
    native = _write(tmp_path, "b.json", {"start": [0, 0], "goal": [5, 0], "obstacles": []})
    broken = _write(tmp_path, "c.json", "{oops")
    assert registry.reader_for(marked).name == "marked"
    assert registry.read_input(marked) == "marked"
    assert registry.reader_for(native).name == "scenario-json"
    assert registry.reader_for(broken).name == "scenario-json"  # whose error names the file
    with pytest.raises(InvalidInputError, match="c.json: not valid JSON"):
        registry.read_input(broken)
    assert registry.reader_for(native, format="marked").name == "marked"


def test_an_unknown_format_name_lists_the_formats(tmp_path):
    with pytest.raises(InvalidInputError, match="format: .*'scenario-json', 'geojson'"):
        registry.reader_for(tmp_path / "x.json", format="ed-269")
