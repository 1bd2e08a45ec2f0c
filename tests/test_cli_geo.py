import json
import subprocess
import sys
from pathlib import Path

import pytest
from pymavlink import mavwp

from igpath.cli import main

EXAMPLE = Path(__file__).parents[1] / "examples" / "heathrow-illustrative.geojson"
START, GOAL = "-0.5060,51.4720", "-0.4180,51.4715"


def _plan(tmp_path, *extra, scenario=EXAMPLE):
    return main(["plan", str(scenario), f"--start={START}", f"--goal={GOAL}", "--clearance", "30",
                 *extra])


def test_the_readme_command_writes_every_output(tmp_path, capsys):
    outs = [tmp_path / n for n in ("mission.plan", "mission.waypoints", "route.geojson",
                                   "route.kml", "route.html", "result.json")]
    png = tmp_path / "route.png"
    args = ["--altitude", "60", "--speed", "10", "--acceptance-radius", "5"]
    for o in outs:
        args += ["-o", str(o)]
    assert _plan(tmp_path, *args, "--plot", str(png)) == 0
    stdout = capsys.readouterr().out
    assert "success" in stdout and "clearance >= " in stdout
    assert all(o.stat().st_size > 0 for o in outs) and png.read_bytes()[:4] == b"\x89PNG"
    plan = json.loads(outs[0].read_text())
    commands = [i["command"] for i in plan["mission"]["items"]]
    assert commands[:2] == [22, 178] and commands[-1] == 21 and set(commands[2:-1]) == {16}
    assert plan["mission"]["items"][1]["params"][1] == 10.0
    assert plan["mission"]["items"][2]["params"][1] == 5.0
    loader = mavwp.MAVWPLoader()
    assert loader.load(str(outs[1])) == len(plan["mission"]["items"]) + 1
    # the results carry lon/lat, the route file is itself a scenario, the map is a page
    result = json.loads(outs[5].read_text())
    assert result["start_lonlat"] == [float(v) for v in START.split(",")]
    assert result["results"][0]["path_lonlat"][-1] == [*map(float, GOAL.split(",")), 60.0]
    assert outs[4].read_text().startswith("<!DOCTYPE html>")
    assert main(["plan", str(outs[2]), "--clearance", "30"]) == 0


def test_start_and_goal_may_come_from_the_file(tmp_path):
    assert main(["plan", str(EXAMPLE), "-o", str(tmp_path / "m.plan")]) == 0
    assert (tmp_path / "m.plan").exists()


def test_no_zones_writes_a_straight_mission(tmp_path):
    empty = tmp_path / "empty.geojson"
    empty.write_text(json.dumps({"type": "FeatureCollection", "features": []}))
    out = tmp_path / "r.geojson"
    assert main(["plan", str(empty), f"--start={START}", f"--goal={GOAL}", "-o", str(out)]) == 0
    route = json.loads(out.read_text())["features"][0]
    assert route["properties"]["min_clearance_m"] is None
    assert len(route["geometry"]["coordinates"]) == 2


def test_python_dash_m_entry_point(tmp_path):
    out = tmp_path / "m.waypoints"
    proc = subprocess.run([sys.executable, "-m", "igpath", "plan", str(EXAMPLE), "--clearance",
                           "30", "-o", str(out)], capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert out.read_text().startswith("QGC WPL 110\n")


def _bad(tmp_path, data):
    path = tmp_path / "bad.geojson"
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def _zone(coords, **props):
    return {"type": "Feature", "properties": props,
            "geometry": {"type": "Polygon", "coordinates": coords}}


SQ = [[[0, 0], [0.01, 0], [0.01, 0.01], [0, 0.01], [0, 0]]]
BAD_INPUTS = [
    ("{oops", "not valid JSON"),
    ('{"type": "FeatureCollection", "features": [], "x": 1' + "0" * 5000 + "}",
     "number igpath cannot read"),
    ({"type": "FeatureCollection", "features": [3]}, "feature 0: expected a Feature object"),
    ({"type": "FeatureCollection", "features": [_zone(SQ), _zone("x")]}, "feature 1: coordinates"),
    ({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
                                                 "geometry": {"type": "Polygon"}}]},
     "feature 0: Polygon has no 'coordinates'"),
    ({"type": "FeatureCollection", "features": [_zone([[[0, 0], [0, 91], [1, 1], [0, 0]]])]},
     "feature 0: coordinates: ring 0: position 1: latitude 91"),
    ({"type": "FeatureCollection", "features": [_zone(SQ, clearance_m=-3)]},
     "feature 0: clearance_m: must be >= 0"),
    ({"type": "FeatureCollection", "features": [
        _zone([[[179.9, 0], [-179.9, 0], [-179.9, 1], [179.9, 0]]])]},
     "feature 0: crosses the antimeridian"),
    ({"type": "FeatureCollection", "features": [_zone(SQ), _zone([[[5, 0], [5.01, 0],
                                                                    [5.01, 0.01], [5, 0]]])]},
     "km from the scenario centre"),
]


