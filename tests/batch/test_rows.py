import math

import numpy as np

import igpath
from igpath.batch.rows import ROW_STATUSES, failed_row, row_from_result


def test_row_from_a_success_and_a_failure():
    env = igpath.Environment([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0.0)
    res = env.plan((0, 0), (6, 0))
    row = row_from_result("a", res, 0.5)
    assert row.success and row.length == res.length == row.cost and row.waypoints == 4
    np.testing.assert_array_equal(row.path, res.path)
    bad = env.plan((0, 0), (6, 0), "visgraph", time_limit=1e-12)
    row = row_from_result("b", bad, 0.1)
    assert row.status == bad.status.value and row.waypoints == 0 and math.isinf(row.length)


def test_failed_rows_are_one_line():
    row = failed_row("c", "error", "RuntimeError: two\nlines\r\n here", 0.0)
    assert row.message == "RuntimeError: two lines here" and row.status in ROW_STATUSES
    assert row.path.shape == (0, 2)
