"""Issue 9's decisions for the 3D transition, and the command line's one error line."""

import os
import shutil
from pathlib import Path

import bpy
import numpy as np
from bscene import (
    circle,
    emit,
    load_addon,
    load_png,
    new_file,
    refusal,
    settings,
    text,
)

load_addon()
from emm_src.emm_addon import cli, compat  # noqa: E402

tmp = Path(os.environ["EMM_TMP"])
out = {}


def attempt(label, call):
    out[label] = refusal(call, tmp)


def slide(obj, frame0, co0, frame1, co1):
    """Key `obj` to move in a straight line from co0 at frame0 to co1 at frame1."""
    for frame, co in ((frame0, co0), (frame1, co1)):
        obj.location = co
        obj.keyframe_insert("location", frame=frame)
    for fc in compat.action_fcurves(obj):
        for kp in fc.keyframe_points:
            kp.interpolation = "LINEAR"


def centre_at(obj, frame):
    """(x, y) of the object's keyed location at `frame`."""
    curves = {fc.array_index: fc for fc in compat.action_fcurves(obj) if fc.data_path == "location"}
    return [curves[i].evaluate(frame) for i in (0, 1)]


def mask_centre(plane, png):
    """World (x, y) of the centroid of a frame's opaque pixels on the plane."""
    alpha = load_png(png)[..., 3] > 0.5
    h, w = alpha.shape
    rows, cols = np.nonzero(alpha)
    sx, sy = plane.dimensions.x, plane.dimensions.y
    x0, y0 = plane.location.x - sx / 2, plane.location.y + sy / 2
    return [x0 + (cols.mean() + 0.5) / w * sx, y0 - (rows.mean() + 0.5) / h * sy]


# Re-bake and Remove are greyed out, saying why, while the scene has no morph result.
new_file()
out["poll_without_results"] = [
    bpy.ops.emm.rebake.poll(),
    bpy.ops.emm.remove.poll(),
    refusal(lambda: bpy.ops.emm.remove(), tmp)["message"],
]

# Animated titles are read where they meet the morph: the source at the start frame,
# the target at the transition's last frame.
new_file()
(tmp / "sub").mkdir()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "sub" / "decisions.blend"))
disk = circle("Disk", radius=0.5)
ring = circle("Ring", radius=0.5)
slide(disk, 1, (0.0, 0.0, 0.0), 31, (10.0, 0.0, 0.0))
slide(ring, 1, (4.0, 0.0, 0.0), 31, (4.0, -6.0, 0.0))
bpy.context.scene.frame_set(1)
settings(length=10)
bpy.ops.emm.bake(source="Disk", target="Ring", start=10)
plane = bpy.data.objects["Disk_to_Ring"]
folder = Path(bpy.path.abspath(plane.emm.folder))
out["animated"] = {
    "source_at_start": centre_at(disk, 10),
    "first_frame": mask_centre(plane, folder / "emm_0001.png"),
    "target_at_end": centre_at(ring, 19),
    "last_frame": mask_centre(plane, folder / "emm_0010.png"),
}
bpy.ops.emm.remove(result="Disk_to_Ring")

# Hidden titles bake as if shown and keep their own state outside the transition;
# titles the scene does not show at all are refused.
a, b = text("A", "AB", location=(0, 3, 0)), text("B", "CD", location=(0, 3, 0))
for case, hide in (
    ("viewport_hidden", lambda o: setattr(o, "hide_viewport", True)),
    ("render_disabled", lambda o: setattr(o, "hide_render", True)),
    ("eye_hidden", lambda o: o.hide_set(True)),
):
    hide(a)
    state = [a.hide_viewport, a.hide_render, a.hide_get()]
    ret = sorted(bpy.ops.emm.bake(source="A", target="B", start=1))
    scene = bpy.context.scene
    scene.frame_set(40)
    after_transition = [a.hide_viewport, a.hide_render]
    scene.frame_set(0)
    before_transition = [a.hide_viewport, a.hide_render]
    bpy.ops.emm.remove(result="A_to_B")
    out[case] = {
        "ret": ret,
        "before": before_transition,
        "after": after_transition,
        "removed": [a.hide_viewport, a.hide_render, a.hide_get()] == state,
    }
    a.hide_viewport = a.hide_render = False
    a.hide_set(False)
shut = bpy.data.collections.new("Shut")
bpy.context.scene.collection.children.link(shut)
excluded = text("Excluded", "EX")
bpy.context.scene.collection.objects.unlink(excluded)
shut.objects.link(excluded)
bpy.context.view_layer.layer_collection.children["Shut"].exclude = True
attempt("excluded", lambda: bpy.ops.emm.bake(source="Excluded", target="B"))
other = bpy.data.scenes.new("Other")
elsewhere = bpy.data.objects.new("Elsewhere", bpy.data.curves.new("Elsewhere", "FONT"))
elsewhere.data.body = "EL"
other.collection.objects.link(elsewhere)
attempt("other_scene", lambda: bpy.ops.emm.bake(source="Elsewhere", target="B"))
orphan = bpy.data.objects.new("Orphan", bpy.data.curves.new("Orphan", "FONT"))
orphan.data.body = "OR"
attempt("no_collection", lambda: bpy.ops.emm.bake(source="Orphan", target="B"))

# An output folder written without '//' lies beside the .blend, not in the working folder.
settings(output_dir="frames/")
bpy.ops.emm.bake(source="A", target="B", start=1)
plane = bpy.data.objects["A_to_B"]
out["relative"] = [
    plane.emm.folder,
    (tmp / "sub" / "frames" / "A_to_B" / "emm_0001.png").is_file(),
    (Path.cwd() / "frames").exists(),
]

# The command line: one error line and exit code 1, whatever fails, before any frame.
fast = ["--clusters", "60", "--length", "6"]
out["cli_resolution_0"] = cli.execute(
    ["bake", "--source", "A", "--target", "B", "--resolution", "0", "--no-save", *fast]
)
(tmp / "gone").mkdir()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "gone" / "cli.blend"))
shutil.rmtree(tmp / "gone")
out["cli_cannot_save"] = cli.execute(
    ["bake", "--source", "A", "--target", "B", "--output", str(tmp / "cli_frames") + "/", *fast]
)
out["cli_cannot_save_frames"] = (tmp / "cli_frames").exists()
out["cli_sequencer_cannot_save"] = cli.execute(["sequencer", "--first", "X", "--second", "Y"])

# Unsaved files get one temporary folder per bake: two files with the same names do not
# overwrite each other.
folders = []
for _ in range(2):
    new_file()
    text("A", "AB")
    text("B", "CD")
    settings()
    bpy.ops.emm.bake(source="A", target="B")
    folders.append(bpy.data.objects["A_to_B"].emm.folder)
out["unsaved"] = [folders[0] != folders[1], [len(os.listdir(f)) for f in folders]]
emit(out)
