"""The exact Euclidean shortest path by Polyanya on a navigation mesh of the free space.

Prepared once per environment and obstacle model: the free space (a box around the
obstacles and the flight area, minus the obstacles) is triangulated with a constrained
Delaunay triangulation (:mod:`igpath.navmesh.mesh`). A query locates its end points in the
mesh and runs the interval search of :mod:`igpath.navmesh.search`. Memory is linear in the
mesh; there is no visibility graph.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import shapely

from ..errors import PlanningFailure
from ..geometry.predicates import cross_xy
from ..navmesh import PointLocator, SearchMesh, build_navmesh, free_box, polyanya
from ..navmesh.landmarks import add_landmarks, perimeter_points
from ..navmesh.search import JIT
from ..options import ObstacleModel, OptionsBase, option
from .base import Capabilities, Deadline, Planner, PlannerOutput, PlanStatus
from .registry import register

if TYPE_CHECKING:
    from ..obstacles import ObstacleSet
    from ..workspace import Workspace

__all__ = ["PolyanyaPlanner", "mesh_box", "split_at_vertices"]


def mesh_box(obstacles: ObstacleSet, extra: list[np.ndarray]
             ) -> tuple[float, float, float, float]:
    """Return the box the mesh spans: around the obstacles and the points in ``extra``.

    A shortest path stays inside the convex hull of its end points and the obstacles, so a
    box strictly around both never bends it.

    Parameters
    ----------
    obstacles : ObstacleSet
        The obstacles (local frame).
    extra : list of numpy.ndarray
        Points of shape (2,) or (N, 2) the box must hold (flight area corners, end points).

    Returns
    -------
    tuple of float
    """
    pts = [np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in extra]
    if obstacles.extent is not None:
        pts.append(np.reshape(obstacles.extent, (2, 2)))
    stacked = np.vstack(pts) if pts else np.zeros((1, 2))
    box = free_box(stacked.min(axis=0), stacked.max(axis=0))
    if not all(np.isfinite(box)):  # never hand the triangulation a NaN (it loops on one)
        raise PlanningFailure(f"polyanya: no finite box around the obstacles and end points "
                              f"({box})")
    return box


#: A mesh vertex this close to a rejected leg (relative to the coordinates' size) splits it.
_IN_LINE = 1e-9


def split_at_vertices(obstacles: ObstacleSet, a: np.ndarray, b: np.ndarray
                      ) -> np.ndarray | None:
    """Return obstacle vertices on the leg a–b that make it free when it bends there, or None.

    A shortest path that passes through another obstacle's corner in line with it (grown
    boxes on a diagonal, a lattice of buildings) is one straight leg to the search, but in
    floating point that corner lies an ulp to one side, and the exact check finds the leg
    cutting the obstacle. Bending at the vertices within rounding of the leg gives the same
    length (to ~1e-18 relative) with legs that each only touch.

    Parameters
    ----------
    obstacles : ObstacleSet
        The planning obstacles (local frame).
    a, b : numpy.ndarray
        The leg's ends, shape (2,).

    Returns
    -------
    numpy.ndarray or None
        The vertices to bend at, in order from ``a``, shape (K, 2); None when there are none
        or the pieces are not all free.
    """
    size = max(1.0, float(np.abs(a).max()), float(np.abs(b).max()))
    tol = _IN_LINE * size
    seg = shapely.linestrings(np.vstack([a, b]))
    near = obstacles.tree.query(seg, predicate="dwithin", distance=tol)
    if len(near) == 0:
        return None
    pts = np.unique(shapely.get_coordinates(obstacles.geoms[near]), axis=0)
    length = float(np.hypot(*(b - a)))
    unit = (b - a) / length
    rel = pts - a
    along = rel @ unit  # the distance along the leg from a, and off it
    off = np.abs(cross_xy(unit[0], unit[1], rel[:, 0], rel[:, 1]))
    # Between the ends, however near one: a vertex a hair from the leg's end (a footprint's
    # near-duplicate corner) is where the path really bends.
    ends = (pts == a).all(axis=1) | (pts == b).all(axis=1)
    inside = (off <= tol) & (along > 0) & (along < length) & ~ends
    if not inside.any():
        return None
    bends = pts[inside][np.argsort(along[inside], kind="stable")]
    chain = np.vstack([a, bends, b])
    if obstacles.blocked_segments(chain[:-1], chain[1:]).any():
        return None
    return bends


def _with_bends(path: list, bends: dict) -> list:
    """Insert each leg's bends (see :func:`split_at_vertices`) into the path."""
    out = [path[0]]
    for p, q in zip(path[:-1], path[1:], strict=True):
        extra = bends.get((p, q))
        if extra is not None:
            out.extend(map(tuple, extra.tolist()))
        out.append(q)
    return out


#: Landmarks by default (``landmarks=None``), with numba; plain Python floods too slowly.
AUTO_LANDMARKS = 4
#: ... on meshes of at least this many free triangles (~2,300 L-shaped buildings). Below,
#: a cross-map query takes a few ms without them, and the floods cost what they save over
#: ~20-60 whole queries (measured: 200 buildings 9 ms of floods, 0.16 ms saved a query;
#: 3,000: 127 ms for 6 ms). Above, the floods cost ~0.7x the mesh and cut a cross-map
#: query 4-16x.
AUTO_MIN_TRIANGLES = 30_000
#: The most expansions one flood may take; a landmark whose flood needs more is dropped.
FLOOD_BUDGET = 50_000_000


def auto_landmarks(sm: SearchMesh) -> int:
    """Return the default landmark count for a mesh: see the constants above."""
    if not JIT:
        return 0
    return AUTO_LANDMARKS if len(sm.mesh[1]) >= AUTO_MIN_TRIANGLES else 0


