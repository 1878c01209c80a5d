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
from scipy import ndimage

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
    # float32 (H, W, 3) linear RGB of a strip of several colours (a text strip's box and
    # text, a logo), each pixel outside the shape the nearest inside one's; None: one colour.
    picture: np.ndarray | None = None
    # The alpha of its most opaque pixels where that is below SOLID (a see-through text):
    # the morph's frames are met at it, as at the strip's opacity. 1.0 otherwise.
    alpha: float = 1.0


# Peak alphas: at least SOLID counts as opaque (8-bit rounding), below MIN_ALPHA as nothing.
SOLID = 0.99
MIN_ALPHA = 0.02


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


def _image_path(strip, frame: int) -> str:
    """The file an image strip shows at `frame` (an image sequence's own frame there)."""
    # Not elements[0]: a sequence may open on a slate, or be trimmed past frames of
    # another kind than the one the morph reads.
    element = strip.strip_elem_from_frame(frame) or strip.elements[0]
    return bpy.path.abspath(strip.directory + element.filename)


def check_image_alpha(strip, role: str, frame: int) -> None:
    """Raise InputError unless the file an image strip shows at `frame` has an alpha
    channel (32 or 64 bits per pixel)."""
    if strip.type != "IMAGE":
        return
    path = _image_path(strip, frame)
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


# Set back first: what the others' valid values depend on (colour depths on the file
# format, looks on the view transform).
RESTORE_FIRST = ("media_type", "file_format", "view_transform", "display_device")
SIMPLE = {"BOOLEAN", "INT", "FLOAT", "ENUM", "STRING"}


def snapshot(struct) -> dict:
    """Every writable plain setting of an RNA struct (render, view settings, ...)."""
    out = {}
    for p in struct.bl_rna.properties:
        if p.is_readonly or p.type not in SIMPLE:
            continue
        value = getattr(struct, p.identifier)
        if isinstance(value, set | str | bool | int | float):
            out[p.identifier] = value
        else:
            out[p.identifier] = tuple(value)
    return out


def restore(struct, saved: dict) -> None:
    """Set back what changed since `snapshot()`, dependencies first."""
    order = sorted(saved, key=lambda k: RESTORE_FIRST.index(k) if k in RESTORE_FIRST else 99)
    now = snapshot(struct)
    for key in order:
        if now.get(key) != saved[key]:
            # An option the restored format does not offer is left as Blender set it.
            with contextlib.suppress(TypeError, ValueError, AttributeError):
                setattr(struct, key, saved[key])


class SceneSettings:
    """Context manager: everything a solo render changes in the scene, put back after.

    All plain settings of the render, its output format (image and movie), the view
    (transform, look, exposure, white balance, curves) and the display are saved whole
    and set back in dependency order; strips, channels and curves muted for the render
    are unmuted again.
    """

    def __init__(self, scene) -> None:
        self.scene = scene
        r = scene.render
        self.structs = [
            r,
            r.image_settings,
            r.ffmpeg,
            scene.view_settings,
            scene.display_settings,
        ]
        self.saved = [snapshot(s) for s in self.structs]
        self.changed: list[tuple[object, str, object]] = []

    def set(self, owner, attr: str, value) -> None:
        """Set `owner.attr` for the render (strips, channels, curves: put back on exit)."""
        self.changed.append((owner, attr, getattr(owner, attr)))
        setattr(owner, attr, value)

    def __enter__(self) -> SceneSettings:
        return self

    def __exit__(self, *exc) -> None:
        for owner, attr, value in reversed(self.changed):
            setattr(owner, attr, value)
        for struct, saved in zip(self.structs, self.saved, strict=True):
            restore(struct, saved)


def _solo(settings: SceneSettings, strip) -> None:
    """Render settings and strip states for rendering `strip` alone, RGBA, as stored."""
    scene = settings.scene
    r = scene.render
    im = r.image_settings
    # The output may be a movie; 5.0 only offers PNG once the media type is an image.
    if hasattr(im, "media_type"):
        im.media_type = "IMAGE"
    im.file_format = "PNG"
    im.color_mode = "RGBA"
    im.color_depth = "8"
    r.use_sequencer = True
    r.resolution_percentage = 100
    r.use_border = False
    r.use_stamp = False  # burnt-in metadata would become part of the shape
    r.dither_intensity = 0.0
    # Stereo 3D would write solo_L.png and solo_R.png instead of the one image read back.
    r.use_multiview = False
    # Colours come out as the sequencer holds them (sRGB), not through a look.
    scene.display_settings.display_device = "sRGB"
    vs = scene.view_settings
    vs.view_transform = "Standard"
    vs.look = "None"
    vs.exposure, vs.gamma = 0.0, 1.0
    vs.use_curve_mapping = False
    if hasattr(vs, "use_white_balance"):
        vs.use_white_balance = False
    # Keyed or driven Mute (a strip's or a channel's) would be applied again by the frame change
    # and bring a background into the shape, or hide the strip itself.
    anim = scene.animation_data
    drivers = list(anim.drivers) if anim is not None else []
    for fc in compat.action_fcurves(scene) + drivers:
        path = fc.data_path
        if path.startswith("sequence_editor.") and path.endswith(".mute") and not fc.mute:
            settings.set(fc, "mute", True)
    for other in compat.sequencer_strips(scene):
        if other != strip and not other.mute:
            settings.set(other, "mute", True)
    settings.set(strip, "mute", False)
    # A muted channel hides its strips as muting them does (channels exist from 3.3 on).
    channels = getattr(scene.sequence_editor, "channels", None)
    if channels is not None and channels[strip.channel].mute:
        settings.set(channels[strip.channel], "mute", False)
    # Animated opacity (the morph's own keys on a re-bake, or the user's fades) is
    # switched off for the read: the silhouette is the strip at full strength.
    path = strip.path_from_id("blend_alpha")
    for fc in compat.action_fcurves(scene):
        if fc.data_path == path and not fc.mute:
            settings.set(fc, "mute", True)
    settings.set(strip, "blend_alpha", 1.0)
    settings.set(strip, "blend_type", "ALPHA_OVER")


