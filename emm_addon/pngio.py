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


def png_size(path: Path) -> tuple[int, int] | None:
    """(width, height) from a PNG file's header, or None if it is not a readable PNG."""
    try:
        with open(path, "rb") as f:
            head = f.read(24)
    except OSError:
        return None
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    """sRGB transfer function, so colours survive the PNG's 8-bit sRGB encoding."""
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


# How the 3-D frames' colours are encoded: the PNG's colour space (its image's, so that
# Blender decodes it into the working space), the primaries the colours are turned into
# (a mathutils.Color method from scene linear) and the transfer curve.
SRGB = "sRGB"
WIDE = "Rec.2020"  # 2.4 exponent, BT.2020 primaries (5.0's configuration)
_PRIMARIES = {
    SRGB: "from_scene_linear_to_rec709_linear",
    WIDE: "from_scene_linear_to_rec2020_linear",
}


def _matrix(encoding: str) -> np.ndarray:
    """Scene linear -> the encoding's linear primaries, as a matrix for row vectors."""
    # The change is linear, so three basis colours give its matrix.
    convert = _PRIMARIES[encoding]
    return np.array([getattr(mathutils.Color(e), convert)() for e in np.eye(3)])


def frame_encoding() -> str:
    """The colour space 3-D frames are written in: sRGB, or Rec.2020 where the file works
    in a wider space than Rec.709 (5.0's ACEScg or Rec.2020) and Blender has one."""
    # Titles' colours are read in the working space; in sRGB a saturated ACEScg colour
    # (or a mid blue: ACEScg (0.1, 0.3, 0.6) has red -0.07 in Rec.709) would clip and the
    # plane would pop in another colour at both ends.
    if np.allclose(_matrix(SRGB), np.eye(3), atol=1e-4):
        return SRGB
    if not hasattr(mathutils.Color, _PRIMARIES[WIDE]):
        return SRGB  # 4.2 with a wide scene_linear: clipped to Rec.709
    items = bpy.types.ColorManagedInputColorspaceSettings.bl_rna.properties["name"].enum_items
    return WIDE if WIDE in items else SRGB


def encode_colors(colors: np.ndarray, encoding: str) -> np.ndarray:
    """Scene-linear colours as linear values in the encoding's primaries (clipped later)."""
    return np.asarray(colors, np.float64) @ _matrix(encoding)


def _transfer(c: np.ndarray, encoding: str) -> np.ndarray:
    """The encoding's transfer curve of linear values."""
    if encoding == WIDE:
        return np.power(np.clip(c, 0.0, 1.0), 1 / 2.4)
    return linear_to_srgb(c)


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

    def __init__(self, width: int, height: int, encoding: str = SRGB) -> None:
        self.image = bpy.data.images.new("EMM frame writer", width, height, alpha=True)
        self.image.file_format = "PNG"
        self.buffer = np.empty((height, width, 4), np.float32)
        self.encoding = encoding

    def write(self, path: Path, coverage: np.ndarray, color_linear: np.ndarray) -> None:
        """Save one frame: colour everywhere (no dark fringe when filtered), alpha = coverage.

        color_linear: (3,) one colour, or (H, W, 3) a colour per pixel, row 0 on top.
        """
        color = np.asarray(color_linear)
        if color.ndim == 3:
            self.buffer[..., :3] = linear_to_srgb_table(color[::-1])
        else:
            self.buffer[..., :3] = _transfer(color.astype(np.float64)[:3], self.encoding)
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
