"""Figures: drawn with the Agg backend, written as PNG."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import shapely  # noqa: E402

import igpath  # noqa: E402
from igpath.plotting import plot, save_figure  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _env():
    return igpath.Environment([shapely.box(4, -1, 6, 1), [(7, 2), (9, 2), (8, 4)]],
                              clearance=0.5, bounds=(-1, -3, 11, 5))


def test_plot_draws_obstacles_covers_and_paths(tmp_path):
    env = _env()
    results = [env.plan((0, 0), (10, 0), m) for m in ("igp", "traditional")]
    ax = plot(env, results, title="two methods")
    # two originals and two inflated covers
    assert len(ax.patches) == 4
    assert len([line for line in ax.get_lines() if len(line.get_xdata()) > 1]) == 2
    assert ax.get_title() == "two methods"
    assert ax.get_xlim() == (-1, 11)
    out = tmp_path / "fig.png"
    save_figure(ax, str(out))
    assert out.read_bytes()[:8] == PNG_MAGIC


def test_plot_into_given_axes_and_skip_failures(tmp_path):
    env = igpath.Environment([shapely.box(10, -5, 14, 5), shapely.box(4.5, 2, 5.5, 3),
                              shapely.box(4.5, -3, 5.5, -2)], clearance=0)
    failed = env.plan((0, 0), (20, 0), "traditional")
    assert not failed.success
    fig, ax = plt.subplots()
    assert plot(env, failed, ax=ax, start=(0, 0), goal=(20, 0)) is ax
    assert len(ax.patches) == 3  # clearance 0: no covers drawn
    assert ax.get_legend() is None  # no successful path to label
    save_figure(ax, str(tmp_path / "f.png"))
    assert (tmp_path / "f.png").read_bytes()[:8] == PNG_MAGIC


def test_plot_environment_only():
    ax = plot(_env())
    assert len(ax.patches) == 4
    plt.close(ax.figure)


def test_unknown_figure_format_is_an_input_error(tmp_path):
    import pytest

    ax = plot(_env())
    with pytest.raises(igpath.InvalidInputError, match="fig.xyz.*png"):
        save_figure(ax, str(tmp_path / "fig.xyz"))
    assert list(tmp_path.iterdir()) == []


def test_plot_3d_draws_a_plan_and_a_side_view(tmp_path):
    import shapely

    from igpath import Environment3D, Prism
    from igpath.plotting import plot_3d, save_figure

    wall = Prism(shapely.box(4, -30, 6, 30), top=10)
    zone = Prism(shapely.box(10, -5, 14, 5), bottom=20, top=60)
    env = Environment3D([wall, zone], band=(0, 80), clearance=0.5)
    res = env.plan((0, 0, 2), (20, 0, 2), "layered")
    ax = plot_3d(env, [res, env.plan((0, 0, 2), (20, 0, 2), "igp")], title="3-D")
    plan, side = ax.figure.axes
    assert len(plan.patches) == 2 and len(plan.lines) >= 2
    assert side.patches and side.lines  # the wall under the track, the altitude profile
    assert side.get_ylim() == (0.0, 80.0)
    out = tmp_path / "threed.png"
    save_figure(ax, str(out))
    assert out.stat().st_size > 1000


def test_geographic_figures_come_from_the_same_module():
    from pathlib import Path

    from igpath.io.geoenv import GeoEnvironment
    from igpath.io.geojson import read_geojson
    from igpath.plotting import plot_geo

    example = Path(__file__).resolve().parents[1] / "examples" / "heathrow-illustrative.geojson"
    genv = GeoEnvironment(read_geojson(example), 30.0)
    res = genv.plan()
    ax = plot_geo(genv, res, title="zones")
    zone_rings = sum(len(z.rings) for z in genv.zones)
    assert len(ax.patches) == zone_rings + len(genv.env.grown_covers)
    assert [line.get_label() for line in ax.get_lines()][0].startswith(res.result.method)
    assert ax.get_title() == "zones"
    again = genv.plot(res)  # the method is this function
    assert len(again.patches) == len(ax.patches)
    plt.close(ax.figure)
    plt.close(again.figure)
