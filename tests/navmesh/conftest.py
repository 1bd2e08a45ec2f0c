"""Fixtures of the navigation mesh's tests."""

from __future__ import annotations

import pytest

from igpath.navmesh import strips


class _Cuts(list):
    """The cuts stitched so far (a short repr in hypothesis' reports)."""

    def __repr__(self) -> str:
        return f"<{len(self)} cuts>"


@pytest.fixture
def split(monkeypatch):
    """Force the split on every map, and count the stitches that happened."""
    monkeypatch.setattr(strips, "SPLIT_MIN_POINTS", 0)
    done = _Cuts()
    real = strips.stitch

    def counted(*args):
        out = real(*args)
        done.append(args[2][0])
        return out

    monkeypatch.setattr(strips, "stitch", counted)
    return done
