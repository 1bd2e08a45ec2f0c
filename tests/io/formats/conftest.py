"""Real clients for the mission files: MAVSDK (its MissionRaw importers) behind a fake autopilot.

MAVSDK needs a System to build its MissionRaw plugin, and a System appears when an autopilot
sends heartbeats: :class:`_mission_clients.FakeAutopilot` is one on loopback. Every wait is
bounded and everything is torn down at the end of the session.
"""

from __future__ import annotations

import pytest
from _mission_clients import EXAMPLE, WAIT_S, FakeAutopilot


@pytest.fixture(scope="session")
def mission_raw():
    """A MAVSDK MissionRaw plugin connected to the fake autopilot on loopback."""
    mavsdk = pytest.importorskip("mavsdk")
    from mavsdk.plugins.mission_raw import MissionRaw

    autopilot = FakeAutopilot().start()
    config = mavsdk.Configuration.create_with_component_type(mavsdk.ComponentType.GROUND_STATION)
    sdk = mavsdk.Mavsdk(config)
    try:
        result = sdk.add_any_connection(f"udpout://127.0.0.1:{autopilot.port}")
        assert result == mavsdk.ConnectionResult.SUCCESS, result
        system = sdk.first_autopilot(WAIT_S)
        assert system is not None, "MAVSDK saw no autopilot on loopback within 10 s"
        yield MissionRaw(system)
    finally:
        sdk.destroy()
        config.destroy()
        autopilot.stop()


@pytest.fixture(scope="session")
def planned():
    """The README's example planned with a 30 m clearance: (scenario, GeoPlanResult)."""
    from igpath.io.geoenv import GeoEnvironment
    from igpath.io.geojson import read_geojson

    sc = read_geojson(EXAMPLE)
    # The paper's planner and model: four waypoints far apart (every one labelled on the map);
    # the default exact shapes round corners by several waypoints a few metres apart.
    res = GeoEnvironment(sc, 30.0).plan("igp", model="hull")
    assert res.success
    return sc, res


