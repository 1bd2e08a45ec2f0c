import igpath


def test_single_square_detour_is_shortest_side():
    res = igpath.plan((0, 0), (10, 0), [[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0)
    assert res.status is igpath.PlanStatus.SUCCESS
    assert res.path.tolist() == [[0.0, 0.0], [4.0, -1.0], [6.0, -1.0], [10.0, 0.0]]
