"""``igpath plan`` on ED-269 / ED-318 files, end to end: decisions, route, files, refusals."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import shapely
from zones_cli import assert_refused

from igpath.airspace import read_zones
from igpath.cli import main

EXAMPLES = Path(__file__).parents[2] / "examples"
ED269, ED318 = EXAMPLES / "ed269-example.json", EXAMPLES / "ed318-example.geojson"
AT = "2022-06-18T20:00:00Z"  # a Saturday evening: the weekday night works are not active
FLIGHT = ["--start", "-0.505,51.470", "--goal", "-0.430,51.4745", "--altitude", "40",
          "--home-amsl", "25", "--clearance", "30", "--vertical-clearance", "5"]
# A second pair whose straight line crosses the night works (EXA0007) and the helipad.
NIGHT = ["--start", "-0.47,51.482", "--goal", "-0.435,51.474", "--altitude", "40",
         "--clearance", "30", "--vertical-clearance", "5", "--authorised", "EXA0004"]


def _plan(capsys, path, *options):
    try:
        code = main(["plan", str(path), *options])
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def _row(out, key):
    return next(line for line in out.splitlines() if line.startswith(key + " "))


def _route(path):
    doc = json.loads(path.read_text())
    return doc["results"][0]["path_lonlat"]


def _crossed(route, zone_file):
    line = shapely.LineString([p[:2] for p in route])
    crossed = set()
    for zone in zone_file.zones:
        for k, volume in enumerate(zone.volumes):
            rings = volume.footprint()
            if line.intersects(shapely.Polygon(rings[0], rings[1:])):
                crossed.add(f"{zone.identifier}/{k}")
    return crossed


@pytest.mark.parametrize("path", [ED269, ED318], ids=["ed269", "ed318"])
def test_the_example_flies_under_the_ring_and_through_the_authorised_zone(path, tmp_path,
                                                                          capsys):
    out_json = tmp_path / "route.json"
    code, out, err = _plan(capsys, path, *FLIGHT, "--at", AT, "--authorised", "EXA0004",
                           "-o", str(out_json))
    assert code == 0, err
    assert "ignored   50–120 m above home is above the flight band 0–40 m" in \
        _row(out, "EXA0002/1")
    assert "ignored   authorised (EXA0004)" in _row(out, "EXA0004")
    assert "avoided" in _row(out, "EXA0001") and "avoided" in _row(out, "EXA0002/0")
    kept = float(out.split("clearance >= ")[1].split(" m")[0])
    assert kept >= 30.0 and f"wrote {out_json}" in out
    route = _route(out_json)
    assert {p[2] for p in route} == {40.0}
    crossed = _crossed(route, read_zones(path))
    assert {"EXA0002/1", "EXA0004/0"} <= crossed  # under the ring; the authorised helipad
    assert _avoided(out) >= {"EXA0001/0", "EXA0002/0"} and not crossed & _avoided(out)


def _avoided(out):
    """The volumes the summary says are avoided, as ``ID/k``."""
    keys = [line.split()[0] for line in out.splitlines()
            if line.startswith("EXA") and "  avoided  " in line]
    return {k if "/" in k else f"{k}/0" for k in keys}


def test_the_inactive_night_works_are_ignored_with_at_and_avoided_without(tmp_path, capsys):
    zf = read_zones(ED269)
    out_json = tmp_path / "r.json"
    code, out, _ = _plan(capsys, ED269, *NIGHT, "--at", AT, "-o", str(out_json))
    assert code == 0 and "ignored   not active at 2022-06-18T20:00:00Z: outside its weekly " \
        "schedule" in _row(out, "EXA0007")
    assert "EXA0007/0" in _crossed(_route(out_json), zf)
    code, out, _ = _plan(capsys, ED269, *NIGHT, "-o", str(out_json))
    assert code == 0 and "avoided   PROHIBITED, may be active (no time of flight given)" in \
        _row(out, "EXA0007")
    assert "EXA0007/0" not in _crossed(_route(out_json), zf)


def test_without_home_amsl_the_amsl_ceiling_is_taken_as_unlimited_and_said(capsys):
    options = [o for o in FLIGHT if o not in ("--home-amsl", "25")]
    code, out, _ = _plan(capsys, ED269, *options, "--at", AT)
    assert code == 0
    assert "note: AMSL ceilings taken as unlimited: no home AMSL given (--home-amsl)" in out
    assert "0–unlimited m" in _row(out, "EXA0006")


def test_an_unknown_authorisation_is_reported_and_the_zone_stays_avoided(capsys):
    code, out, _ = _plan(capsys, ED269, *FLIGHT, "--authorized", "EXA9999")
    assert code == 0
    assert "note: authorised 'EXA9999' matches no zone identifier" in out
    assert "avoided" in _row(out, "EXA0004")


def test_format_overrides_detection(tmp_path, capsys):
    code, out, _ = _plan(capsys, ED269, *FLIGHT, "--format", "ed269")
    assert code == 0 and ": ED269, 7 zones" in out
    code, out, err = _plan(capsys, ED269, *FLIGHT, "--format", "ed318")
    assert_refused(code, out, err)
    assert "ED-318" in err


@pytest.mark.parametrize("options, message", [
    (["--start", "-0.485,51.472"], "inside no-fly zone feature 0 (EXA0001 'Example prison"),
    (["--at", "2022-13-18"], "argument --at: expected a time like"),
    (["--at", "2022-06-18T20:00:00"], "has no timezone"),
    (["--home-amsl", "nan"], "--home-amsl"),
    (["--band", "50,10"], "band"),
    (["--altitude", "0"], "--altitude: must be > 0"),
    ([], "--altitude: the default 60 m lies outside --band 0,40; give --altitude"),
    (["--safety", "paper"], "only --safety inflate, and no --compare"),
    (["--method", "igp"], "--model: method 'igp' flies the zones' convex covers only; give "
                          "--model hull"),
    (["--method", "nope"], "--method"),
])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(options, message, tmp_path,
                                                            capsys):
    plan = tmp_path / "route.plan"
    flight = FLIGHT if options else [*FLIGHT[:4], "--band", "0,40"]
    code, out, err = _plan(capsys, ED269, *flight, *options, "-o", str(plan))
    assert_refused(code, out, err, plan)
    assert message in err


def test_a_missing_start_and_a_bad_geometry_are_refused(tmp_path, capsys):
    plan = tmp_path / "route.plan"
    code, out, err = _plan(capsys, ED269, "--goal", "-0.43,51.47", "-o", str(plan))
    assert_refused(code, out, err, plan)
    assert "--start: a geozone file has no start" in err
    data = json.loads(ED269.read_text())
    data["features"][2]["geometry"][0]["horizontalProjection"]["coordinates"][0][1][1] = 95.0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    code, out, err = _plan(capsys, bad, *FLIGHT, "-o", str(plan))
    assert_refused(code, out, err, plan)
    assert "feature 2 (EXA0003)" in err and "latitude 95" in err


def test_geozone_options_are_refused_for_other_inputs(capsys):
    code, out, err = _plan(capsys, EXAMPLES / "heathrow-illustrative.geojson", "--at", AT)
    assert_refused(code, out, err)
    assert "--at: only for ED-269 / ED-318 geozone files" in err


def test_python_m_igpath_plans_the_readme_command(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parents[2] / "src")}
    cmd = [sys.executable, "-m", "igpath", "plan", str(ED269), *FLIGHT, "--at", AT,
           "--authorised", "EXA0004", "-o", "route.plan", "-o", "route.waypoints",
           "-o", "route.kml", "-o", "route.html"]
    proc = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    for name in ("route.plan", "route.waypoints", "route.kml", "route.html"):
        assert (tmp_path / name).stat().st_size > 0 and f"wrote {name}" in proc.stdout


def test_the_summary_names_zones_whose_convex_cover_closes_airspace(capsys):
    # At 40 m the ring (with a hole) is flown under: nothing to say. At 60 m it is avoided,
    # as its convex cover: the summary says so.
    code, out, _ = _plan(capsys, ED269, *FLIGHT, "--at", AT, "--authorised", "EXA0004",
                         "--model", "hull")
    assert code == 0 and "convex covers" not in out
    options = [o if o != "40" else "60" for o in FLIGHT]
    code, out, _ = _plan(capsys, ED269, *options, "--at", AT, "--authorised", "EXA0004")
    assert code == 0 and "convex covers" not in out  # the exact shapes: nothing closed
    code, out, _ = _plan(capsys, ED269, *options, "--at", AT, "--authorised", "EXA0004",
                         "--model", "hull")
    assert code == 0
    note = next(line for line in out.splitlines() if "convex covers" in line)
    assert note.startswith("note: zones are flown around as their convex covers")
    assert note.endswith("feature 1 (EXA0002 'Example power station (made-up, stacked "
                         "floors)') volume 1 (holes)")


def test_a_concave_zone_is_named_in_the_convex_cover_note(tmp_path, capsys):
    ell = [[0.0, 0.0], [0.004, 0.0], [0.004, 0.001], [0.001, 0.001], [0.001, 0.004],
           [0.0, 0.004], [0.0, 0.0]]
    doc = {"features": [{"identifier": "ELL", "restriction": "PROHIBITED", "geometry": [
        {"uomDimensions": "M", "lowerLimit": 0, "upperLimit": 120,
         "lowerVerticalReference": "AGL", "upperVerticalReference": "AGL",
         "horizontalProjection": {"type": "Polygon", "coordinates": [ell]}}]}]}
    path = tmp_path / "ell.json"
    path.write_text(json.dumps(doc))
    code, out, _ = _plan(capsys, path, "--start", "-0.002,0.002", "--goal", "0.006,0.002",
                         "--altitude", "40", "--clearance", "10", "--model", "hull")
    assert code == 0 and "which here also closes: feature 0 (ELL) (concave)" in out


# In the power station ring's hole (EXA0002 volume 1, 50-120 m with a hole), outside the
# circle in its middle: free in the zones' exact shapes, inside the ring's convex cover.
IN_THE_HOLE = ["--start", "-0.466,51.4725", "--goal", "-0.430,51.4745", "--home-amsl", "25",
               "--clearance", "30", "--vertical-clearance", "5", "--at", AT,
               "--authorised", "EXA0004"]


def test_the_example_is_flown_as_the_zones_exact_shapes_by_default(tmp_path, capsys):
    out_json = tmp_path / "route.json"
    code, out, err = _plan(capsys, ED269, *IN_THE_HOLE, "--altitude", "60", "-o", str(out_json))
    assert code == 0, err
    assert "convex covers" not in out and ", layered, " in out
    route = _route(out_json)
    # Out of the hole under the ring (its floor 50 m - β 5 m), back up to 60 m at the goal.
    assert route[0] == [-0.466, 51.4725, 60.0] and route[-1] == [-0.43, 51.4745, 60.0]
    assert min(p[2] for p in route) == pytest.approx(45.0)
    zones = read_zones(ED269)
    ring = zones.zones[1].volumes[1].footprint()
    core = zones.zones[1].volumes[0].footprint()
    for a, b in zip(route[:-1], route[1:], strict=True):
        leg = shapely.LineString([a[:2], b[:2]]) if a[:2] != b[:2] else shapely.Point(a[:2])
        assert not leg.intersects(shapely.Polygon(core[0]))
        if min(a[2], b[2]) > 45.0:  # at the ring's altitudes: not into the ring itself
            assert not leg.intersects(shapely.Polygon(ring[0], ring[1:]))


def test_model_hull_is_the_papers_model_and_refuses_a_start_in_the_cover(tmp_path, capsys):
    plan = tmp_path / "route.plan"
    code, out, err = _plan(capsys, ED269, *IN_THE_HOLE, "--altitude", "60", "--model", "hull",
                           "-o", str(plan))
    assert_refused(code, out, err, plan)
    assert ("inside the convex cover of no-fly zone feature 1 (EXA0002 'Example power station "
            "(made-up, stacked floors)') volume 1") in err
    code, out, err = _plan(capsys, ED269, *FLIGHT, "--at", AT, "--authorised", "EXA0004",
                           "--method", "igp", "--model", "hull")
    assert code == 0, err
    assert ", igp, " in out and "convex covers" not in out  # the ring flown under at 40 m


def test_a_start_just_under_a_zones_floor_is_led_down_and_said(tmp_path, capsys):
    # 3 m under the ring's 50 m floor (β = 5 m): down to 45 m, then the route.
    out_json = tmp_path / "route.json"
    code, out, err = _plan(capsys, ED269, *IN_THE_HOLE[2:], "--start", "-0.469,51.47",
                           "--altitude", "47", "-o", str(out_json))
    assert code == 0, err
    note = next(line for line in out.splitlines() if line.startswith("  note: start lay"))
    assert "within the clearance of no-fly zone feature 1 (EXA0002" in note
    assert "left by the shortest way (2, downwards); clearance reduced to vertical 3" in note
    route = _route(out_json)
    assert route[0] == [-0.469, 51.47, 47.0] and route[1] == [-0.469, 51.47, 45.0]
    code, out, err = _plan(capsys, ED269, *IN_THE_HOLE[2:], "--start", "-0.469,51.47",
                           "--altitude", "60")
    assert code == 2 and "at 60 m lies inside no-fly zone feature 1 (EXA0002" in err
