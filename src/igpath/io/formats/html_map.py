"""Writer ``.html``: one self-contained page with the zones, the route and its altitudes on a map.

The page inlines the vendored Leaflet (:mod:`igpath.io.vendor`, BSD 2-Clause) and its data,
so it draws offline; OpenStreetMap background tiles load only when the browser is online.
Zones are coloured by restriction, each with a tooltip (name, limits, why it was avoided or
ignored); the route's waypoints are labelled with their altitude above home. Zone names come
from user files, so the data travels as escaped JSON and the page builds every label with
``textContent``, never as HTML.
"""

from __future__ import annotations

import html
import json
import os
from functools import cache
from importlib import resources
from typing import Any

from ..atomic import write_atomic
from ..mission import GeoMission, MissionZone
from ..registry import register_writer
from ..results import PlanOutput

__all__ = ["RESTRICTION_COLOURS", "IGNORED_COLOUR", "map_data", "map_html", "write_html_map"]

#: Fill colour per restriction (ED-269 names; NO_FLY for plain GeoJSON zones).
RESTRICTION_COLOURS = {
    "NO_FLY": "#d62728",
    "PROHIBITED": "#d62728",
    "REQ_AUTHORISATION": "#ff7f0e",
    "CONDITIONAL": "#e3b505",
    "NO_RESTRICTION": "#2ca02c",
}
#: Colour of zones the route was not planned around (drawn dashed).
IGNORED_COLOUR = "#7f7f7f"
_OTHER_COLOUR = "#9467bd"
#: Waypoints are labelled permanently up to this many; beyond, on hover only.
_MAX_LABELS = 40


@cache
def _vendor(name: str) -> str:
    text = resources.files("igpath.io.vendor").joinpath("leaflet", name).read_text("utf-8")
    # The source map is not shipped; drop the reference so no browser asks for it.
    return "\n".join(line for line in text.splitlines()
                     if not line.startswith(("//# sourceMappingURL", "/*# sourceMappingURL")))


def _zone_data(zone: MissionZone) -> dict[str, Any]:
    colour = (RESTRICTION_COLOURS.get(zone.restriction, _OTHER_COLOUR) if zone.avoided
              else IGNORED_COLOUR)
    status = "avoided" if zone.avoided else "ignored"
    return {
        "name": zone.name or zone.label,
        "restriction": zone.restriction,
        "avoided": zone.avoided,
        "colour": colour,
        "tooltip": [zone.name or zone.label, f"{zone.restriction}, {zone.limits_text()}",
                    f"{status}: {zone.reason}" if zone.reason else status],
        "polygons": [[ring[:, ::-1].tolist()]
                     + [h[:, ::-1].tolist() for h in (zone.holes[k] if k < len(zone.holes)
                                                      else [])]
                     for k, ring in enumerate(zone.rings)],
        "circle": None if zone.circle is None else [zone.circle[1], zone.circle[0],
                                                    zone.circle[2]],
    }


def map_data(mission: GeoMission) -> dict[str, Any]:
    """Return what the page draws, JSON-ready ([lat, lon] order, as Leaflet takes it).

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    dict
        ``title``, ``summary`` (lines), ``zones`` (name, restriction, avoided, colour,
        tooltip lines, polygons with holes, or a circle [lat, lon, radius_m]), ``route``
        ([lat, lon] per waypoint), ``waypoints`` (lat, lon, alt, label), ``legend``.
    """
    alts = mission.altitudes
    n = len(mission.route)
    waypoints = []
    for k, ((lon, lat), alt) in enumerate(zip(mission.route, alts, strict=True)):
        if k == 0:
            label = f"start: take-off to {alt:g} m"
        elif k == n - 1:
            label = f"goal: {alt:g} m, then {mission.end.value}"
        else:
            label = f"waypoint {k}: {alt:g} m"
        waypoints.append({"lat": float(lat), "lon": float(lon), "alt": float(alt),
                          "label": label})
    props = mission.properties
    summary = [mission.name]
    if props.get("length_m") is not None:
        summary.append(f"{props.get('method', 'route')}: {props['length_m'] / 1e3:.2f} km, "
                       f"{n} waypoints")
    if props.get("min_clearance_m") is not None:
        summary.append(f"clearance >= {props['min_clearance_m']:.1f} m")
    heights = (f"altitude {alts.min():g} m" if alts.min() == alts.max()
               else f"altitudes {alts.min():g}-{alts.max():g} m")
    summary.append(f"{heights} above home; end: {mission.end.value}")
    zones = [_zone_data(z) for z in mission.zones]
    legend: dict[str, str] = {}
    for z in zones:
        key = z["restriction"] if z["avoided"] else "ignored"
        legend.setdefault(key, z["colour"])
    return {"title": mission.name, "summary": summary, "zones": zones,
            "route": mission.route[:, ::-1].tolist(), "waypoints": waypoints,
            "legend": [[k, v] for k, v in legend.items()], "labels": n <= _MAX_LABELS}


