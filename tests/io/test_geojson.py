import copy
import json

import numpy as np
import pytest

from igpath import InvalidInputError
from igpath.io.geojson import (
    as_lonlat,
    check_extent,
    parse_geojson,
    parse_lonlat,
    read_geojson,
)

SQUARE = [[[0.0, 0.0], [0.01, 0.0], [0.01, 0.01], [0.0, 0.01], [0.0, 0.0]]]


def zone(coords=SQUARE, kind="Polygon", **props):
    return {"type": "Feature", "properties": props,
            "geometry": {"type": kind, "coordinates": coords}}


def point(lonlat, role):
    return {"type": "Feature", "properties": {"role": role},
            "geometry": {"type": "Point", "coordinates": lonlat}}


def collection(*features):
    return {"type": "FeatureCollection", "features": list(features)}


def good():
    return collection(zone(name="A", clearance_m=25), point([-0.01, 0.005], "start"),
                      point([0.02, 0.005], "goal"))


def test_reads_zones_clearances_and_end_points():
    sc = parse_geojson(good())
    assert len(sc.zones) == 1
    z = sc.zones[0]
    assert (z.feature, z.name, z.clearance_m) == (0, "A", 25.0)
    assert z.rings[0].tolist() == SQUARE[0][:-1]  # closing position dropped
    assert sc.start.tolist() == [-0.01, 0.005] and sc.start_feature == 1
    assert sc.goal.tolist() == [0.02, 0.005] and sc.goal_feature == 2
    assert z.label == "feature 0 ('A')"


