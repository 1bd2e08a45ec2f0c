"""Prepared recipes: one per worker, safe when a worker's threads share it."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from igpath.batch.prepared import Prepared, plan_chunk, prepared_for
from igpath.batch.queries import QueryList
from igpath.batch.runner import make_recipe

from .helpers import direct_row, random_queries


def _chunk(queries):
    return next(QueryList(queries).chunks(len(queries)))


def test_a_worker_builds_a_recipe_once_and_drops_the_previous_one(dense_env):
    first, second = make_recipe(dense_env), make_recipe(dense_env, "visgraph")
    built = prepared_for(first)
    assert prepared_for(first) is built and isinstance(built, Prepared)
    assert prepared_for(second) is not built and prepared_for(first) is not built


@pytest.mark.parametrize("method", ["polyanya", "visgraph", "igp"])
def test_threads_of_one_worker_share_a_prepared_recipe_safely(dense_env, method):
    # A Dask worker with several threads runs chunks concurrently on one prepared recipe.
    recipe = make_recipe(dense_env, method)
    chunks = [_chunk(random_queries(12, seed=k)) for k in range(8)]
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda c: plan_chunk(recipe, c)[2], chunks))
    for chunk, rows in zip(chunks, results, strict=True):
        for row, query in zip(rows, chunk.queries(), strict=True):
            status, length, path, _ = direct_row(dense_env, query.start, query.goal, method)
            assert row.status == status and (row.length == length or status != "success")
            if status == "success":
                np.testing.assert_array_equal(row.path, path)
