"""The Video Sequencer transition: two strips in, one morph image strip above them out.

Each scenario builds an edit in a saved file, morphs, then renders frames before, inside
and after the transition through Blender's sequencer at 128x72 and checks the pixels.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

# Helpers for the scenarios (they run inside the Blender subprocess, after bscene).
HELPERS = """
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import compat, sequencer, strips as strip_io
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
    s = compat.new_effect_strip(compat.sequencer_strips(bpy.context.scene), name, "TEXT",
                                channel, start, length)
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

def strip_facts(s):
    return {"type": s.type, "channel": s.channel, "range": [s.frame_final_start,
            s.frame_final_end], "blend": s.blend_type, "alpha": s.blend_alpha,
            "dir": s.directory, "elements": [e.filename for e in s.elements],
            "is_result": s.emm.is_result, "inputs": [s.emm.first, s.emm.second],
            "settings": [s.emm.length, s.emm.clusters, s.emm.start, s.emm.end]}

def renders(scene, frames, name, solo):
    # The composite at each frame, compared with the inputs rendered alone.
    out = {}
    for f in frames:
        px = seq_render(f, name)
        m = mask_of(px)
        out[f] = {"area": int(m.sum()), "color": mean_color(px),
                  "iou": {k: iou(m, v) for k, v in solo.items()}}
    return out
"""

RED, BLUE = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)

TEXTS = (
    HELPERS
    + """
scene = edit("texts")
a = text_strip("Title1", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
b = text_strip("Title2", "OK", 2, 21, 30, (0.0, 0.0, 1.0), location=(0.55, 0.45))
solo = {"a": mask_of(strip_io.render_alone(scene, a, 25)),
        "b": mask_of(strip_io.render_alone(scene, b, 25))}
before = [s.name for s in compat.sequencer_strips(scene)]
for s in compat.sequencer_strips(scene):
    s.select = False
a.select = b.select = True
ret = bpy.ops.emm.sequencer_morph()
m = compat.all_strips(scene)["Title1_to_Title2"]
folder = Path(bpy.path.abspath(m.directory))
emit({
    "ret": sorted(ret),
    "before": before,
    "after": sorted(s.name for s in compat.sequencer_strips(scene)),
    "strip": strip_facts(m),
    "files": sorted(p.name for p in folder.iterdir()),
    "folder": str(folder),
    "keys": {"a": keys(scene, a), "b": keys(scene, b)},
    "inputs": [[a.frame_final_start, a.frame_final_end, a.channel, a.blend_alpha, a.text],
               [b.frame_final_start, b.frame_final_end, b.channel, b.blend_alpha, b.text]],
    "solo_area": {k: int(v.sum()) for k, v in solo.items()},
    "renders": renders(scene, (20, 21, 25, 30, 31), "texts", solo),
    "active": scene.sequence_editor.active_strip.name,
})
"""
)


@pytest.fixture(scope="module")
def texts(blender_module):
    """Morph "EMM" (red, channel 1, frames 1-30) into "OK" (blue, channel 2, frames 21-50)."""
    facts = blender_module(TEXTS, name="texts")
    facts["tmp"] = blender_module.tmp
    return facts


def test_text_morph_adds_one_image_strip_above(texts):
    assert texts["ret"] == ["FINISHED"]
    assert texts["after"] == sorted([*texts["before"], "Title1_to_Title2"])
    s = texts["strip"]
    assert s["type"] == "IMAGE" and s["channel"] == 3
    assert s["range"] == [21, 31]  # the overlap of frames 1-30 and 21-50
    assert s["blend"] == "ALPHA_OVER" and s["alpha"] == 1.0
    assert s["dir"] == "//emm/Title1_to_Title2/"
    assert s["elements"] == [f"emm_{i:04d}.png" for i in range(1, 11)]
    assert s["is_result"] and s["inputs"] == ["Title1", "Title2"]
    assert s["settings"] == [10, 60, 21, 31]
    assert texts["active"] == "Title1_to_Title2"


def test_text_morph_leaves_the_inputs_intact_and_keys_their_opacity(texts):
    assert texts["inputs"] == [[1, 31, 1, 1.0, "EMM"], [21, 51, 2, 1.0, "OK"]]
    hide = [[20.0, 1.0, "CONSTANT"], [21.0, 0.0, "CONSTANT"], [31.0, 1.0, "CONSTANT"]]
    assert texts["keys"] == {"a": hide, "b": hide}


def test_text_morph_frames_on_disk(texts):
    folder = Path(texts["folder"])
    assert folder == texts["tmp"] / "emm" / "Title1_to_Title2"
    assert texts["files"] == [f"emm_{i:04d}.png" for i in range(1, 11)]
    first = np.asarray(Image.open(folder / "emm_0001.png").convert("RGBA"))
    last = np.asarray(Image.open(folder / "emm_0010.png").convert("RGBA"))
    assert first.shape == (72, 128, 4)
    # Straight alpha: the colour is the same everywhere, the alpha is the shape.
    assert tuple(first[0, 0, :3]) == (255, 0, 0) and tuple(last[0, 0, :3]) == (0, 0, 255)
    assert (first[..., 3] > 127).sum() == texts["solo_area"]["a"]
    assert (last[..., 3] > 127).sum() == texts["solo_area"]["b"]


def test_text_morph_renders_first_morph_second(texts):
    r = {int(k): v for k, v in texts["renders"].items()}
    # Before: the first text alone, red.
    assert r[20]["iou"]["a"] > 0.98 and r[20]["iou"]["b"] < 0.5
    assert r[20]["color"] == pytest.approx([1, 0, 0], abs=0.02)
    # The morph's end frames are the inputs' silhouettes.
    assert r[21]["iou"]["a"] > 0.95 and r[30]["iou"]["b"] > 0.95
    # Inside: a shape that is neither, in a colour between red and blue (alpha 4/9).
    mid = r[25]
    assert mid["iou"]["a"] < 0.8 and mid["iou"]["b"] < 0.8
    lo, hi = sorted(texts["solo_area"].values())
    assert 0.8 * lo < mid["area"] < 1.2 * hi
    red, green, blue = mid["color"]
    assert 0.6 < red < 0.9 and green < 0.05 and 0.55 < blue < 0.85
    # After: the second text alone, blue.
    assert r[31]["iou"]["b"] > 0.98 and r[31]["iou"]["a"] < 0.5
    assert r[31]["color"] == pytest.approx([0, 0, 1], abs=0.02)
