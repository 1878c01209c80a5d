"""The sequencer transition's result: an image strip over the two, and their opacity keys.

``apply()`` adds (or updates) the morph strip and hides the inputs over the transition
with constant keys on their opacity (opacity.py derives them from every morph); Remove
takes them out again. The user's strips are never trimmed or deleted.
"""

from __future__ import annotations

import contextlib
import uuid

import bpy

from . import compat, folders, opacity, temp_frames
from .opacity import record_of
from .pngio import frame_name
from .strip_transition import Plan, hidden_by, twins


def _release_inputs(scene, result) -> None:
    """Undo the hiding of the inputs of `result` (those still in the scene, copies too)."""
    for strip in hidden_by(scene, result):
        opacity.unhide(scene, strip, record_of(strip, result.emm.uid))


def _set_frames(strip, plan_: Plan) -> None:
    """Point the image strip at the plan's frames, one element per frame."""
    n = plan_.span.length
    strip.directory = plan_.folder_path.rstrip("/\\") + "/"
    while len(strip.elements) > n:
        strip.elements.pop(len(strip.elements) - 1)
    for i, element in enumerate(strip.elements):
        element.filename = frame_name(i)
    for i in range(len(strip.elements), n):
        strip.elements.append(frame_name(i))
    strip.frame_offset_start = 0
    strip.frame_offset_end = 0
    strip.frame_start = plan_.span.start
    strip.channel = plan_.channel
    # The images cover only the box: place them 1:1 where it lies in the frame.
    t = strip.transform
    t.scale_x = t.scale_y = 1.0
    t.rotation = 0.0
    t.origin = (0.5, 0.5)
    t.offset_x, t.offset_y = plan_.box.offset()
    # Whole-pixel offsets keep 100 % exact; bilinear keeps reduced render sizes smooth.
    t.filter = "BILINEAR"
    c = strip.crop
    c.min_x = c.max_x = c.min_y = c.max_y = 0
    _match_colorspace(strip, plan_.scene)


# The colour space of data: a sequencer working in it converts no image into it.
DATA = "Non-Color"


def _match_colorspace(strip, scene) -> None:
    """Read the frames as the sequencer's own values where it works in Non-Color."""
    # The frames hold what the strips rendered alone showed. A Non-Color sequencer takes
    # an sRGB image's bytes unconverted and then encodes them for display once more
    # (0.10 came out 0.35); a Non-Color image's bytes it shows as its strips' values.
    cs = strip.colorspace_settings
    if scene.sequencer_colorspace_settings.name == DATA:
        cs.name = DATA
    elif cs.name == DATA:  # baked under Non-Color, re-baked under another space
        with contextlib.suppress(TypeError):  # a configuration without sRGB keeps it
            cs.name = "sRGB"


def apply(context, plan_: Plan):
    """Add the result strip (or update the re-baked one) and hide the inputs."""
    scene = plan_.scene
    everything = compat.all_strips(scene)
    first, second = everything[plan_.first], everything[plan_.second]
    result = everything[plan_.result_name] if plan_.result_name else None
    if result is not None:
        if plan_.independent:
            result.emm.uid = ""  # the records on the inputs stay the original's
        else:
            _release_inputs(scene, result)
        _set_frames(result, plan_)
        result.invalidate_cache("RAW")
        strip = result
    else:
        strip = compat.sequencer_strips(scene).new_image(
            name=plan_.name,
            filepath=str(plan_.job.folder / frame_name(0)),
            channel=plan_.channel,
            frame_start=plan_.span.start,
            fit_method="ORIGINAL",
        )
        _set_frames(strip, plan_)
    # Blended as the strips it stands in for (Add, Screen... over footage), so it does not
    # pop to Alpha Over where it takes over; of two modes, the first strip's.
    strip.blend_type = first.blend_type
    strip.blend_alpha = 1.0
    pg = strip.emm
    for k, v in plan_.values.items():
        setattr(pg, k, v)
    pg.is_result = True
    pg.first, pg.second = first.name, second.name
    pg.folder = plan_.folder_path
    pg.start, pg.end = plan_.span.start, plan_.span.end
    pg.size = (plan_.box.W, plan_.box.H)
    if not pg.uid:
        pg.uid = uuid.uuid4().hex
    opacity.hide(scene, first, plan_.span, pg.uid, "first")
    opacity.hide(scene, second, plan_.span, pg.uid, "second")
    for s in (first, second, strip):
        s.invalidate_cache("COMPOSITE")
    scene.frame_set(scene.frame_current)
    return strip


def remove(context, result) -> None:
    """Delete a result strip and its keys on the inputs; the frames stay on disk."""
    scene = compat.sequencer_scene(context)
    if not twins(scene, result):  # a copy's inputs stay hidden by the original
        _release_inputs(scene, result)
    folder = result.emm.folder
    # The user may have grouped the morph into a meta strip since (Ctrl+G).
    compat.strips_holding(scene, result).remove(result)
    if folder:
        folders.release(bpy.path.abspath(folder))  # Undo may bring the strip back
    temp_frames.release(folder)
    scene.frame_set(scene.frame_current)


def summary(plan_: Plan, strip) -> str:
    """What a morph made, for its report and the command line."""
    return (
        f"morphed {plan_.first!r} into {plan_.second!r} over frames {plan_.span.start} to "
        f"{plan_.span.end - 1}: strip {strip.name!r} on channel {strip.channel}, "
        f"{plan_.span.length} frames in {plan_.folder_path}"
    )


def activate(context, strip) -> None:
    """Make the morph strip the sequencer's active strip."""
    strip.id_data.sequence_editor.active_strip = strip
