"""Planar and prism recipes: a worker rebuilds the caller's environment from its inputs."""

import numpy as np

from igpath.batch.recipe import PlaneRecipe, SpaceRecipe
from igpath.batch.settings import PlanSettings
from igpath.threed.front import Environment3D
from igpath.threed.model import Prism

from .helpers import direct_row, random_queries


def test_a_plane_recipe_rebuilds_the_same_environment(dense_env):
    recipe = PlaneRecipe.from_environment(dense_env, PlanSettings("igp"))
    rebuilt = recipe.environment()
    assert rebuilt is not dense_env
    planned = 0
    for _, start, goal in random_queries(12, seed=3):
        a, b = direct_row(dense_env, start, goal), direct_row(rebuilt, start, goal)
        assert a[0] == b[0] and a[1] == b[1] and a[3] == b[3]
        np.testing.assert_array_equal(a[2], b[2])
        planned += a[0] == "success"
    assert planned >= 3


def test_a_space_recipe_rebuilds_the_same_prisms():
    env = Environment3D([Prism([(2, -1), (4, -1), (4, 1), (2, 1)], 0.0, 10.0)], band=(0, 20),
                        clearance=0.5)
    rebuilt = SpaceRecipe.from_environment(env, PlanSettings("layered")).environment()
    a = env.plan((0, 0, 5), (6, 0, 5), "layered")
    b = rebuilt.plan((0, 0, 5), (6, 0, 5), "layered")
    assert a.success and a.cost == b.cost
    np.testing.assert_array_equal(a.path, b.path)


def test_plan_settings_give_the_plan_keywords():
    settings = PlanSettings("visgraph", "polygon", 2.0, (("arc_segments", 8),))
    assert settings.plan_kwargs() == {"arc_segments": 8, "model": "polygon", "time_limit": 2.0}
    assert PlanSettings().plan_kwargs() == {}
