"""Options as data: one conversion rule for every number, flag and choice, at every boundary."""

import dataclasses
import inspect
import json
import math

import numpy as np
import pytest

import igpath
from igpath import InvalidInputError
from igpath.cli import build_parser, main
from igpath.compare import compare
from igpath.generate import random_scenario
from igpath.io.geojson import read_geojson
from igpath.options import (
    DEFAULT_CLEARANCE,
    OptionSpec,
    QueryOptions,
    Safety,
    WorkspaceOptions,
    convert,
    option_fields,
)
from igpath.planning.registry import PLANNERS, available_methods
from igpath.scenario import Scenario
from igpath.workspace import Workspace

BOX = [(4, -1), (6, -1), (6, 1), (4, 1)]
SCENE = {"start": [0, 0], "goal": [10, 0], "obstacles": [BOX]}


# -- the one conversion function ----------------------------------------------------------------
NUMBER = OptionSpec("number", minimum=0.0)
WHOLE = OptionSpec("integer", minimum=1)
FLAG = OptionSpec("flag")


@pytest.mark.parametrize("value", [2, 2.0, np.int64(2), np.float32(2.0), np.float64(2.0),
                                   np.uint8(2)])
def test_numpy_scalars_are_numbers(value):
    out = convert("x", value, NUMBER)
    assert out == 2.0 and type(out) is float


@pytest.mark.parametrize("value", [True, False, np.bool_(True), "2", b"2", None, [2], (2,),
                                   {"x": 2}, 2 + 0j])
def test_bools_strings_and_containers_are_not_numbers(value):
    with pytest.raises(InvalidInputError, match="^x: expected a number"):
        convert("x", value, NUMBER)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, np.float64("nan")])
def test_non_finite_numbers_are_refused(value):
    with pytest.raises(InvalidInputError, match="^x: must be"):
        convert("x", value, NUMBER)


def test_a_huge_integer_is_refused_by_name():
    with pytest.raises(InvalidInputError, match="^x: too large for a float"):
        convert("x", 10 ** 400, NUMBER)


def test_ranges_are_enforced_with_the_range_in_the_message():
    spec = OptionSpec("number", minimum=0.0, exclusive_minimum=True, maximum=10.0)
    assert convert("x", 10, spec) == 10.0
    for bad in (0, -1, 10.5):
        with pytest.raises(InvalidInputError, match=r"^x: must be > 0 and <= 10, got"):
            convert("x", bad, spec)


def test_infinity_only_where_the_option_allows_it():
    spec = OptionSpec("number", minimum=0.0, exclusive_minimum=True, finite=False)
    assert convert("x", math.inf, spec) == math.inf
    with pytest.raises(InvalidInputError, match="must be > 0"):
        convert("x", math.nan, spec)


@pytest.mark.parametrize("value", [3, np.int64(3), np.int32(3), np.uint16(3)])
def test_whole_numbers_accept_numpy_integers(value):
    out = convert("n", value, WHOLE)
    assert out == 3 and type(out) is int


@pytest.mark.parametrize("value", [3.0, 2.5, True, np.bool_(True), "3", None])
def test_whole_numbers_refuse_floats_bools_and_strings(value):
    with pytest.raises(InvalidInputError, match="^n: expected a whole number >= 1"):
        convert("n", value, WHOLE)


@pytest.mark.parametrize("value", [True, False, np.bool_(False)])
def test_flags_take_bools(value):
    assert convert("f", value, FLAG) is bool(value)


@pytest.mark.parametrize("value", [1, 0, "no", "True", None, np.int64(1)])
def test_flags_refuse_everything_else(value):
    with pytest.raises(InvalidInputError, match="^f: expected True or False"):
        convert("f", value, FLAG)


def test_choices_take_the_member_or_its_value_and_list_them_otherwise():
    spec = OptionSpec("choice", choices=Safety)
    assert convert("safety", "paper", spec) is Safety.PAPER
    assert convert("safety", Safety.INFLATE, spec) is Safety.INFLATE
    for bad in ("Paper", 1, None):
        with pytest.raises(InvalidInputError, match="'inflate', 'paper'"):
            convert("safety", bad, spec)


# -- every planner declares its options once -----------------------------------------------------
@pytest.mark.parametrize("method", available_methods())
def test_every_planner_declares_frozen_options_whose_defaults_pass_their_own_rule(method):
    cls = PLANNERS[method]
    assert dataclasses.is_dataclass(cls.Options)
    assert cls.Options.__dataclass_params__.frozen
    fields = option_fields(cls.Options)
    assert cls.option_names() == list(fields)
    assert [f.name for f in dataclasses.fields(cls.Options)] == list(fields)  # all declared
    defaults = cls.Options()
    for name, spec in fields.items():
        assert convert(name, getattr(defaults, name), spec) == getattr(defaults, name)
        assert spec.doc, f"{method}.{name} has no doc line"
    if fields:
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(defaults, next(iter(fields)), None)


