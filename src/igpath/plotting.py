"""Figures of environments, geographic missions and paths: every figure igpath draws is drawn here.

Matplotlib is imported only when a figure is drawn.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from .environment import Environment
    from .io.geoenv import GeoEnvironment, GeoPlanResult
    from .planning.base import PlanResult
    from .threed.front import Environment3D

__all__ = ["plot", "plot_3d", "plot_geo", "save_figure", "figure_format", "draw_covers",
           "draw_obstacles", "draw_shapes", "mark_endpoints", "finish_axes"]

# Colour, line style and width per method; the exact path is drawn thin and dashed so the
# paths that coincide with it stay visible.
_STYLES = {"igp": ("tab:red", "-", 2.4), "traditional": ("tab:orange", "-.", 1.4),
           "astar": ("tab:blue", "-", 1.2), "visgraph": ("black", "--", 0.9),
           "layered": ("tab:purple", "-", 1.8)}


def draw_covers(ax: Axes, rings: Sequence[np.ndarray], edgecolor: str = "0.55") -> None:
    """Outline grown covers (clearance boundaries), dashed."""
    from matplotlib.patches import Polygon as Patch

    for ring in rings:
        ax.add_patch(Patch(ring, closed=True, facecolor="none", edgecolor=edgecolor,
                           linestyle="--", linewidth=0.8))


def draw_obstacles(ax: Axes, rings: Sequence[np.ndarray], *, facecolor: str = "0.8",
                   edgecolor: str = "0.3", alpha: float = 1.0) -> None:
    """Fill obstacles (or no-fly zones)."""
    from matplotlib.patches import Polygon as Patch

    for ring in rings:
        ax.add_patch(Patch(ring, closed=True, facecolor=facecolor, edgecolor=edgecolor,
                           linewidth=0.8, alpha=alpha))


def draw_shapes(ax: Axes, geoms: Sequence[Any], *, facecolor: str = "0.8",
                edgecolor: str = "0.3", alpha: float = 1.0, linestyle: str = "-") -> None:
    """Draw shapely polygons with their holes (``facecolor="none"``: outlines only)."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath

    for geom in geoms:
        for part in getattr(geom, "geoms", [geom]):
            rings = [part.exterior, *part.interiors]
            verts = np.concatenate([np.asarray(r.coords)[:, :2] for r in rings])
            codes = np.concatenate([[MplPath.MOVETO] + [MplPath.LINETO] * (len(r.coords) - 2)
                                    + [MplPath.CLOSEPOLY] for r in rings])
            ax.add_patch(PathPatch(MplPath(verts, codes), facecolor=facecolor,
                                   edgecolor=edgecolor, linewidth=0.8, alpha=alpha,
                                   linestyle=linestyle))


def _world_shapes(env: Environment, model: Any, grown: bool) -> list[Any]:
    """Return the polygon model's obstacles (or their growth) in world coordinates."""
    import shapely

    ws = env.workspace
    shapes = ws.grown_covers(model) if grown else ws.covers(model)
    return list(shapely.transform(shapes.geoms, lambda xy: xy + ws.origin))


def mark_endpoints(ax: Axes, start: Any, goal: Any, *, start_size: float = 6.0,
                   goal_size: float = 9.0, offset: float = 4.0) -> None:
    """Mark S (a square) and T (a star) where given."""
    if start is not None:
        ax.plot(*np.asarray(start, float), "ks", markersize=start_size)
        ax.annotate("S", np.asarray(start, float), textcoords="offset points",
                    xytext=(offset, offset))
    if goal is not None:
        ax.plot(*np.asarray(goal, float), "k*", markersize=goal_size)
        ax.annotate("T", np.asarray(goal, float), textcoords="offset points",
                    xytext=(offset, offset))


