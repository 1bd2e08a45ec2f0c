"""``igpath bench pathcheck``: the path check and the leg test of cross-map paths at scale.

On building maps (:func:`igpath.generate.building_obstacles`, L-shapes, clearance 0.5, the
polygon model) each cross-map ``polyanya`` path is checked by :func:`check_path` and its legs
by ``ObstacleSet.blocked_segments`` (polyanya's own leg test), with the kernels on
(:mod:`igpath.kernels.rings` for the legs, :mod:`igpath.kernels.nearest` for the clearance)
and off (GEOS alone, what the polygon model ran before), interleaved in one process. The
verdicts, reasons and clearances must be identical (the clearance bit for bit). Writes
``pathcheck.csv`` (provenance header) and ``summary-pathcheck.md``; exits 1 on a missed bar
or a difference.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .. import kernels
from ..environment import Environment
from ..errors import InvalidInputError
from ..generate import building_obstacles
from ..io.atomic import write_atomic
from ..options import ObstacleModel
from ..planning.validation import check_path
from .records import prepare_run, provenance, write_csv

__all__ = ["run_pathcheck", "BARS", "CLEARANCE"]

CLEARANCE = 0.5
#: The check of one cross-map path, kernels on (ms): issue 10/14's goal, and proportionally
#: (about three times the legs) at 100,000 obstacles.
BARS = {10_000: 2.0, 100_000: 6.0}
COLUMNS = ["obstacles", "query", "legs", "check_ms", "check_geos_ms", "legs_ms", "legs_geos_ms",
           "clearance", "identical"]


def _cross_map(env: Environment, width: float, height: float, count: int, seed: int
               ) -> list[tuple[np.ndarray, np.ndarray]]:
    """Free points near one corner paired with free points near the opposite corner."""
    rng = np.random.default_rng([seed, 11])
    size = np.array([width, height])
    corners = [((0.0, 0.0), (1.0, 1.0)), ((0.0, 1.0), (1.0, 0.0))]

    def free(corner: np.ndarray) -> np.ndarray:
        for _ in range(10_000):
            p = corner * size + (1 - 2 * corner) * rng.uniform(0, 0.05, 2) * size
            try:
                return env.check_endpoint(p, "start", model=ObstacleModel.POLYGON)
            except InvalidInputError:
                continue
        raise InvalidInputError("no free point found near a corner")  # pragma: no cover

    return [(free(np.array(corners[q % 2][0])), free(np.array(corners[q % 2][1])))
            for q in range(count)]


def _median_ms(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def _same(a, b) -> bool:
    return (a.ok, a.reason) == (b.ok, b.reason) and (
        a.min_clearance == b.min_clearance
        or (math.isnan(a.min_clearance) and math.isnan(b.min_clearance)))


def _timed(args: tuple, repeats: int) -> tuple[dict, bool, object]:
    """Time check_path and the leg test on one path, kernels on and off; compare verdicts."""
    path, grown = args[0], args[3]
    a, b = path[:-1], path[1:]
    check_path(*args)  # the packs built and the kernels loaded before timing
    on, off = [], []
    for _ in range(repeats):  # interleaved: the same load on both
        on.append(_median_ms(lambda: check_path(*args), 1))
        with kernels.use(False):
            off.append(_median_ms(lambda: check_path(*args), 1))
    legs_on = _median_ms(lambda: grown.blocked_segments(a, b), repeats)
    with kernels.use(False):
        legs_off = _median_ms(lambda: grown.blocked_segments(a, b), repeats)
        want, want_legs = check_path(*args), grown.blocked_segments(a, b)
    got = check_path(*args)
    same = _same(got, want) and np.array_equal(grown.blocked_segments(a, b), want_legs)
    return ({"check_ms": statistics.median(on), "check_geos_ms": statistics.median(off),
             "legs_ms": legs_on, "legs_geos_ms": legs_off}, same, got)


def _size_rows(count: int, seed: int, queries: int, repeats: int) -> list[dict]:
    obstacles, width, height = building_obstacles(count, seed, shape="lshape")
    env = Environment(obstacles, clearance=CLEARANCE, bounds=(0, 0, width, height))
    ws = env.workspace
    model = ObstacleModel.POLYGON
    grown, reference = ws.grown_covers(model), ws.covers(model)
    # The steady state: packed now, not after the first queries (ObstacleSet.reused_ring_pack).
    grown.ring_pack()
    reference.ring_pack()
    rows = []
    for q, (s, g) in enumerate(_cross_map(env, width, height, queries, seed)):
        res = env.plan(s, g, "polyanya", model="polygon")
        if not res.success:
            continue
        path = ws.to_local(res.path)
        path[0], path[-1] = ws.to_local(s), ws.to_local(g)
        args = (path, path[0], path[-1], grown, reference, ws.promised_clearance)
        timed, same, got = _timed(args, repeats)
        rows.append({"obstacles": count, "query": q, "legs": len(path) - 1, **timed,
                     "clearance": got.min_clearance, "identical": same})
    return rows


def _summary(rows: list[dict], sizes: Sequence[int]) -> tuple[str, list[str], int]:
    lines = ["| obstacles | queries | legs | check ms (kernels) | check ms (GEOS) | ratio | "
             "leg test ms (kernels) | leg test ms (GEOS) | identical | bar |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    missed = 0
    verdicts = []
    for count in sizes:
        rs = [r for r in rows if r["obstacles"] == count]
        if not rs:
            missed += 1
            verdicts.append(f"{count}: no successful query")
            continue
        med = {k: statistics.median(r[k] for r in rs)
               for k in ("legs", "check_ms", "check_geos_ms", "legs_ms", "legs_geos_ms")}
        identical = all(r["identical"] for r in rs)
        bar = BARS.get(count)
        met = bar is None or med["check_ms"] <= bar
        missed += (not met) + (not identical)
        bar_text = "—" if bar is None else f"≤ {bar:g} ms: {'met' if met else 'MISSED'}"
        lines.append(f"| {count} | {len(rs)} | {med['legs']:.0f} | {med['check_ms']:.3f} | "
                     f"{med['check_geos_ms']:.3f} | "
                     f"{med['check_geos_ms'] / med['check_ms']:.1f}x | {med['legs_ms']:.3f} | "
                     f"{med['legs_geos_ms']:.3f} | {'yes' if identical else 'NO'} | {bar_text} |")
        verdicts.append(f"{count}: check {med['check_ms']:.3f} ms ({bar_text}), "
                        f"identical to GEOS: {'yes' if identical else 'NO'}")
    return "\n".join(lines), verdicts, missed


def run_pathcheck(out: str | Path, *, quick: bool = False, sizes: Sequence[int] | None = None,
                  queries: int = 3, repeats: int | None = None, seed: int = 0
                  ) -> tuple[Path, int]:
    """Run the benchmark; write ``pathcheck.csv`` and ``summary-pathcheck.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        1,000 obstacles only (seconds).
    sizes : sequence of int, optional
        Obstacle counts (default 10,000 and 100,000).
    queries : int
        Cross-map queries per size.
    repeats : int, optional
        Timings per path and variant (default 7; 3 when quick).
    seed : int
        Map seed.

    Returns
    -------
    pathlib.Path, int
        The CSV written and the number of bars missed (a difference counts as one).
    """
    folder, repeats = prepare_run(out, repeats, 3 if quick else 7)
    sizes = tuple(sizes) if sizes else ((1000,) if quick else (10_000, 100_000))
    rows = []
    for count in sizes:
        print(f"pathcheck: {count} L-shaped obstacles ...", flush=True)
        rows.extend(_size_rows(int(count), seed, queries, repeats))
    header = provenance(benchmark="igpath bench pathcheck", seed=seed, queries=queries,
                        repeats=repeats, clearance=f"{CLEARANCE:g} (inflate), polygon model",
                        bars=str(BARS))
    csv_path = folder / "pathcheck.csv"
    write_csv(csv_path, header, rows, COLUMNS)
    table, verdicts, missed = _summary(rows, sizes)
    text = ("\n".join(f"- {k}: {v}" for k, v in header.items()) + "\n\n" + table + "\n\n"
            + "\n".join(f"- {v}" for v in verdicts) + "\n")
    write_atomic(folder / "summary-pathcheck.md", text)
    return csv_path, missed