@register
class PolyanyaPlanner(Planner):
    """Polyanya (Cui, Harabor & Grastien, IJCAI 2017): exact, online, on a navigation mesh.

    Supports both obstacle models. Paths equal ``visgraph``'s in length, without its
    quadratic visibility graph: prepare is a triangulation, memory linear in the obstacles.

    Parameters
    ----------
    workspace : Workspace
        The obstacles, frame, clearance and bounds.
    obstacle_model : ObstacleModel
        ``hull`` or ``polygon``.
    options : PolyanyaPlanner.Options, optional
        ``landmarks``: how many ALT landmarks to flood at prepare (see
        :mod:`igpath.navmesh.landmarks`); None picks by :func:`auto_landmarks`, 0 turns
        them off. Lengths are the same either way (exact); landmarks cut a query's
        expansions for a longer prepare.

    Examples
    --------
    >>> import igpath
    >>> env = igpath.Environment([[(4, -1), (6, -1), (6, 2), (4, 2)]], clearance=0)
    >>> res = env.plan((0, 0), (10, 0), "polyanya")
    >>> res.path.tolist(), round(res.length, 6)
    ([[0.0, 0.0], [4.0, -1.0], [6.0, -1.0], [10.0, 0.0]], 10.246211)
    """

    name = "polyanya"
    capabilities = Capabilities(exact=True,
                                obstacle_models=(ObstacleModel.HULL, ObstacleModel.POLYGON))

    @dataclass(frozen=True)
    class Options(OptionsBase):
        """The options of ``polyanya``."""

        landmarks: int | None = option(
            None, "integer", minimum=0, maximum=16,
            doc="ALT landmarks flooded at prepare (None: by the mesh's size; 0: off)")

    def __init__(self, workspace: Workspace, obstacle_model: ObstacleModel,
                 options: OptionsBase | None = None) -> None:
        super().__init__(workspace, obstacle_model, options)
        bounds = self.workspace.local_bounds()
        extra = [] if bounds is None else [np.vstack(bounds)]
        self._build(mesh_box(self.obstacles, extra))

    def _build(self, box: tuple[float, float, float, float]) -> None:
        self.mesh = build_navmesh(self.obstacles.geoms, box)
        self.locator = PointLocator(self.mesh)
        self._search_mesh = SearchMesh.from_mesh(self.mesh)
        self.landmark_stats = self._add_landmarks()

    def _add_landmarks(self) -> dict:
        """Flood from the landmarks (their count by the option or :func:`auto_landmarks`)."""
        wanted = self.options.landmarks
        k = auto_landmarks(self._search_mesh) if wanted is None else wanted
        if k == 0:
            return {"landmarks": 0}
        starts = []
        for p in perimeter_points(self.mesh.box, k):
            tris, vertex = self.locator.locate(p)
            if tris:
                starts.append(((float(p[0]), float(p[1])), tris, vertex))
        t0 = time.perf_counter()
        done = add_landmarks(self._search_mesh, starts, budget=FLOOD_BUDGET)
        return {"landmarks": sum(e >= 0 for e in done), "flood_s": time.perf_counter() - t0,
                "flood_expanded": sum(e for e in done if e >= 0)}

    def _holds(self, p: np.ndarray) -> bool:
        xmin, ymin, xmax, ymax = self.mesh.box
        return bool(xmin < p[0] < xmax and ymin < p[1] < ymax)

    def query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline) -> PlannerOutput:
        """Return the shortest path from ``start`` to ``goal`` (local frame)."""
        obstacles = self.obstacles
        if obstacles.is_free(start, goal):
            return PlannerOutput(PlanStatus.SUCCESS, np.vstack([start, goal]), "",
                                 {"expanded": 0})
        if not (self._holds(start) and self._holds(goal)):
            # No flight area, and a query beyond the mesh: span it too (kept for later queries).
            xmin, ymin, xmax, ymax = self.mesh.box
            corners = np.array([[xmin, ymin], [xmax, ymax]])
            self._build(mesh_box(obstacles, [corners, start, goal]))
        s_tris, s_vertex = self.locator.locate(start)
        g_tris, _ = self.locator.locate(goal)
        for tris, what in ((s_tris, "start"), (g_tris, "goal")):
            if not tris:
                raise PlanningFailure(f"polyanya: the {what} lies in no free triangle of the mesh")
        comp = self.mesh.component
        if not {int(comp[t]) for t in s_tris} & {int(comp[t]) for t in g_tris}:
            return PlannerOutput(
                PlanStatus.NO_PATH, None,
                "no path: the goal is not reachable from the start (enclosed by obstacles)",
                {"expanded": 0})

        bends: dict = {}

        def legs_free(a: np.ndarray, b: np.ndarray) -> np.ndarray:
            free = ~obstacles.blocked_segments(a, b)
            for i in np.flatnonzero(~free).tolist():  # rare: a leg through corners in line
                extra = split_at_vertices(obstacles, a[i], b[i])
                if extra is not None:
                    free[i] = True
                    bends[(tuple(a[i].tolist()), tuple(b[i].tolist()))] = extra
            return free

        result = polyanya(self._search_mesh, (float(start[0]), float(start[1])),
                          (float(goal[0]), float(goal[1])), s_tris, g_tris, s_vertex,
                          legs_free, deadline.check)
        if result.path is None:
            raise PlanningFailure(
                "polyanya: the search ended without a checked path to a reachable goal",
                result.stats)
        path = np.array(_with_bends(result.path, bends), dtype=np.float64)
        path[0], path[-1] = start, goal
        stats = {**result.stats, "landmarks": int(self._search_mesh.mesh[10].shape[1])}
        return PlannerOutput(PlanStatus.SUCCESS, path, "", stats)
