"""Progress reports, cancellation and stage timings of a morph."""

from __future__ import annotations

import time
from collections.abc import Callable

# Fraction of the work done at the end of each stage, for progress reports. The canvas
# frames are made afterwards, one at a time, by whoever writes them.
STAGES = {"fcm": 0.13, "flows": 0.2, "transport": 0.47, "pacing": 0.73, "denoise": 1.0}


class CancelledError(Exception):
    """The morph was stopped by its progress callback (the one cancellation error of core)."""


class Progress:
    """Calls the user's progress callback and turns a False answer into CancelledError."""

    def __init__(self, callback: Callable[[float], bool | None] | None) -> None:
        self.callback = callback

    def __call__(self, fraction: float) -> None:
        if self.callback is not None and self.callback(min(1.0, fraction)) is False:
            raise CancelledError("the morph was cancelled")


class Stopwatch:
    """Seconds per stage: each `lap(name)` books the time since the previous lap."""

    def __init__(self) -> None:
        self.start = self.last = time.perf_counter()
        self.timings: dict[str, float] = {}

    def lap(self, stage: str) -> None:
        """Book the time since the previous lap under `stage`."""
        now = time.perf_counter()
        self.timings[stage] = now - self.last
        self.last = now

    def total(self) -> dict[str, float]:
        """The laps and their sum (from the start)."""
        self.timings["total"] = time.perf_counter() - self.start
        return self.timings
