"""Helpers for the mission-file tests: a fake autopilot for MAVSDK, item comparisons.

MAVSDK needs a System to build its MissionRaw plugin, and a System appears when an autopilot
sends heartbeats. The fake autopilot is a pymavlink MAVLink 2 encoder on a loopback UDP socket
(a PX4 quadrotor): it learns MAVSDK's address from MAVSDK's own heartbeats and answers with
its own (after each packet, at least every 100 ms), in a thread. Every wait is bounded and
everything is torn down at the end.
"""

from __future__ import annotations

import socket
import threading
from pathlib import Path

import pytest

WAIT_S = 10.0


class FakeAutopilot:
    """Heartbeats of a PX4 quadrotor (system 1, component 1) to whoever talks to it."""

    def __init__(self) -> None:
        from pymavlink.dialects.v20 import common as mavlink2

        self._mavlink2 = mavlink2
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.1)
        self.port = self.sock.getsockname()[1]
        self._mav = mavlink2.MAVLink(None, srcSystem=1, srcComponent=1)
        self._peer: tuple[str, int] | None = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="fake-px4", daemon=True)

    def start(self) -> FakeAutopilot:
        self._thread.start()
        return self

    def _run(self) -> None:
        m = self._mavlink2
        while not self._stop.is_set():
            try:
                _, peer = self.sock.recvfrom(4096)
                self._peer = peer
            except (TimeoutError, OSError):
                pass
            if self._peer is not None:
                beat = self._mav.heartbeat_encode(m.MAV_TYPE_QUADROTOR, m.MAV_AUTOPILOT_PX4, 0,
                                                  0, m.MAV_STATE_STANDBY).pack(self._mav)
                assert beat[0] == 0xFD  # a MAVLink 2 frame
                try:
                    self.sock.sendto(beat, self._peer)
                except OSError:
                    pass

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=WAIT_S)
        self.sock.close()


EXAMPLE = Path(__file__).parents[3] / "examples" / "heathrow-illustrative.geojson"


def as_output(mission):
    """A PlanOutput holding only the mission (what the mission writers read)."""
    import numpy as np

    from igpath.io.results import PlanOutput

    return PlanOutput([], [], np.zeros(2), [], geo=mission)


def expected_items(mission):
    """igpath's mission items as MAVLink MISSION_ITEM_INT fields (x, y in degE7)."""
    from igpath.io.mission import mission_items

    rows = []
    for item in mission_items(mission):
        p = item.params
        rows.append({"command": item.command, "frame": item.frame, "params": p[:4],
                     "x": round(p[4] * 1e7), "y": round(p[5] * 1e7), "z": p[6]})
    return rows


def imported_items(items):
    """MAVSDK's MissionItem objects in the same form."""
    return [{"command": i.command, "frame": i.frame,
             "params": (i.param1, i.param2, i.param3, i.param4), "x": i.x, "y": i.y, "z": i.z}
            for i in items]


def assert_same_items(got, want):
    """Compare item by item: commands, frames and positions exactly, params as float32."""
    import math

    assert [g["command"] for g in got] == [w["command"] for w in want]
    for k, (g, w) in enumerate(zip(got, want, strict=True)):
        assert (g["frame"], g["x"], g["y"]) == (w["frame"], w["x"], w["y"]), k
        assert g["z"] == pytest.approx(w["z"], rel=1e-6, abs=1e-4), k
        for a, b in zip(g["params"], w["params"], strict=True):
            assert (math.isnan(a) and math.isnan(b)) or a == pytest.approx(b, rel=1e-6), k
