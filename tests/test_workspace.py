"""The workspace: obstacle sets, frame, clearance and bounds, immutable; planners see only it."""

import numpy as np
import pytest
import shapely
import shapely.affinity

import igpath
from igpath import InvalidInputError, ObstacleModel, PlanStatus
from igpath.planning.base import Deadline
from igpath.planning.igp import IGPPlanner
from igpath.planning.registry import PLANNERS, available_methods
from igpath.workspace import Workspace, as_bounds, local_origin

BOX = shapely.box(4, -1, 6, 1)
RING = shapely.box(0, 0, 10, 10).difference(shapely.box(3, 3, 7, 7))  # a ring with a hole


def test_the_three_sets_are_named_for_what_they_hold():
    ws = Workspace([BOX, shapely.box(6, -1, 7, 1), shapely.box(20, 0, 21, 1)], clearance=0.5)
    assert ws.input_polygons[0] is BOX and len(ws.input_polygons) == 3
    assert ws.input_count == 3
    # The two touching boxes become one convex cover; growing keeps the other apart.
    assert sorted(ws.covers().sources) == [(0, 1), (2,)]
    assert len(ws.grown_covers()) == 2
    grown_area = sum(shapely.area(ws.grown_covers().geoms))
    assert grown_area > sum(shapely.area(ws.covers().geoms))
    # Paper mode grows nothing: the planners avoid the covers themselves.
    paper = Workspace([BOX], clearance=0.5, safety="paper")
    assert paper.grown_covers() is paper.covers()
    assert (paper.promised_clearance, paper.detour_shift) == (0.0, 0.5)
    assert (ws.promised_clearance, ws.detour_shift) == (0.5, 0.0)


def test_the_polygon_model_keeps_holes_and_is_built_once():
    ws = Workspace([RING], clearance=0.25)
    first = ws.grown_covers(ObstacleModel.POLYGON)
    assert ws.grown_covers(ObstacleModel.POLYGON) is first
    assert ws.covers(ObstacleModel.POLYGON).vertices is None
    assert len(first.geoms[0].interiors) == 1  # the hole is free space
    assert ws.covers().vertices is not None and len(ws.covers().vertices[0]) == 4  # its hull


def test_the_workspace_is_immutable():
    ws = Workspace([BOX], clearance=0.5, bounds=(-1, -5, 12, 5))
    for name, value in [("clearance", 1.0), ("bounds", None), ("origin", np.ones(2)),
                        ("new", 1)]:
        with pytest.raises(AttributeError, match="immutable"):
            setattr(ws, name, value)
    with pytest.raises(AttributeError, match="immutable"):
        del ws.clearance
    with pytest.raises(ValueError, match="read-only"):
        ws.origin[0] = 5.0
    with pytest.raises(ValueError, match="read-only"):
        ws.covers().vertices[0][0, 0] = 99.0
    with pytest.raises(ValueError, match="read-only"):
        ws.grown_covers().geoms[0] = None
    with pytest.raises(AttributeError):
        ws.covers().sources = ()


def test_the_local_frame_round_trips_and_keeps_utm_coordinates_exact():
    far = shapely.box(512_340, 4_212_340, 512_350, 4_212_350)
    ws = Workspace([far], clearance=0.0)
    assert ws.origin.tolist() == [512_345.0, 4_212_345.0]
    corner = np.array([512_340.0, 4_212_340.0])
    assert ws.to_world(ws.to_local(corner)).tolist() == corner.tolist()
    assert np.isin(ws.to_local(corner), ws.covers().vertices[0]).all()
    assert local_origin([]).tolist() == [0.0, 0.0]
    lo, hi = Workspace([far], bounds=(512_000, 4_212_000, 513_000, 4_213_000)).local_bounds()
    assert lo.tolist() == [-345.0, -345.0] and hi.tolist() == [655.0, 655.0]
    assert Workspace([far]).local_bounds() is None


@pytest.mark.parametrize("bad, reason", [
    ([0, 0, 1], "expected"), ("0 0 1 1", "expected"), ([0, 0, "1", 1], "bounds\\[2\\]"),
    ([0, True, 1, 1], "bounds\\[1\\]"), ([1, 0, 0, 1], "xmin < xmax"), ([0, 0, 1, np.nan],
                                                                        "bounds\\[3\\]"),
    ([0, 0, 1e300, 1], "bounds\\[2\\]"), (5, "expected"),
])
def test_bad_bounds_name_the_entry(bad, reason):
    with pytest.raises(InvalidInputError, match=f"bounds.*{reason}|{reason}"):
        as_bounds(bad)
    with pytest.raises(InvalidInputError, match="bounds"):
        Workspace([BOX], bounds=bad)


def test_bounds_accept_numpy_numbers():
    assert as_bounds(np.array([0, 0, 5, 5], dtype=np.int64)) == (0.0, 0.0, 5.0, 5.0)
    assert as_bounds(None) is None


# -- planners are built from the workspace alone ------------------------------------------------
def test_a_planner_built_from_a_workspace_alone_answers_like_the_front():
    ws = Workspace([BOX], clearance=0.0)
    planner = IGPPlanner(ws, ObstacleModel.HULL, IGPPlanner.Options(shortcut=False))
    start, goal = ws.to_local(np.array([0.0, 0.0])), ws.to_local(np.array([10.0, 0.0]))
    out = planner.query(start, goal, Deadline(None))  # the local frame: origin (5, 0) here
    assert out.status is PlanStatus.SUCCESS
    via_front = igpath.Environment([BOX], clearance=0.0).plan((0, 0), (10, 0), shortcut=False)
    assert ws.to_world(out.path).tolist() == via_front.path.tolist()
    assert planner.workspace is ws and planner.options.shortcut is False
    assert planner.obstacles is ws.grown_covers()


