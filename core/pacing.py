"""Pacing: the transport time of each frame, so the outline moves by about equal steps."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

PACINGS = ("even", "linear")
# Even pacing changes the speed along the flows by at most PACING_RANGE either way, and
# keeps the first cut where no frame would move by more than PACING_MIN_SHIFT.
PACING_RANGE = 4.0
PACING_MIN_SHIFT = 0.002


def outline_length(masks: np.ndarray) -> np.ndarray:
    """Length of each frame's outline, counted in pixel edges between inside and outside."""
    return (masks[:, 1:] != masks[:, :-1]).sum(axis=(1, 2)) + (
        masks[:, :, 1:] != masks[:, :, :-1]
    ).sum(axis=(1, 2))


def even_times(labels: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Transport times at which the outline of a first cut moves at an even speed.

    Transport moves mass at constant speed, but the outline does not follow at one:
    where a neck thins and breaks or a hole opens, much changes at once, and the frame
    step across it jumps. How far the outline moves between two frames is the area it
    sweeps over its length; the frames are re-spaced to equal steps of that distance
    between the first and last time, so an event shares its step with less motion.
    A shape that only moves or scales sweeps evenly and keeps its constant speed.
    labels: the first cut, frames in order of `times` (non-decreasing).
    """
    if len(times) < 3 or times[-1] <= times[0]:
        return times
    swept = np.count_nonzero(labels[1:] ^ labels[:-1], axis=(1, 2))
    outline = outline_length(labels)
    moved = swept / np.maximum(0.5 * (outline[1:] + outline[:-1]), 1)
    span = np.diff(times)
    if not moved.any():
        return times
    # Speeds are kept within PACING_RANGE of the mean, so that a still stretch is not
    # skipped and one event does not take every frame.
    mean = moved.sum() / span.sum()
    moved = np.clip(moved, span * mean / PACING_RANGE, span * mean * PACING_RANGE)
    distance = np.r_[0.0, np.cumsum(moved)]
    even = (times - times[0]) / (times[-1] - times[0]) * distance[-1]
    paced = np.interp(even, distance, times)
    paced[[0, -1]] = times[[0, -1]]
    return paced


def pace_evenly(
    volume: np.ndarray,
    times: np.ndarray,
    first_cut: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    remake: Callable[[np.ndarray], np.ndarray],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Even pacing: (times, the blend volume at them, the area aim for the final cut).

    A first, rough cut of `volume` (`first_cut` -> labels, next aim) shows where the
    outline jumps; the frames are then moved along the flows to even it out (`remake`
    makes the volume at new times), keeping the areas of their alphas. The first cut's
    area misses tell the final cut where to aim.
    """
    first, aim = first_cut(volume)
    paced = even_times(first, times)
    if np.max(np.abs(paced - times), initial=0.0) > PACING_MIN_SHIFT:
        return paced, remake(paced), aim
    return times, volume, aim
