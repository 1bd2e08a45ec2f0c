"""The command line end to end, through cli.main and through ``python -m igpath``."""

import json
import subprocess
import sys

import pytest

import igpath
from igpath.cli import main
from igpath.io.scenario_json import read_scenario

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

GOOD = {"start": [0, 0], "goals": [[10, 0], [10, 4]], "clearance": 0.5,
        "obstacles": [[[4, -1], [6, -1], [6, 1], [4, 1]]]}
# Paper Fig. 5: the traditional planner's path is invalid, so it fails (exit 1).
FIG5 = {"start": [0, 0], "goal": [20, 0], "clearance": 0,
        "obstacles": [[[10, -5], [14, -5], [14, 5], [10, 5]], [[4.5, 2], [5.5, 2], [5.5, 3],
                      [4.5, 3]], [[4.5, -3], [5.5, -3], [5.5, -2], [4.5, -2]]]}


def _write(tmp_path, data, name="scenario.json"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def test_plan_prints_length_waypoints_time_and_writes_files(tmp_path, capsys):
    scenario = _write(tmp_path, GOOD)
    out, png = tmp_path / "res.json", tmp_path / "res.png"
    code = main(["plan", str(scenario), "-o", str(out), "--plot", str(png)])
    text = capsys.readouterr().out
    assert code == 0
    assert text.count("success, length") == 2 and "waypoints: (0, 0)" in text and " ms" in text
    results = json.loads(out.read_text())
    assert [r["status"] for r in results["results"]] == ["success", "success"]
    expected = igpath.plan((0, 0), (10, 0), GOOD["obstacles"], clearance=0.5)
    assert results["results"][0]["length"] == pytest.approx(expected.length)
    assert results["results"][0]["path"] == expected.path.tolist()
    assert png.read_bytes()[:8] == PNG_MAGIC


@pytest.mark.parametrize("method", ["igp", "traditional"])
def test_plan_options(tmp_path, capsys, method):
    scenario = _write(tmp_path, GOOD)
    code = main(["plan", str(scenario), "--method", method, "--clearance", "0.2",
                 "--safety", "paper"])
    assert code == 0
    assert "success" in capsys.readouterr().out


def test_plan_failure_exits_1(tmp_path, capsys):
    scenario = _write(tmp_path, FIG5)
    out = tmp_path / "r.json"
    assert main(["plan", str(scenario), "--method", "traditional", "-o", str(out)]) == 1
    assert "failed (invalid path rejected" in capsys.readouterr().out
    assert json.loads(out.read_text())["results"][0]["length"] is None
    assert main(["plan", str(scenario)]) == 0  # igp gets through


def test_a_goal_in_a_clearance_zone_is_planned_and_noted(tmp_path, capsys):
    scenario = _write(tmp_path, {**GOOD, "goals": [[6.2, 0]]})
    assert main(["plan", str(scenario)]) == 0
    out = capsys.readouterr().out
    assert "goal (6.2, 0): success" in out and "clearance 0.2," in out
    assert ("  note: goal lay within the clearance 0.5 of obstacle 0 (0.2 from obstacle 0); "
            "reached by the shortest way in (0.3); clearance reduced to 0.2\n") in out


def test_time_limit_reports_timeout_and_exits_1(tmp_path, capsys):
    scenario = _write(tmp_path, FIG5)
    assert main(["plan", str(scenario), "--time-limit", "1e-9"]) == 1
    assert "timeout (time limit of 1e-09 s reached)" in capsys.readouterr().out
    assert main(["plan", str(scenario), "--time-limit", "0"]) == 2
    assert "time_limit" in capsys.readouterr().err


def test_output_cut_short_by_the_reader_ends_quietly_and_writes_every_file(tmp_path):
    # 300 goals print ~30 kB: more than the pipe holds, so the pipe breaks mid-run.
    goals = [[10 + (k % 30) * 0.1, -3 + (k // 30) * 0.7] for k in range(300)]
    scenario = _write(tmp_path, {**GOOD, "goals": goals})
    out = tmp_path / "r.json"
    proc = subprocess.Popen([sys.executable, "-m", "igpath", "plan", str(scenario), "-o",
                             str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = proc.stdout.readline()  # like `| head -1`
    proc.stdout.close()
    _, err = proc.communicate(timeout=120)
    assert first.startswith(b"goal (")
    assert proc.returncode == 0 and err == b"", err.decode()
    assert len(json.loads(out.read_text())["results"]) == 300


@pytest.mark.parametrize(
    "content, args, pattern",
    [
        (None, [], "no such file"),
        ("{not json", [], "not valid JSON"),
        ('{"start": [1' + "0" * 5000 + ', 0], "goal": [1, 1]}', [], "number igpath cannot read"),
        ({"start": [5, 0], "goal": [10, 0], "obstacles": GOOD["obstacles"]}, [],
         "start: .*inside obstacle 0"),
        ({"start": [0, 0], "goal": [1, 1], "obstacles": [[[0, 0], [1, 1]]]}, [],
         "obstacle 0: fewer than 3 distinct vertices"),
        (GOOD, ["--clearance", "-1"], "clearance"),
        (GOOD, ["-o", "out.xyz"], "unknown output suffix"),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, content, args, pattern):
    scenario = tmp_path / "missing.json" if content is None else _write(tmp_path, content)
    args = [a if a != "out.xyz" else str(tmp_path / a) for a in args]
    assert main(["plan", str(scenario), *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("igpath: error: ")
    assert "Traceback" not in err
    import re

    assert re.search(pattern, err)


def test_argparse_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["plan", "x.json", "--method", "nope"])
    assert info.value.code == 2
    assert "invalid choice" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main([])
    assert info.value.code == 2


def test_generate_writes_a_seeded_scenario(tmp_path, capsys):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["generate", "--area", "40", "--obstacles", "30", "--seed", "1", "-o", str(a)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert main(["generate", "--area", "40", "--obstacles", "30", "--seed", "1", "-o", str(b)]) == 0
    assert a.read_text() == b.read_text()
    sc = read_scenario(a)
    assert 24 <= len(sc.obstacles) <= 30 and sc.bounds == (0, 0, 40, 40)
    assert main(["plan", str(a)]) == 0
    assert main(["generate", "--area", "-5", "-o", str(tmp_path / "c.json")]) == 2


@pytest.mark.parametrize(
    "args, pattern",
    [
        (["--goals", "0"], "goals"),
        (["--goals", "-2"], "goals"),
        (["--seed", "-1"], "seed"),
        (["--area", "1e300"], "area"),
        (["--clearance", "-1"], "clearance"),
    ],
)
def test_generate_bad_arguments_exit_2(tmp_path, capsys, args, pattern):
    out = tmp_path / "s.json"
    assert main(["generate", *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and pattern in err
    assert not out.exists()


def test_unwritable_outputs_exit_2_naming_the_file(tmp_path, capsys):
    missing_dir = tmp_path / "no" / "such" / "s.json"
    assert main(["generate", "-o", str(missing_dir)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(missing_dir) in err
    scenario = _write(tmp_path, GOOD)
    assert main(["plan", str(scenario), "--plot", str(tmp_path / "fig.bmpx")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "fig.bmpx" in err and "png" in err
    assert main(["demo", "-o", str(tmp_path / "demo.nope")]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_demo_writes_its_figure(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["demo"]) == 0
    text = capsys.readouterr().out
    assert "igp" in text and "success" in text
    assert (tmp_path / "igpath-demo.png").read_bytes()[:8] == PNG_MAGIC
    other = tmp_path / "other.png"
    assert main(["demo", "-o", str(other)]) == 0
    assert other.read_bytes()[:8] == PNG_MAGIC


def _run(args, cwd):
    return subprocess.run([sys.executable, "-m", "igpath", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=120)


def test_python_dash_m_end_to_end(tmp_path):
    assert _run(["--version"], tmp_path).stdout.strip() == f"igpath {igpath.__version__}"
    gen = _run(["generate", "--area", "100", "--obstacles", "15", "--seed", "2", "--goals", "3",
                "-o", "s.json"], tmp_path)
    assert gen.returncode == 0 and (tmp_path / "s.json").exists()
    ok = _run(["plan", "s.json", "-o", "r.json", "--plot", "r.png"], tmp_path)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert len(json.loads((tmp_path / "r.json").read_text())["results"]) == 3
    assert (tmp_path / "r.png").read_bytes()[:8] == PNG_MAGIC
    _write(tmp_path, FIG5, "fig5.json")
    assert _run(["plan", "fig5.json", "--method", "traditional"], tmp_path).returncode == 1
    bad = _run(["plan", "missing.json"], tmp_path)
    assert bad.returncode == 2
    assert bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr
    demo = _run(["demo"], tmp_path)
    assert demo.returncode == 0 and (tmp_path / "igpath-demo.png").exists()


def test_bad_plot_path_is_refused_before_anything_is_written(tmp_path, capsys):
    scenario = _write(tmp_path, GOOD)
    out = tmp_path / "res.json"
    assert main(["plan", str(scenario), "-o", str(out), "--plot", str(tmp_path / "p.xyz")]) == 2
    assert "unknown figure format" in capsys.readouterr().err
    assert not out.exists()
    missing = tmp_path / "nowhere" / "p.png"
    assert main(["plan", str(scenario), "-o", str(out), "--plot", str(missing)]) == 2
    assert "folder does not exist" in capsys.readouterr().err
    assert not out.exists()


def test_usage_errors_are_one_line(capsys):
    with pytest.raises(SystemExit) as info:
        main(["plan", "x.json", "--clearance", "abc"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "invalid float value" in err


CONCAVE_SCENE = {"start": [5, 12], "goal": [5, 5], "clearance": 0,
                 "obstacles": [[[0, 0], [10, 0], [10, 10], [6, 10], [6, 3], [4, 3], [4, 10],
                                [0, 10]]]}


def test_the_model_flag_and_its_deprecated_alias(tmp_path, capsys):
    path = tmp_path / "u.json"
    path.write_text(json.dumps(CONCAVE_SCENE))
    assert main(["plan", str(path), "--method", "visgraph", "--model", "polygon"]) == 0
    new = capsys.readouterr()
    assert "success" in new.out and new.err == ""
    assert main(["plan", str(path), "--method", "visgraph", "--obstacles", "polygon"]) == 0
    old = capsys.readouterr()
    assert old.out == new.out.replace(_ms(new.out), _ms(old.out))
    assert old.err.count("\n") == 1 and "--obstacles is renamed --model" in old.err
    assert main(["plan", str(path), "--method", "visgraph"]) == 2  # the hull holds the goal
    assert "inside obstacle 0" in capsys.readouterr().err
    assert main(["plan", str(path), "--model", "polygon", "--obstacles", "hull"]) == 2
    assert "not both" in capsys.readouterr().err


def _ms(text):
    import re

    return re.search(r"[0-9.]+ ms", text).group(0)