def test_the_issues_cases_through_the_python_api():
    env = igpath.Environment([BOX])
    with pytest.raises(InvalidInputError, match="^resolution: expected a number, got True"):
        env.plan((0, 0), (10, 0), "astar", resolution=True)
    assert env.plan((0, 0), (10, 0), "visgraph", memory_limit_mb=np.int64(100)).success
    assert env.plan((0, 0), (10, 0), max_depth=np.int64(3)).success
    assert env.plan((0, 0), (10, 0), "astar", resolution=np.float64(0.5)).success
    assert igpath.Environment([BOX], arc_segments=np.int64(3)).plan((0, 0), (10, 0)).success
    assert env.plan((0, 0), (10, 0), time_limit=np.float32(30)).success
    with pytest.raises(InvalidInputError, match="^compare: expected True or False"):
        env.plan((0, 0), (10, 0), compare="yes")


@pytest.mark.parametrize("bad", ["0.5", True, np.bool_(False), 1e300, math.nan, -1, [0.5]])
def test_a_bad_clearance_is_refused_at_every_boundary(bad, tmp_path):
    pattern = "clearance"
    with pytest.raises(InvalidInputError, match=pattern):
        igpath.Environment([BOX], clearance=bad)
    with pytest.raises(InvalidInputError, match=pattern):
        Workspace([BOX], clearance=bad)
    with pytest.raises(InvalidInputError, match=pattern):
        igpath.plan((0, 0), (10, 0), [BOX], clearance=bad)
    with pytest.raises(InvalidInputError, match=pattern):
        compare((0, 0), (10, 0), [BOX], clearance=bad)
    with pytest.raises(InvalidInputError, match=pattern):
        random_scenario(20, 3, 1, clearance=bad)
    if isinstance(bad, float) and math.isnan(bad):
        return  # JSON has no NaN literal (the fuzz suites cover NaN tokens)
    if not isinstance(bad, np.bool_):
        with pytest.raises(InvalidInputError, match=pattern):
            Scenario.from_dict({**SCENE, "clearance": bad})
        zone = {"type": "Feature", "properties": {"clearance_m": bad},
                "geometry": {"type": "Polygon", "coordinates": [[[8.0, 47.0], [8.001, 47.0],
                                                                 [8.001, 47.001], [8.0, 47.0]]]}}
        path = tmp_path / "zones.geojson"
        path.write_text(json.dumps({"type": "FeatureCollection", "features": [zone]}))
        with pytest.raises(InvalidInputError, match="clearance_m"):
            read_geojson(path)


def test_a_scenario_clearance_of_1e300_is_refused_and_the_cli_exits_2(tmp_path, capsys):
    path = tmp_path / "s.json"
    path.write_text(json.dumps({**SCENE, "clearance": 1e300}))
    assert main(["plan", str(path)]) == 2
    assert "clearance: must be >= 0 and <= 1e+12" in capsys.readouterr().err
    good = tmp_path / "good.json"
    good.write_text(json.dumps(SCENE))
    assert main(["plan", str(good), "--clearance", "nan"]) == 2
    assert "clearance: must be" in capsys.readouterr().err
    assert main(["plan", str(good), "--time-limit", "-1"]) == 2
    assert "time_limit: must be > 0" in capsys.readouterr().err


def test_the_same_value_gets_the_same_answer_from_every_front():
    # Accepted everywhere: a NumPy float clearance.
    value = np.float64(0.25)
    assert igpath.Environment([BOX], clearance=value).clearance == 0.25
    assert Scenario.from_dict({**SCENE, "clearance": value}).clearance == 0.25
    assert random_scenario(20, 3, 1, clearance=value).clearance == 0.25


# -- each default is defined once ----------------------------------------------------------------
def test_the_default_clearance_is_defined_once():
    assert WorkspaceOptions().clearance == DEFAULT_CLEARANCE == 0.5
    for func in (igpath.Environment, igpath.plan, compare, random_scenario, Workspace):
        default = inspect.signature(func).parameters["clearance"].default
        assert default is DEFAULT_CLEARANCE, func
    assert igpath.Environment([BOX]).clearance == DEFAULT_CLEARANCE
    parser = build_parser()
    sub = parser._subparsers._group_actions[0].choices  # noqa: SLF001 - argparse has no API
    assert sub["generate"].get_default("clearance") is DEFAULT_CLEARANCE


def test_query_options_defaults():
    q = QueryOptions()
    assert (q.model.value, q.time_limit, q.compare) == ("hull", None, False)


def test_remembered_options_still_tell_1_from_true():
    env = igpath.Environment([BOX])
    assert env.plan((0, 0), (10, 0), shortcut=True).success
    with pytest.raises(InvalidInputError, match="^shortcut: expected True or False, got 1"):
        env.plan((0, 0), (10, 0), shortcut=1)
    assert env.plan((0, 0), (10, 0), max_depth=3).success
    assert env.plan((0, 0), (10, 0), max_depth=np.int64(3)).success
    with pytest.raises(InvalidInputError, match="max_depth"):
        env.plan((0, 0), (10, 0), max_depth=3.0)
