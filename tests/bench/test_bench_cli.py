import subprocess
import sys

import pytest

from igpath.bench.records import read_csv
from igpath.cli import main


def test_bench_paper_quick_then_plot(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["bench", "paper", "--quick", "--out", str(out), "--no-plot",
                 "--coverage", "20", "--repeats", "1", "--seed", "2"]) == 0
    printed = capsys.readouterr()
    assert "| environment |" in printed.out
    assert "/" in printed.err  # the progress bar
    header, _ = read_csv(out / "paper.csv")
    assert header["seed"] == "2" and header["coverages"] == "0.2"
    assert main(["bench", "plot", str(out)]) == 0
    for name in ("fig7.png", "fig8.png", "fig9.png"):
        assert (out / name).stat().st_size > 10_000


def test_bench_scale_quick(tmp_path, capsys):
    assert main(["bench", "scale", "--quick", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "scale.png").exists() and (tmp_path / "scale.csv").exists()
    assert "side (30 obstacles, scaled map)" in capsys.readouterr().out


def test_bench_plot_of_an_empty_folder_exits_2(tmp_path, capsys):
    assert main(["bench", "plot", str(tmp_path)]) == 2
    assert "no paper.csv or scale.csv" in capsys.readouterr().err


@pytest.mark.parametrize("args", [["--coverage", "0.9"], ["--coverage", "x"],
                                  ["--repeats", "0"], ["--targets", "-1"], ["--gap", "0"]])
def test_bad_bench_arguments_exit_2(tmp_path, args, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["bench", "paper", "--quick", "--out", str(tmp_path), *args])
    assert exc.value.code == 2
    assert "error" in capsys.readouterr().err


def test_python_dash_m_reaches_bench():
    proc = subprocess.run([sys.executable, "-m", "igpath", "bench", "--help"],
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0
    for name in ("paper", "plot", "scale", "igp", "exact", "fairness", "soak", "geo", "large"):
        assert name in proc.stdout


def test_bench_paper_gap_is_recorded(tmp_path, capsys):
    out = tmp_path / "gap"
    assert main(["bench", "paper", "--quick", "--out", str(out), "--no-plot", "--coverage",
                 "0.15", "--repeats", "1", "--targets", "1", "--gap", "2.5"]) == 0
    header, rows = read_csv(out / "paper.csv")
    assert header["gap"] == "2.5"
    assert {r["coverage_target"] for r in rows} == {"0.15"}