def render_alone(scene, strip, frame: int) -> np.ndarray:
    """RGBA floats (H, W, 4), row 0 on top, of `strip` alone at `frame` (sRGB, straight)."""
    folder = Path(tempfile.mkdtemp(prefix="emm-strip-"))
    path = folder / "solo.png"
    old_frame = scene.frame_current
    try:
        with SceneSettings(scene) as settings:
            _solo(settings, strip)
            scene.render.filepath = str(path)
            scene.frame_set(frame)
            if bpy.context.scene == scene:
                bpy.ops.render.render(write_still=True, scene=scene.name)
            else:
                # 5.0's Sequencer may edit another scene than the window shows; a render
                # of it took the window scene's frame, whatever frame_set() chose. (Only
                # then: the override made 4.2's modal bake crash now and then.)
                with bpy.context.temp_override(scene=scene):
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
    """The strip's shape (alpha over half its peak) at `frame`, its colour and its alpha;
    InputError if it has none."""
    rgba = render_alone(scene, strip, frame)
    # A strip shown see-through all over (a text of colour alpha 0.4) is a shape at its
    # own strength: the shape is what reaches half of it, and the morph is met at it.
    peak = float(rgba[..., 3].max())
    alpha = peak if MIN_ALPHA <= peak < SOLID else 1.0
    mask = rgba[..., 3] > 0.5 * alpha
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
    if strip.type in NEEDS_ALPHA and _is_box(mask) and not _clear_somewhere(strip, frame):
        hint = (
            "render that scene with Film > Transparent"
            if strip.type == "SCENE"
            else "use footage with an alpha channel"
        )
        raise InputError(
            f"the {role} strip {strip.name!r} renders as a solid rectangle: it has no "
            f"transparency, so it has no shape to morph; {hint}"
        )
    picture = _picture(rgba, mask)
    weight = rgba[..., 3] * mask
    mean = (rgba[..., :3] * weight[..., None]).sum(axis=(0, 1)) / weight.sum()
    own = np.asarray(strip.color[:3]) if strip.type in ("TEXT", "COLOR") else None
    # The strip's own colour is exact where the render shows it (the PNG's 8 bits are
    # not); a Multiply, Saturation or modifier changes what shows, and the render says so.
    if picture is None and own is not None and np.abs(mean - own).max() <= ONE_COLOUR:
        color = srgb_to_linear(own)
    else:
        color = srgb_to_linear(mean)
    return Silhouette(mask=mask, color=color, picture=picture, alpha=alpha)


# A strip whose opaque pixels differ by no more than this (sRGB, 0-1) has one colour: a
# plain text's anti-aliased edge keeps its colour in straight alpha.
ONE_COLOUR = 2.0 / 255


def _picture(rgba: np.ndarray, mask: np.ndarray) -> np.ndarray | None:
    """The strip's colours (linear), spread outward from its shape; None if it has one."""
    solid = rgba[..., 3] > 0.99
    inside = rgba[solid][:, :3] if solid.any() else rgba[mask][:, :3]
    if np.ptp(inside, axis=0).max() <= ONE_COLOUR:
        return None
    # Outside the shape each pixel takes the nearest opaque one's colour, so that the
    # morph, which moves the shape, finds a colour wherever it goes.
    source = solid if solid.any() else mask
    _, (iy, ix) = ndimage.distance_transform_edt(~source, return_indices=True)
    return srgb_to_linear(rgba[iy, ix, :3]).astype(np.float32)


def _clear_somewhere(strip, frame: int) -> bool:
    """Whether the strip's own picture has transparency, so that a rectangle it renders is
    a shape (a lower-third bar in a transparent PNG or a movie with alpha, a card rendered
    on a transparent film), not footage without alpha."""
    if strip.type == "SCENE":
        return bool(strip.scene is not None and strip.scene.render.film_transparent)
    if strip.type == "IMAGE":
        path = _image_path(strip, frame)
    elif strip.type == "MOVIE":
        path = bpy.path.abspath(strip.filepath)  # loaded as an image: its first frame
    else:
        return False
    try:
        img = bpy.data.images.load(path, check_existing=False)
    except RuntimeError:  # a format only the sequencer reads: taken for footage
        return False
    try:
        px = np.empty(img.size[0] * img.size[1] * 4, np.float32)
        img.pixels.foreach_get(px)
    finally:
        bpy.data.images.remove(img)
    return bool((px[3::4] < 0.5).any())


def _is_box(mask: np.ndarray) -> bool:
    """True when the mask is one filled axis-aligned rectangle (an opaque frame)."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    box = (rows[-1] - rows[0] + 1) * (cols[-1] - cols[0] + 1)
    return int(mask.sum()) == int(box)
