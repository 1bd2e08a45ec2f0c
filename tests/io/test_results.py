import math

import numpy as np
import pytest

from igpath import InvalidInputError, PlanResult, PlanStatus
from igpath.io.mission import GeoMission
from igpath.io.results import PlanOutput, result_to_dict


def test_a_failed_result_has_no_infinite_numbers():
    res = PlanResult(PlanStatus.NO_PATH, np.empty((0, 2)), math.inf, math.nan, "igp", "enclosed",
                     {"seconds": 0.25})
    data = result_to_dict(res, np.array([3.0, 4.0]))
    assert data == {"goal": [3.0, 4.0], "status": "no_path", "method": "igp", "length": None,
                    "min_clearance": None, "seconds": 0.25, "message": "enclosed", "path": []}


def test_the_mission_is_there_only_for_a_geographic_plan():
    plain = PlanOutput([], [], np.zeros(2), [])
    with pytest.raises(InvalidInputError, match="m.kml: this format needs a geographic"):
        plain.mission("m.kml")
    mission = GeoMission(np.array([[0.0, 0.0], [0.001, 0.0]]))
    assert PlanOutput([], [], np.zeros(2), [], geo=mission).mission() is mission
