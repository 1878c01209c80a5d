"""Write RGBA PNG frames through Blender's own image API (no Pillow inside Blender)."""

from __future__ import annotations

from pathlib import Path

import bpy
import mathutils
import numpy as np

FRAME_PREFIX = "emm_"
FRAME_DIGITS = 4


def frame_name(index: int) -> str:
    """File name of frame `index` (0-based); numbered from 1 as Blender's image sequences expect."""
    return f"{FRAME_PREFIX}{index + 1:0{FRAME_DIGITS}d}.png"


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    """sRGB transfer function, so colours survive the PNG's 8-bit sRGB encoding."""
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def rec709_from_scene_linear(colors: np.ndarray) -> np.ndarray:
    """Colours in the file's scene-linear space (its working space) as linear Rec.709."""
    # The frames are sRGB PNGs, which Blender turns into the working space when it loads
    # them; a title's colour is read in that space, which is not Rec.709 under ACEScg or
    # Rec.2020 (5.0's working space, or an OCIO config's scene_linear role). The change
    # is linear, so three basis colours give its matrix. Colours outside Rec.709 clip.
    basis = np.array([mathutils.Color(e).from_scene_linear_to_rec709_linear() for e in np.eye(3)])
    return np.asarray(colors, np.float64) @ basis


# linear_to_srgb at 16384 steps: a picture's colours (a frame of 4K takes 0.6 s through
# the transfer function, 0.1 s through the table), within a fifth of an 8-bit level.
_STEPS = 16383
_TABLE = linear_to_srgb(np.linspace(0.0, 1.0, _STEPS + 1)).astype(np.float32)


def linear_to_srgb_table(c: np.ndarray) -> np.ndarray:
    """linear_to_srgb of a large array, looked up in a table."""
    index = np.clip(np.asarray(c, np.float32) * _STEPS + 0.5, 0, _STEPS).astype(np.uint16)
    return _TABLE[index]


class FrameWriter:
    """Writes coverage frames as straight-alpha RGBA PNGs, one call per frame."""

    def __init__(self, width: int, height: int) -> None:
        self.image = bpy.data.images.new("EMM frame writer", width, height, alpha=True)
        self.image.file_format = "PNG"
        self.buffer = np.empty((height, width, 4), np.float32)

    def write(self, path: Path, coverage: np.ndarray, color_linear: np.ndarray) -> None:
        """Save one frame: colour everywhere (no dark fringe when filtered), alpha = coverage.

        color_linear: (3,) one colour, or (H, W, 3) a colour per pixel, row 0 on top.
        """
        color = np.asarray(color_linear)
        if color.ndim == 3:
            self.buffer[..., :3] = linear_to_srgb_table(color[::-1])
        else:
            self.buffer[..., :3] = linear_to_srgb(color.astype(np.float64)[:3])
        # Blender's pixel rows start at the bottom; masks start at the top.
        self.buffer[..., 3] = coverage[::-1]
        self.image.pixels.foreach_set(self.buffer.ravel())
        self.image.filepath_raw = str(path)
        try:
            self.image.save()
        except RuntimeError as exc:  # bpy reports I/O failures as RuntimeError
            raise OSError(f"cannot write {path}: {exc}") from None

    def close(self) -> None:
        """Remove the scratch image from the file's data."""
        if self.image is not None:
            bpy.data.images.remove(self.image)
            self.image = None
