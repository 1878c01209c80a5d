"""File > Clean Up > Unused Morph Frames deletes the frame folders of this file that no
result uses (kept for Undo after Remove), and nothing else."""

from __future__ import annotations

import pytest

SCENARIO = """
import shutil
from pathlib import Path
load_addon()
from emm_src.emm_addon import owner
from emm_src.emm_addon.pngio import frame_name
from seq_helpers import text_strip
tmp = saved_file("cleanup")
settings(resolution=64, clusters=30, length=6)
text("A", "Hi"); text("B", "OK", location=(0.1, 0, 0))
bpy.ops.emm.bake(source="A", target="B", start=1)
bpy.ops.emm.remove(result="A_to_B")
bpy.ops.emm.bake(source="A", target="B", start=1)  # into A_to_B_2: A_to_B is Undo's
emm = tmp / "emm"
# A sequencer morph's folder is in use too.
scene = bpy.context.scene
scene.sequence_editor_create()
scene.emm_sequencer.clusters, scene.emm_sequencer.length = 30, 6
text_strip("S1", "EMM", 1, 1, 20, (1, 0, 0)); text_strip("S2", "OK", 2, 11, 20, (0, 0, 1))
bpy.ops.emm.sequencer_morph(first="S1", second="S2")
# Frames another file baked, and a folder of the user's.
shutil.copytree(emm / "A_to_B", emm / "theirs")
owner.stamp(emm / "theirs" / frame_name(0), str(tmp / "other.blend"))
(emm / "notes").mkdir()
(emm / "notes" / "todo.txt").write_text("keep me")
before = sorted(p.name for p in emm.iterdir())
assert bpy.ops.emm.clean_frames() == {"FINISHED"}
after = sorted(p.name for p in emm.iterdir())
again = bpy.ops.emm.clean_frames("INVOKE_DEFAULT")
result = bpy.data.objects["A_to_B"]  # the live result, reading A_to_B_2
shown = (Path(bpy.path.abspath(result.emm.folder)) / frame_name(0)).is_file()
# Copies saved beside this file (Save As, one compressed) read the same folders: their
# results' frames stay after this file removes them, until the copies are gone.
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "copy.blend"), copy=True, compress=True)
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "plain.blend"), copy=True)
bpy.ops.emm.remove(result="A_to_B")
bpy.ops.emm.sequencer_remove(result="S1_to_S2")
bpy.ops.wm.save_mainfile()
copies = {"compressed": (tmp / "copy.blend").read_bytes()[:4] == bytes.fromhex("28b52ffd")}
copies["kept"] = sorted(bpy.ops.emm.clean_frames())
copies["with_copies"] = sorted(p.name for p in emm.iterdir())
(tmp / "plain.blend").unlink()
bpy.ops.emm.clean_frames()
copies["one_copy"] = sorted(p.name for p in emm.iterdir())
(tmp / "copy.blend").unlink()
bpy.ops.emm.clean_frames()
copies["no_copy"] = sorted(p.name for p in emm.iterdir())
# Copies in a subfolder and in the folder above (their paths go //../ and //work/...):
# the save recorded them in the frames, so Clean Up finds them wherever they lie.
bpy.ops.emm.bake(source="A", target="B", start=1)
third = Path(bpy.path.abspath(next(o for o in bpy.data.objects if o.emm.is_result).emm.folder))
(tmp / "versions").mkdir()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "versions" / "v2.blend"), copy=True)
bpy.ops.wm.save_as_mainfile(filepath=str(tmp.parent / f"{tmp.name}_up.blend"), copy=True)
bpy.ops.emm.remove(result="A_to_B")
bpy.ops.wm.save_mainfile()
far = {"users": sorted(Path(u).name for u in owner.users(third / frame_name(0)))}
far["kept"] = sorted(bpy.ops.emm.clean_frames())
far["with_copies"] = third.is_dir()
(tmp / "versions" / "v2.blend").unlink()
bpy.ops.emm.clean_frames()
far["one_copy"] = third.is_dir()
(tmp.parent / f"{tmp.name}_up.blend").unlink()
bpy.ops.emm.clean_frames()
far["no_copy"] = third.is_dir()
emit({"before": before, "after": after, "again": sorted(again), "copies": copies, "far": far,
      "shown": shown,
      "menu": [f.__module__.rsplit(".", 1)[-1] for f in
               bpy.types.TOPBAR_MT_file_cleanup._dyn_ui_initialize()]})
"""


@pytest.fixture(scope="module")
def cleaned(blender_module):
    return blender_module(SCENARIO, name="cleanup")


def test_clean_up_deletes_only_this_files_unused_frames(cleaned):
    r = cleaned
    assert r["before"] == ["A_to_B", "A_to_B_2", "S1_to_S2", "notes", "theirs"]
    # The removed result's frames go; the live results', another file's and yours stay.
    assert r["after"] == ["A_to_B_2", "S1_to_S2", "notes", "theirs"]
    assert r["again"] == ["CANCELLED"]  # nothing left to delete: nothing asked
    assert r["shown"]
    assert "cleanup" in r["menu"]  # File > Clean Up > Unused Morph Frames


def test_clean_up_keeps_frames_a_copy_beside_the_file_uses(cleaned):
    c = cleaned["copies"]
    assert c["compressed"]
    # Before the fix the removed results' folders went, though the copies still read them.
    assert c["with_copies"] == ["A_to_B_2", "S1_to_S2", "notes", "theirs"]
    assert c["kept"] == ["CANCELLED"]  # nothing unused
    # Both copies name both folders: with one left, both stay; with none, both go.
    assert c["one_copy"] == ["A_to_B_2", "S1_to_S2", "notes", "theirs"]
    assert c["no_copy"] == ["notes", "theirs"]


def test_clean_up_keeps_frames_a_copy_elsewhere_uses(cleaned):
    f = cleaned["far"]
    # Both copies were recorded in the frames when they were saved.
    assert len(f["users"]) == 2 and f["users"][0].endswith("_up.blend"), f
    assert f["users"][1] == "v2.blend"
    # Before the fix a copy in a subfolder or the folder above lost its frames.
    assert f["kept"] == ["CANCELLED"] and f["with_copies"]
    assert f["one_copy"] and not f["no_copy"]
