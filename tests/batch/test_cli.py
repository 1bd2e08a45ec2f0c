"""``igpath batch`` end to end: through cli.main and ``python -m igpath`` subprocesses."""

import csv
import json
import os
import signal
import subprocess
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest

from igpath.airspace import read_zones
from igpath.airspace.planning import AirspaceEnvironment
from igpath.batch import read_results
from igpath.cli import main
from igpath.io.geoenv import GeoEnvironment
from igpath.io.geojson import read_geojson

from .helpers import (
    direct_row,
    pyarrow_or_skip,
    random_queries,
    write_queries_csv,
    write_scenario_json,
)

EXAMPLE = Path(__file__).parents[2] / "examples" / "heathrow-illustrative.geojson"
SRC = str(Path(__file__).parents[2] / "src")


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = SRC + os.pathsep + env.get("PYTHONPATH", "")
    return env


@pytest.fixture()
def files(tmp_path, dense_scenario):
    scenario = write_scenario_json(tmp_path / "scenario.json", dense_scenario)
    queries = random_queries(150, seed=11)
    return scenario, write_queries_csv(tmp_path / "q.csv", queries), queries


def test_batch_writes_every_row_equal_to_direct_plans(files, tmp_path, dense_env, capsys):
    scenario, qfile, queries = files
    out = tmp_path / "r.csv"
    code = main(["batch", str(scenario), str(qfile), "-o", str(out), "--workers", "2"])
    text = capsys.readouterr()
    assert code == 1  # some random end points lie inside obstacles: invalid rows
    assert "wrote 150 rows" in text.out and "invalid" in text.out and "success" in text.out
    assert text.err == ""  # no progress bar when stderr is not a terminal
    with out.open() as fh:
        assert next(csv.reader(fh)) == ["id", "status", "length", "cost", "waypoints",
                                        "seconds", "message", "path"]
    rows = {r.id: r for r in read_results(out)}
    assert len(rows) == 150
    for qid, start, goal in queries:
        status, length, path, _ = direct_row(dense_env, start, goal)
        assert rows[qid].status == status and rows[qid].length == length
        if status == "success":
            np.testing.assert_array_equal(rows[qid].path, path)


def test_all_successful_exits_0_and_method_options(tmp_path, capsys):
    scenario = tmp_path / "s.json"
    scenario.write_text(json.dumps({"start": [0, 0], "goal": [1, 1], "clearance": 0.5,
                                    "obstacles": [[[4, -1], [6, -1], [6, 1], [4, 1]]]}))
    qfile = write_queries_csv(tmp_path / "q.csv", [("a", (0, 0), (10, 0)),
                                                   ("b", (0, 3), (10, -3))])
    out = tmp_path / "r.csv"
    assert main(["batch", str(scenario), str(qfile), "-o", str(out), "--method", "visgraph",
                 "--clearance", "0.25", "--workers", "1"]) == 0
    assert {r.status for r in read_results(out)} == {"success"}


@pytest.mark.parametrize("extra, match", [
    (["--method", "nope"], "invalid choice"),
    (["--workers", "0"], "must be >= 1"),
    (["--model", "polygon"], "supports only"),
    (["--time-limit", "-1"], "time_limit"),
])
def test_bad_options_exit_2_and_write_nothing(files, tmp_path, capsys, extra, match):
    scenario, qfile, _ = files
    out = tmp_path / "r.csv"
    with pytest.raises(SystemExit) if "choice" in match or ">=" in match else _nothing() as e:
        code = main(["batch", str(scenario), str(qfile), "-o", str(out), *extra])
    if e is None:
        assert code == 2
    assert match in capsys.readouterr().err
    assert not out.exists()


class _nothing:
    def __enter__(self):
        return None

    def __exit__(self, *exc):
        return False


