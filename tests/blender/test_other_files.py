"""Frames on disk that this file's results do not use are never written over: another
.blend beside this one (a second shot, a version saved with Save As, a second scene's
edit) keeps its frames, whatever its transitions are called."""

from __future__ import annotations

SCENARIO = """
import hashlib
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import compat
from seq_helpers import edit, text_strip
tmp = Path(os.environ["EMM_TMP"])
out = {}

def hashes(folder):
    # The frames' pixels: a save records the files that read a folder in its first
    # frame's metadata (for Clean Up), which changes its bytes but not the frame.
    return {
        p.name: hashlib.sha1(load_png(p).tobytes()).hexdigest() for p in sorted(folder.iterdir())
    }

def result():
    return next(o for o in bpy.data.objects if o.emm.is_result)

# Shot 1: "A" -> "B", saved.
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "shot1.blend"))
settings()
text("A", "AB"); text("B", "OK")
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
bpy.ops.wm.save_mainfile()
shot1 = hashes(tmp / "emm" / "A_to_B")

# Shot 2 beside it: other titles with the same names, baked with the default name.
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "shot2.blend"))
settings()
text("A", "Z"); text("B", "W")
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
out["shot2_folder"] = result().emm.folder
out["shot1_kept"] = hashes(tmp / "emm" / "A_to_B") == shot1

# Shot 1 again, saved as a second version beside it, its text changed, re-baked.
bpy.ops.wm.open_mainfile(filepath=str(tmp / "shot1.blend"))
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "shot1_v2.blend"))
bpy.data.objects["B"].data.body = "NO"
bpy.ops.emm.rebake(result="A_to_B")
plane = result()
out["v2"] = [plane.name, plane.emm.folder, len(list((tmp / "emm" / plane.emm.name).iterdir()))]
out["v1_kept"] = hashes(tmp / "emm" / "A_to_B") == shot1
# Re-baking the version again writes over its own frames now, not over another file's.
v2 = hashes(tmp / "emm" / plane.emm.name)
bpy.data.objects["B"].data.body = "OK"
bpy.ops.emm.rebake(result="A_to_B")
out["v2_again"] = [result().emm.folder, hashes(tmp / "emm" / result().emm.name) != v2]
out["v1_still_kept"] = hashes(tmp / "emm" / "A_to_B") == shot1
# The first file itself still re-bakes into its own folder.
bpy.ops.wm.open_mainfile(filepath=str(tmp / "shot1.blend"))
bpy.ops.emm.rebake(result="A_to_B")
out["v1_rebake_folder"] = result().emm.folder

# Sequencer: two scenes of one file, each with strips "T1" -> "T2".
scene = edit("edit")
folders = []
for n, body in enumerate(("EMM", "XY")):
    if n:
        scene = bpy.data.scenes.new("Second")
        bpy.context.window.scene = scene
        r = scene.render
        r.resolution_x, r.resolution_y, r.resolution_percentage = 128, 72, 100
        scene.sequence_editor_create()
        scene.emm_sequencer.clusters, scene.emm_sequencer.length = 60, 10
    a = text_strip("T1", body, 1, 1, 30, (1.0, 0.0, 0.0))
    b = text_strip("T2", "OK", 2, 21, 30, (0.0, 0.0, 1.0))
    for s in compat.sequencer_strips(scene):
        s.select = s in (a, b)
    bpy.ops.emm.sequencer_morph()
    morph = next(s for s in compat.all_strips(scene) if s.emm.is_result)
    folders.append(morph.emm.folder)
    if not n:
        first = hashes(Path(bpy.path.abspath(morph.emm.folder)))
out["strip_folders"] = folders
out["first_scene_kept"] = hashes(Path(bpy.path.abspath(folders[0]))) == first
# The edit saved as a second version, its first morph re-baked with another text.
bpy.ops.wm.save_mainfile()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "edit_v2.blend"))
scene = bpy.data.scenes["Scene"]
bpy.context.window.scene = scene
compat.all_strips(scene)["T1"].text = "NEW"
bpy.ops.emm.sequencer_rebake(result="T1_to_T2")
morph = compat.all_strips(scene)["T1_to_T2"]
out["strip_v2"] = [morph.emm.folder, morph.directory]
out["strip_v1_kept"] = hashes(Path(bpy.path.abspath(folders[0]))) == first
emit(out)
"""


def test_frames_of_other_files_and_scenes_are_never_written_over(blender):
    r = blender(SCENARIO, name="other_files")
    # A second .blend beside the first gets a folder of its own ...
    assert r["shot2_folder"] == "//emm/A_to_B_2" and r["shot1_kept"]
    # ... and so does a version saved with Save As, once it is re-baked; the report says so.
    assert r["v2"] == ["A_to_B", "//emm/A_to_B_3", 10] and r["v1_kept"]
    assert "shared its frames with the file" in blender.stdout
    assert r["v2_again"] == ["//emm/A_to_B_3", True] and r["v1_still_kept"]
    assert r["v1_rebake_folder"] == "//emm/A_to_B"
    # Two scenes' sequencer morphs of strips with the same names.
    assert r["strip_folders"] == ["//emm/T1_to_T2", "//emm/T1_to_T2_2"]
    assert r["first_scene_kept"]
    assert r["strip_v2"] == ["//emm/T1_to_T2_3", "//emm/T1_to_T2_3/"] and r["strip_v1_kept"]
