"""The paper's study over many seeds: medians and spreads over seeds, per environment and method."""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence

import numpy as np

__all__ = ["seeds_summary_table", "per_seed"]


def _num(value: object) -> float:
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan


def _median(values: Sequence[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return statistics.median(finite) if finite else math.nan


def per_seed(rows: Sequence[dict]) -> dict[tuple[str, str], dict[str, list[float]]]:
    """Return, per (environment, method), one value per seed of what the summary reports.

    Parameters
    ----------
    rows : sequence of dict
        ``paper.csv``/``seeds.csv`` rows (as written, or read back as strings).

    Returns
    -------
    dict
        ``(environment, label) -> {"solved": [...], "targets": [...], "ms": [...],
        "ratio": [...]}``, lists aligned by seed: targets solved, targets, median query ms,
        median ratio to the optimum over the targets solved.
    """
    groups: dict[tuple[str, str, str], list[dict]] = {}
    for r in rows:
        groups.setdefault((str(r["environment"]), str(r["label"]), str(r["seed"])), []).append(r)
    out: dict[tuple[str, str], dict[str, list[float]]] = {}
    for (env, label, _), rs in groups.items():
        entry = out.setdefault((env, label), {"solved": [], "targets": [], "ms": [],
                                              "ratio": []})
        entry["solved"].append(float(sum(1 for r in rs if r["status"] == "success")))
        entry["targets"].append(float(len(rs)))
        entry["ms"].append(_median([_num(r["median_query_s"]) * 1e3 for r in rs]))
        entry["ratio"].append(_median([_num(r["ratio_to_optimum"]) for r in rs]))
    return out


def _spread(values: Sequence[float], fmt: str) -> str:
    finite = np.array([v for v in values if math.isfinite(v)])
    if not len(finite):
        return "–"
    lo, mid, hi = np.percentile(finite, [25, 50, 75])
    return f"{format(mid, fmt)} [{format(lo, fmt)}–{format(hi, fmt)}]"


def seeds_summary_table(rows: Sequence[dict]) -> str:
    """Return a Markdown table of medians and spreads over seeds.

    Per environment and method: how many seeds, targets solved per seed (median and range,
    and in how many seeds every target was solved), and the median over seeds of the
    per-seed median query time and median ratio to the optimum, each with its interquartile
    range [p25–p75] over seeds.

    Parameters
    ----------
    rows : sequence of dict
        Rows of every seed.

    Returns
    -------
    str
    """
    lines = ["| environment | method | seeds | solved per seed: median [min–max] / targets | "
             "seeds with every target solved | median query ms [p25–p75 over seeds] | "
             "median ratio to optimum [p25–p75] |",
             "|---|---|---|---|---|---|---|"]
    for (env, label), v in per_seed(rows).items():
        solved, targets = v["solved"], v["targets"]
        every = sum(1 for s, t in zip(solved, targets, strict=True) if s == t)
        lines.append(
            f"| {env} | {label} | {len(solved)} | {statistics.median(solved):g} "
            f"[{min(solved):g}–{max(solved):g}] / {statistics.median(targets):g} | "
            f"{every}/{len(solved)} | {_spread(v['ms'], '.3f')} | "
            f"{_spread(v['ratio'], '.4f')} |")
    return "\n".join(lines)
