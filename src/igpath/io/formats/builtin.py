"""Importing this module registers the built-in formats (one import line per format)."""
# isort: skip_file

# Writers, by suffix.
from . import results_json  # .json  # noqa: F401
from . import qgc_plan  # .plan  # noqa: F401
from . import wpl_waypoints  # .waypoints  # noqa: F401
from . import route_geojson  # .geojson  # noqa: F401
from . import kml  # .kml  # noqa: F401
from . import html_map  # .html  # noqa: F401

# Readers. A reader elsewhere (an ED-269 module under igpath.airspace, say) joins with one
# import line here like those below (``from ...airspace import ed269``), its function decorated
# with ``@register_reader("ed269", (".json",), geographic=True, claims=...)``.
from . import scenario_reader  # .json (native)  # noqa: F401
from . import zones_reader  # .geojson  # noqa: F401
from . import geozones_reader  # ED-269 .json, ED-318 .geojson (by content)  # noqa: F401
