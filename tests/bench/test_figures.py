import pytest

import igpath
from igpath.bench.figures import plot_paper
from igpath.bench.paper import run_paper

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def quick_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("figs")
    run_paper(out, quick=True, coverages=(0.2,), repeats=1, n_targets=2)
    return out


def test_figures_are_drawn_from_the_csv_without_planning(quick_dir, monkeypatch):
    def no_planning(*args, **kwargs):
        raise AssertionError("figures must not plan")

    monkeypatch.setattr(igpath.Environment, "plan", no_planning)
    figs = plot_paper(quick_dir)
    assert [f.name for f in figs] == ["fig7.png", "fig8.png", "fig9.png"]
    for f in figs:
        data = f.read_bytes()
        assert data.startswith(PNG) and len(data) > 10_000


def test_plot_without_a_csv_is_invalid_input(tmp_path):
    with pytest.raises(igpath.InvalidInputError, match="no such file"):
        plot_paper(tmp_path)