def _json_for_script(data: Any) -> str:
    # Inside <script> only "</script" and "<!--" matter; escaping every <, > and & is simpler.
    text = json.dumps(data, allow_nan=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


_ERROR_COLLECTOR = """
window.igpathErrors = [];
function igpathReport(message) {
  window.igpathErrors.push(String(message));
  var el = document.getElementById("igpath-errors");
  if (el) { el.textContent = window.igpathErrors.join("\\n"); }
}
window.addEventListener("error", function (e) { igpathReport(e.message || e); });
window.addEventListener("unhandledrejection", function (e) {
  igpathReport("unhandled rejection: " + e.reason);
});
"""

_PAGE_SCRIPT = """
(function () {
  var data = JSON.parse(document.getElementById("igpath-data").textContent);
  function lines(parts) {
    var box = document.createElement("div");
    parts.forEach(function (text, i) {
      var row = document.createElement(i === 0 ? "b" : "div");
      row.textContent = text;
      box.appendChild(row);
    });
    return box;
  }
  var map = L.map("map", {zoomControl: true, zoomSnap: 0.25});
  L.tileLayer("https://tile.openstreetmap.org/{z}/{x}/{y}.png", {
    maxZoom: 19, attribution: "&copy; OpenStreetMap contributors"
  }).addTo(map);
  L.control.scale({imperial: false}).addTo(map);
  // The view first: Leaflet renders vector layers only on a map that has one.
  var bounds = L.latLngBounds(data.route);
  data.zones.forEach(function (zone) {
    if (zone.circle) {
      bounds.extend(L.latLng(zone.circle[0], zone.circle[1]).toBounds(2 * zone.circle[2]));
    } else {
      zone.polygons.forEach(function (rings) { bounds.extend(rings[0]); });
    }
  });
  // Room on the right for the waypoint labels, which are drawn to the right of each point.
  map.fitBounds(bounds, {paddingTopLeft: [40, 40], paddingBottomRight: [170, 40]});
  data.zones.forEach(function (zone, i) {
    var style = {color: zone.colour, fillColor: zone.colour, weight: 2,
                 fillOpacity: zone.avoided ? 0.35 : 0.12, dashArray: zone.avoided ? null : "6 4",
                 className: "igpath-zone igpath-zone-" + i};
    var layer = zone.circle
      ? L.circle([zone.circle[0], zone.circle[1]], Object.assign({radius: zone.circle[2]}, style))
      : L.polygon(zone.polygons, style);
    layer.addTo(map).bindTooltip(lines(zone.tooltip), {sticky: true});
    var el = layer.getElement();
    el.setAttribute("data-name", zone.name);
    el.setAttribute("data-tooltip", zone.tooltip.join(" | "));
  });
  var route = L.polyline(data.route, {color: "#1f4fd1", weight: 4, className: "igpath-route"});
  route.addTo(map).bindTooltip(lines(data.summary), {sticky: true});
  route.getElement().setAttribute("data-waypoints", String(data.route.length));
  // Labels stay on screen unless they would sit on the previous one (then: on hover).
  var lastLabel = null;
  data.waypoints.forEach(function (wp, k) {
    var marker = L.circleMarker([wp.lat, wp.lon], {
      radius: 5, color: "#10307f", weight: 2, fillColor: "#ffffff", fillOpacity: 1,
      className: "igpath-waypoint"});
    var here = map.latLngToContainerPoint([wp.lat, wp.lon]);
    var last = k === data.waypoints.length - 1;
    var permanent = data.labels && (last || lastLabel === null ||
                                    here.distanceTo(lastLabel) >= 60);
    if (permanent) { lastLabel = here; }
    marker.addTo(map).bindTooltip(wp.label, {permanent: permanent, direction: "right",
                                             className: "igpath-label"});
    marker.getElement().setAttribute("data-altitude", String(wp.alt));
    marker.getElement().setAttribute("data-label", wp.label);
  });
  var info = L.control({position: "topright"});
  info.onAdd = function () {
    var box = lines(data.summary);
    box.className = "igpath-info";
    data.legend.forEach(function (entry) {
      var row = document.createElement("div");
      var swatch = document.createElement("span");
      swatch.className = "igpath-swatch";
      swatch.style.background = entry[1];
      row.appendChild(swatch);
      row.appendChild(document.createTextNode(entry[0]));
      box.appendChild(row);
    });
    return box;
  };
  info.addTo(map);
  document.documentElement.setAttribute("data-igpath-ready", "1");
})();
"""

_STYLE = """
html, body { height: 100%; margin: 0; }
#map { height: 100%; background: #e9eef2; }
.igpath-info { background: rgba(255,255,255,0.92); padding: 6px 9px; border-radius: 4px;
  font: 12px/1.4 sans-serif; box-shadow: 0 1px 4px rgba(0,0,0,0.3); }
.igpath-swatch { display: inline-block; width: 12px; height: 12px; margin-right: 6px;
  vertical-align: middle; border: 1px solid #333; }
.igpath-label { font: 11px sans-serif; padding: 1px 4px; }
#igpath-errors { display: none; }
"""


def map_html(mission: GeoMission) -> str:
    """Return the map page (HTML5, no external script or style).

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    str
        The page; ``#igpath-errors`` collects any script error (for tests), and the root
        element gets ``data-igpath-ready="1"`` once everything is drawn.
    """
    title = html.escape(mission.name)
    return "\n".join([
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{title}</title>",
        f"<script>{_ERROR_COLLECTOR}</script>",
        f"<style>{_vendor('leaflet.css')}</style>",
        f"<style>{_STYLE}</style>",
        f"<script>{_vendor('leaflet.js')}</script>",
        "</head>",
        "<body>",
        '<div id="map"></div>',
        '<pre id="igpath-errors"></pre>',
        f'<script type="application/json" id="igpath-data">{_json_for_script(map_data(mission))}'
        "</script>",
        f"<script>try {{{_PAGE_SCRIPT}}} catch (e) {{ igpathReport(e && e.stack || e); }}"
        "</script>",
        "</body>",
        "</html>",
        "",
    ])


@register_writer(".html", geographic=True, description="map page (self-contained HTML)")
def write_html_map(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write the map page (see :func:`map_html`)."""
    write_atomic(path, map_html(output.mission(path)))