def finish_axes(ax: Axes, *, bounds: Sequence[float] | None = None, legend: bool = False,
                legend_loc: str = "upper left", title: str | None = None) -> Axes:
    """Limits (the bounds, else the data), equal aspect, legend and title."""
    if bounds is not None:
        xmin, ymin, xmax, ymax = bounds
        ax.set_xlim(xmin, xmax)
        ax.set_ylim(ymin, ymax)
    else:
        ax.autoscale_view()
    ax.set_aspect("equal")
    if legend:
        ax.legend(loc=legend_loc, fontsize=8)
    if title:
        ax.set_title(title)
    return ax


def plot(
    env: Environment,
    result: PlanResult | Sequence[PlanResult] | None = None,
    ax: Axes | None = None,
    *,
    start: Any = None,
    goal: Any = None,
    title: str | None = None,
    model: Any = "hull",
) -> Axes:
    """Draw the obstacles as the model flies them (and their growth) and one or more paths.

    Parameters
    ----------
    env : Environment
        The environment.
    result : PlanResult or sequence of them, optional
        Paths to draw (failed results are skipped).
    model : {"hull", "polygon"}
        The obstacle model the paths were planned in: the convex covers, or the polygons
        themselves (holes free).
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure when None.
    start, goal : array_like, optional
        Points to mark when no successful result shows them.
    title : str, optional
        The axes title.

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    from .options import ObstacleModel, parse_option

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 6))
    chosen = parse_option("model", model, ObstacleModel)
    if chosen is ObstacleModel.POLYGON:
        if env.workspace.promised_clearance > 0:
            draw_shapes(ax, _world_shapes(env, chosen, grown=True), facecolor="none",
                        edgecolor="0.55", linestyle="--")
        draw_shapes(ax, _world_shapes(env, chosen, grown=False))
    else:
        if env.workspace.promised_clearance > 0:
            draw_covers(ax, env.grown_covers)
        draw_obstacles(ax, env.convex_covers)
    results = [] if result is None else [result] if hasattr(result, "status") else list(result)
    for res in results:
        if not res.success:
            continue
        colour, style, width = _STYLES.get(res.method, (None, "-", 1.4))
        ax.plot(res.path[:, 0], res.path[:, 1], marker="o", markersize=2.5, linestyle=style,
                linewidth=width, color=colour, label=f"{res.method} ({res.length:.2f})")
        start = res.path[0] if start is None else start
        goal = res.path[-1] if goal is None else goal
    mark_endpoints(ax, start, goal)
    return finish_axes(ax, bounds=env.bounds, legend=any(r.success for r in results),
                       title=title)


def plot_geo(genv: GeoEnvironment, results: GeoPlanResult | Sequence[GeoPlanResult] = (),
             ax: Axes | None = None, *, title: str | None = None) -> Axes:
    """Draw no-fly zones, their clearance boundaries and routes in metres, with a scale bar.

    Parameters
    ----------
    genv : GeoEnvironment
        The geographic environment.
    results : GeoPlanResult or sequence of them
        Routes to draw (failed ones are skipped).
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure when None.
    title : str, optional
        The axes title.

    Returns
    -------
    matplotlib.axes.Axes
    """
    import textwrap

    import matplotlib.pyplot as plt

    results = [results] if hasattr(results, "lonlat") else list(results)
    # The clearance boundary of the model the routes were flown in (exact shapes or covers).
    covers = genv.clearance_outlines(next((r.model for r in results if r.success), "hull"))
    if ax is None:
        pts = np.concatenate(covers + [np.vstack([genv.start_m, genv.goal_m])])
        dx, dy = np.ptp(pts, axis=0) + 1e-9
        _, ax = plt.subplots(figsize=(9, float(np.clip(9 * dy / dx + 1.2, 3.5, 10))))
    draw_covers(ax, covers, edgecolor="0.5")
    for zone in genv.zones:
        rings = [genv.projection.forward(ring) for ring in zone.rings]
        draw_obstacles(ax, rings, facecolor="tab:red", edgecolor="darkred", alpha=0.35)
        for xy in rings if zone.name else []:
            cx, cy = xy.mean(axis=0)
            ax.annotate(textwrap.fill(zone.name, 14), (cx, cy), fontsize=7, ha="center",
                        va="center")
    for res in results:
        if not res.success:
            continue
        p = res.result.path
        ax.plot(p[:, 0], p[:, 1], "-o", color="tab:blue", markersize=3, linewidth=1.5,
                label=f"{res.result.method}: {res.result.length / 1e3:.2f} km, "
                      f"clearance ≥ {res.clearance_m:.1f} m")
    mark_endpoints(ax, genv.start_m, genv.goal_m, start_size=8, goal_size=8, offset=5)
    ax.margins(0.06)
    ax.set_xlabel(f"east of {genv.projection.lon0:.5f}° (m)")
    ax.set_ylabel(f"north of {genv.projection.lat0:.5f}° (m)")
    finish_axes(ax, legend=any(r.success for r in results), legend_loc="best", title=title)
    _scale_bar(ax)  # after the limits: the bar is under a quarter of their span
    return ax


def plot_3d(env: Environment3D, result: PlanResult | Sequence[PlanResult] | None = None,
            axes: Sequence[Axes] | None = None, *, title: str | None = None,
            model: Any = "hull") -> Axes:
    """Draw a 3-D plan: a plan view (footprints shaded by height) above a side view.

    The side view unrolls the first successful path: distance flown horizontally against
    altitude, with every prism the path's plan track crosses drawn between its bottom and top
    where the track is over its footprint (the clearances dashed around it).

    Parameters
    ----------
    env : Environment3D
        The 3-D environment.
    result : PlanResult or sequence of them, optional
        3-D results to draw (failed ones are skipped).
    axes : pair of matplotlib.axes.Axes, optional
        ``(plan, side)``; a new figure when None.
    title : str, optional
        The plan view's title.
    model : {"hull", "polygon"}
        The obstacle model the paths were planned in: footprints drawn as convex covers, or
        as themselves (holes free).

    Returns
    -------
    matplotlib.axes.Axes
        The plan view (pass it to :func:`save_figure`).
    """
    import matplotlib.pyplot as plt
    import shapely
    from matplotlib.patches import Rectangle

    from .options import ObstacleModel, parse_option

    space = env.model
    shapes, owners = space.shapes(parse_option("model", model, ObstacleModel))
    if axes is None:
        _, (top, side) = plt.subplots(2, 1, figsize=(7, 9), height_ratios=[2, 1])
    else:
        top, side = axes
    finite = [p.top for p in space.prisms if math.isfinite(p.top)]
    highest = max(finite) if finite else 1.0
    cmap = plt.get_cmap("viridis")
    for geom, owner in zip(shapes.geoms, owners.tolist(), strict=True):
        prism = space.prisms[owner]
        shade = cmap(min(prism.top, highest) / highest if highest > 0 else 1.0)
        draw_shapes(top, [geom], facecolor=shade,
                    alpha=0.35 if math.isfinite(prism.bottom) else 0.8)
    results = [] if result is None else [result] if hasattr(result, "status") else list(result)
    drawn = [r for r in results if r.success]
    for res in drawn:
        colour, style, width = _STYLES.get(res.method, ("tab:red", "-", 1.6))
        top.plot(res.path[:, 0], res.path[:, 1], linestyle=style, color=colour, linewidth=width,
                 marker="o", markersize=2.5, label=f"{res.method} (cost {res.cost:.2f})")
    if drawn:
        _side_view(side, space, (shapes.geoms, owners), drawn, shapely, Rectangle)
        mark_endpoints(top, drawn[0].path[0, :2], drawn[0].path[-1, :2])
    finish_axes(top, legend=bool(drawn),
                title=title or "plan view (footprints shaded by top altitude)")
    side.set_xlabel("horizontal distance flown")
    side.set_ylabel("altitude")
    side.set_title("side view along the path")
    return top


def _side_view(ax: Axes, model: Any, footprints: tuple[Any, np.ndarray],
               results: Sequence[PlanResult], shapely: Any, rectangle: Any) -> None:
    """Unroll the first result's track; draw the prisms it passes over or beside."""
    first = results[0].path
    track = shapely.LineString(first[:, :2]) if len(np.unique(first[:, :2], axis=0)) > 1 else None
    lo, hi = model.band
    zs = np.concatenate([r.path[:, 2] for r in results])
    floor = lo if math.isfinite(lo) else float(zs.min()) - 10.0
    ceiling = hi if math.isfinite(hi) else float(zs.max()) + 10.0
    if track is not None:
        for poly, owner in zip(footprints[0], footprints[1].tolist(), strict=True):
            prism = model.prisms[owner]
            for grow, style in ((model.alpha, "--"), (0.0, "-")):
                shape = poly.buffer(grow) if grow > 0 else poly
                over = shapely.get_parts(track.intersection(shape))
                for piece in over:
                    if piece.is_empty or piece.length == 0:
                        continue
                    a, b = sorted(track.project(shapely.Point(c)) for c in piece.coords[::len(
                        piece.coords) - 1])
                    bottom = max(prism.bottom - (model.beta if grow else 0.0), floor)
                    height = min(prism.top + (model.beta if grow else 0.0), ceiling) - bottom
                    ax.add_patch(rectangle((a, bottom), b - a, height,
                                           facecolor="0.75" if not grow else "none",
                                           edgecolor="0.35", linestyle=style, linewidth=0.7))
    for res in results:
        legs = np.diff(res.path[:, :2], axis=0)
        along = np.concatenate([[0.0], np.cumsum(np.hypot(legs[:, 0], legs[:, 1]))])
        colour, style, width = _STYLES.get(res.method, ("tab:red", "-", 1.6))
        ax.plot(along, res.path[:, 2], linestyle=style, color=colour, linewidth=width,
                marker="o", markersize=2.5)
    ax.set_ylim(floor, ceiling)
    ax.autoscale_view(scaley=False)


