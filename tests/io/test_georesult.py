import math

import numpy as np

from igpath.io.georesult import GeoPlanResult
from igpath.options import ObstacleModel
from igpath.planning.base import PlanResult, PlanStatus


def _result(status):
    return PlanResult(status=status, path=np.empty((0, 2)), length=math.inf,
                      min_clearance=math.nan, method="polyanya")


def test_success_follows_the_local_plans_status():
    ok = GeoPlanResult(_result(PlanStatus.SUCCESS), np.zeros((2, 2)), 30.0, [30.0],
                       ObstacleModel.POLYGON)
    failed = GeoPlanResult(_result(PlanStatus.FAILED), np.empty((0, 2)), math.nan, [math.inf])
    assert ok.success and not failed.success
    assert failed.model is ObstacleModel.HULL  # the paper's model unless told
