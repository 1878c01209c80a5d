"""Helpers of the sequencer scenarios: an edit, text strips, renders and masks."""

import os
from pathlib import Path

import bpy
import numpy as np
from bscene import load_addon, load_png, new_file

load_addon()
# Re-exported for the scenarios: emm_src exists only once load_addon() ran.
from emm_src.emm_addon import (  # noqa: E402, F401
    bake,
    cli,
    compat,
    sequencer,
    strip_result,
    strip_transition,  # noqa: E402, F401
)
from emm_src.emm_addon import strips as strip_io  # noqa: E402, F401

tmp = Path(os.environ["EMM_TMP"])
W, H = 128, 72


def edit(name):
    new_file()
    scene = bpy.context.scene
    r = scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = W, H, 100
    r.use_sequencer = True
    r.image_settings.file_format = "PNG"
    r.image_settings.color_mode = "RGBA"
    scene.view_settings.view_transform = "Standard"
    scene.frame_start, scene.frame_end = 1, 60
    scene.sequence_editor_create()
    pg = scene.emm_sequencer
    pg.clusters, pg.length = 60, 10
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp / f"{name}.blend"))
    return scene


def text_strip(name, body, channel, start, length, color, location=(0.5, 0.5)):
    s = compat.new_effect_strip(
        compat.sequencer_strips(bpy.context.scene), name, "TEXT", channel, start, length
    )
    s.text, s.font_size, s.use_bold = body, 44, True
    s.color = (*color, 1.0)
    s.location = location
    return s


def seq_render(frame, name):
    scene = bpy.context.scene
    scene.frame_set(frame)
    scene.render.filepath = str(tmp / f"{name}_{frame}.png")
    bpy.ops.render.render(write_still=True)
    return load_png(Path(scene.render.filepath))


def mask_of(rgba):
    return rgba[..., 3] > 0.5


def iou(a, b):
    return float((a & b).sum() / max(1, (a | b).sum()))


def mean_color(rgba):
    m = mask_of(rgba)
    return [round(float(x), 3) for x in rgba[m][:, :3].mean(axis=0)] if m.any() else None


def keys(scene, strip):
    path = strip.path_from_id("blend_alpha")
    for fc in compat.action_fcurves(scene):
        if fc.data_path == path:
            return [[k.co[0], round(k.co[1], 3), k.interpolation] for k in fc.keyframe_points]
    return []


def centroid(mask):
    ys, xs = np.nonzero(mask)
    return np.array([ys.mean(), xs.mean()])


def half_size_shift(scene, frame):
    # Where the strip lands in a 50 % render against the 100 % one, in full-size pixels.
    full = centroid(mask_of(seq_render(frame, "full")))
    scene.render.resolution_percentage = 50
    half = centroid(mask_of(seq_render(frame, "half")))
    scene.render.resolution_percentage = 100
    return [round(float(x), 2) for x in (half + 0.5) * 2 - 0.5 - full]


def strip_facts(s):
    return {
        "type": s.type,
        "channel": s.channel,
        "range": [s.frame_final_start, s.frame_final_end],
        "blend": s.blend_type,
        "alpha": s.blend_alpha,
        "dir": s.directory,
        "elements": [e.filename for e in s.elements],
        "is_result": s.emm.is_result,
        "inputs": [s.emm.first, s.emm.second],
        "settings": [s.emm.length, s.emm.clusters, s.emm.start, s.emm.end],
    }


def renders(scene, frames, name, solo):
    # The composite at each frame, compared with the inputs rendered alone.
    out = {}
    for f in frames:
        px = seq_render(f, name)
        m = mask_of(px)
        out[f] = {
            "area": int(m.sum()),
            "color": mean_color(px),
            "iou": {k: iou(m, v) for k, v in solo.items()},
            "diff": {k: int((m != v).sum()) for k, v in solo.items()},
        }
    return out