def _scale_bar(ax: Axes) -> None:
    """Add a scale bar of a round length (1, 2 or 5 × 10^k m) under a quarter of the width."""
    import math

    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    span = float(np.diff(ax.get_xlim())[0])
    bar = 10 ** math.floor(math.log10(max(span / 4, 1e-9)))
    bar = next(b for b in (5 * bar, 2 * bar, bar) if b <= span / 4)
    text = f"{bar / 1e3:g} km" if bar >= 1000 else f"{bar:g} m"
    ax.add_artist(AnchoredSizeBar(ax.transData, bar, text, "lower right", pad=0.5,
                                  frameon=True, size_vertical=span / 300))


def figure_format(path: str) -> str:
    """Return the image format a figure path names, or raise an error listing the formats.

    Parameters
    ----------
    path : str
        Destination; its suffix picks the format (PNG when it has none).

    Returns
    -------
    str
        The format, e.g. ``"png"``.
    """
    from matplotlib.backend_bases import FigureCanvasBase

    from .errors import InvalidInputError

    fmt = path.rsplit(".", 1)[-1].lower() if "." in Path(path).name else "png"
    formats = FigureCanvasBase.get_supported_filetypes()
    if fmt not in formats:
        listed = ", ".join(sorted(formats))
        raise InvalidInputError(f"{path}: unknown figure format {fmt!r}; choose one of {listed}")
    return fmt


def save_figure(ax: Axes, path: str, dpi: int = 120) -> None:
    """Save the figure holding ``ax`` to ``path`` and close it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Any axes of the figure.
    path : str
        Destination (its suffix picks the format).
    dpi : int
        Resolution.
    """
    import io

    import matplotlib.pyplot as plt

    from .errors import InvalidInputError
    from .io.atomic import write_atomic

    fig = ax.figure
    try:
        fmt = figure_format(path)
    except InvalidInputError:
        plt.close(fig)
        raise
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, dpi=dpi, format=fmt)
    plt.close(fig)
    write_atomic(path, buffer.getvalue())
