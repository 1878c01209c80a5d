"""Dev-side imaging: lazy Pillow import, PNG read/write and contact sheets.

Pillow is not part of the Blender extension, so nothing here is imported by the
morph itself; every function that needs Pillow imports it on first use.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .boxes import box_around

# The command line needs Pillow only; the dev tools' text shapes add matplotlib's fonts.
PILLOW_HINT = "needs Pillow: pip install pillow (or run `make setup`)"


def require_pillow():
    """Return the PIL package, or raise an ImportError that says how to install it."""
    try:
        import PIL.Image
        import PIL.ImageDraw
        import PIL.ImageFont
    except ImportError as err:
        raise ImportError(f"this feature {PILLOW_HINT}") from err
    return PIL


def to_uint8(image: np.ndarray) -> np.ndarray:
    """Return a bool or [0, 1] float image as uint8 0..255 (rounded, clipped)."""
    a = np.asarray(image)
    if a.dtype == np.uint8:
        return a
    if a.dtype == bool:
        return a.astype(np.uint8) * 255
    if a.ndim != 2:
        return _quantised(a)
    # A title fills a small part of its canvas: only the box of non-zero values is
    # converted (the rest is 0 either way), which is most of the cost of writing 4K frames.
    box = box_around([a != 0])
    out = np.zeros(a.shape, np.uint8)
    if box is not None:
        out[box] = _quantised(a[box])
    return out


def _quantised(a: np.ndarray) -> np.ndarray:
    """[0, 1] values as rounded 0..255 uint8 (out-of-range values clipped)."""
    return np.round(np.clip(a.astype(np.float64), 0.0, 1.0) * 255.0).astype(np.uint8)


def save_png(path: str | Path, image: np.ndarray) -> None:
    """Write a 2-D (grey) or H x W x 4 (RGBA) image, bool/float [0, 1]/uint8, as PNG."""
    pil = require_pillow()
    a = to_uint8(image)
    if a.ndim not in (2, 3) or (a.ndim == 3 and a.shape[2] not in (3, 4)):
        raise ValueError(f"cannot write an image of shape {a.shape} as PNG")
    # Pillow infers L, RGB or RGBA from a uint8 array's shape.
    pil.Image.fromarray(np.ascontiguousarray(a)).save(str(path))


def pick_columns(count: int, columns: int) -> np.ndarray:
    """Indices of `columns` frames spread evenly over `count`, always the first and last."""
    if count <= columns:
        return np.arange(count)
    return np.unique(np.round(np.linspace(0, count - 1, columns)).astype(int))


def contact_sheet(
    rows_of_frames: Sequence[np.ndarray],
    labels: Sequence[str],
    *,
    columns: int = 8,
    column_labels: Sequence[str] | None = None,
    title: str = "",
    cell: int | None = None,
) -> np.ndarray:
    """Return a grey uint8 sheet: one row per (T, H, W) stack, `columns` frames picked evenly.

    Frames are bool or float in [0, 1] (white = inside). Each cell is resized (nearest,
    integer steps) to about `cell` pixels; `column_labels` has one entry per frame (e.g.
    its alpha). Labels are drawn with Pillow's default font.
    """
    if len(rows_of_frames) != len(labels):
        raise ValueError(f"{len(rows_of_frames)} rows but {len(labels)} labels")
    if not rows_of_frames:
        raise ValueError("contact_sheet needs at least one row")
    t, h, w = np.asarray(rows_of_frames[0]).shape
    pick = pick_columns(t, columns)
    # Integer up/down sampling keeps single-pixel defects visible on the sheet.
    cell = cell or max(96, min(256, max(h, w)))
    step = max(1, int(np.ceil(max(h, w) / cell)))
    up = max(1, cell // max(h, w)) if step == 1 else 1
    ch, cw = -(-h // step) * up, -(-w // step) * up
    gap, left, top = 4, 96, 16 + (14 if title else 0)
    sheet = np.full(
        (top + len(rows_of_frames) * (ch + gap), left + len(pick) * (cw + gap)), 64, np.uint8
    )
    for r, frames in enumerate(rows_of_frames):
        frames = np.asarray(frames)
        if frames.shape != (t, h, w):
            raise ValueError(f"row {r} has shape {frames.shape}, expected {(t, h, w)}")
        for c, i in enumerate(pick):
            img = to_uint8(frames[i])[::step, ::step]
            img = np.repeat(np.repeat(img, up, axis=0), up, axis=1)
            y, x = top + r * (ch + gap), left + c * (cw + gap)
            sheet[y : y + img.shape[0], x : x + img.shape[1]] = img
    pil = require_pillow()
    im = pil.Image.fromarray(sheet)
    draw = pil.ImageDraw.Draw(im)
    font = pil.ImageFont.load_default()
    if title:
        draw.text((4, 2), title, fill=255, font=font)
    heads = list(column_labels) if column_labels is not None else [f"#{i}" for i in range(t)]
    for c, i in enumerate(pick):
        draw.text((left + c * (cw + gap) + 2, top - 14), heads[i], fill=255, font=font)
    for r, text in enumerate(labels):
        draw.text((4, top + r * (ch + gap) + ch // 2 - 6), text, fill=255, font=font)
    return np.asarray(im, np.uint8).copy()
