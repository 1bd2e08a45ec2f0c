"""A progress bar for batches: rows done, rate and time left, on a terminal only."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["BatchProgress"]


class BatchProgress:
    """One redrawn line on stderr while a batch runs; nothing when stderr is not a terminal.

    Parameters
    ----------
    total : int
        Rows the batch will write.
    stream : file, optional
        Where to draw (default ``sys.stderr``).
    enabled : bool, optional
        Force drawing on or off (default: only when ``stream`` is a terminal).
    interval : float
        Seconds between redraws.
    """

    def __init__(self, total: int, stream: TextIO | None = None, enabled: bool | None = None,
                 interval: float = 0.2) -> None:
        self.total = max(int(total), 0)
        self.stream = stream if stream is not None else sys.stderr
        if enabled is None:
            enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = enabled
        self.interval = interval
        self.done = 0
        self._t0 = time.perf_counter()
        self._drawn = -float("inf")

    def line(self) -> str:
        """Return the bar's text as it stands."""
        elapsed = max(time.perf_counter() - self._t0, 1e-9)
        rate = self.done / elapsed
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        frac = self.done / self.total if self.total else 1.0
        filled = int(round(min(frac, 1.0) * 24))
        eta = f"~{_duration(left)} left" if self.done < self.total else f"{_duration(elapsed)}"
        return (f"[{'#' * filled}{'.' * (24 - filled)}] {self.done:,}/{self.total:,} rows  "
                f"{rate:,.0f} rows/s  {eta}")

    def update(self, rows: int) -> None:
        """Count ``rows`` more rows done and redraw (at most every ``interval`` seconds)."""
        self.done += rows
        if not self.enabled:
            return
        now = time.perf_counter()
        if now - self._drawn >= self.interval or self.done >= self.total:
            self._drawn = now
            self.stream.write("\r" + self.line().ljust(78))
            self.stream.flush()

    def close(self) -> None:
        """End the bar's line."""
        if self.enabled and self.done:
            self.stream.write("\r" + self.line().ljust(78) + "\n")
            self.stream.flush()


def _duration(seconds: float) -> str:
    if seconds != seconds or seconds == float("inf"):
        return "?"
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    minutes, s = divmod(seconds, 60)
    if minutes < 60:
        return f"{minutes} min {s:02d} s"
    hours, m = divmod(minutes, 60)
    return f"{hours} h {m:02d} min"
