"""Bakes that must stop cleanly: replaced materials, deleted inputs, the user's files."""

import hashlib
import os
from pathlib import Path

import bpy
import numpy as np
from bscene import (
    Event,
    driven,
    emit,
    fcurve_keys,
    fingerprint,
    load_addon,
    new_file,
    refusal,
    settings,
    text,
)

load_addon()
from emm_src.emm_addon import checks, operators  # noqa: E402
from emm_src.emm_addon.runner import MorphJob, MorphTask  # noqa: E402

tmp = Path(os.environ["EMM_TMP"])
out = {}


def attempt(label, call):
    out[label] = refusal(call, tmp)


def hashes(folder):
    return {p.name: hashlib.sha1(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


def bake_op(source, target, name=""):
    """The bake operator, driven by hand."""
    return driven(operators.EMM_OT_bake, source=source, target=target, transition_name=name)


# 13: a refused, a failed and a cancelled first bake leave no emm/ folder behind.
new_file()
a, b = text("A", "AB"), text("B", "CD")
blank = text("Blank", "  ")
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "failures.blend"))
settings()
attempt("refused_first", lambda: bpy.ops.emm.bake(source="Blank", target="B"))
square = np.zeros((64, 64), bool)
square[16:48, 16:48] = True
task = MorphTask(
    MorphJob(square, square, np.linspace(0, 1, 4), np.ones((4, 3)), tmp / "emm" / "Failed")
)
task.job.morph_options = {"pacing": "no such pacing"}
try:
    task.run()
    out["failed_error"] = None
except ValueError as exc:
    out["failed_error"] = str(exc)
out["failed_left"] = (tmp / "emm").exists()
op = bake_op("A", "B")
op.start_modal(bpy.context)
op.modal(bpy.context, Event("ESC", "PRESS"))
out["cancelled"] = [op.reports, (tmp / "emm").exists()]

# 7: the target deleted while a modal bake runs: nothing of the result stays.
before = fingerprint(tmp)
doomed = text("Doomed", "EF")
op = bake_op("A", "Doomed", name="Gone")
op.start_modal(bpy.context)
bpy.data.objects.remove(doomed)
result = {"RUNNING_MODAL"}
while result == {"RUNNING_MODAL"}:
    result = op.modal(bpy.context, Event("TIMER"))
    op._task._thread.join(0.01)
after = fingerprint(tmp)
after["counts"]["curves"] -= 1  # the deleted target's text data stays, as Blender keeps it
out["deleted_during"] = {
    "result": sorted(result),
    "reports": op.reports,
    "unchanged": after == before,
    "folder": (tmp / "emm" / "Gone").exists(),
}

# A title whose visibility the user keyed is refused: the morph keys it itself.
own = text("Blinking", "GH")
own.hide_render = True
own.keyframe_insert("hide_render", frame=3)
attempt("users_visibility_keys", lambda: bpy.ops.emm.bake(source="Blinking", target="B"))
bpy.data.objects.remove(own)

# 14: the type refusal's grammar.
empty = bpy.data.objects.new("Instance", None)
bpy.context.scene.collection.objects.link(empty)
attempt("empty_source", lambda: bpy.ops.emm.bake(source="Instance", target="B"))
# Named as Blender's interface names them, not by their identifiers ("a meta").
empty.instance_type, empty.instance_collection = "COLLECTION", bpy.data.collections.new("Logo")
attempt("instance_source", lambda: bpy.ops.emm.bake(source="Instance", target="B"))
bpy.data.objects.remove(empty)
ball = bpy.data.objects.new("Ball", bpy.data.metaballs.new("Ball"))
bpy.context.scene.collection.objects.link(ball)
attempt("meta_source", lambda: bpy.ops.emm.bake(source="Ball", target="B"))
bpy.data.objects.remove(ball)

# 12: a file (or a folder of the user's) where the frames folder goes is never touched.
(tmp / "emm").mkdir(exist_ok=True)
(tmp / "emm" / "Mine").write_text("the user's notes")
(tmp / "emm" / "Theirs").mkdir()
(tmp / "emm" / "Theirs" / "keep.txt").write_text("keep")
attempt("file_in_the_way", lambda: bpy.ops.emm.bake(source="A", target="B", transition_name="Mine"))
attempt(
    "folder_in_the_way", lambda: bpy.ops.emm.bake(source="A", target="B", transition_name="Theirs")
)
out["users_files"] = [
    (tmp / "emm" / "Mine").read_text(),
    (tmp / "emm" / "Theirs" / "keep.txt").read_text(),
    sorted(p.name for p in (tmp / "emm").iterdir()),
]

