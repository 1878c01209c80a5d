"""A sequencer morph's life: Undo, re-bake after edits, refusals, Remove, renames."""

from pathlib import Path

import bpy
from bscene import Panel, emit
from seq_helpers import (
    W,
    compat,
    edit,
    iou,
    keys,
    mask_of,
    seq_render,
    sequencer,
    strip_facts,
    strip_io,
    text_strip,
)


def draw_panel():
    log = []
    sequencer.EMM_PT_sequencer.draw(Panel(log), bpy.context)
    return log


out = {}
scene = edit("life")
a = text_strip("Title1", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
b = text_strip("Title2", "OK", 2, 21, 30, (0.0, 0.0, 1.0))
# A fade-in the user keyed on the first strip, away from the transition: it must survive.
for frame, value in ((1, 0.0), (5, 1.0)):
    a.blend_alpha = value
    a.keyframe_insert("blend_alpha", frame=frame)
out["panel_new"] = draw_panel()
out["menus"] = [draw in getattr(bpy.types, m)._dyn_ui_initialize() for m, draw in sequencer.MENUS]
log = []
sequencer.EMM_MT_sequencer.draw(Panel(log), bpy.context)
out["strip_menu"] = log


# 5.0 edits the workspace's sequencer scene, which need not be the window's scene.
class Ctx:
    scene = bpy.context.scene
    sequencer_scene = None


other = bpy.data.scenes.new("Other")
out["sequencer_scene"] = [compat.sequencer_scene(Ctx).name]
Ctx.sequencer_scene = other
out["sequencer_scene"].append(compat.sequencer_scene(Ctx).name)
bpy.data.scenes.remove(other)
out["flags"] = sorted(bpy.types.EMM_OT_sequencer_morph.bl_options)

# Undo after a morph restores the edit (push the steps the UI pushes around an operator).
bpy.ops.ed.undo_push(message="before morph")
bpy.ops.emm.sequencer_morph(first="Title1", second="Title2")
bpy.ops.ed.undo_push(message="Morph Transition")
out["before_undo"] = sorted(s.name for s in compat.sequencer_strips(bpy.context.scene))
bpy.ops.ed.undo()
scene = bpy.context.scene
a, b = compat.all_strips(scene)["Title1"], compat.all_strips(scene)["Title2"]
out["after_undo"] = {
    "strips": sorted(s.name for s in compat.sequencer_strips(scene)),
    "keys": [keys(scene, a), keys(scene, b)],
}

bpy.ops.emm.sequencer_morph(first="Title1", second="Title2")
m = compat.all_strips(scene)["Title1_to_Title2"]
scene.sequence_editor.active_strip = m
out["panel_result"] = draw_panel()
out["size"] = list(m.emm.size)
scene.render.resolution_x = 200
out["panel_resized"] = [n for k, n, _ in draw_panel() if k == "label"]
scene.render.resolution_x = W
folder = Path(bpy.path.abspath(m.directory))
out["first_bake"] = {"strip": strip_facts(m), "keys": [keys(scene, a), keys(scene, b)]}

# The user edits the second text and slides it earlier: re-bake follows.
b.text = "GO"
b.frame_start = 16  # now frames 16-45: the overlap is 15 frames
solo_go = mask_of(strip_io.render_alone(scene, b, 40))
ret = bpy.ops.emm.sequencer_rebake()
out["rebake"] = {
    "ret": sorted(ret),
    "strip": strip_facts(m),
    "keys": [keys(scene, a), keys(scene, b)],
    "files": sorted(p.name for p in folder.iterdir()),
    "iou_last": iou(mask_of(seq_render(30, "rebake")), solo_go),
    "iou_after": iou(mask_of(seq_render(31, "rebake")), solo_go),
}

# A re-bake that cannot work (the text was emptied) is refused and changes nothing.
b.text = ""


def facts():
    return [
        strip_facts(m),
        keys(scene, a),
        keys(scene, b),
        sorted(p.name for p in folder.iterdir()),
    ]


before_bad = facts()
try:
    bpy.ops.emm.sequencer_rebake()
    out["empty_rebake"] = ""
except RuntimeError as exc:
    out["empty_rebake"] = str(exc)
out["empty_rebake_unchanged"] = facts() == before_bad
b.text = "GO"

# A key of the user's inside the transition is refused, and nothing changes.
b.blend_alpha = 0.5
b.keyframe_insert("blend_alpha", frame=25)
b.blend_alpha = 1.0
try:
    bpy.ops.emm.sequencer_rebake(result="Title1_to_Title2")
    out["conflict"] = ""
except RuntimeError as exc:
    out["conflict"] = str(exc)
out["conflict_keys"] = keys(scene, b)
path = b.path_from_id("blend_alpha")
fc = next(fc for fc in compat.action_fcurves(scene) if fc.data_path == path)
fc.keyframe_points.remove(next(k for k in fc.keyframe_points if k.co[0] == 25.0))

# Remove: the morph strip goes, the inputs' keys go, the user's fade stays, files stay.
b.frame_start = 18  # moving a strip moves its keys: Remove finds them there
bpy.ops.emm.sequencer_remove(result="Title1_to_Title2")
out["removed"] = {
    "strips": sorted(s.name for s in compat.sequencer_strips(scene)),
    "keys": [keys(scene, a), keys(scene, b)],
    "alpha": [a.blend_alpha, b.blend_alpha],
    "files": len(list(folder.iterdir())),
}


def refusal(call):
    try:
        call()
        return ""
    except RuntimeError as exc:
        return str(exc)


# With no morph strip left, re-bake and remove are greyed out, saying why.
out["no_morph"] = [
    refusal(lambda: bpy.ops.emm.sequencer_rebake(result="Title1")),
    bpy.ops.emm.sequencer_remove.poll(),
]

# Morph again, rename both inputs: the morph still finds them (by its id, not by name).
bpy.ops.emm.sequencer_morph(first="Title1", second="Title2")
out["not_result"] = refusal(lambda: bpy.ops.emm.sequencer_rebake(result="Title1"))
m = compat.all_strips(scene)["Title1_to_Title2"]
a.name, b.name = "Intro", "Outro"
out["renamed_rebake"] = sorted(bpy.ops.emm.sequencer_rebake(result="Title1_to_Title2"))
out["renamed_inputs"] = [m.emm.first, m.emm.second]
# Deleting the morph strip by hand leaves its keys: the panel offers to show the strips again.
compat.sequencer_strips(scene).remove(m)
scene.sequence_editor.active_strip = b
out["orphan_panel"] = draw_panel()
out["orphan_keys"] = [len(keys(scene, a)), len(keys(scene, b))]
for name in ("Intro", "Outro"):
    bpy.ops.emm.sequencer_release(strip=name)
out["released"] = {
    "keys": [keys(scene, a), keys(scene, b)],
    "records": [len(a.emm_hidden), len(b.emm_hidden)],
}
try:
    bpy.ops.emm.sequencer_release(strip="Outro")
    out["release_again"] = ""
except RuntimeError as exc:
    out["release_again"] = str(exc)
emit(out)
