"""Importing this module registers the built-in formats (one import line per format)."""
# isort: skip_file

# Writers, by suffix.
from . import results_json  # noqa: F401  .json
from . import qgc_plan  # noqa: F401  .plan
from . import wpl_waypoints  # noqa: F401  .waypoints
from . import route_geojson  # noqa: F401  .geojson
from . import kml  # noqa: F401  .kml
from . import html_map  # noqa: F401  .html

# Readers. A reader elsewhere (an ED-269 module under igpath.airspace, say) joins with one
# line here, e.g. ``from ...airspace import ed269  # noqa: F401``, its function decorated with
# ``@register_reader("ed269", (".json",), geographic=True, claims=...)``.
from . import scenario_reader  # noqa: F401  .json (native)
from . import zones_reader  # noqa: F401  .geojson