def test_either_winding_altitudes_holes_multipolygons_and_routes():
    clockwise = [SQUARE[0][::-1]]
    hole = [[0.004, 0.004], [0.006, 0.004], [0.006, 0.006], [0.004, 0.004]]
    with_alt = [[[x, y, 12.0] for x, y in SQUARE[0]]]
    far = [[[x + 0.05, y] for x, y in SQUARE[0]]]
    route = {"type": "Feature", "properties": {"role": "route"},
             "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}
    sc = parse_geojson(collection(zone(clockwise), zone([SQUARE[0], hole]), zone(with_alt),
                                  zone([SQUARE, far], "MultiPolygon"), route))
    assert [z.feature for z in sc.zones] == [0, 1, 2, 3]
    assert sc.zones[0].rings[0].tolist() == clockwise[0][:-1]
    assert len(sc.zones[1].holes[0]) == 1  # kept for writing back, not for planning
    assert sc.zones[2].rings[0].shape == (4, 2)
    assert len(sc.zones[3].rings) == 2
    assert sc.start is None and sc.goal is None
    # a zone writes back as the geometry it was read from
    assert sc.zones[1].to_geometry() == {"type": "Polygon", "coordinates": [SQUARE[0], hole]}
    assert sc.zones[3].to_geometry()["type"] == "MultiPolygon"


def test_null_properties_are_allowed():
    f = zone()
    f["properties"] = None
    assert parse_geojson(collection(f)).zones[0].clearance_m is None


def _with(feature_index, mutate):
    data = copy.deepcopy(good())
    mutate(data["features"][feature_index])
    return data


def _set_geometry(**geometry):
    return lambda f: f.__setitem__("geometry", geometry)


def _set_coords(coords):
    return lambda f: f["geometry"].__setitem__("coordinates", coords)


def _set_prop(key, value):
    return lambda f: f["properties"].__setitem__(key, value)


BAD_FEATURES = [
    # (feature index, mutation, reason fragment)
    (0, _set_geometry(type="Polygon"), "has no 'coordinates'"),
    (0, lambda f: f.pop("geometry"), "missing 'geometry'"),
    (0, _set_geometry(type="Polygon", coordinates="oops"), "non-empty list of linear rings"),
    (0, _set_coords([[[0, 0], [1, 0], [0, 0]]]), "at least 4 positions"),
    (0, _set_coords([[[0, 0], [0.01, 0], [0.01, 0.01], [0, 0.01]]]), "not closed"),
    (0, _set_coords([[[0, 0], [0.01, 95], [0.01, 0.01], [0, 0]]]), "latitude 95"),
    (0, _set_coords([[[0, 0], [200, 0], [0.01, 0.01], [0, 0]]]), "longitude 200"),
    (0, _set_coords([[[0, 0], ["a", 0], [0.01, 0.01], [0, 0]]]), "finite numbers"),
    (0, _set_coords([[[0, 0], [True, 0], [0.01, 0.01], [0, 0]]]), "finite numbers"),
    (0, _set_coords([[[0, 0], [1], [0.01, 0.01], [0, 0]]]), "expected a position"),
    (0, _set_coords([[[0, 0], [0.01, 0], [0.02, 0], [0, 0]]]), "zero area"),
    (0, _set_coords([[[0, 0], [0, 0], [0.01, 0.01], [0, 0]]]), "fewer than 3 distinct"),
    (0, _set_coords([[[179.9, 0], [-179.9, 0], [-179.9, 0.1], [179.9, 0]]]),
     "crosses the antimeridian"),
    (0, _set_coords([[[170, 0], [180, 0], [180, 1], [170, 0]]]), "touches the antimeridian"),
    (0, _set_coords([[[0, 89], [90, 89], [0, 90], [0, 89]]]), "reaches a pole"),
    (0, _set_prop("clearance_m", -1), "clearance_m: must be >= 0"),
    (0, _set_prop("clearance_m", "30"), "clearance_m: expected a number"),
    (0, _set_prop("clearance_m", True), "clearance_m: expected a number"),
    (0, lambda f: f.__setitem__("properties", [1]), "'properties' must be an object"),
    (0, lambda f: f.__setitem__("type", "Thing"), "expected type 'Feature'"),
    (0, _set_geometry(type="GeometryCollection", geometries=[]), "unsupported geometry type"),
    (0, _set_geometry(type="MultiPolygon", coordinates=[]), "non-empty list of polygons"),
    (0, lambda f: f.__setitem__("geometry", None), "geometry is null"),
    (0, lambda f: f.__setitem__("geometry", 3), "'geometry' must be an object"),
    (1, _set_prop("role", "home"), "needs property role 'start' or 'goal'"),
    (1, _set_coords([0.0]), "expected a position"),
    (1, lambda f: f["geometry"].__setitem__("type", "LineString"), "is not a no-fly zone"),
    (2, _set_prop("role", "start"), "a second start point (feature 1"),
]


@pytest.mark.parametrize(("index", "mutate", "reason"), BAD_FEATURES)
def test_bad_features_name_the_feature_and_the_reason(index, mutate, reason):
    with pytest.raises(InvalidInputError) as err:
        parse_geojson(_with(index, mutate))
    message = str(err.value)
    assert message.startswith(f"feature {index}"), message
    assert reason in message, message


def test_multipolygon_part_errors_name_the_part():
    bad = [SQUARE, [[[0, 0], [0.01, 0], [0.01, 0.01], [0, 0.02]]]]
    with pytest.raises(InvalidInputError, match=r"feature 0: coordinates: polygon 1: ring 0 is "
                                                r"not closed"):
        parse_geojson(collection(zone(bad, "MultiPolygon")))


def test_a_named_feature_is_named_in_messages():
    with pytest.raises(InvalidInputError, match=r"feature 0 \('A'\): .*latitude -91"):
        parse_geojson(_with(0, _set_coords([[[0, 0], [0, -91], [1, 1], [0, 0]]])))


@pytest.mark.parametrize(("data", "reason"), [
    ([], "expected a FeatureCollection object, got list"),
    ({"type": "Feature"}, "expected type 'FeatureCollection'"),
    ({"type": "FeatureCollection"}, "'features' must be a list, got null"),
    ({"type": "FeatureCollection", "features": [3]}, "feature 0: expected a Feature object"),
])
def test_bad_collections(data, reason):
    with pytest.raises(InvalidInputError, match=reason):
        parse_geojson(data)


def test_read_geojson_names_the_file(tmp_path):
    path = tmp_path / "zones.geojson"
    path.write_text(json.dumps(_with(0, _set_coords([[[0, 0], [0, 1], [1, 1]]]))))
    with pytest.raises(InvalidInputError, match=r"zones.geojson: feature 0 \('A'\): .*at least 4"):
        read_geojson(path)
    path.write_text("{not json")
    with pytest.raises(InvalidInputError, match=r"zones.geojson: not valid JSON"):
        read_geojson(path)
    with pytest.raises(InvalidInputError, match=r"no such file"):
        read_geojson(tmp_path / "missing.geojson")
    path.write_text(json.dumps(good()))
    assert read_geojson(path).zones[0].name == "A"


def test_parse_lonlat():
    assert parse_lonlat("-0.45,51.47", "--start").tolist() == [-0.45, 51.47]
    for text, reason in [("1", "expected LON,LAT"), ("a,b", "two numbers"),
                         ("0,91", "latitude 91"), ("nan,0", "finite"), ("181,0", "longitude")]:
        with pytest.raises(InvalidInputError, match=f"--start: .*{reason}"):
            parse_lonlat(text, "--start")
    with pytest.raises(InvalidInputError, match="goal"):
        as_lonlat([1, 2, 3], "goal")


def test_extent_limits():
    sc = parse_geojson(good())
    proj = check_extent(sc)
    assert proj.lon0 == pytest.approx(0.005) and proj.lat0 == pytest.approx(0.005)
    far = [[[x + 4.6, y] for x, y in SQUARE[0]]]  # ~510 km east
    wide = parse_geojson(collection(zone(), zone(far, name="far")))
    # the two zones are equally far from the box centre; either may be named
    with pytest.raises(InvalidInputError, match=r"feature (0|1 \('far'\)): lies 2\d\d km from the "
                                                r"scenario centre.*at most 250 km"):
        check_extent(wide)
    east = [[[x + 179.0, y] for x, y in SQUARE[0]]]
    west = [[[x - 179.5, y] for x, y in SQUARE[0]]]
    straddle = parse_geojson(collection(zone(east), zone(west)))
    with pytest.raises(InvalidInputError, match="straddles the antimeridian"):
        check_extent(straddle)
    with pytest.raises(InvalidInputError, match="--goal: lies"):
        check_extent(sc, [("--goal", np.array([5.0, 0.0]))])
    with pytest.raises(InvalidInputError, match="no zones and no end points"):
        check_extent(parse_geojson(collection()))
