"""Headless Chromium for the map tests: dump the DOM or take a screenshot of a local page."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--no-first-run", "--disable-sync",
         # Offline on purpose: the page must draw its zones and route without any tile.
         "--host-resolver-rules=MAP * ~NOTFOUND", "--window-size=1000,700",
         "--virtual-time-budget=5000"]


def chromium() -> str:
    """The browser's path, or skip: .ci/run installs it (``apt-get install chromium``)."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    pytest.skip("chromium is not installed and could not be here (apt-get install chromium; "
                ".ci/run installs it)")


def run(page: Path, profile: Path, *args: str) -> subprocess.CompletedProcess:
    """Run Chromium on ``page`` with a fresh profile folder; bounded to 90 s."""
    cmd = [chromium(), *FLAGS, f"--user-data-dir={profile}", *args, page.resolve().as_uri()]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=90, check=False)


def dump_dom(page: Path, profile: Path) -> str:
    """The page's DOM after its scripts ran."""
    proc = run(page, profile, "--dump-dom")
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout


def screenshot(page: Path, profile: Path, png: Path) -> Path:
    """A 1000×700 screenshot of the page."""
    proc = run(page, profile, f"--screenshot={png}")
    assert proc.returncode == 0 and png.exists(), proc.stderr[-2000:]
    return png
