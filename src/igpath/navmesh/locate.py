"""Point location in a navigation mesh: which free triangles hold a point.

A coarse grid over the box remembers one triangle per cell (one whose centroid falls in it);
a query walks from the cell's triangle towards the point across any triangle (free or not),
which ends because the box is convex. A point on an edge or a vertex is held by every free
triangle around it, so all of them are returned: the search starts from each.
"""

from __future__ import annotations

import math

import numpy as np

from .derive import cell_index, cell_size, seed_cells
from .mesh import NavMesh

__all__ = ["PointLocator"]

#: Relative distance below which a point counts as on a triangle's edge (rounding of the
#: orientation test; a triangle too many only adds a search start, which the exact path
#: check then judges).
_ON_EDGE = 1e-12


class PointLocator:
    """Locate points in a :class:`NavMesh`.

    Parameters
    ----------
    mesh : NavMesh
        The mesh.
    """

    def __init__(self, mesh: NavMesh) -> None:
        self.mesh = mesh
        # Walks cross obstacles too: every triangle may seed a cell.
        self._side, self._seeds = seed_cells(mesh.vertices, mesh.triangles, mesh.box)
        self._box = np.array(mesh.box, dtype=np.float64)
        self._cell = cell_size(mesh.box, self._side)
        self._xy = mesh.vertices
        self._tri = mesh.triangles
        self._nb = mesh.neighbours
        self._scale = float(np.abs(np.asarray(mesh.box)).max()) + 1e-300

    def containing(self, point: np.ndarray) -> list[int]:
        """Return the free triangles whose closure holds ``point`` (empty outside free space).

        Parameters
        ----------
        point : numpy.ndarray
            Shape (2,), inside the mesh's box.

        Returns
        -------
        list of int
        """
        return self.locate(point)[0]

    def locate(self, point: np.ndarray) -> tuple[list[int], int]:
        """Return the free triangles holding ``point`` and the mesh vertex it lies on (or -1).

        Parameters
        ----------
        point : numpy.ndarray
            Shape (2,), inside the mesh's box.

        Returns
        -------
        triangles : list of int
            Free triangles whose closure holds the point (empty outside free space).
        vertex : int
            The vertex at the point, -1 if none.
        """
        t = self._walk(float(point[0]), float(point[1]))
        if t < 0:
            return [], -1
        mesh = self.mesh
        tri, xy = self._tri[t].tolist(), self._xy
        px, py = float(point[0]), float(point[1])
        on = []
        for k in range(3):
            a, b = xy[tri[k]].tolist(), xy[tri[(k + 1) % 3]].tolist()
            length = math.hypot(b[0] - a[0], b[1] - a[1])
            dist = ((b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0])) / length
            if abs(dist) <= _ON_EDGE * self._scale:
                on.append(k)
        if len(on) >= 2:  # at a vertex: every triangle around it
            shared = ({tri[on[0]], tri[(on[0] + 1) % 3]} & {tri[on[1]], tri[(on[1] + 1) % 3]})
            vertex = shared.pop()
            cand = mesh.triangles_at(vertex).tolist()
        else:
            vertex = -1
            cand = [t] + [int(self._nb[t, k]) for k in on if self._nb[t, k] >= 0]
        free = mesh.free
        return sorted({c for c in cand if free[c]}), vertex

    def _walk(self, px: float, py: float) -> int:
        """Return a triangle whose closure holds (px, py), walking from the cell's seed."""
        t = int(self._seeds[cell_index(px, py, self._box, self._cell, self._side)])
        tri, nb, xy = self._tri, self._nb, self._xy
        limit = min(4 * len(tri), 1 << 20) + 16
        offset, came_from = 0, -1
        for _ in range(limit):
            moved = False
            corners = xy[tri[t]].tolist()
            for j in range(3):
                k = (j + offset) % 3
                a, b = corners[k], corners[(k + 1) % 3]
                # Never straight back: the triangle behind said the point lies on this
                # side of their edge, so "outside" here is rounding (the point is on it).
                if (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]) < 0 \
                        and int(nb[t, k]) != came_from:
                    came_from, t = t, int(nb[t, k])
                    if t < 0:
                        return -1
                    moved = True
                    break
            if not moved:
                return t
            offset = (offset + 1) % 3  # vary the first edge tried, so walks cannot cycle
        return self._scan(px, py)

    def _scan(self, px: float, py: float) -> int:  # pragma: no cover - a walk that cycled
        p = self.mesh.vertices[self.mesh.triangles]
        # Each side's signed distance, with the on-edge tolerance of locate: within it the
        # point is held (rounding decides nothing here).
        side = []
        for k in range(3):
            d = p[:, (k + 1) % 3] - p[:, k]
            cross = d[:, 0] * (py - p[:, k, 1]) - d[:, 1] * (px - p[:, k, 0])
            side.append(cross / np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-300))
        hit = np.flatnonzero(np.min(side, axis=0) >= -_ON_EDGE * self._scale)
        return int(hit[0]) if len(hit) else -1
