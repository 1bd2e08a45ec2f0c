"""Grid A*, the paper's baseline: 8-connected cells, octile heuristic, no corner cutting.

The flight area is cut into square cells of side ``resolution``. A cell is *blocked* when
its closed square meets a planning obstacle (the convex covers, grown by the clearance in
``inflate`` mode); the blocked mask is rasterised once per planner with one vectorised
STRtree query. A* then searches the free cells; a diagonal move needs both cells beside it
free (no corner cutting), so every move between two cell centres stays inside the union of
free closed cells.

The path is start → cell centres → goal, where the first centre is that of a free cell
whose closed square holds the start (and the last one a free cell holding the goal). A
closed square is convex and meets no obstacle, so the first and last legs are free too:
with these rules every path A* returns is collision-free, and it is checked like every
other planner's output. When the start or goal lies only in blocked cells — closer than a
cell to an obstacle — the query FAILS with that reason: the input is valid, the grid is the
limitation (a finer ``resolution`` may succeed).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from .. import kernels
from ..errors import PlanningFailure
from ..options import OptionsBase, option
from .base import Capabilities, Deadline, Planner, PlannerOutput, PlanStatus
from .raster import rasterize
from .registry import register
from .simplify import drop_collinear

if TYPE_CHECKING:
    from ..options import ObstacleModel
    from ..workspace import Workspace

__all__ = ["AStarPlanner", "OccupancyGrid", "rasterize", "MAX_CELLS"]

_SQRT2 = math.sqrt(2.0)
#: Largest grid built (cells); a finer resolution over a larger area is refused.
MAX_CELLS = 40_000_000
#: Largest padded grid the compiled search runs on (13 bytes a cell of per-planner state);
#: larger grids use the Python search, whose memory follows the cells it expands.
KERNEL_CELLS = 16_000_000
# Relative slack when deciding which cells' closed squares hold a point on a cell boundary.
_EDGE_EPS = 1e-9


@dataclass(frozen=True)
class OccupancyGrid:
    """Square cells over a rectangle, each free or blocked.

    Attributes
    ----------
    origin : numpy.ndarray
        Lower-left corner of cell (0, 0), local frame, shape (2,).
    resolution : float
        Cell side.
    blocked : numpy.ndarray of bool
        Shape (rows, cols); ``blocked[r, c]`` is the cell ``[x0 + c·res, x0 + (c+1)·res] ×
        [y0 + r·res, y0 + (r+1)·res]``.
    """

    origin: np.ndarray
    resolution: float
    blocked: np.ndarray

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return self.blocked.shape  # type: ignore[return-value]

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the whole grid."""
        rows, cols = self.shape
        x0, y0 = self.origin
        return (float(x0), float(y0), float(x0 + cols * self.resolution),
                float(y0 + rows * self.resolution))

    def covers(self, point: np.ndarray) -> bool:
        """Return True if ``point`` lies in the grid's closed rectangle."""
        xmin, ymin, xmax, ymax = self.extent
        return bool(xmin <= point[0] <= xmax and ymin <= point[1] <= ymax)

    def centres(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Centres of cells ``(rows[k], cols[k])``, shape (K, 2)."""
        half = 0.5 * self.resolution
        return np.column_stack([self.origin[0] + cols * self.resolution + half,
                                self.origin[1] + rows * self.resolution + half])

    def cells_holding(self, point: np.ndarray) -> list[tuple[int, int]]:
        """Return the cells whose closed square holds ``point`` (up to four on boundaries).

        Parameters
        ----------
        point : numpy.ndarray
            Shape (2,), inside :attr:`extent`.

        Returns
        -------
        list of (row, col)
        """
        rows, cols = self.shape
        # Plain floats, in the order of the NumPy expressions they replace (a query calls
        # this twice; NumPy's per-call overhead on two-element arrays dominated it).
        res = self.resolution
        ox, oy = float(self.origin[0]), float(self.origin[1])
        px, py = float(point[0]), float(point[1])
        ux, uy = (px - ox) / res, (py - oy) / res
        eps = _EDGE_EPS * max(1.0, abs(ux), abs(uy))
        cs = sorted({min(max(math.floor(ux + s), 0), cols - 1) for s in (-eps, eps)})
        rs = sorted({min(max(math.floor(uy + s), 0), rows - 1) for s in (-eps, eps)})
        half = 0.5 * res
        reach = half * (1 + 1e-12)
        out = []
        for r in rs:
            for c in cs:
                # Keep only cells whose closed square really holds the point.
                cx, cy = ox + res * c + half, oy + res * r + half
                if abs(px - cx) <= reach and abs(py - cy) <= reach:
                    out.append((r, c))
        return out


@register
class AStarPlanner(Planner):
    """Grid A* (8-connected, octile heuristic, no corner cutting), the paper's baseline.

    Parameters
    ----------
    workspace : Workspace
        The workspace. The grid spans its bounds when given, else the bounding box of the
        obstacles, start and goal, padded by two cells.
    obstacle_model : ObstacleModel
        Only ``hull``.
    options : AStarPlanner.Options
        ``resolution``: cell side in world units (the paper's unit grid: 1.0).

    Notes
    -----
    The grid is built once per planner (and rebuilt larger only if a query without bounds
    falls outside it). ``stats`` reports ``expanded`` (cells popped), ``cells`` and
    ``blocked`` (grid size and blocked count). A grid of more than :data:`MAX_CELLS` cells
    is not built: the planner cannot be prepared (status FAILED, saying why).
    """

    name = "astar"
    # Uses the bounds when the workspace has them; grows its grid to the query otherwise.
    capabilities = Capabilities(exact=False)

    @dataclass(frozen=True)
    class Options(OptionsBase):
        """The options of ``astar``."""

        resolution: float = option(1.0, "number", minimum=0.0, exclusive_minimum=True,
                                   doc="cell side in world units (the paper's unit grid)")

    def __init__(self, workspace: Workspace, obstacle_model: ObstacleModel,
                 options: AStarPlanner.Options | None = None) -> None:
        super().__init__(workspace, obstacle_model, options)
        self.resolution = self.options.resolution
        self._grid: OccupancyGrid | None = None
        self._flat: bytearray | None = None
        self._closed: bytearray | None = None
        self._blocked_count = 0
        self._padded: np.ndarray | None = None  # the padded grid, flat, for the kernel
        self._kstate: Any = None  # the compiled search's arrays, made on its first query
        corners = workspace.local_bounds()
        if corners is not None:
            self._build(*corners)
        else:
            boxes = shapely.bounds(self.obstacles.geoms) if len(self.obstacles) else None
            if boxes is not None:
                self._build(boxes[:, :2].min(axis=0), boxes[:, 2:].max(axis=0), pad=True)

    # -- the grid -------------------------------------------------------------------------------
    @property
    def grid(self) -> OccupancyGrid | None:
        """The occupancy grid (None until a grid has been needed)."""
        return self._grid

    def _build(self, lo: np.ndarray, hi: np.ndarray, pad: bool = False) -> None:
        res = self.resolution
        if pad:
            # Snap to multiples of the resolution in world coordinates, two free cells around,
            # so a rebuilt (larger) grid keeps the same cells.
            world_lo = self.workspace.to_world(lo)
            world_hi = self.workspace.to_world(hi)
            world_lo = (np.floor(world_lo / res) - 2) * res
            world_hi = (np.ceil(world_hi / res) + 2) * res
            lo, hi = self.workspace.to_local(world_lo), self.workspace.to_local(world_hi)
        cols = max(1, int(math.ceil((hi[0] - lo[0]) / res - 1e-9)))
        rows = max(1, int(math.ceil((hi[1] - lo[1]) / res - 1e-9)))
        # The grid must hold the whole rectangle, whatever the rounding above.
        cols += int(lo[0] + cols * res < hi[0])
        rows += int(lo[1] + rows * res < hi[1])
        if rows * cols > MAX_CELLS:
            raise PlanningFailure(
                f"astar: resolution {res:g} gives a {cols}x{rows} grid, more than "
                f"{MAX_CELLS:,} cells; use a coarser resolution")
        origin = np.asarray(lo, dtype=np.float64)
        blocked = rasterize(self.obstacles, origin, res, (rows, cols))
        self._grid = OccupancyGrid(origin, res, blocked)
        # The search runs on a bytearray with a blocked border one cell wide: no bounds checks.
        padded = np.ones((rows + 2, cols + 2), dtype=np.uint8)
        padded[1:-1, 1:-1] = blocked
        self._flat = bytearray(padded.tobytes())
        self._padded = padded.ravel()
        self._kstate = None
        # Per-query "closed" marks, allocated once and cleared cell by cell after each
        # query, so a query costs what it expands, not the grid's area.
        self._closed = bytearray(len(self._flat))
        self._blocked_count = int(blocked.sum())

    def _grid_for(self, *points: np.ndarray) -> OccupancyGrid:
        grid = self._grid
        if grid is not None and all(grid.covers(p) for p in points):
            return grid
        # No bounds: grow the grid to hold the query's points (cached for later queries).
        pts = np.vstack(points)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        if grid is not None:
            xmin, ymin, xmax, ymax = grid.extent
            lo = np.minimum(lo, [xmin, ymin])
            hi = np.maximum(hi, [xmax, ymax])
        if len(self.obstacles):
            boxes = shapely.bounds(self.obstacles.geoms)
            lo = np.minimum(lo, boxes[:, :2].min(axis=0))
            hi = np.maximum(hi, boxes[:, 2:].max(axis=0))
        self._build(lo, hi, pad=True)
        assert self._grid is not None
        return self._grid

    # -- the query ------------------------------------------------------------------------------
    def query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline) -> PlannerOutput:
        """Search the grid from the start's cell to the goal's cell."""
        grid = self._grid_for(start, goal)
        deadline.check()  # rebuilding the grid for a far query may have used the time up
        flat = self._flat
        assert flat is not None
        rows, cols = grid.shape
        width = cols + 2
        stats = {"cells": rows * cols, "blocked": self._blocked_count, "expanded": 0}

        sources = self._free_cells(grid, start, "start", width, stats)
        targets = self._free_cells(grid, goal, "goal", width, stats)
        assert self._closed is not None
        if kernels.enabled() and len(flat) <= KERNEL_CELLS:
            found = self._compiled_search(width, sources, targets, deadline, stats, start,
                                          goal)
        else:
            cells = _search(flat, self._closed, width, sources, dict(targets),
                            self.resolution, deadline, stats)
            found = None if cells is None else _waypoints(grid, cells, width, start, goal)
        if found is None:
            free = rows * cols - stats["blocked"]
            return PlannerOutput(
                PlanStatus.NO_PATH, None,
                f"no path on the {cols}x{rows} grid at resolution {self.resolution:g} "
                f"({stats['expanded']} of {free} free cells reachable from the start)", stats)
        path, stats["grid_waypoints"] = found
        return PlannerOutput(PlanStatus.SUCCESS, path, "", stats)

    def _compiled_search(self, width: int, sources: list[tuple[int, float]],
                         targets: list[tuple[int, float]], deadline: Deadline, stats: dict,
                         start: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, int] | None:
        """:func:`_search` and :func:`_waypoints` compiled: the same cells, the same path.

        See :mod:`igpath.kernels.gridsearch` and :mod:`igpath.kernels.gridpath`.
        """
        gs = kernels.kernel_module("gridsearch")

        assert self._padded is not None
        if self._kstate is None:
            self._kstate = gs.GridState(len(self._padded))
        state = self._kstate
        res = self.resolution
        src = np.array([c for c, _ in sources], dtype=np.int64)
        src_cost = np.array([d for _, d in sources], dtype=np.float64)
        tgt = np.array([c for c, _ in targets], dtype=np.int64)
        tgt_extra = np.array([d for _, d in targets], dtype=np.float64)
        # The Python loop checks the deadline every 1024 expansions; so does this one.
        chunk = 1 << 62 if deadline.limit is None else 1024
        inv_delta = gs.BUCKETS / (gs.WINDOW * res)
        try:
            while True:
                code = gs.search(self._padded, width, src, src_cost, tgt, tgt_extra, res,
                                 res * _SQRT2, (_SQRT2 - 2.0) * res, inv_delta,
                                 *state.arrays(), chunk)
                if code == gs.PAUSED:
                    deadline.check()
                elif code == gs.GROW:
                    state.grow()
                else:
                    break
            stats["expanded"] = state.expanded
            grid = self._grid
            assert grid is not None
            if code == gs.WIDE:  # an f beyond the buckets' window (not seen): the reference
                assert self._flat is not None and self._closed is not None
                cells = _search(self._flat, self._closed, width, sources, dict(targets), res,
                                deadline, stats)
                return None if cells is None else _waypoints(grid, cells, width, start, goal)
            if code != gs.FOUND:
                return None
            return kernels.kernel_module("gridpath").grid_path(
                state.parent, state.goal_cell, width, float(grid.origin[0]),
                float(grid.origin[1]), res, start, goal)
        finally:
            gs.clear(*state.arrays())

    def _free_cells(self, grid: OccupancyGrid, point: np.ndarray, what: str, width: int,
                    stats: dict) -> list[tuple[int, float]]:
        """Return the free cells (flat index, distance) whose closed square holds ``point``."""
        held = grid.cells_holding(point)
        if not held:  # cannot happen for a point inside the grid; kept as a typed failure
            raise PlanningFailure(f"{what} lies outside the grid", stats)
        out = []
        half = 0.5 * self.resolution
        for r, c in held:
            if not grid.blocked[r, c]:
                # The cell's centre as OccupancyGrid.centres computes it.
                dx = point[0] - (grid.origin[0] + c * self.resolution + half)
                dy = point[1] - (grid.origin[1] + r * self.resolution + half)
                out.append(((r + 1) * width + (c + 1), float(np.hypot(dx, dy))))
        if out:
            return out
        world = self.workspace.to_world(point)
        r, c = held[0]
        x0, y0 = grid.origin + self.resolution * np.array([c, r])
        cell = shapely.box(x0, y0, x0 + self.resolution, y0 + self.resolution)
        hits = self.obstacles.tree.query(cell, predicate="intersects")
        near = f" meets {self.obstacles.name(int(hits[0]))}" if len(hits) else ""
        raise PlanningFailure(
            f"{what} ({world[0]:.6g}, {world[1]:.6g}) lies in a blocked grid cell (the cell"
            f"{near}); try a finer resolution than {self.resolution:g}", stats)


def _search(flat: bytearray, closed: bytearray, width: int, sources: list[tuple[int, float]],
            targets: dict[int, float], res: float, deadline: Deadline,
            stats: dict) -> list[int] | None:
    """Run A* over the padded flat grid; return the cells from a source to a target.

    Costs are in world units: ``res`` per straight move, ``res·√2`` per diagonal; a source
    starts at its distance from the start point and a target adds its distance to the goal
    point (a virtual goal node, so the cheapest of several candidate cells wins). The
    heuristic is the octile distance to the nearest target cell, consistent, so the first
    time the virtual goal is popped its cost is optimal. ``closed`` is all zeros on entry and
    on return.
    """
    diag = res * _SQRT2
    h = _octile_heuristic([divmod(t, width) for t in targets], width, res)
    g, parent, heap = _seed(sources, h)
    goal_cost, goal_parent = math.inf, -1
    # Neighbour offsets: straight moves, then diagonals with the two cells they pass between.
    straight = (1, -1, width, -width)
    diagonals = ((width + 1, 1, width), (width - 1, -1, width),
                 (-width + 1, 1, -width), (-width - 1, -1, -width))
    push, pop = heapq.heappush, heapq.heappop
    expanded = 0
    try:
        while heap:
            f, neg_g, i = pop(heap)
            if i < 0:  # the virtual goal
                break
            if closed[i]:
                continue
            closed[i] = 1
            gi = -neg_g
            expanded += 1
            if not expanded & 1023:
                deadline.check()
            extra = targets.get(i)
            if extra is not None:
                total = gi + extra
                if total < goal_cost:
                    goal_cost, goal_parent = total, i
                    push(heap, (total, -total, -1))
            for d in straight:
                j = i + d
                if flat[j] or closed[j]:
                    continue
                gj = gi + res
                if gj < g.get(j, math.inf):
                    g[j] = gj
                    parent[j] = i
                    push(heap, (gj + h(j), -gj, j))
            for d, a, b in diagonals:
                j = i + d
                if flat[j] or closed[j] or flat[i + a] or flat[i + b]:
                    continue
                gj = gi + diag
                if gj < g.get(j, math.inf):
                    g[j] = gj
                    parent[j] = i
                    push(heap, (gj + h(j), -gj, j))
    finally:
        for i in g:  # every closed cell has a g value
            closed[i] = 0
    stats["expanded"] = expanded
    return None if goal_parent < 0 else _walk_back(parent, goal_parent)


def _waypoints(grid: OccupancyGrid, cells: list[int], width: int, start: np.ndarray,
               goal: np.ndarray) -> tuple[np.ndarray, int]:
    """Return the path start → the cells' centres → goal, cleaned, and the cell count."""
    found = np.asarray(cells, dtype=np.int64)
    r_idx, c_idx = np.divmod(found, width)
    centres = grid.centres(r_idx - 1, c_idx - 1)
    return drop_collinear(np.vstack([start, centres, goal])), len(found)


def _seed(sources: list[tuple[int, float]], h: Callable[[int], float]
          ) -> tuple[dict[int, float], dict[int, int], list[tuple[float, float, int]]]:
    """Return the search's start: costs, parents and heap holding the source cells."""
    g: dict[int, float] = {}
    parent: dict[int, int] = {}
    # Entries (f, −g, cell): among equal f the deeper node first, the usual A* tie-break.
    heap: list[tuple[float, float, int]] = []
    for cell, cost in sources:
        if cost < g.get(cell, math.inf):
            g[cell] = cost
            parent[cell] = -1
            heapq.heappush(heap, (cost + h(cell), -cost, cell))
    return g, parent, heap


def _octile_heuristic(goal_rc: list[tuple[int, int]], width: int, res: float
                      ) -> Callable[[int], float]:
    """Return h(cell): the octile distance (world units) to the nearest target cell."""
    k = (_SQRT2 - 2.0) * res  # octile: res·(dx + dy) + (√2 − 2)·res·min(dx, dy)
    if len(goal_rc) == 1:
        (gr, gc), = goal_rc

        def h(i: int) -> float:
            r, c = divmod(i, width)
            dr = r - gr if r > gr else gr - r
            dc = c - gc if c > gc else gc - c
            return res * (dr + dc) + k * (dr if dr < dc else dc)
        return h

    def h_many(i: int) -> float:
        r, c = divmod(i, width)
        best = math.inf
        for gr, gc in goal_rc:
            dr, dc = abs(r - gr), abs(c - gc)
            best = min(best, res * (dr + dc) + k * min(dr, dc))
        return best
    return h_many


def _walk_back(parent: dict[int, int], last: int) -> list[int]:
    """Return the cells from a source to ``last``, following ``parent`` links."""
    cells = [last]
    while parent[cells[-1]] >= 0:
        cells.append(parent[cells[-1]])
    cells.reverse()
    return cells
