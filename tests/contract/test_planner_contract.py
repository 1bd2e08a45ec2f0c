"""The contract every registered planner keeps, on the same generated scenes (as in OMPL).

For every method in :func:`igpath.available_methods` and every obstacle model it supports:

* a SUCCESS path starts at the start, ends at the goal, enters no obstacle interior and
  keeps the clearance promised — checked by :mod:`.oracle` with plain Shapely on the raw
  obstacles, not by igpath's checker;
* any other status carries no path and says why;
* a start or goal is rejected (InvalidInputError) only when it really lies in an obstacle
  or its clearance zone, and no other exception escapes; one in a clearance zone is
  usually accepted and left by legs that must enter no obstacle (their clearance is
  measured, not promised);
* when ``visgraph`` is registered and answers NO_PATH, no method answers SUCCESS;
* no method answers SUCCESS where the brute-force oracle finds no path: in the hull model
  (where every query is solvable), and in the ``polygon`` model on enclosures — goals inside
  rings and U's of concave obstacles, whose slits are open or closed by the clearance — where
  the run must include unsolvable queries (counted, and asserted at the end);
* ``visgraph``, the exact planner, returns the brute-force optimum (1e-9 relative) and
  answers SUCCESS on every solvable enclosure;
* igp and visgraph are never FAILED on a solvable query; the FAILED rates of the others
  (traditional, astar) are measured and printed in the session summary.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings

import igpath
from igpath import Environment, InvalidInputError, PlanStatus
from igpath.generate import random_scenario
from igpath.planning.registry import planner_class

from .oracle import (
    Reference,
    VisibilityOracle,
    check_path,
    path_exists,
    rejection_is_justified,
    shortest_free_length,
)
from .strategies import ENCLOSURE_KINDS, SLITS, Scene, enclosure_scene, enclosures, scenes

#: Seconds allowed per query in these tests (TIMEOUT is an acceptable answer).
TIME_LIMIT = 2.0

METHOD_MODELS = [
    (method, model.value)
    for method in igpath.available_methods()
    for model in planner_class(method).obstacle_models
]

#: Measured rates, printed by ``conftest.pytest_terminal_summary``.
MEASURED: dict[str, str] = {}

#: Exact planners (by capability): their length is the optimum.
EXACT = {m for m in igpath.available_methods() if planner_class(m).capabilities.exact}
#: Methods that must solve every solvable query (the exact ones, and the paper's planner in
#: the hull model, whose free space is connected): FAILED on a solvable query is a bug.
NEVER_FAILED = {"igp"} | EXACT
POLYGON_METHODS = [m for m, model in METHOD_MODELS if model == "polygon"]
#: What the polygon-model enclosure test planned: queries, and those with no path.
ENCLOSED = {"queries": 0, "unsolvable": 0}


def _options(method: str, scene: Scene) -> dict:
    """Options that must follow the scene's scale (a grid planner's cell size)."""
    if "resolution" in planner_class(method).option_names():
        return {"resolution": 0.25 * scene.scale}  # about 100 cells across a scene
    return {}


def _env(scene: Scene, safety: str = "inflate") -> Environment:
    return Environment(scene.obstacles, clearance=scene.clearance, safety=safety,
                       bounds=scene.bounds)


def _merged_covers(env: Environment) -> list[np.ndarray]:
    covers, sources = env.covers, env.planning_obstacles().sources
    return [covers[i] for i, src in enumerate(sources) if len(src) > 1]


def _path_exists(env: Environment, start: np.ndarray, goal: np.ndarray) -> bool:
    """Brute-force oracle on the covers igpath plans around, in its local frame.

    The local frame matters: a start on a cover's vertex stays exactly on it there, while
    the world copy of the cover is rounded by the frame shift.
    """
    covers = env.planning_obstacles().vertices
    assert covers is not None
    return math.isfinite(shortest_free_length(env.to_local(start), env.to_local(goal), covers))


def _plan_and_check(env: Environment, scene: Scene, method: str, model: str,
                    reference: Reference) -> igpath.PlanResult | None:
    """Plan one query and check the answer independently; None when an endpoint is rejected."""
    try:
        res = env.plan(scene.start, scene.goal, method, model=model, time_limit=TIME_LIMIT,
                       **_options(method, scene))
    except InvalidInputError as exc:
        msg = str(exc)
        assert msg.startswith(("start:", "goal:")), f"unexpected rejection: {msg}"
        point = scene.start if msg.startswith("start:") else scene.goal
        assert rejection_is_justified(point, reference, scene.clearance, _merged_covers(env)), (
            f"{method}: rejected a valid endpoint: {msg}")
        return None
    assert isinstance(res.status, PlanStatus)
    assert res.method == method
    if res.status is PlanStatus.SUCCESS:
        # An end point in a clearance margin is left by legs that keep less than the
        # clearance: fair only where a rejection used to be (within the zone or a merger).
        excused = (res.stats.get("margin_legs_start", 0), res.stats.get("margin_legs_goal", 0))
        for count, point in zip(excused, (scene.start, scene.goal), strict=True):
            assert not count or rejection_is_justified(
                point, reference, scene.clearance, _merged_covers(env)), (
                f"{method}: legs excused at a free end point {point}")
        breach = check_path(res.path, scene.start, scene.goal, reference, scene.clearance,
                            excused)
        assert breach is None, f"{method}/{model}: invalid SUCCESS path: {breach}"
        legs = np.diff(res.path, axis=0)
        assert res.length == pytest.approx(float(np.hypot(*legs.T).sum()), rel=1e-9, abs=1e-9)
        # The reported clearance is never more than the distance measured to the raw hulls
        # (merged covers are larger than the hulls they merge, so it may be less).
        measured = reference.clearance_of(res.path)
        assert res.min_clearance <= measured * (1 + 1e-9) + reference.tol, (
            f"{method}: reports clearance {res.min_clearance!r}, measured {measured!r}")
    else:
        assert res.path.shape == (0, 2)
        assert math.isinf(res.length)
        assert res.message, f"{method}: status {res.status} without a message"
    return res


# Shrunk failures found while writing this suite are kept as examples (see test_regressions).
_UTM = np.array([5.0e5, 4.0e6])
_EXAMPLES = [
    # A goal pushed onto the clearance zone's edge at UTM coordinates.
    Scene([_UTM + [[2, -1], [4, -1], [4, 1], [2, 1]]], _UTM + [0.0, 0.0],
          _UTM + [3.0, 1.0 + 0.5 * (1 + 1e-6)], 0.5, tuple(np.r_[_UTM - 3, _UTM + 9]), 1.0,
          _UTM, ["example:utm-goal-on-zone-edge"]),
    # Two boxes 1e-9 apart, planned between at a clearance of 0.
    Scene([np.array([[2, 2], [4, 2], [4, 4], [2, 4.0]]),
           np.array([[4 + 1e-9, 2], [6, 2], [6, 4], [4 + 1e-9, 4]])],
          np.array([4.0, 0.0]), np.array([4.0, 6.0]), 0.0, (-2, -2, 22, 22), 1.0,
          np.zeros(2), ["example:needle-gap"]),
    # Shrunk by hypothesis: a 3 mm star at UTM coordinates was refused as "zero area" (the
    # shoelace sum cancelled; fixed in geometry/hull.py, see test_regressions).
    Scene([_UTM + 1e-3 * np.array([[3.0, 2.0], [2.25, 2.43301], [1.5, 2.86603], [1.5, 2.0],
                                   [1.5, 1.13397], [2.25, 1.56699]])],
          _UTM.copy(), _UTM.copy(), 0.0, tuple(np.r_[_UTM - 0.002, _UTM + 0.022]), 1e-3,
          _UTM, ["example:utm-star"]),
    # Shrunk by hypothesis: a query 4.7e-167 long (GEOS warns of a division by zero while
    # measuring its distance; the answer is still checked).
    Scene([1e-3 * np.array([[3.0, 2.0], [2.99144486, 2.13052619], [2.96592583, 2.25881905],
                            [1.00855514, 1.86947381]])],
          np.zeros(2), np.array([0.0, 4.7473119e-167]), 0.0, (-0.002, -0.002, 0.022, 0.022),
          1e-3, np.zeros(2), ["example:subnormal-query"]),
]


@pytest.mark.parametrize(("method", "model"), METHOD_MODELS)
@given(scene=scenes())
@example(scene=_EXAMPLES[0])
@example(scene=_EXAMPLES[1])
@example(scene=_EXAMPLES[2])
@example(scene=_EXAMPLES[3])
@settings(suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
def test_success_paths_keep_every_promise(method: str, model: str, scene: Scene) -> None:
    env = _env(scene)
    _plan_and_check(env, scene, method, model, Reference(scene.obstacles, model))


@pytest.mark.parametrize(("method", "model"), METHOD_MODELS)
@given(scene=scenes(clearances=(0.0,)))
def test_reversed_query_keeps_every_promise(method: str, model: str, scene: Scene) -> None:
    env = _env(scene)
    reference = Reference(scene.obstacles, model)
    flipped = Scene(scene.obstacles, scene.goal, scene.start, scene.clearance, scene.bounds,
                    scene.scale, scene.offset, scene.kinds)
    _plan_and_check(env, scene, method, model, reference)
    _plan_and_check(env, flipped, method, model, reference)


@pytest.mark.parametrize("method", [m for m, model in METHOD_MODELS if model == "hull"])
@given(scene=scenes(clearances=(0.1, 0.5)))
def test_paper_safety_paths_enter_no_obstacle(method: str, scene: Scene) -> None:
    # safety="paper" promises only that no leg enters an obstacle (clearance is reported).
    env = _env(scene, safety="paper")
    reference = Reference(scene.obstacles, "hull")
    no_clearance = Scene(scene.obstacles, scene.start, scene.goal, 0.0, scene.bounds,
                         scene.scale, scene.offset, scene.kinds)
    res = _plan_and_check(env, no_clearance, method, "hull", reference)
    if res is not None and res.success:
        assert res.min_clearance >= 0.0


@pytest.mark.skipif("visgraph" not in igpath.available_methods(),
                    reason="visgraph is not registered")
@given(scene=scenes(max_groups=4))
def test_no_method_succeeds_where_visgraph_finds_no_path(scene: Scene) -> None:
    env = _env(scene)
    answers = {}
    for method, model in METHOD_MODELS:
        try:
            answers[method, model] = env.plan(scene.start, scene.goal, method, model=model,
                                              time_limit=TIME_LIMIT,
                                              **_options(method, scene)).status
        except InvalidInputError:
            return  # an endpoint inside an obstacle: nothing to compare
    for model in [m for (meth, m) in answers if meth == "visgraph"]:
        if answers["visgraph", model] is not PlanStatus.NO_PATH:
            continue
        # Hull obstacles cover polygon ones: no path among polygons means none among hulls.
        covered = {"polygon": {"polygon", "hull"}, "hull": {"hull"}}[model]
        wrong = [k for k, s in answers.items() if k[1] in covered and s is PlanStatus.SUCCESS]
        assert not wrong, f"visgraph ({model}) says NO_PATH but {wrong} say SUCCESS"


@given(scene=scenes(max_groups=4, clearances=(0.0, 0.5)))
def test_no_method_succeeds_where_the_brute_force_oracle_finds_no_path(scene: Scene) -> None:
    # The brute-force visibility graph on igpath's own covers says whether a path exists.
    env = _env(scene)
    try:
        s = env.check_endpoint(scene.start, "start")
        g = env.check_endpoint(scene.goal, "goal")
    except InvalidInputError:
        return
    exists = _path_exists(env, s, g)
    for method, model in METHOD_MODELS:
        if model != "hull":
            continue
        res = env.plan(s, g, method, time_limit=TIME_LIMIT, **_options(method, scene))
        if not exists:
            assert res.status is not PlanStatus.SUCCESS, f"{method} succeeded without a path"


def test_failed_on_solvable_queries_is_zero_for_igp_and_visgraph() -> None:
    """FAILED on queries the brute-force oracle solves: 0 for igp and visgraph, others measured.

    visgraph's length on every solvable query equals the oracle's optimum (1e-9 relative).
    """
    methods = [m for m, model in METHOD_MODELS if model == "hull"]
    solvable = 0
    failed = dict.fromkeys(methods, 0)
    for area, count, gap in ((40.0, 25, 1.2), (20.0, 40, 0.1)):
        for seed in range(3):
            sc = random_scenario(area, count, seed, goals=6, gap=gap)
            env = Environment(sc.obstacles, clearance=0.5, bounds=sc.bounds)
            oracle = VisibilityOracle(env.planning_obstacles().vertices)
            for goal in sc.goals:
                try:
                    s = env.check_endpoint(sc.start, "start")
                    g = env.check_endpoint(goal, "goal")
                except InvalidInputError:
                    continue
                best = oracle.shortest(env.to_local(s), env.to_local(g))
                answers = {m: env.plan(s, g, m, time_limit=TIME_LIMIT) for m in methods}
                if not math.isfinite(best):
                    continue
                solvable += 1
                for m, res in answers.items():
                    failed[m] += res.status is PlanStatus.FAILED
                    if m in EXACT and res.success:
                        assert res.length == pytest.approx(best, rel=1e-9, abs=_slack(res.path))
    assert solvable >= 20
    for m in methods:
        MEASURED[f"{m} FAILED rate"] = (
            f"{failed[m]}/{solvable} solvable queries ({100 * failed[m] / solvable:.1f} %)")
    MEASURED["solvable per"] = "the brute-force visibility graph"
    assert {m: failed[m] for m in methods if m in NEVER_FAILED} == dict.fromkeys(
        NEVER_FAILED & set(methods), 0)


def _slack(path: np.ndarray) -> float:
    """Rounding of a length summed in world coordinates after the local→world shift."""
    return 16 * float(np.finfo(float).eps) * max(1.0, float(np.abs(path).max())) * len(path)


@pytest.mark.skipif("visgraph" not in igpath.available_methods(),
                    reason="visgraph is not registered")
@given(scene=scenes(max_groups=4))
@example(scene=_EXAMPLES[0])
@example(scene=_EXAMPLES[1])
def test_visgraph_length_is_the_brute_force_optimum(scene: Scene) -> None:
    env = _env(scene)
    try:
        s = env.check_endpoint(scene.start, "start")
        g = env.check_endpoint(scene.goal, "goal")
    except InvalidInputError:
        return
    best = VisibilityOracle(env.planning_obstacles().vertices).shortest(env.to_local(s),
                                                                       env.to_local(g))
    res = env.plan(s, g, "visgraph", time_limit=TIME_LIMIT)
    assert math.isfinite(best), "the hull model's free space is connected"
    assert res.status is PlanStatus.SUCCESS, res.message
    assert res.length == pytest.approx(best, rel=1e-9, abs=_slack(res.path))


def _enclosed_query(method: str, scene: Scene, exists: bool) -> None:
    """Plan an enclosure query on the polygon model and hold the answer to the oracle."""
    env = _env(scene)
    res = _plan_and_check(env, scene, method, "polygon", Reference(scene.obstacles, "polygon"))
    assert res is not None, "enclosure end points keep clear of the walls"
    oracle = path_exists(scene.start, scene.goal, scene.obstacles, scene.clearance)
    assert oracle == exists, f"the oracle says {oracle}, the construction {exists}: {scene}"
    ENCLOSED["queries"] += 1
    ENCLOSED["unsolvable"] += not exists
    if not exists:
        assert res.status is not PlanStatus.SUCCESS, f"{method} succeeded without a path"
        assert res.status in (PlanStatus.NO_PATH, PlanStatus.TIMEOUT), res.message
    elif method in NEVER_FAILED:
        assert res.status is PlanStatus.SUCCESS, f"{method}: {res.status.value}: {res.message}"


@pytest.mark.parametrize("method", POLYGON_METHODS)
@given(case=enclosures())
def test_no_success_without_a_path_among_polygons(method: str, case: tuple[Scene, bool]) -> None:
    scene, exists = case
    _enclosed_query(method, scene, exists)


@pytest.mark.parametrize("method", POLYGON_METHODS)
def test_enclosures_of_every_kind_and_slit(method: str) -> None:
    # Deterministic: every kind x slit x clearance, at two world mappings.
    rng = np.random.default_rng(9)
    unsolvable = 0
    for kind in ENCLOSURE_KINDS:
        for rule in SLITS[kind]:
            for clearance in (0.0, 0.1, 0.5):
                for scale, offset in ((1.0, (0.0, 0.0)), (1e3, (5.0e5, 4.0e6))):
                    scene, exists = enclosure_scene(
                        kind, rule, clearance, tuple(rng.uniform(-1, 1, 2)),
                        float(rng.uniform(0, 2 * math.pi)), bool(rng.integers(2)), False,
                        (6.0, 5.5, 0.8), float(rng.uniform(0, math.pi)), scale, offset)
                    _enclosed_query(method, scene, exists)
                    unsolvable += not exists
    assert unsolvable >= 10


def test_the_enclosure_run_included_unsolvable_queries() -> None:
    # Runs after the tests above (pytest keeps the file's order); a selection without them
    # has nothing to count.
    if not POLYGON_METHODS:
        pytest.skip("no method supports the polygon model")
    if ENCLOSED["queries"] == 0:
        pytest.skip("the enclosure tests did not run in this session")
    MEASURED["polygon-model enclosure queries"] = (
        f"{ENCLOSED['queries']}, of which {ENCLOSED['unsolvable']} have no path")
    assert ENCLOSED["unsolvable"] >= max(10, ENCLOSED["queries"] // 5)
