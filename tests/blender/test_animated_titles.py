"""Titles animated in before the morph are read where they meet it, not at the playhead."""

from __future__ import annotations

import pytest

SCENARIO = """
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import compat, transition
from emm_src.emm_addon.pngio import frame_name
from emm_src.emm_addon.settings import Settings
tmp = Path(os.environ["EMM_TMP"])
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "animated.blend"))
scene = bpy.context.scene
out = {}

def bake(name, source, target):
    pg.name = name
    scene.frame_set(1)  # the playhead at the start of the shot, before the titles are in
    try:
        result = sorted(bpy.ops.emm.bake(source=source, target=target))
    except RuntimeError as exc:  # refused: say why in the test's failure
        result = str(exc)
    out[name] = {"result": result, "playhead": scene.frame_current}
    return bpy.data.objects.get(name)

pg = settings(resolution=160, length=8)
pg.start = 30

# Popped in: scale 0 at frame 1, 1 from frame 10. Read at the playhead it has no area.
pop = text("Pop", "Hi")
pop.scale = (0, 0, 0); pop.keyframe_insert("scale", frame=1)
pop.scale = (1, 1, 1); pop.keyframe_insert("scale", frame=10)
text("PopTo", "OK", location=(0.1, 0, 0))
bake("pop", "Pop", "PopTo")

# Faded in: its material's Alpha 0 at frame 1, 1 from frame 10. Read at the playhead, the
# morph's frames were all transparent.
fade = text("Fade", "Hi", location=(0, 4, 0))
m = principled("FadeMat", (1, 0, 0))
compat.set_render_method(m, "BLENDED")
alpha = m.node_tree.nodes["Principled BSDF"].inputs["Alpha"]
alpha.default_value = 0.0; alpha.keyframe_insert("default_value", frame=1)
alpha.default_value = 1.0; alpha.keyframe_insert("default_value", frame=10)
fade.data.materials.append(m)
text("FadeTo", "OK", location=(0.1, 4, 0))
plane = bake("fade", "Fade", "FadeTo")
folder = Path(bpy.path.abspath(plane.emm.folder)) if plane else None
out["fade"]["first_alpha"] = float(load_png(folder / frame_name(0))[..., 3].max()) if plane else 0.0

# Slid in from far left: at the playhead its letters lie off the canvas the target sets,
# and their parts were lost (LEMON gave one part: Letters became Whole).
slide = text("Slide", "LEMON", location=(-30, 8, 0))
slide.keyframe_insert("location", frame=1)
slide.location.x = 0; slide.keyframe_insert("location", frame=10)
text("SlideTo", "MELON", location=(0, 8, 0))
scene.frame_set(1)
job = transition.plan(bpy.context, slide, bpy.data.objects["SlideTo"], Settings.from_pg(pg)).job
out["slide"] = {"parts": [int(job.source_parts.max()), int(job.target_parts.max())],
                "playhead": scene.frame_current}

# A shot whose frames are 1001-1100, the transition left at its default Start 1.
scene.frame_start, scene.frame_end = 1001, 1100
text("Shot", "Hi", location=(0, 12, 0)), text("ShotTo", "OK", location=(0.1, 12, 0))
pg.start = 1
bake("outside", "Shot", "ShotTo")

# A title with an empty action of the user's (made for keys to come): Remove gives it back.
scene.frame_start, scene.frame_end = 1, 250
own = text("Own", "Hi", location=(0, 16, 0))
own.animation_data_create().action = bpy.data.actions.new("ForLater")
text("OwnTo", "OK", location=(0.1, 16, 0))
pg.start = 30
bake("own_action", "Own", "OwnTo")
bpy.ops.emm.remove(result="own_action")
anim = own.animation_data
out["own_action"]["after_remove"] = anim.action.name if anim and anim.action else None
emit(out)
"""


@pytest.fixture(scope="module")
def animated(blender_module):
    facts = blender_module(SCENARIO, name="animated")
    facts["stdout"] = blender_module.stdout
    return facts


def test_a_title_scaled_in_is_baked_as_it_is_when_the_morph_starts(animated):
    # With the playhead on frame 1 the title had scale 0 there: "no filled area".
    assert animated["pop"] == {"result": ["FINISHED"], "playhead": 1}


def test_a_title_faded_in_gives_opaque_frames(animated):
    # Its Alpha is 1 at the morph's start (frame 30), 0 at the playhead (frame 1).
    fade = animated["fade"]
    assert fade["result"] == ["FINISHED"] and fade["playhead"] == 1
    assert fade["first_alpha"] > 0.95


def test_a_title_slid_in_keeps_one_part_per_letter(animated):
    assert animated["slide"] == {"parts": [5, 5], "playhead": 1}


def test_a_transition_outside_the_scenes_frames_is_baked_with_a_warning(animated):
    # Start defaults to 1: in a shot of frames 1001-1100 the morph landed before the
    # shot, and nothing said so.
    assert animated["outside"]["result"] == ["FINISHED"]
    assert "lies outside the scene's frame range (1001 to 1100)" in animated["stdout"]


def test_remove_gives_a_title_back_its_own_empty_action(animated):
    # Remove dropped every empty action on its titles, the user's too.
    assert animated["own_action"]["result"] == ["FINISHED"]
    assert animated["own_action"]["after_remove"] == "ForLater"