@pytest.mark.parametrize(("data", "reason"), BAD_INPUTS)
def test_bad_geojson_exits_2_with_one_line(tmp_path, capsys, data, reason):
    out = tmp_path / "m.plan"
    code = main(["plan", str(_bad(tmp_path, data)), "--start=-0.01,0.005", "--goal=0.02,0.005",
                 "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("igpath: error: ") and reason in err, err
    assert not out.exists()


@pytest.mark.parametrize(("args", "reason"), [
    ([], "no start: give a Point feature"),
    (["--start=-0.01,0.005"], "no goal"),
    (["--start=0.005,0.005", "--goal=0.02,0.005"], "start (0.005, 0.005) lies inside no-fly zone "
                                                   "feature 0"),
    (["--start=x,0", "--goal=0.02,0.005"], "--start: expected two numbers"),
    (["--start=-0.01,0.005", "--goal=0.02,0.005", "--altitude", "-5"], "altitude: must be > 0"),
    (["--start=-0.01,0.005", "--goal=0.02,0.005", "--speed", "0"], "speed: must be > 0"),
    (["--start=-0.01,0.005", "--goal=0.02,0.005", "-o", "m.xyz"], "unknown output suffix"),
    (["--start=-0.01,0.005", "--goal=0.02,0.005", "-o", "/nonexistent/dir/m.plan"],
     "the folder does not exist"),
    (["--start=-0.01,0.005", "--goal=0.02,0.005", "--safety", "paper"], "use 'inflate'"),
])
def test_bad_options_exit_2_and_write_nothing(tmp_path, capsys, monkeypatch, args, reason):
    monkeypatch.chdir(tmp_path)
    path = _bad(tmp_path, {"type": "FeatureCollection", "features": [_zone(SQ, name="A")]})
    ok = tmp_path / "ok.plan"
    code = main(["plan", str(path), "-o", str(ok), *args])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and reason in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.geojson"]


def test_geo_options_are_refused_for_json_scenarios(tmp_path, capsys):
    scenario = tmp_path / "s.json"
    scenario.write_text(json.dumps({"start": [0, 0], "goal": [10, 0], "obstacles": []}))
    assert main(["plan", str(scenario), "--altitude", "50"]) == 2
    assert "--altitude: only for .geojson scenarios" in capsys.readouterr().err
    assert main(["plan", str(scenario), "--end", "rtl"]) == 2
    assert "--end: only for .geojson scenarios" in capsys.readouterr().err
    assert main(["plan", str(scenario), "-o", str(tmp_path / "m.plan")]) == 2
    assert "needs a geographic scenario" in capsys.readouterr().err
    assert not (tmp_path / "m.plan").exists()


def test_no_path_exits_1_and_writes_nothing(tmp_path, capsys, monkeypatch):
    import math

    import numpy as np

    from igpath.io.geoenv import GeoEnvironment, GeoPlanResult
    from igpath.planning.base import PlanResult, PlanStatus

    def no_path(self, method="igp", **options):
        res = PlanResult(PlanStatus.NO_PATH, np.empty((0, 2)), math.inf, math.nan, method,
                         "goal enclosed", {"seconds": 0.0})
        return GeoPlanResult(res, np.empty((0, 2)), math.nan, [])

    monkeypatch.setattr(GeoEnvironment, "plan", no_path)
    out = tmp_path / "m.plan"
    assert _plan(tmp_path, "-o", str(out), "--plot", str(tmp_path / "r.png")) == 1
    assert "no_path: goal enclosed" in capsys.readouterr().out
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("end", "last"), [("land", 21), ("rtl", 20), ("loiter", 17),
                                           ("none", 16)])
def test_end_action_at_the_goal(tmp_path, capsys, end, last):
    out = tmp_path / "m.plan"
    assert _plan(tmp_path, "--end", end, "-o", str(out)) == 0
    items = json.loads(out.read_text())["mission"]["items"]
    assert items[0]["command"] == 22 and items[-1]["command"] == last
    note = "not planned around the zones" in capsys.readouterr().out
    assert note == (end == "rtl")


def test_a_bad_end_action_exits_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["plan", str(EXAMPLE), "--end", "crash"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "invalid choice: 'crash'" in err


def test_a_negative_longitude_needs_no_equals_sign(tmp_path):
    out = tmp_path / "r.json"
    code = main(["plan", str(EXAMPLE), "--start", START, "--goal", GOAL, "--clearance", "30",
                 "-o", str(out)])
    assert code == 0
    assert json.loads(out.read_text())["start_lonlat"] == [-0.506, 51.472]


def test_a_closed_pipe_ends_quietly_and_still_writes_the_files(tmp_path):
    out = tmp_path / "m.plan"
    proc = subprocess.Popen([sys.executable, "-m", "igpath", "plan", str(EXAMPLE), "--start",
                             START, "--goal", GOAL, "--clearance", "30", "-o", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # the reader is gone before anything is printed (like `| head -0`)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0 and err == b"", err.decode()
    assert json.loads(out.read_text())["fileType"] == "Plan"


def test_a_goal_within_a_zones_clearance_is_flown_and_noted(tmp_path, capsys):
    square = [[0, 0], [0.01, 0], [0.01, 0.01], [0, 0.01], [0, 0]]
    scenario = tmp_path / "zone.geojson"
    scenario.write_text(json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": "A"},
         "geometry": {"type": "Polygon", "coordinates": [square]}}]}))
    out = tmp_path / "m.plan"
    # 0.0003° (~33 m) east of zone A, whose clearance is 50 m.
    assert main(["plan", str(scenario), "--start=-0.01,0.005", "--goal=0.0103,0.005",
                 "--clearance", "50", "-o", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert "  note: goal lay within the clearance 50 m of no-fly zone feature 0 ('A')" in stdout
    assert "clearance reduced to 3" in stdout and out.exists()
    # Inside the zone: exit 2, naming it.
    assert main(["plan", str(scenario), "--start=0.005,0.005", "--goal=0.02,0.005"]) == 2
    assert ("start (0.005, 0.005) lies inside no-fly zone feature 0 ('A')"
            in capsys.readouterr().err)


# -- the zones' exact shapes are the default; --method igp --model hull is the paper's model --
U_ZONE = [[0, 0], [0.01, 0], [0.01, 0.01], [0.008, 0.01], [0.008, 0.002], [0.002, 0.002],
          [0.002, 0.01], [0, 0.01], [0, 0]]


@pytest.fixture
def u_zone(tmp_path):
    path = tmp_path / "u.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": "U"},
         "geometry": {"type": "Polygon", "coordinates": [U_ZONE]}}]}))
    return path