@pytest.mark.parametrize("method", available_methods())
def test_every_planner_sees_the_workspace_and_its_options_only(method):
    env = igpath.Environment([BOX], clearance=0.5, bounds=(-2, -5, 12, 5))
    model = PLANNERS[method].capabilities.obstacle_models[-1]
    planner = env.planner(method, model=model)
    assert planner.workspace is env.workspace
    assert isinstance(planner.options, PLANNERS[method].Options)
    assert not hasattr(planner, "env")
    assert planner.obstacles is env.workspace.grown_covers(model)


def test_the_environment_reads_its_workspace_through():
    env = igpath.Environment([BOX, shapely.box(6, -1, 7, 1)], clearance=0.5, bounds=(0, -5, 12, 5))
    ws = env.workspace
    assert (env.clearance, env.safety, env.bounds) == (ws.clearance, ws.safety, ws.bounds)
    assert env.input_polygons is ws.input_polygons and env.merged == ws.merged == [(0, 1)]
    assert [c.tolist() for c in env.convex_covers] == [c.tolist() for c in env.obstacles]
    assert [c.tolist() for c in env.grown_covers] == [c.tolist() for c in env.covers]
    assert env.planning_obstacles() is ws.grown_covers()
    assert env.reference_obstacles() is ws.covers()


# -- the hull model is built on first use; the polygon model never needs it ------------------
def test_the_hull_model_is_built_on_first_use_only(monkeypatch):
    import igpath.workspace as workspace

    calls = []
    real = workspace.convex_covers
    monkeypatch.setattr(workspace, "convex_covers", lambda raw: calls.append(1) or real(raw))
    ws = Workspace([BOX, RING], clearance=0.5)
    assert ws.input_count == 2 and calls == []
    ws.grown_covers(ObstacleModel.POLYGON)
    assert calls == []  # the polygon model does not build the covers
    first = ws.covers()
    assert calls == [1] and ws.covers() is first and ws.grown_covers() is ws.grown_covers()
    assert calls == [1]


def test_lazy_hull_covers_equal_the_paper_model_built_at_once():
    # The pipeline the constructor ran eagerly before the covers became lazy.
    from igpath.geometry.inflation import inflate_all
    from igpath.obstacles import convex_covers, merge_touching

    far_ring = shapely.affinity.translate(RING, 40, 0)
    raw = [BOX, shapely.box(6, -1, 7, 1), far_ring, [(30, 30), (34, 30), (32, 29), (32, 33)]]
    ws = Workspace(raw, clearance=0.5)
    hulls, sources = convex_covers(raw)
    hulls, sources = merge_touching([h - ws.origin for h in hulls], sources)
    grown, grown_sources = merge_touching(inflate_all(hulls, 0.5), sources)
    for ours, (ref, ref_sources) in ((ws.covers(), (hulls, sources)),
                                     (ws.grown_covers(), (grown, grown_sources))):
        assert ours.sources == tuple(ref_sources)
        assert [v.tolist() for v in ours.vertices] == [v.tolist() for v in ref]
    assert ws.merged == [(0, 1)]


def test_bad_input_is_refused_by_the_constructor_not_on_first_use():
    with pytest.raises(InvalidInputError, match="^obstacle 1: zero area"):
        Workspace([BOX, [(0, 0), (1, 1), (2, 2)]])
    with pytest.raises(InvalidInputError, match="^obstacle 0: vertex 1 is not finite"):
        igpath.Environment([[(0, 0), (1, np.nan), (0, 1)]])


def test_the_polygon_model_keeps_every_polygon_make_valid_returns():
    # A ring with a spike between two lobes: make_valid gives a GeometryCollection that holds
    # a MultiPolygon (both lobes) and lines; both lobes are the obstacle.
    lobes = shapely.Polygon([(0, 0), (4, 0), (4, 4), (0, 4), (0, 0), (-1, -1), (-2, 0), (-3, 0),
                             (-3, -3), (-2, -3), (-2, 0), (-1, -1), (0, 0)])
    ws = Workspace([lobes], clearance=0.0)
    model = ws.covers(ObstacleModel.POLYGON)
    assert sorted(shapely.area(model.geoms).tolist()) == [3.0, 16.0]
    assert model.sources == ((0,), (0,))


def test_a_polygon_that_folds_to_no_area_is_named():
    # Its cover has area, its polygon none (the ring runs out and back along itself).
    fold = [(0, 0), (2, 0), (2, 2), (2, 0)]
    Workspace([fold])  # the paper's model takes it: its hull is a triangle
    with pytest.raises(InvalidInputError, match="^obstacle 1: zero area"):
        Workspace([BOX, fold]).covers(ObstacleModel.POLYGON)


def test_polygon_model_sources_name_every_input_in_a_part():
    raw = [shapely.box(0, 0, 2, 2), shapely.box(1, 1, 3, 3), shapely.box(10, 10, 11, 11),
           np.array([[2.5, 2.5], [5.0, 2.5], [5.0, 5.0]])]
    ws = Workspace(raw, clearance=0.0)
    assert sorted(ws.covers(ObstacleModel.POLYGON).sources) == [(0, 1, 3), (2,)]