# 5: re-bake after the user replaced, emptied or deleted the plane's material.
bpy.ops.emm.bake(source="A", target="B", start=1)
plane = bpy.data.objects["A_to_B"]
folder = tmp / "emm" / "A_to_B"
frames = hashes(folder)
keys = fcurve_keys(a, "hide_render")
own = plane.active_material
theirs = bpy.data.materials.new("Theirs")
plane.data.materials[0] = theirs
plane.emm.seed = 5
attempt("replaced_material", lambda: bpy.ops.emm.rebake(result="A_to_B"))
out["replaced_kept"] = [hashes(folder) == frames, fcurve_keys(a, "hide_render") == keys]
plane.data.materials[0] = own
own.node_tree.nodes.remove(own.node_tree.nodes["Image Texture"])
attempt("no_image_node", lambda: bpy.ops.emm.rebake(result="A_to_B"))
plane.data.materials[0] = None
out["emptied_slot"] = sorted(bpy.ops.emm.rebake(result="A_to_B"))
plane.emm.seed = 6
bpy.data.materials.remove(plane.active_material)
out["deleted_material"] = sorted(bpy.ops.emm.rebake(result="A_to_B"))
node = plane.active_material.node_tree.nodes["Image Texture"]
out["new_material"] = [plane.active_material.name, node.image.filepath, hashes(folder) != frames]

# 6: the missing-frames check counts the baked frames, not the edited Length.
settings(length=10)
plane.emm.length = 30
out["longer_length"] = checks.object_problem(plane)
plane.emm.length = 5
for name in ("emm_0009.png", "emm_0010.png"):
    (folder / name).unlink()
out["shorter_length"] = checks.object_problem(plane)

# 1: titles linked from another .blend are refused (their keys would not be saved).
new_file()
text("LinkA", "AB")
text("LinkB", "CD")
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "library.blend"))
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "linking.blend"))
with bpy.data.libraries.load(str(tmp / "library.blend"), link=True) as (src, dst):
    dst.objects = ["LinkA", "LinkB"]
for obj in dst.objects:
    bpy.context.scene.collection.objects.link(obj)
settings()
attempt("linked", lambda: bpy.ops.emm.bake(source="LinkA", target="LinkB"))
# What the sentence says to do works: library overrides bake, and their keys are saved.
overrides = [obj.override_create(remap_local_usages=True) for obj in list(dst.objects)]
out["override_bake"] = sorted(bpy.ops.emm.bake(source="LinkA", target="LinkB"))
bpy.ops.wm.save_mainfile()
bpy.ops.wm.open_mainfile(filepath=str(tmp / "linking.blend"))
out["override_keys_saved"] = sorted(
    fcurve_keys(o, "hide_render")[0][0]
    for o in bpy.data.objects
    if o.library is None and o.override_library is not None
)

# Titles in a collection overridden as a whole (Make > Library Override of the linked
# collection): the override takes no new children, so the result goes to the scene.
new_file()
titles = bpy.data.collections.new("Titles")
bpy.context.scene.collection.children.link(titles)
for obj in (text("OverA", "AB"), text("OverB", "CD", location=(0.1, 0, 0))):
    bpy.context.scene.collection.objects.unlink(obj)
    titles.objects.link(obj)
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "titles_lib.blend"))
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "overriding.blend"))
with bpy.data.libraries.load(str(tmp / "titles_lib.blend"), link=True) as (src, dst):
    dst.collections = ["Titles"]
scene = bpy.context.scene
scene.collection.children.link(dst.collections[0])
dst.collections[0].override_hierarchy_create(scene, bpy.context.view_layer, do_fully_editable=True)
scene.collection.children.unlink(dst.collections[0])
settings()
attempt("override_collection", lambda: bpy.ops.emm.bake(source="OverA", target="OverB"))
result = next((o for o in bpy.data.objects if o.emm.is_result), None)
out["override_collection"]["home"] = [c.name for c in result.users_collection] if result else []
out["override_collection"]["at_root"] = bool(result) and any(
    c.name in scene.collection.children for c in result.users_collection
)

# A local title animated by an action linked from another file: the morph's visibility
# keys cannot go into that action, so the bake is refused before it changes anything.
new_file()
fly = text("Fly", "x")
fly.keyframe_insert("location", frame=1)
fly.animation_data.action.name = "FlyIn"
fly.animation_data.action.use_fake_user = True
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "actions.blend"))
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "animated.blend"))
with bpy.data.libraries.load(str(tmp / "actions.blend"), link=True) as (src, dst):
    dst.actions = ["FlyIn"]
anim_a, anim_b = text("AnimA", "AB"), text("AnimB", "CD")
anim = anim_a.animation_data_create()
anim.action = dst.actions[0]
if getattr(anim, "action_suitable_slots", None):  # 5.0: the action's slot for the object
    anim.action_slot = anim.action_suitable_slots[0]
settings()
attempt("linked_action", lambda: bpy.ops.emm.bake(source="AnimA", target="AnimB"))
out["linked_action"]["objects"] = sorted(o.name for o in bpy.data.objects)
emit(out)
