"""``igpath plan`` on 3-D scenario files, end to end (main() and python -m igpath)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from igpath.cli import main

SCENARIO = {
    "start": [0, 0, 5], "goals": [[20, 0, 5], [20, 10, 30]],
    "prisms": [{"footprint": [[4, -50], [6, -50], [6, 50], [4, 50]], "top": 10},
               {"footprint": [[14, -2], [16, -2], [16, 2], [14, 2]], "bottom": 20, "top": 40}],
    "obstacles": [[[8, 20], [9, 20], [9, 21]]],
    "band": [0, 60], "clearance": 0.5, "vertical_clearance": 1.0,
}


def write(tmp_path, data, name="s.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return str(path)


def test_plan_a_3d_scenario_with_output_and_plot(tmp_path, capsys):
    path = write(tmp_path, SCENARIO)
    out, fig = tmp_path / "r.json", tmp_path / "r.png"
    assert main(["plan", path, "--method", "layered", "-o", str(out), "--plot", str(fig),
                 "--climb-cost", "0.5"]) == 0
    printed = capsys.readouterr().out
    assert printed.count(": success, cost ") == 2 and "climb 6" in printed
    data = json.loads(out.read_text())
    first = data["results"][0]
    assert first["status"] == "success" and len(first["path"][0]) == 3
    assert first["climb"] == pytest.approx(6.0) and first["cost"] == pytest.approx(20 + 3 + 6)
    assert fig.stat().st_size > 10_000


def test_single_level_with_a_2d_method_and_the_band_from_the_command_line(tmp_path, capsys):
    path = write(tmp_path, {k: v for k, v in SCENARIO.items() if k != "band"})
    assert main(["plan", path, "--method", "igp", "--band", "0,50"]) == 0
    assert capsys.readouterr().out.count(": success, cost ") == 2
    # Below the wall's top plus β, the only way is around it.
    one = write(tmp_path, {**SCENARIO, "goals": [[20, 0, 5]], "band": [0, 8]}, "low.json")
    assert main(["plan", one, "--method", "igp"]) == 0
    printed = capsys.readouterr().out
    assert "climb 0," in printed and "(4, 50" not in printed and "50.5" in printed


@pytest.mark.parametrize("data, args, message", [
    ({**SCENARIO, "start": [5, 0, 5]}, [], "start: .* lies inside prism 0"),
    ({**SCENARIO, "band": [10, 0]}, [], r"band: lo \(10\) must not be above hi \(0\)"),
    ({**SCENARIO, "prisms": [{"footprint": [[0, 0], [1, 0], [1, 1]], "bottom": 5, "top": 5}]},
     [], r"prism 0: bottom \(5\) must be below top \(5\)"),
    ({**SCENARIO, "goals": [[20, 0]]}, [], r"goal 0: expected a 3-D point"),
    ({**SCENARIO, "wind": 3}, [], "unknown key 'wind'"),
    (SCENARIO, ["-o", "x.kml"], "a 3-D plan is written as .json only"),
    (SCENARIO, ["--safety", "paper"], "only --safety inflate"),
    (SCENARIO, ["--climb-cost", "-1"], "climb_cost: must be >= 0"),
])
def test_bad_3d_input_exits_2_with_one_line(tmp_path, capsys, data, args, message):
    path = write(tmp_path, data)
    assert main(["plan", path, *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert re.search(message, err), err
    assert not (tmp_path / "x.kml").exists()


def test_3d_options_on_a_2d_scenario_are_refused(tmp_path, capsys):
    path = write(tmp_path, {"start": [0, 0], "goal": [10, 0], "obstacles": []})
    assert main(["plan", path, "--band", "0,10"]) == 2
    assert "only for 3-D scenarios" in capsys.readouterr().err
    assert main(["plan", path]) == 0


def test_python_dash_m(tmp_path):
    path = write(tmp_path, SCENARIO)
    src = Path(__file__).resolve().parents[2] / "src"
    env = dict(os.environ, PYTHONPATH=str(src))
    done = subprocess.run([sys.executable, "-m", "igpath", "plan", path, "--method", "layered"],
                          capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "waypoints: (0, 0, 5) (0, 0, 11)" in done.stdout


GEO = {"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"name": "tower", "height_m": 40},
     "geometry": {"type": "Polygon", "coordinates": [[[0.002, -0.02], [0.006, -0.02],
                                                      [0.006, 0.02], [0.002, 0.02],
                                                      [0.002, -0.02]]]}},
    {"type": "Feature", "properties": {"role": "start"},
     "geometry": {"type": "Point", "coordinates": [-0.002, 0.0]}},
    {"type": "Feature", "properties": {"role": "goal"},
     "geometry": {"type": "Point", "coordinates": [0.010, 0.0]}}]}


def test_plan_a_geojson_with_heights_in_3d(tmp_path, capsys):
    path = write(tmp_path, GEO, "zones.geojson")
    out, fig = tmp_path / "route.json", tmp_path / "route.png"
    assert main(["plan", path, "--method", "layered", "--altitude", "20", "--band", "0,150",
                 "--clearance", "10", "-o", str(out), "--plot", str(fig)]) == 0
    printed = capsys.readouterr().out
    assert "success: " in printed and "climb 30.0 m" in printed  # over the tower: 40 + β 10
    data = json.loads(out.read_text())
    waypoints = data["results"][0]["path_lonlat"]
    assert waypoints[0] == [-0.002, 0.0, 20.0] and waypoints[-1] == [0.01, 0.0, 20.0]
    assert max(w[2] for w in waypoints) == pytest.approx(50.0)
    assert data["climb_m"] == pytest.approx(30.0) and "projection" in data
    assert fig.stat().st_size > 10_000


def test_a_3d_geojson_route_writes_missions_at_its_altitudes(tmp_path, capsys):
    path = write(tmp_path, GEO, "zones.geojson")
    plan, wpl = tmp_path / "m.plan", tmp_path / "m.waypoints"
    assert main(["plan", path, "--method", "layered", "--altitude", "20", "--band", "0,150",
                 "--clearance", "10", "-o", str(plan), "-o", str(wpl)]) == 0
    items = json.loads(plan.read_text())["mission"]["items"]
    alts = [i["params"][6] for i in items if i["command"] in (16, 22)]
    # It climbs from 20 m to 50 m over the start: the take-off goes to the top of that climb.
    assert alts[0] == pytest.approx(50.0) and items[0]["command"] == 22
    assert items[-1]["command"] == 21  # land at the goal
    assert "3-D plan is written as .json only" not in capsys.readouterr().err
    assert main(["plan", path, "-o", str(tmp_path / "m.txt")]) == 2
    assert not (tmp_path / "m.txt").exists()


def test_a_2d_geojson_still_plans_in_2d(tmp_path, capsys):
    flat = json.loads(json.dumps(GEO))
    del flat["features"][0]["properties"]["height_m"]
    path = write(tmp_path, flat, "flat.geojson")
    assert main(["plan", path, "--clearance", "10"]) == 0
    assert "waypoints (lon, lat): " in capsys.readouterr().out


U_GEO = {"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"upper_m": 120, "name": "U"},
     "geometry": {"type": "Polygon", "coordinates": [[
         [0.0, 0.0], [0.006, 0.0], [0.006, 0.006], [0.004, 0.006], [0.004, 0.002],
         [0.002, 0.002], [0.002, 0.006], [0.0, 0.006], [0.0, 0.0]]]}}]}
NOTCH = ["--start", "0.003,0.005", "--goal", "0.003,-0.004", "--altitude", "60",
         "--band", "0,100", "--clearance", "20"]


def test_a_3d_geojson_is_flown_as_exact_shapes_by_the_layered_planner_by_default(tmp_path,
                                                                                capsys):
    path = write(tmp_path, U_GEO, "u.geojson")
    assert main(["plan", path, *NOTCH]) == 0
    out = capsys.readouterr().out
    assert ", layered, " in out and "success: " in out
    assert main(["plan", path, *NOTCH, "--method", "polyanya"]) == 0
    assert ", polyanya, " in capsys.readouterr().out
    # The paper's model: the notch lies inside the U's convex cover.
    assert main(["plan", path, *NOTCH, "--model", "hull"]) == 2
    assert "inside the convex cover of no-fly zone feature 0 ('U')" in capsys.readouterr().err
    assert main(["plan", path, *NOTCH, "--method", "igp"]) == 2
    assert "--model: method 'igp' flies the zones' convex covers only; give --model hull" in \
        capsys.readouterr().err
    outside = ["--start", "-0.002,0.003", *NOTCH[2:]]
    assert main(["plan", path, *outside, "--method", "igp", "--model", "hull"]) == 0
    assert ", igp, " in capsys.readouterr().out


def test_a_3d_scenario_takes_model_polygon(tmp_path, capsys):
    data = dict(SCENARIO, prisms=[{"footprint": [[0, 0], [9, 0], [9, 9], [6, 9], [6, 3], [3, 3],
                                                 [3, 9], [0, 9]], "top": 20}],
                start=[4.5, 7, 10], goals=[[4.5, -5, 10]], obstacles=[])
    path = write(tmp_path, data)
    assert main(["plan", path, "--method", "layered", "--model", "polygon"]) == 0
    assert "goal (4.5, -5, 10): success" in capsys.readouterr().out
    assert main(["plan", path, "--method", "layered"]) == 2  # hull: the notch is in the cover
    assert "start: [4.5, 7.0, 10.0] lies inside prism 0" in capsys.readouterr().err
