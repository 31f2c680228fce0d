"""Progress of a run: flushed printing, the estimated time left, and a clock that says
when the next progress line is due (every ``period`` wall seconds)."""

from __future__ import annotations

import time

__all__ = ["say", "eta_s", "Clock"]


def say(line: str) -> None:
    """The default progress sink: print and flush (progress shows in a log file too)."""
    print(line, flush=True)


def eta_s(wall_s: float, fraction: float) -> float:
    """Wall seconds left [s] when ``fraction`` (0..1, clipped) of the run took
    ``wall_s`` seconds, at the same rate; NaN before anything is done."""
    f = min(max(float(fraction), 0.0), 1.0)
    return wall_s * (1.0 - f) / f if f > 0 else float("nan")


class Clock:
    """Wall time of a run and the period of its progress lines.

    ``wall0`` is when the run started (``time.time()``), ``period`` the wall seconds
    between progress lines [s]."""

    def __init__(self, period: float):
        self.period = float(period)
        self.restart()

    def restart(self) -> None:
        """Start the wall time (and the period of the next line) now."""
        self.wall0 = self.last_line = time.time()

    def wall_s(self) -> float:
        """Wall seconds since the start [s]."""
        return time.time() - self.wall0

    def due(self, now: float | None = None) -> bool:
        """True (once per period) when the next progress line is due."""
        now = time.time() if now is None else now
        if now - self.last_line >= self.period:
            self.last_line = now
            return True
        return False