@pytest.mark.parametrize("extra, method", [((), "polyanya"), (("--method", "visgraph"), "visgraph"),
                                           (("--model", "polygon"), "polyanya")])
def test_a_start_in_a_u_shaped_zones_notch_plans_by_default(tmp_path, capsys, u_zone, extra,
                                                             method):
    out = tmp_path / "route.geojson"
    code = main(["plan", str(u_zone), "--start=0.005,0.008", "--goal=0.02,0.0", "--clearance",
                 "20", *extra, "-o", str(out)])
    assert code == 0, capsys.readouterr()
    route = json.loads(out.read_text())["features"][0]["properties"]
    assert (route["method"], route["model"]) == (method, "polygon")
    assert route["min_clearance_m"] >= 20.0


@pytest.mark.parametrize("extra", [("--method", "igp", "--model", "hull"), ("--method", "igp"),
                                   ("--model", "hull")])
def test_the_hull_model_refuses_a_start_in_the_notch(tmp_path, capsys, u_zone, extra):
    out = tmp_path / "route.geojson"
    code = main(["plan", str(u_zone), "--start=0.005,0.008", "--goal=0.02,0.0", *extra,
                 "-o", str(out)])
    assert code == 2 and not out.exists()
    assert "inside the convex cover of no-fly zone feature 0 ('U')" in capsys.readouterr().err


def test_igp_on_the_exact_shapes_is_refused_naming_the_model(u_zone, capsys):
    assert main(["plan", str(u_zone), "--start=-0.01,0.0", "--goal=0.02,0.0", "--method", "igp",
                 "--model", "polygon"]) == 2
    assert "model: method 'igp' supports only 'hull'" in capsys.readouterr().err
