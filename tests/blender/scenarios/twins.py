"""Results that share titles: twins, a chain, a copy (Shift+D), a renamed collection."""

import hashlib
import os
from pathlib import Path

import bpy
from bscene import emit, fcurve_keys, load_addon, new_file, settings, text

load_addon()
from emm_src.emm_addon import compat  # noqa: E402

tmp = Path(os.environ["EMM_TMP"])
out = {}


def shown(names, frames, path="hide_render"):
    """{frame: [names not hidden in the render (or the viewport)]}."""
    scene = bpy.context.scene
    res = {}
    for f in frames:
        scene.frame_set(f)
        objs = [bpy.data.objects[n] for n in names if n in bpy.data.objects]
        res[f] = [o.name for o in objs if not getattr(o, path)]
    return res


def hashes(folder):
    return {p.name: hashlib.sha1(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


new_file()
text("A", "AB")
text("B", "CD")
text("C", "EF")
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "twins.blend"))
settings()

# 3: two identical transitions; removing the second keeps the first one working.
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
out["twin_names"] = sorted(o.name for o in bpy.data.objects if o.emm.is_result)
bpy.ops.emm.remove(result="A_to_B_2")
out["twin_after_remove"] = {
    "keys_a": fcurve_keys(bpy.data.objects["A"], "hide_render"),
    "keys_b": fcurve_keys(bpy.data.objects["B"], "hide_render"),
    "shown": shown(["A", "A_to_B", "B"], (0, 5, 15)),
}
bpy.ops.emm.remove(result="A_to_B")
out["twin_after_both"] = [bpy.data.objects[n].animation_data is None for n in "AB"]

# 4: a chain A -> B at 1, B -> C at 20, then Remove both: B is shown again for good.
b = bpy.data.objects["B"]
b.hide_render = True  # the user's own state: render-disabled, shown in the viewport
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
bpy.ops.emm.bake(source="B", target="C", start=20, length=10)
chain = ["A", "A_to_B", "B", "B_to_C", "C"]
out["chain_shown"] = shown(chain, (0, 5, 15, 25, 35))
out["chain_viewport"] = shown(chain, (0, 5, 15, 25, 35), "hide_viewport")
bpy.ops.emm.remove(result="A_to_B")
bpy.ops.emm.remove(result="B_to_C")
out["chain_after"] = {
    n: [o.hide_viewport, o.hide_render, o.animation_data is None]
    for n, o in ((n, bpy.data.objects[n]) for n in "ABC")
}
b.hide_render = False

# There and back: A -> B at 1, B -> A at 20; A shows again after the second morph.
bpy.ops.emm.bake(source="A", target="B", start=1, length=10, transition_name="There")
bpy.ops.emm.bake(source="B", target="A", start=20, length=10, transition_name="Back")
out["there_and_back"] = shown(["A", "There", "B", "Back"], (0, 5, 15, 25, 35))
bpy.ops.emm.remove(result="There")
bpy.ops.emm.remove(result="Back")

# 8: a copy of a result (Shift+D) re-bakes into its own folder; removing it keeps the
# original's keys and frames.
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
orig = bpy.data.objects["A_to_B"]
# Not //emm/A_to_B: the results removed above keep theirs for Undo.
folder = Path(bpy.path.abspath(orig.emm.folder))
before = hashes(folder)


def duplicate(obj, frame=5, linked=False):
    """Shift+D (Alt+D: linked) on `obj`, at a frame where it shows (else it is unselectable)."""
    bpy.context.scene.frame_set(frame)
    for o in bpy.context.scene.objects:
        o.select_set(o == obj)
    bpy.context.view_layer.objects.active = obj
    before = set(bpy.data.objects)
    bpy.ops.object.duplicate(linked=linked)
    (new,) = set(bpy.data.objects) - before
    return new


copy = duplicate(orig)
out["copy_shares"] = [copy.name, copy.emm.uid == orig.emm.uid, copy.emm.folder == orig.emm.folder]
copy.emm.seed, copy.emm.start = 3, 2
bpy.ops.emm.rebake(result=copy.name)
out["copy_rebaked"] = {
    "original_frames_same": hashes(folder) == before,
    "copy_folder": copy.emm.folder,
    "copy_files": len(list(Path(bpy.path.abspath(copy.emm.folder)).iterdir())),
    "own_uid": copy.emm.uid != orig.emm.uid,
    "own_material": copy.active_material != orig.active_material,
    "original_image": orig.active_material.node_tree.nodes["Image Texture"].image.filepath,
    "original_folder": orig.emm.folder,
}
bpy.ops.emm.remove(result=copy.name)
out["copy_removed"] = {
    "keys_a": fcurve_keys(bpy.data.objects["A"], "hide_render"),
    "shown": shown(["A", "A_to_B", "B"], (0, 5, 15)),
    "original_material": orig.active_material is not None,
}
# A copy removed without a re-bake shares everything: the original keeps all of it.
copy2 = duplicate(orig)
bpy.ops.emm.remove(result=copy2.name)
out["copy2_removed"] = {
    "keys_a": fcurve_keys(bpy.data.objects["A"], "hide_render"),
    "image": orig.active_material.node_tree.nodes["Image Texture"].image is not None,
    "frames_same": hashes(folder) == before,
}

# 9: rename the result's collection, bake the same pair again: a new name and folder.
bpy.data.collections["EMM A_to_B"].name = "My morph"
bpy.ops.emm.bake(source="A", target="B", start=40, length=10)
out["renamed"] = {
    "results": sorted(o.emm.name for o in bpy.data.objects if o.emm.is_result),
    "first_frames_same": hashes(folder) == before,
}

# A linked duplicate (Alt+D) of a keyed title starts without the morph's keys (no morph
# uses it), and the original's stay.
a = bpy.data.objects["A"]
keys_a = fcurve_keys(a, "hide_render")
twin_a = duplicate(a, frame=0, linked=True)
copied = {
    "dup_keys": fcurve_keys(twin_a, "hide_render"),
    "dup_kept": twin_a.emm_title.kept,
    "original_keys": fcurve_keys(a, "hide_render") == keys_a,
    "shown": shown([a.name, twin_a.name], (0, 45)),
}
# A title that shares its action with another object (location keys of its own): baking
# it gives it an action of its own, and the other object's animation stays as it was.
twin_a.location.y = 3
twin_a.keyframe_insert("location", frame=1)
other = duplicate(twin_a, frame=0, linked=True)
shared = twin_a.animation_data.action == other.animation_data.action
bpy.ops.emm.bake(source=twin_a.name, target="C", start=60, length=10)
out["linked_title"] = {
    **copied,
    "shared_before": shared,
    "own_action": twin_a.animation_data.action != other.animation_data.action,
    "other_curves": sorted({fc.data_path for fc in compat.action_fcurves(other)}),
    "original_keys_same": fcurve_keys(a, "hide_render") == keys_a,
    "copy_keys": fcurve_keys(twin_a, "hide_render"),
}
emit(out)