def test_bad_query_file_exits_2_naming_row_and_column(files, tmp_path, capsys):
    scenario, qfile, _ = files
    lines = qfile.read_text().splitlines()
    lines[37] = lines[37].replace(",", ",x", 1)
    qfile.write_text("\n".join(lines) + "\n")
    out = tmp_path / "r.csv"
    assert main(["batch", str(scenario), str(qfile), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "row 37 (line 38), column start_x" in err and err.count("\n") == 1
    assert not out.exists()


def test_geojson_results_need_a_geographic_scenario(files, tmp_path, capsys):
    scenario, qfile, _ = files
    assert main(["batch", str(scenario), str(qfile), "-o", str(tmp_path / "r.geojson")]) == 2
    assert "need a geographic scenario" in capsys.readouterr().err


@pytest.mark.parametrize("extra, method, model", [
    ((), "polyanya", None),  # the default: the zones' exact shapes, as igpath plan
    (("--method", "igp", "--model", "hull"), "igp", "hull"),  # the paper's model
    (("--method", "visgraph", "--model", "polygon"), "visgraph", "polygon"),
])
def test_geographic_batch_equals_single_plans(tmp_path, capsys, extra, method, model):
    qfile = tmp_path / "q.csv"
    qfile.write_text("id,start_lon,start_lat,goal_lon,goal_lat\n"
                     "west-east,-0.5060,51.4720,-0.4180,51.4715\n"
                     "east-west,-0.4180,51.4715,-0.5060,51.4720\n"
                     "short,-0.5060,51.4720,-0.5050,51.4725\n")
    out = tmp_path / "r.geojson"
    assert main(["batch", str(EXAMPLE), str(qfile), "-o", str(out), "--clearance", "30",
                 "--workers", "2", *extra]) == 0
    data = json.loads(out.read_text())
    assert data["type"] == "FeatureCollection" and len(data["features"]) == 3
    rows = {r.id: r for r in read_results(out)}
    scenario = read_geojson(EXAMPLE)
    # The batch projects once, holding the zones and the box of every query's end points.
    corners = [(-0.5060, 51.4715), (-0.5060, 51.4725), (-0.4180, 51.4715), (-0.4180, 51.4725)]
    for qid, s, g in (("west-east", (-0.5060, 51.4720), (-0.4180, 51.4715)),
                      ("east-west", (-0.4180, 51.4715), (-0.5060, 51.4720))):
        direct = GeoEnvironment(scenario, 30.0, start=s, goal=g, extent=corners).plan(
            method, model=model)
        assert rows[qid].status == "success" and rows[qid].length == direct.result.length
        np.testing.assert_array_equal(rows[qid].path, direct.lonlat)
        # igpath plan's own projection (centred on this query alone) gives the same route
        # up to the projections' rounding.
        single = GeoEnvironment(scenario, 30.0, start=s, goal=g).plan(method, model=model)
        assert rows[qid].length == pytest.approx(single.result.length, rel=1e-8)
    assert main(["batch", str(EXAMPLE), str(qfile), "-o", str(tmp_path / "r.csv"), *extra]) == 0


def test_a_geographic_batch_refuses_igp_on_the_exact_shapes(tmp_path, capsys):
    qfile = tmp_path / "q.csv"
    qfile.write_text("id,start_lon,start_lat,goal_lon,goal_lat\n"
                     "a,-0.5060,51.4720,-0.4180,51.4715\n")
    out = tmp_path / "r.geojson"
    assert main(["batch", str(EXAMPLE), str(qfile), "-o", str(out), "--method", "igp",
                 "--model", "polygon"]) == 2
    assert "model: method 'igp' supports only 'hull', not 'polygon'" in capsys.readouterr().err
    assert not out.exists()


def _wait_for_rows(path, n, proc, timeout=60.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if path.exists() and path.read_text().count("\n") > n:
            return
        if proc.poll() is not None:
            pytest.fail(f"batch ended early: {proc.communicate()}")
        time.sleep(0.05)
    pytest.fail("no rows appeared")


def test_ctrl_c_leaves_a_valid_file_and_resume_adds_the_rest(tmp_path, dense_scenario):
    scenario = write_scenario_json(tmp_path / "scenario.json", dense_scenario)
    # Enough queries that the batch is still running when SIGINT arrives on an idle machine.
    queries = random_queries(10_000, seed=12)
    qfile = write_queries_csv(tmp_path / "q.csv", queries)
    out = tmp_path / "r.csv"
    cmd = [sys.executable, "-m", "igpath", "batch", str(scenario), str(qfile), "-o", str(out),
           "--workers", "2"]
    # A shell starts background jobs with SIGINT ignored, and the batch inherits that: give
    # it the default disposition, as a terminal's Ctrl-C finds it.
    proc = subprocess.Popen(cmd, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=tmp_path,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_for_rows(out, 1, proc)
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, stderr
    assert "interrupted" in stderr and "--resume" in stderr and "Traceback" not in stderr
    partial = read_results(out)  # a valid file of complete rows
    assert 1 <= len(partial) < len(queries)
    assert len({r.id for r in partial}) == len(partial)
    done = subprocess.run(cmd + ["--resume"], env=_env(), capture_output=True, text=True,
                          timeout=120, cwd=tmp_path)
    assert done.returncode in (0, 1), done.stderr
    assert f"{len(partial):,} already there, skipped" in done.stdout
    ids = [r.id for r in read_results(out)]
    assert sorted(ids) == sorted(q[0] for q in queries)  # every id exactly once


def test_progress_bar_on_a_terminal(files, tmp_path):
    pty = pytest.importorskip("pty")
    scenario, qfile, _ = files
    leader, follower = pty.openpty()
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "igpath", "batch", str(scenario), str(qfile), "-o",
             str(tmp_path / "r.csv"), "--workers", "1"],
            env=_env(), stdout=subprocess.PIPE, stderr=follower, timeout=120)
        os.close(follower)
        follower = None
        seen = b""
        while True:
            try:
                chunk = os.read(leader, 4096)
            except OSError:
                break
            if not chunk:
                break
            seen += chunk
    finally:
        if follower is not None:
            os.close(follower)
        os.close(leader)
    assert proc.returncode == 1
    text = seen.decode()
    assert "150/150 rows" in text and "rows/s" in text


def test_parquet_queries_to_parquet_results_then_resume(tmp_path, dense_scenario, dense_env,
                                                        capsys):
    pa, pq = pyarrow_or_skip()
    scenario = write_scenario_json(tmp_path / "scenario.json", dense_scenario)
    queries = random_queries(60, seed=13)
    columns = {"id": [q for q, _, _ in queries],
               "start_x": [s[0] for _, s, _ in queries], "start_y": [s[1] for _, s, _ in queries],
               "goal_x": [g[0] for _, _, g in queries], "goal_y": [g[1] for _, _, g in queries]}
    half = tmp_path / "half.parquet"
    pq.write_table(pa.table({k: v[:25] for k, v in columns.items()}), half)
    full = tmp_path / "q.parquet"
    pq.write_table(pa.table(columns), full)
    out = tmp_path / "r.parquet"
    assert main(["batch", str(scenario), str(half), "-o", str(out), "--workers", "2"]) in (0, 1)
    assert main(["batch", str(scenario), str(full), "-o", str(out), "--workers", "2",
                 "--resume"]) in (0, 1)
    assert "25 already there, skipped" in capsys.readouterr().out
    rows = {r.id: r for r in read_results(out)}
    assert len(rows) == len(read_results(out)) == 60
    for qid, start, goal in queries:
        status, length, path, _ = direct_row(dense_env, start, goal)
        assert rows[qid].status == status and rows[qid].length == length
        if status == "success":
            np.testing.assert_array_equal(rows[qid].path, path)


SPACE = {"start": [0, 0, 5], "goal": [20, 0, 5], "band": [0, 60], "clearance": 0.5,
         "prisms": [{"footprint": [[8, -20], [12, -20], [12, 20], [8, 20]], "bottom": 0,
                     "top": 10}]}


def test_3d_scenario_batch_equals_environment3d_plans(tmp_path, capsys):
    import igpath

    scenario = tmp_path / "s3.json"
    scenario.write_text(json.dumps(SPACE))
    qfile = tmp_path / "q.csv"
    qfile.write_text("id,start_x,start_y,start_z,goal_x,goal_y,goal_z\n"
                     "over,0,0,5,20,0,5\nhigh,0,5,30,20,-5,30\ninside,10,0,5,20,0,5\n")
    out = tmp_path / "r.csv"
    code = main(["batch", str(scenario), str(qfile), "-o", str(out), "--method", "layered",
                 "--climb-cost", "2", "--workers", "1"])
    assert code == 1 and "success 2" in capsys.readouterr().out
    rows = {r.id: r for r in read_results(out)}
    env = igpath.Environment3D([igpath.Prism(SPACE["prisms"][0]["footprint"], 0, 10)],
                               band=(0, 60), clearance=0.5)
    for qid, start, goal in [("over", (0, 0, 5), (20, 0, 5)), ("high", (0, 5, 30), (20, -5, 30))]:
        direct = env.plan(start, goal, "layered", climb_cost=2.0)
        assert rows[qid].status == "success" and rows[qid].cost == direct.cost
        np.testing.assert_array_equal(rows[qid].path, direct.path)
    assert rows["over"].path[:, 2].max() > 10  # it climbed over the wall
    assert rows["inside"].status == "invalid" and "prism 0" in rows["inside"].message


@pytest.mark.parametrize("scene, queries, extra, match", [
    ("3d", "id,start_x,start_y,goal_x,goal_y\na,0,0,20,0\n", [], "needs start_z and goal_z"),
    ("2d", "id,start_x,start_y,goal_x,goal_y\na,0,0,20,0\n", ["--climb-cost", "2"],
     "only for 3-D scenarios"),
    ("2d", "id,start_x,start_y,goal_x,goal_y\na,0,0,20,0\n", ["--method", "layered"],
     "only for 3-D scenarios"),
    ("3d", "id,start_x,start_y,start_z,goal_x,goal_y,goal_z\na,0,0,5,20,0,5\n",
     ["--safety", "paper"], "3-D scenarios use 'inflate'"),
])
def test_3d_options_and_queries_are_checked_first(tmp_path, capsys, scene, queries, extra,
                                                   match):
    scenario = tmp_path / "s.json"
    data = SPACE if scene == "3d" else {"start": [0, 0], "goal": [1, 1], "obstacles": []}
    scenario.write_text(json.dumps(data))
    qfile = tmp_path / "q.csv"
    qfile.write_text(queries)
    out = tmp_path / "r.csv"
    assert main(["batch", str(scenario), str(qfile), "-o", str(out), *extra]) == 2
    assert match in capsys.readouterr().err
    assert not out.exists()


ED269 = Path(__file__).parents[2] / "examples" / "ed269-example.json"


def test_a_geozone_file_batch_plans_in_3d_and_writes_3d_routes(tmp_path, capsys):
    qfile = tmp_path / "q.csv"
    qfile.write_text("id,start_lon,start_lat,goal_lon,goal_lat,start_z,goal_z\n"
                     "a,-0.505,51.470,-0.430,51.4745,40,40\n"
                     "prison,-0.485,51.472,-0.430,51.4745,40,40\n")
    out = tmp_path / "r.geojson"
    args = ["batch", str(ED269), str(qfile), "-o", str(out), "--clearance", "30",
            "--at", "2022-06-18T20:00:00Z", "--authorised", "EXA0004", "--home-amsl", "25",
            "--vertical-clearance", "5", "--workers", "1"]
    assert main(args) == 1  # the start inside the prison zone is an invalid row
    rows = {r.id: r for r in read_results(out)}
    assert rows["a"].status == "success" and rows["a"].path.shape[1] == 3
    assert rows["prison"].status == "invalid" and "EXA0001" in rows["prison"].message
    # The same route as igpath plan (ends at 40 m, the band from the ground to 40 m), up to
    # the two projections' rounding.
    single = AirspaceEnvironment(read_zones(ED269).zones, 30.0, start=(-0.505, 51.470),
                                 goal=(-0.430, 51.4745), altitude=40.0, vertical_clearance=5.0,
                                 at=datetime(2022, 6, 18, 20, tzinfo=UTC),
                                 authorised=["EXA0004"], home_amsl_m=25.0).plan()
    assert rows["a"].cost == pytest.approx(single.result.cost, rel=1e-8)
    capsys.readouterr()
    two_d = tmp_path / "q2.csv"
    two_d.write_text("id,start_lon,start_lat,goal_lon,goal_lat\na,-0.505,51.470,-0.430,51.4745\n")
    assert main(["batch", str(ED269), str(two_d), "-o", str(tmp_path / "r2.csv")]) == 2
    assert "is planned in 3-D: give start_z and goal_z" in capsys.readouterr().err
    assert main(["batch", str(EXAMPLE), str(two_d), "-o", str(tmp_path / "r3.csv"),
                 "--at", "2022-06-18T20:00:00Z"]) == 2
    assert "--at: only for ED-269 / ED-318 geozone files" in capsys.readouterr().err
    assert not (tmp_path / "r2.csv").exists() and not (tmp_path / "r3.csv").exists()
