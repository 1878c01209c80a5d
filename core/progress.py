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
    """Calls the user's progress callback and turns a False answer into CancelledError.

    The fractions reported never go down: a stage run again (the pipeline's fallback to
    the density blend) reports the highest fraction so far until it passes it.
    """

    def __init__(self, callback: Callable[[float], bool | None] | None) -> None:
        self.callback = callback
        self.highest = 0.0

    def __call__(self, fraction: float) -> None:
        self.highest = max(self.highest, min(1.0, fraction))
        if self.callback is not None and self.callback(self.highest) is False:
            raise CancelledError("the morph was cancelled")


class Stopwatch:
    """Seconds per stage: each `lap(name)` adds the time since the previous lap."""

    def __init__(self) -> None:
        self.start = self.last = time.perf_counter()
        self.timings: dict[str, float] = {}

    def lap(self, stage: str) -> None:
        """Add the time since the previous lap to `stage` (a stage may run twice)."""
        now = time.perf_counter()
        self.timings[stage] = self.timings.get(stage, 0.0) + now - self.last
        self.last = now

    def total(self) -> dict[str, float]:
        """The laps and their sum (from the start)."""
        self.timings["total"] = time.perf_counter() - self.start
        return self.timings
