"""Figs 7, 8 and 9 of the paper, redrawn from ``paper.csv`` alone (no planning).

- Fig. 7: each environment with the grown obstacles and the ``igp`` and ``astar`` paths to
  one target (the farthest target igp and an A* reached; a failed A* is named in the
  legend; obstacles from the scenario JSON the CSV names, paths from the CSV).
- Fig. 8: median query time against target distance, every method, one panel per
  environment (log scale; failed queries drawn hollow).
- Fig. 9: path length against target distance, one panel per environment, plus a panel of
  the ratio to the optimum (``visgraph``) per method — to IGP's length when the run had no
  ``visgraph``.

Matplotlib is imported when a figure is drawn.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..environment import Environment
from ..io.scenario_json import read_scenario
from .records import path_from_text, read_csv

__all__ = ["plot_paper", "fig7", "fig8", "fig9", "METHOD_STYLE", "save_small_png"]

#: Colour and marker per benchmark label.
METHOD_STYLE = {
    "traditional": ("tab:orange", "v"),
    "igp": ("tab:red", "o"),
    "astar-1": ("tab:blue", "s"),
    "astar-0.25": ("tab:cyan", "D"),
    "visgraph": ("tab:green", "^"),
}


def _style(label: str) -> tuple[str | None, str]:
    return METHOD_STYLE.get(label, (None, "x"))


def _num(value: str) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _environments(rows: Sequence[dict]) -> list[str]:
    seen: dict[str, None] = {}
    for r in rows:
        seen.setdefault(r["environment"], None)
    return list(seen)


def _labels(rows: Sequence[dict]) -> list[str]:
    seen: dict[str, None] = {}
    for r in rows:
        seen.setdefault(r["label"], None)
    return list(seen)


def plot_paper(folder: str | Path) -> list[Path]:
    """Draw ``fig7.png``, ``fig8.png`` and ``fig9.png`` into ``folder`` from its ``paper.csv``.

    Parameters
    ----------
    folder : path-like
        A folder written by ``igpath bench paper``.

    Returns
    -------
    list of pathlib.Path
        The three figures.
    """
    folder = Path(folder)
    header, rows = read_csv(folder / "paper.csv")
    return [fig7(folder, rows), fig8(folder, rows, header), fig9(folder, rows, header)]


def _subplots(n: int, size: float = 4.2):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    cols = min(n, 2) if n > 1 else 1
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(size * cols + 0.6, size * rows),
                             squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    return fig, axes.ravel()[:n]


def save_small_png(fig, path: Path, dpi: int = 80) -> Path:
    """Save as a small PNG: drawn at ``dpi``, then reduced to a 256-colour palette."""
    import io

    import matplotlib.pyplot as plt
    from PIL import Image

    from ..io.atomic import write_atomic

    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, dpi=dpi, format="png")
    plt.close(fig)
    buffer.seek(0)
    small = io.BytesIO()
    Image.open(buffer).convert("RGB").quantize(256).save(small, format="png", optimize=True)
    write_atomic(path, small.getvalue())
    return path


def fig7(folder: Path, rows: Sequence[dict]) -> Path:
    """Fig. 7: each environment with its ``igp`` and ``astar`` paths to one target."""
    from ..plotting import plot

    envs = _environments(rows)
    fig, axes = _subplots(len(envs), size=4.6)
    for ax, name in zip(axes, envs, strict=True):
        env_rows = [r for r in rows if r["environment"] == name]
        scenario = read_scenario(folder / env_rows[0]["scenario"])
        env = Environment(scenario.obstacles, clearance=scenario.clearance or 0.0,
                          bounds=scenario.bounds)
        shown = [lab for lab in ("igp", "astar-1", "astar-0.25") if lab in _labels(env_rows)]
        index = _fig7_target(env_rows, shown)
        picked = [r for r in env_rows if r["target_index"] == index and r["label"] in shown]
        goal = (float(picked[0]["target_x"]), float(picked[0]["target_y"])) if picked else None
        plot(env, None, ax, start=scenario.start, goal=goal)
        for r in picked:
            path = path_from_text(r["path"])
            colour, _ = _style(r["label"])
            if len(path):
                ax.plot(path[:, 0], path[:, 1], "-", color=colour, linewidth=1.5,
                        label=f"{r['label']} ({_num(r['length']):.2f})")
            else:
                ax.plot([], [], "-", color=colour, label=f"{r['label']} ({r['status']})")
        ax.legend(loc="upper left", fontsize=7)
        ax.set_title(f"{name}: {env_rows[0]['obstacles']} obstacles, "
                     f"{_num(env_rows[0]['coverage']):.0%} covered", fontsize=9)
    fig.suptitle("Fig. 7: paths found (grey: obstacles; dashed: grown by the clearance)",
                 fontsize=10)
    return save_small_png(fig, folder / "fig7.png")


def _fig7_target(env_rows: Sequence[dict], shown: Sequence[str]) -> str:
    """Pick the farthest target igp and some A* reached (else the farthest any reached)."""
    by_target: dict[str, dict[str, dict]] = {}
    for r in env_rows:
        by_target.setdefault(r["target_index"], {})[r["label"]] = r
    order = sorted(by_target, key=lambda t: _num(next(iter(by_target[t].values()))["distance"]))

    def solved(t: str, label: str) -> bool:
        return by_target[t].get(label, {}).get("status") == "success"

    grids = [lab for lab in shown if lab != "igp"]
    tests = [lambda t: solved(t, "igp") and any(solved(t, lab) for lab in grids),
             lambda t: any(solved(t, lab) for lab in shown)]
    for test in tests:
        for t in reversed(order):
            if test(t):
                return t
    return order[-1]


def _series(rows: Sequence[dict], name: str, label: str, column: str):
    rs = sorted((r for r in rows if r["environment"] == name and r["label"] == label),
                key=lambda r: _num(r["distance"]))
    x = np.array([_num(r["distance"]) for r in rs])
    y = np.array([_num(r[column]) for r in rs])
    ok = np.array([r["status"] == "success" for r in rs], dtype=bool)
    return x, y, ok


def fig8(folder: Path, rows: Sequence[dict], header: dict | None = None) -> Path:
    """Fig. 8: median query time against target distance, one panel per environment."""
    envs = _environments(rows)
    fig, axes = _subplots(len(envs))
    for ax, name in zip(axes, envs, strict=True):
        for label in _labels(rows):
            x, y, ok = _series(rows, name, label, "median_query_s")
            colour, marker = _style(label)
            ax.plot(x, y * 1e3, "-", color=colour, linewidth=1.1, label=label)
            ax.plot(x[ok], y[ok] * 1e3, marker, color=colour, markersize=4)
            ax.plot(x[~ok], y[~ok] * 1e3, marker, color=colour, markersize=5,
                    markerfacecolor="none")
        ax.set_yscale("log")
        ax.set_xlabel("distance from start (1, 1) to target")
        ax.set_ylabel("median query time (ms)")
        ax.set_title(name, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Fig. 8: query time (hollow marker: the method failed that target)"
                 + _footer(header), fontsize=9)
    return save_small_png(fig, folder / "fig8.png")


def fig9(folder: Path, rows: Sequence[dict], header: dict | None = None) -> Path:
    """Fig. 9: length against target distance per environment, plus ratio to the optimum."""
    envs = _environments(rows)
    fig, axes = _subplots(len(envs) + 1)
    for ax, name in zip(axes[:len(envs)], envs, strict=True):
        for label in _labels(rows):
            x, y, ok = _series(rows, name, label, "length")
            colour, marker = _style(label)
            ax.plot(x[ok], y[ok], "-" + marker, color=colour, markersize=4, linewidth=1.1,
                    label=label)
        ax.set_xlabel("distance from start (1, 1) to target")
        ax.set_ylabel("path length")
        ax.set_title(name, fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7)
    ax = axes[-1]
    has_optimum = any(math.isfinite(_num(r["ratio_to_optimum"])) for r in rows)
    column, reference = ("ratio_to_optimum", "visgraph") if has_optimum else ("", "igp")
    labels = [lab for lab in _labels(rows) if lab != reference]
    igp = {(r["environment"], r["target_index"]): _num(r["length"])
           for r in rows if r["label"] == "igp"}

    def ratio(r: dict) -> float:
        if column:
            return _num(r[column])
        return _num(r["length"]) / igp.get((r["environment"], r["target_index"]), math.nan)

    data = [[ratio(r) for r in rows if r["label"] == lab] for lab in labels]
    data = [[v for v in d if math.isfinite(v)] for d in data]
    positions = [i for i, d in enumerate(data) if d]
    if positions:
        ax.boxplot([data[i] for i in positions], positions=positions, widths=0.5)
        for i in positions:
            colour, _ = _style(labels[i])
            jitter = np.linspace(-0.15, 0.15, len(data[i]))
            ax.plot(i + jitter, data[i], ".", color=colour, alpha=0.6)
        ax.set_xticks(range(len(labels)), labels, fontsize=8)
        ax.axhline(1.0, color="0.5", linewidth=0.8)
        if has_optimum:
            ax.set_ylabel("length / optimum (visgraph)")
            ax.set_title("ratio to the optimum, all environments", fontsize=9)
        else:
            ax.set_ylabel("length / igp length")
            ax.set_title("ratio to igp (visgraph not registered: no optimum)", fontsize=9)
    else:
        ax.text(0.5, 0.5, "no ratio to show", ha="center", va="center",
                transform=ax.transAxes)
        ax.set_axis_off()
    fig.suptitle("Fig. 9: path length" + _footer(header), fontsize=9)
    return save_small_png(fig, folder / "fig9.png")


def _footer(header: dict | None) -> str:
    if not header:
        return ""
    return (f"\nigpath {header.get('igpath', '?')}, seed {header.get('seed', '?')}, "
            f"repeats {header.get('repeats', '?')}, clearance {header.get('clearance', '?')}")
