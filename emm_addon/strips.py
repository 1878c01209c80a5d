"""Sequencer strips as silhouettes: render one strip alone, RGBA, and take its alpha.

Rendering through Blender's own sequencer is what makes every input agree with the final
cut: a text strip's font, size, wrap and alignment, an image's transform and crop, a
scene strip's camera all come out exactly as the editor shows them.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import bpy
import numpy as np

from . import compat
from .transition import InputError

SUPPORTED = ("TEXT", "IMAGE", "MOVIE", "SCENE", "COLOR")
# Inputs that can only be used when they carry transparency (else they render as a box).
NEEDS_ALPHA = ("IMAGE", "MOVIE", "SCENE")


@dataclass
class Silhouette:
    """One strip at one frame: its coverage and its colour."""

    mask: np.ndarray  # bool (H, W), row 0 on top
    color: np.ndarray  # (3,) linear RGB


def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    """Inverse sRGB transfer function (the sequencer's colours are sRGB-encoded)."""
    c = np.clip(np.asarray(c, np.float64), 0.0, 1.0)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def check_input(strip, role: str) -> None:
    """Raise InputError for a strip that cannot be morphed, before anything is rendered."""
    kind = strip.type
    if kind not in SUPPORTED:
        article = "an" if kind[0] in "AEIOU" else "a"
        raise InputError(
            f"the {role} strip {strip.name!r} is {article} {kind.lower()} strip; the morph takes "
            f"text, image, movie, scene and color strips"
        )
    if kind == "TEXT" and not strip.text.strip():
        raise InputError(f"the {role} text strip {strip.name!r} is empty; type some text into it")
    if kind == "SCENE" and strip.scene is None:
        raise InputError(f"the {role} scene strip {strip.name!r} shows no scene; pick one")
    if kind == "IMAGE":
        _check_image_alpha(strip, role)


def _check_image_alpha(strip, role: str) -> None:
    """An image strip's first file must have an alpha channel (32 or 64 bits per pixel)."""
    path = bpy.path.abspath(strip.directory + strip.elements[0].filename)
    if not os.path.isfile(path):
        raise InputError(f"the {role} image strip {strip.name!r} shows a missing file {path!r}")
    img = bpy.data.images.load(path, check_existing=False)
    try:
        depth = img.depth
    finally:
        bpy.data.images.remove(img)
    # Bits per pixel: grey, RGB, 16-bit RGB, float RGB have no alpha plane.
    if depth in (8, 24, 48, 96):
        raise InputError(
            f"the {role} image strip {strip.name!r} has no alpha channel, so it has no shape "
            f"to morph; use a PNG or EXR with transparency"
        )


class _Solo:
    """Render settings and strip states changed for one solo render, and put back after."""

    def __init__(self, scene, strip) -> None:
        self.scene = scene
        self.strip = strip
        self.saved: list[tuple[object, str, object]] = []
        r = scene.render
        im = r.image_settings
        # The output may be a movie; 5.0 only offers PNG once the media type is an image.
        self.format = (getattr(im, "media_type", None), im.file_format)
        # Switching the format away and back resets the movie codec (4.2): keep them all.
        self.movie = {
            p.identifier: getattr(r.ffmpeg, p.identifier)
            for p in r.ffmpeg.bl_rna.properties
            if not p.is_readonly and p.type in {"BOOLEAN", "INT", "FLOAT", "ENUM", "STRING"}
        }

    def set(self, owner, attr: str, value) -> None:
        self.saved.append((owner, attr, getattr(owner, attr)))
        setattr(owner, attr, value)

    def __enter__(self) -> _Solo:
        try:
            self._solo()
        except BaseException:
            self.__exit__()  # put back what was changed before the failure
            raise
        return self

    def _solo(self) -> None:
        scene, strip = self.scene, self.strip
        r = scene.render
        im = r.image_settings
        if self.format[0] is not None:
            im.media_type = "IMAGE"
        im.file_format = "PNG"
        self.set(r, "use_sequencer", True)
        self.set(r, "resolution_percentage", 100)
        self.set(r, "use_border", False)
        self.set(r, "use_stamp", False)  # burnt-in metadata would become part of the shape
        self.set(r, "dither_intensity", 0.0)
        self.set(r.image_settings, "color_mode", "RGBA")
        self.set(r.image_settings, "color_depth", "8")
        self.set(r, "filepath", r.filepath)
        # Colours come out as the sequencer holds them (sRGB), not through a look.
        vs = scene.view_settings
        self.set(vs, "view_transform", "Standard")
        self.set(vs, "look", "None")
        self.set(vs, "exposure", 0.0)
        self.set(vs, "gamma", 1.0)
        self.set(vs, "use_curve_mapping", False)
        for other in compat.sequencer_strips(scene):
            if other != strip and not other.mute:
                self.set(other, "mute", True)
        self.set(strip, "mute", False)
        # A muted channel hides its strips as muting them does (channels exist from 3.3 on).
        channels = getattr(scene.sequence_editor, "channels", None)
        if channels is not None and channels[strip.channel].mute:
            self.set(channels[strip.channel], "mute", False)
        # Animated opacity (the morph's own keys on a re-bake, or the user's fades) is
        # switched off for the read: the silhouette is the strip at full strength.
        path = strip.path_from_id("blend_alpha")
        for fc in compat.action_fcurves(scene):
            if fc.data_path == path and not fc.mute:
                self.set(fc, "mute", True)
        self.set(strip, "blend_alpha", 1.0)
        self.set(strip, "blend_type", "ALPHA_OVER")

    def __exit__(self, *exc) -> None:
        im = self.scene.render.image_settings
        media_type, file_format = self.format
        # The format first: colour mode and depth are only valid for their own format.
        if media_type is not None:
            im.media_type = media_type
        im.file_format = file_format
        for key, value in self.movie.items():
            # An option the restored codec does not offer is left as Blender set it.
            with contextlib.suppress(TypeError, ValueError):
                setattr(self.scene.render.ffmpeg, key, value)
        for owner, attr, value in reversed(self.saved):
            setattr(owner, attr, value)


def render_alone(scene, strip, frame: int) -> np.ndarray:
    """RGBA floats (H, W, 4), row 0 on top, of `strip` alone at `frame` (sRGB, straight)."""
    folder = Path(tempfile.mkdtemp(prefix="emm-strip-"))
    path = folder / "solo.png"
    old_frame = scene.frame_current
    try:
        with _Solo(scene, strip):
            scene.render.filepath = str(path)
            scene.frame_set(frame)
            bpy.ops.render.render(write_still=True, scene=scene.name)
        img = bpy.data.images.load(str(path), check_existing=False)
        try:
            img.colorspace_settings.name = "Non-Color"
            w, h = img.size
            px = np.empty(w * h * 4, np.float32)
            img.pixels.foreach_get(px)
        finally:
            bpy.data.images.remove(img)
    finally:
        scene.frame_set(old_frame)
        shutil.rmtree(folder, ignore_errors=True)
    return px.reshape(h, w, 4)[::-1]


def silhouette(scene, strip, frame: int, role: str) -> Silhouette:
    """The strip's shape (alpha > 0.5) at `frame` and its colour; InputError if it has none."""
    rgba = render_alone(scene, strip, frame)
    mask = rgba[..., 3] > 0.5
    h, w = mask.shape
    if not mask.any():
        hint = (
            "give its scene a camera that sees something"
            if strip.type == "SCENE"
            else "move it into the frame or make it larger"
        )
        raise InputError(
            f"the {role} strip {strip.name!r} shows nothing opaque at frame {frame} at "
            f"{w}x{h}; {hint}"
        )
    if strip.type in NEEDS_ALPHA and _is_box(mask):
        hint = (
            "render that scene with Film > Transparent"
            if strip.type == "SCENE"
            else "use footage with an alpha channel"
        )
        raise InputError(
            f"the {role} strip {strip.name!r} renders as a solid rectangle: it has no "
            f"transparency, so it has no shape to morph; {hint}"
        )
    if strip.type in ("TEXT", "COLOR"):
        color = srgb_to_linear(np.asarray(strip.color[:3]))
    else:
        weight = rgba[..., 3] * mask
        mean = (rgba[..., :3] * weight[..., None]).sum(axis=(0, 1)) / weight.sum()
        color = srgb_to_linear(mean)
    return Silhouette(mask=mask, color=color)


def _is_box(mask: np.ndarray) -> bool:
    """True when the mask is one filled axis-aligned rectangle (an opaque frame)."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    box = (rows[-1] - rows[0] + 1) * (cols[-1] - cols[0] + 1)
    return int(mask.sum()) == int(box)
