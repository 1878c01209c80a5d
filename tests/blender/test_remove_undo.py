"""Remove, bake the pair again, Undo: the result Undo brings back still has its own frames."""

from __future__ import annotations

import pytest

SCENARIO = """
import hashlib, os
from pathlib import Path
load_addon()
from emm_src.emm_addon import checks, compat
from seq_helpers import edit, text_strip
tmp = Path(os.environ["EMM_TMP"])
out = {}

def digest(folder, names):
    here = [n for n in names if (folder / n).is_file()]
    data = b"".join((folder / n).read_bytes() for n in here)
    return [len(names), len(here), hashlib.sha1(data).hexdigest()]

def plane_digest(p):
    from emm_src.emm_addon.pngio import frame_name
    names = [frame_name(i) for i in range(p.emm.keyed_length)]
    return digest(Path(bpy.path.abspath(p.emm.folder)), names)

# 3D: bake A -> B, Remove it, bake A -> B again (another length), Undo back to the first.
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "undo.blend"))
text("A", "Hi"); text("B", "OK", location=(0.1, 0, 0))
pg = settings(resolution=128, length=9)
bpy.ops.ed.undo_push(message="start")
bpy.ops.emm.bake(source="A", target="B")
bpy.ops.ed.undo_push(message="Bake")
first = bpy.data.objects["A_to_B"]
out["first"] = [first.emm.folder, plane_digest(first)]
bpy.ops.emm.remove(result="A_to_B")
bpy.ops.ed.undo_push(message="Remove")
pg.length = 5
bpy.ops.emm.bake(source="A", target="B")
bpy.ops.ed.undo_push(message="Bake again")
again = bpy.data.objects["A_to_B"]
out["again"] = [again.name, again.emm.folder, plane_digest(again)]
bpy.ops.ed.undo()
bpy.ops.ed.undo()
back = bpy.data.objects["A_to_B"]
out["back"] = [back.emm.folder, plane_digest(back), checks.object_problem(back)]

# Sequencer: the same with morph strips.
scene = edit("undo_seq")
scene.render.resolution_x, scene.render.resolution_y = 128, 72
text_strip("S1", "EMM", 1, 1, 40, (1, 0, 0))
text_strip("S2", "OK", 2, 41, 30, (0, 0, 1))
bpy.ops.ed.undo_push(message="start")

def strip_digest(m):
    return digest(Path(bpy.path.abspath(m.directory)), [e.filename for e in m.elements])

bpy.ops.emm.sequencer_morph(first="S1", second="S2", length=12)
bpy.ops.ed.undo_push(message="Morph")
m = compat.all_strips(bpy.context.scene)["S1_to_S2"]
out["seq_first"] = [m.directory, strip_digest(m)]
bpy.ops.emm.sequencer_remove(result="S1_to_S2")
bpy.ops.ed.undo_push(message="Remove")
bpy.ops.emm.sequencer_morph(first="S1", second="S2", length=6)
bpy.ops.ed.undo_push(message="Morph again")
m = compat.all_strips(bpy.context.scene)["S1_to_S2"]
out["seq_again"] = [m.name, m.directory, strip_digest(m)]
bpy.ops.ed.undo()
bpy.ops.ed.undo()
m = compat.all_strips(bpy.context.scene)["S1_to_S2"]
out["seq_back"] = [m.directory, strip_digest(m), checks.strip_problem(m)]
emit(out)
"""


@pytest.fixture(scope="module")
def undone(blender_module):
    return blender_module(SCENARIO, name="remove_undo")


def test_a_result_removed_then_baked_again_comes_back_whole_with_undo(undone):
    # The second bake used to write into the removed result's folder: Undo brought back a
    # plane showing the second morph, a third of its frames missing (magenta).
    folder, frames = undone["first"]
    name, folder_again, frames_again = undone["again"]
    assert name == "A_to_B" and folder_again != folder  # the name back, other frames
    assert frames[:2] == [9, 9] and frames_again[:2] == [5, 5]
    assert undone["back"] == [folder, frames, None]


def test_a_morph_strip_removed_then_made_again_comes_back_whole_with_undo(undone):
    folder, frames = undone["seq_first"]
    name, folder_again, frames_again = undone["seq_again"]
    assert name == "S1_to_S2" and folder_again != folder
    assert frames[:2] == [12, 12] and frames_again[:2] == [6, 6]
    assert undone["seq_back"] == [folder, frames, None]


USERS_MATERIAL = """
load_addon()
saved_file("mine")
settings(resolution=64, clusters=20, length=3)
text("S", "Hi"), text("T", "OK", location=(0.1, 0, 0))
bpy.ops.emm.bake(source="S", target="T", start=5)
plane = bpy.data.objects["S_to_T"]
ours = plane.active_material.name
mine = bpy.data.materials.new("Mine")
mine.use_fake_user = False
plane.material_slots[0].material = mine  # the user shades the morph themselves
bpy.ops.emm.remove(result="S_to_T")
emit({"ours": ours, "left": sorted(m.name for m in bpy.data.materials)})
"""


def test_remove_keeps_the_users_own_material_and_deletes_the_morphs(blender):
    # Remove deleted the user's material (then unused) and left the morph's own behind.
    r = blender(USERS_MATERIAL, name="users_material")
    assert "Mine" in r["left"] and r["ours"] not in r["left"]
