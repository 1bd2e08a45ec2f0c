"""Figures of environments and paths (Matplotlib is imported only when a figure is drawn)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from .environment import Environment
    from .planning.base import PlanResult

__all__ = ["plot", "save_figure", "figure_format"]

# Colour, line style and width per method; the exact path is drawn thin and dashed so the
# paths that coincide with it stay visible.
_STYLES = {"igp": ("tab:red", "-", 2.4), "traditional": ("tab:orange", "-.", 1.4),
           "astar": ("tab:blue", "-", 1.2), "visgraph": ("black", "--", 0.9)}


def plot(
    env: Environment,
    result: PlanResult | Sequence[PlanResult] | None = None,
    ax: Axes | None = None,
    *,
    start: Any = None,
    goal: Any = None,
    title: str | None = None,
) -> Axes:
    """Draw the obstacles (original and grown covers) and, if given, one or more paths.

    Parameters
    ----------
    env : Environment
        The environment.
    result : PlanResult or sequence of them, optional
        Paths to draw (failed results are skipped).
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
    from matplotlib.patches import Polygon as Patch

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 6))
    if env.safety == "inflate" and env.clearance > 0:
        for cover in env.covers:
            ax.add_patch(Patch(cover, closed=True, facecolor="none", edgecolor="0.55",
                               linestyle="--", linewidth=0.8))
    for hull in env.obstacles:
        ax.add_patch(Patch(hull, closed=True, facecolor="0.8", edgecolor="0.3", linewidth=0.8))
    results = [] if result is None else [result] if hasattr(result, "status") else list(result)
    for res in results:
        if not res.success:
            continue
        colour, style, width = _STYLES.get(res.method, (None, "-", 1.4))
        ax.plot(res.path[:, 0], res.path[:, 1], marker="o", markersize=2.5, linestyle=style,
                linewidth=width, color=colour, label=f"{res.method} ({res.length:.2f})")
        start = res.path[0] if start is None else start
        goal = res.path[-1] if goal is None else goal
    if start is not None:
        ax.plot(*np.asarray(start, float), "ks", markersize=6)
        ax.annotate("S", np.asarray(start, float), textcoords="offset points", xytext=(4, 4))
    if goal is not None:
        ax.plot(*np.asarray(goal, float), "k*", markersize=9)
        ax.annotate("T", np.asarray(goal, float), textcoords="offset points", xytext=(4, 4))
    if env.bounds is not None:
        xmin, ymin, xmax, ymax = env.bounds
        ax.set_xlim(xmin, xmax)
        ax.set_ylim(ymin, ymax)
    else:
        ax.autoscale_view()
    ax.set_aspect("equal")
    if any(r.success for r in results):
        ax.legend(loc="upper left", fontsize=8)
    if title:
        ax.set_title(title)
    return ax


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
