"""A GeoJSON scenario from zone polygons and the two end points (shared by the io tests)."""

from igpath.io.geojson import parse_geojson


def zone_collection(zones, start, goal):
    """Parse zones ``[(coordinates, properties), ...]`` with a start and a goal Point."""
    feats = [{"type": "Feature", "properties": props,
              "geometry": {"type": "Polygon", "coordinates": coords}} for coords, props in zones]
    feats += [{"type": "Feature", "properties": {"role": role},
               "geometry": {"type": "Point", "coordinates": list(p)}}
              for role, p in (("start", start), ("goal", goal))]
    return parse_geojson({"type": "FeatureCollection", "features": feats})
