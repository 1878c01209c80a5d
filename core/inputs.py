"""Validation of user input: every bad value gets a message that says what to do."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

# The largest canvas (pixels per frame times frames) the morph accepts. The frames and
# the labelling take 5 bytes a voxel (the rest of the work runs on the coarser working
# grid), so this keeps a morph near 1 GiB at most: 1920 x 1080 x 64 frames fits.
MAX_VOXELS = 128 * 1024 * 1024
MAX_SIDE = 8192


def as_mask(image: np.ndarray, name: str) -> np.ndarray:
    """Return a boolean silhouette from a bool, 0/1, 0..1 float or 0..255 uint8 array."""
    a = np.asarray(image)
    if a.dtype == object or not (np.issubdtype(a.dtype, np.number) or a.dtype == bool):
        raise TypeError(f"{name} must be a numeric or boolean array, got dtype {a.dtype}")
    if a.ndim != 2:
        raise ValueError(f"{name} must be a 2-D array (H, W), got shape {a.shape}")
    if a.shape[0] < 2 or a.shape[1] < 2:
        raise ValueError(f"{name} is {a.shape[0]}x{a.shape[1]} pixels; it needs at least 2x2")
    if max(a.shape) > MAX_SIDE:
        raise ValueError(
            f"{name} is {a.shape[1]}x{a.shape[0]} pixels; the largest side allowed "
            f"is {MAX_SIDE}: downscale the silhouettes first"
        )
    if a.dtype == bool:
        mask = a
    else:
        if np.issubdtype(a.dtype, np.floating) and not np.isfinite(a).all():
            raise ValueError(f"{name} contains NaN or infinite values")
        if a.min() < 0:
            raise ValueError(f"{name} has negative values; expected 0/1, 0..1 or 0..255")
        # 0..255 images are thresholded at the middle grey, 0..1 images at 0.5.
        threshold = 127.5 if a.max() > 1 else 0.5
        mask = a > threshold
    if not mask.any():
        raise ValueError(f"{name} is empty (no pixel inside the shape): nothing to morph")
    return np.ascontiguousarray(mask)


def as_alphas(frames: int | Sequence[float] | np.ndarray) -> np.ndarray:
    """Return the transition values: `frames` evenly spaced in [0, 1], or the given ones."""
    if isinstance(frames, bool):
        raise TypeError("frames must be an int or a sequence of alpha values, not a bool")
    if isinstance(frames, int | np.integer):
        if frames < 2:
            raise ValueError(f"frames must be at least 2 (the two end frames), got {frames}")
        return np.linspace(0.0, 1.0, int(frames))
    try:
        alphas = np.asarray(frames, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError("frames must be an int or a 1-D sequence of alpha values") from None
    if alphas.ndim != 1 or alphas.size < 1:
        raise ValueError(
            f"frames as alpha values must be a non-empty 1-D sequence, got shape {alphas.shape}"
        )
    if not np.isfinite(alphas).all():
        raise ValueError("frames contains NaN or infinite alpha values")
    if alphas.min() < 0.0 or alphas.max() > 1.0:
        raise ValueError(f"alpha values must lie in [0, 1], got {alphas.min():g}..{alphas.max():g}")
    return alphas


def check_pair(source: np.ndarray, target: np.ndarray, alphas: np.ndarray) -> None:
    """Raise if the two masks cannot be morphed on one canvas within the memory budget."""
    if source.shape != target.shape:
        raise ValueError(
            f"source and target must have the same shape, got {source.shape} "
            f"and {target.shape}: rasterize both onto one canvas"
        )
    voxels = source.size * len(alphas)
    if voxels > MAX_VOXELS:
        h, w = source.shape
        raise ValueError(
            f"{w}x{h} pixels x {len(alphas)} frames = {voxels / 2**20:.0f} M voxels is more "
            f"than the {MAX_VOXELS // 2**20} M allowed (e.g. 1920x1080 x 64 frames): "
            f"use fewer frames or a smaller canvas"
        )


def check_count(value: int, name: str, low: int, high: int | None = None) -> int:
    """Return `value` as an int if low <= value (<= high), else raise with the range."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TypeError(f"{name} must be an int, got {type(value).__name__}")
    if value < low or (high is not None and value > high):
        rng = f">= {low}" if high is None else f"between {low} and {high}"
        raise ValueError(f"{name} must be {rng}, got {value}")
    return int(value)


def check_real(
    value: float, name: str, low: float, high: float | None = None, low_open: bool = False
) -> float:
    """Return `value` as a float if it lies in range, else raise with the range."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number, got {type(value).__name__}") from None
    too_low = v < low or (low_open and v == low)
    bad = not np.isfinite(v) or too_low or (high is not None and v > high)
    if bad:
        lo = f"> {low:g}" if low_open else f">= {low:g}"
        rng = lo if high is None else f"{lo} and <= {high:g}"
        raise ValueError(f"{name} must be {rng}, got {value!r}")
    return v
