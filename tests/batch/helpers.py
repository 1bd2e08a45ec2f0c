"""Helpers of the batch tests: random queries, files, and the direct answers they must equal."""

import json

import numpy as np
import pytest

import igpath


def random_queries(n, seed=0, area=40.0):
    """Queries with uniform random end points: some land inside obstacles (invalid rows)."""
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0, area, size=(n, 4))
    return [(f"q{i}", tuple(p[:2]), tuple(p[2:])) for i, p in enumerate(pts.tolist())]


def write_queries_csv(path, queries):
    lines = ["id,start_x,start_y,goal_x,goal_y"]
    lines += [f"{q},{s[0]!r},{s[1]!r},{g[0]!r},{g[1]!r}" for q, s, g in queries]
    path.write_text("\n".join(lines) + "\n")
    return path


def write_scenario_json(path, scenario):
    path.write_text(json.dumps(scenario.to_dict()))
    return path


def direct_row(env, start, goal, method="igp", **kwargs):
    """(status, length, path) of a direct env.plan call; refused queries are 'invalid'."""
    try:
        res = env.plan(start, goal, method, **kwargs)
    except igpath.InvalidInputError as exc:
        return "invalid", float("inf"), np.empty((0, 2)), str(exc)
    return res.status.value, res.length, res.path, res.message


def pyarrow_or_skip():
    """Return (pyarrow, pyarrow.parquet), or skip when pyarrow cannot be imported here."""
    try:
        import pyarrow
        import pyarrow.parquet
    except ImportError as exc:  # also a pyarrow built for another NumPy
        pytest.skip(f"pyarrow cannot be imported: {exc}")
    return pyarrow, pyarrow.parquet
