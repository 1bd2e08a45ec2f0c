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


U_SHAPE = [(0, 0), (6, 0), (6, 6), (4, 6), (4, 2), (2, 2), (2, 6), (0, 6)]
RING = shapely.box(10, 0, 16, 6).difference(shapely.box(12, 2, 14, 4))


def _patch_area(patch):
    # The filled area of a patch's path, holes subtracted (its rings are drawn even-odd).
    polys = [shapely.Polygon(p) for p in patch.get_path().to_polygons() if len(p) >= 3]
    area = 0.0
    for p in polys:
        inside = sum(1 for q in polys if q is not p and q.contains(p))
        area += -p.area if inside % 2 else p.area
    return area


def test_plot_in_the_polygon_model_draws_notches_and_holes():
    env = igpath.Environment([U_SHAPE, RING], clearance=0.25, bounds=(-2, -2, 18, 8))
    res = env.plan((3, 5), (17, 7), "visgraph", model="polygon")  # from inside the notch
    assert res.success
    ax = plot(env, res, model="polygon")
    filled = [p for p in ax.patches if p.get_facecolor()[3] > 0]
    outlines = [p for p in ax.patches if p.get_facecolor()[3] == 0]
    assert len(filled) == 2 and len(outlines) == 2  # the two polygons and their growth
    areas = sorted(_patch_area(p) for p in filled)
    assert areas == [shapely.Polygon(U_SHAPE).area, RING.area]  # notch and hole left open
    hull_ax = plot(env, model="hull")
    assert sorted(_patch_area(p) for p in hull_ax.patches if p.get_facecolor()[3] > 0) == [
        36.0, 36.0]  # the convex covers fill the notch and the hole
    plt.close("all")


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


def test_plot_3d_in_the_polygon_model_draws_real_footprints():
    from igpath import Environment3D, Prism
    from igpath.plotting import plot_3d

    env = Environment3D([Prism(U_SHAPE, top=10), Prism(RING, bottom=20, top=40)],
                        band=(0, 60), clearance=0.25)
    res = env.plan((3, 5, 5), (17, 7, 5), "layered", model="polygon")
    assert res.success
    plan, _ = plot_3d(env, res, model="polygon").figure.axes
    assert sorted(round(_patch_area(p), 9) for p in plan.patches) == [
        shapely.Polygon(U_SHAPE).area, RING.area]
    plan, _ = plot_3d(env, model="hull").figure.axes
    assert sorted(round(_patch_area(p), 9) for p in plan.patches) == [36.0, 36.0]
    plt.close("all")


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
