"""Validation of user input: every bad value gets a message that says what to do."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

# The largest working grid (working pixels per frame times frames) a morph accepts. The
# cut and pacing take about 24 bytes a working voxel, so this keeps a morph near 1.5 GiB;
# canvas frames are made one at a time from it, so the canvas itself has no cap.
MAX_WORK_VOXELS = 64 * 1024 * 1024
# The largest canvas of sdf_morph, which keeps the whole (T, H, W) stack at 5 bytes a voxel.
MAX_VOXELS = 128 * 1024 * 1024
MAX_SIDE = 8192


def _array(image: np.ndarray, name: str) -> np.ndarray:
    """`image` as a 2-D numeric or boolean array; raises naming `name` if it is not one."""
    a = np.asarray(image)
    if a.dtype == object or not (np.issubdtype(a.dtype, np.number) or a.dtype == bool):
        raise TypeError(f"{name} must be a numeric or boolean array, got dtype {a.dtype}")
    if np.iscomplexobj(a):
        raise TypeError(f"{name} must be a real array, got dtype {a.dtype}: pass its .real")
    if a.ndim != 2:
        hint = ""
        if a.ndim == 3 and a.shape[2] in (1, 3, 4):
            alpha = " or the alpha, image[..., 3]" if a.shape[2] == 4 else ""
            hint = f": pass one channel, e.g. image[..., 0]{alpha}"
        raise ValueError(f"{name} must be a 2-D array (H, W), got shape {a.shape}{hint}")
    return a


def _threshold(a: np.ndarray, name: str) -> np.ndarray:
    """Inside pixels of a checked 2-D array: true, or above half of 1 (0..1) or of 255."""
    if a.dtype == bool:
        return a
    if np.issubdtype(a.dtype, np.floating) and not np.isfinite(a).all():
        raise ValueError(f"{name} contains NaN or infinite values")
    if a.min() < 0:
        raise ValueError(f"{name} has negative values; expected 0/1, 0..1 or 0..255")
    # 0..255 images are thresholded at the middle grey, 0..1 images at 0.5.
    threshold = 127.5 if a.max() > 1 else 0.5
    return a > threshold


def inside(image: np.ndarray, name: str = "mask") -> np.ndarray:
    """The inside pixels (bool H x W) of a mask, by the same rule as `as_mask`; may be empty."""
    return _threshold(_array(image, name), name)


def as_mask(image: np.ndarray, name: str, max_side: int | None = MAX_SIDE) -> np.ndarray:
    """Return a boolean silhouette from a bool, 0/1, 0..1 float or 0..255 uint8 array.

    max_side: the longest side accepted (None: any).
    """
    a = _array(image, name)
    if a.shape[0] < 2 or a.shape[1] < 2:
        raise ValueError(f"{name} is {a.shape[0]}x{a.shape[1]} pixels; it needs at least 2x2")
    if max_side is not None and max(a.shape) > max_side:
        raise ValueError(
            f"{name} is {a.shape[1]}x{a.shape[0]} pixels; the largest side allowed "
            f"is {max_side}: downscale the silhouettes first"
        )
    mask = _threshold(a, name)
    if not mask.any():
        raise ValueError(f"{name} is empty (no pixel inside the shape){_why_empty(a)}")
    # A bool mask is the caller's own array: a result keeps it (its end frames are made
    # from it on demand), so a buffer reused for the next image must not change them.
    return np.array(mask, order="C", copy=True) if mask is a else np.ascontiguousarray(mask)


def _why_empty(a: np.ndarray) -> str:
    """The end of the empty-mask message: why values that are there fell outside."""
    top = float(a.max())
    if a.dtype == bool or top == 0:
        return ": nothing to morph"
    if top <= 1:
        return f": its largest value is {top:g}; 0..1 masks are inside above 0.5"
    why = f": its largest value is {top:g}, so it is read as 0..255, inside above 127.5"
    # Cubic resampling of a 0..1 mask overshoots 1 a little.
    return why + ("; clip a 0..1 mask to [0, 1] first" if top < 2 else "")


def as_alphas(frames: int | Sequence[float] | np.ndarray) -> np.ndarray:
    """Return the transition values: `frames` evenly spaced in [0, 1], or the given ones."""
    if isinstance(frames, bool):
        raise TypeError("frames must be an int or a sequence of alpha values, not a bool")
    if isinstance(frames, int | np.integer):
        if frames < 2:
            raise ValueError(f"frames must be at least 2 (the two end frames), got {frames}")
        return np.linspace(0.0, 1.0, int(frames))
    if hasattr(frames, "__next__"):
        # A generator or an iterator (alphas made on the fly): read it once, as a list.
        frames = list(frames)
    if np.ndim(frames) == 0:
        # A count computed as fps * seconds is a float: say so, not "shape ()".
        hint = ": pass int(frames)" if isinstance(frames, float | np.floating) else ""
        raise TypeError(
            f"frames must be an int (the number of frames) or a 1-D sequence of alpha "
            f"values, got {type(frames).__name__} {frames!r}{hint}"
        )
    try:
        # A copy: the result reports these, and the caller may reuse the array.
        alphas = np.array(frames, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError("frames must be an int or a 1-D sequence of alpha values") from None
    if alphas.ndim != 1 or alphas.size < 1:
        raise ValueError(
            f"frames as alpha values must be a non-empty 1-D sequence, got shape {alphas.shape}"
        )
    if not np.isfinite(alphas).all():
        raise ValueError("frames contains NaN or infinite alpha values")
    if alphas.min() < 0.0 or alphas.max() > 1.0:
        raise ValueError(
            f"frames as alpha values must lie in [0, 1], got {alphas.min():g}..{alphas.max():g}"
        )
    return alphas


def check_pair(source: np.ndarray, target: np.ndarray) -> None:
    """Raise if the two masks are not on one canvas."""
    if source.shape != target.shape:
        raise ValueError(
            f"source and target must have the same shape, got {source.shape} "
            f"and {target.shape}: rasterize both onto one canvas"
        )


def check_canvas(shape: tuple[int, int], frames: int) -> None:
    """Raise if a whole (frames, H, W) stack at canvas size is beyond the memory budget."""
    voxels = shape[0] * shape[1] * frames
    if voxels > MAX_VOXELS:
        h, w = shape
        raise ValueError(
            f"{w}x{h} pixels x {frames} frames = {voxels / 2**20:.0f} M voxels is more "
            f"than the {MAX_VOXELS // 2**20} M allowed (e.g. 1920x1080 x 64 frames): "
            f"use fewer frames or a smaller canvas"
        )


def check_work_grid(shape: tuple[int, int], factor: int, frames: int) -> None:
    """Raise if the working grid (`shape` blocks of factor² pixels) x frames is too large."""
    voxels = -(-shape[0] // factor) * -(-shape[1] // factor) * frames
    if voxels > MAX_WORK_VOXELS:
        raise ValueError(
            f"the working grid of {voxels / 2**20:.0f} M voxels ({frames} frames) is more "
            f"than the {MAX_WORK_VOXELS // 2**20} M allowed: use fewer frames or fewer clusters "
            f"(the grid is about 6 pixels per cluster spacing)"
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
    value: float,
    name: str,
    low: float,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Return `value` as a float if it lies in range, else raise with the range."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number, got {type(value).__name__}") from None
    too_low = v < low or (low_open and v == low)
    too_high = high is not None and (v > high or (high_open and v == high))
    if not np.isfinite(v) or too_low or too_high:
        lo = f"> {low:g}" if low_open else f">= {low:g}"
        rng = lo if high is None else f"{lo} and {'<' if high_open else '<='} {high:g}"
        raise ValueError(f"{name} must be {rng}, got {value!r}")
    return v


def check_settings(
    clusters: int,
    fuzziness: float,
    nor_weight: float,
    smoothness: float,
    blur: float,
    min_feature: float,
    neighbours: int,
    seed: int,
    pacing: str,
    pacings: Sequence[str],
    transport: str,
    transports: Sequence[str],
) -> dict:
    """The morph's numeric settings checked and converted (int/float); raises if one is bad."""
    checked = {
        "clusters": check_count(clusters, "clusters", 1),
        "fuzziness": check_real(fuzziness, "fuzziness", 1.0, low_open=True),
        "nor_weight": check_real(nor_weight, "nor_weight", 0.0),
        "smoothness": check_real(smoothness, "smoothness", 0.0),
        "blur": check_real(blur, "blur", 0.0),
        "min_feature": check_real(min_feature, "min_feature", 0.0, 1.0),
        "neighbours": check_count(neighbours, "neighbours", 1),
        "seed": check_count(seed, "seed", 0),
    }
    if pacing not in pacings:
        raise ValueError(f"pacing must be one of {', '.join(map(repr, pacings))}, got {pacing!r}")
    if transport not in transports:
        raise ValueError(
            f"transport must be one of {', '.join(map(repr, transports))}, got {transport!r}"
        )
    return checked


def check_flag(value: object, name: str) -> bool:
    """A True/False setting checked: a string or None there is a mistake, not a truthy value."""
    if not isinstance(value, bool | np.bool_):
        raise TypeError(f"{name} must be True or False, got {type(value).__name__} {value!r}")
    return bool(value)


def check_clusters(clusters: int, source: np.ndarray, target: np.ndarray) -> None:
    """Raise if there are more clusters than pixels in the smaller shape."""
    fewest = min(int(source.sum()), int(target.sum()))
    if clusters > fewest:
        raise ValueError(
            f"clusters={clusters} is more than the {fewest} pixels of the smaller "
            f"shape: use at most {fewest} clusters or a larger canvas"
        )
