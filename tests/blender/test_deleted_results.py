"""A result deleted outside the add-on (X, the Outliner, a script) takes its keys with it."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

K = "CONSTANT"

# Both scenarios delete a result as the interface does, then Undo and Redo it.
HELPERS = """
def delete_with_x(name, frame):
    bpy.context.scene.frame_set(frame)  # where the result shows: a hidden one cannot be selected
    for o in bpy.context.view_layer.objects:
        o.select_set(o.name == name)
    bpy.context.view_layer.objects.active = bpy.data.objects[name]
    assert bpy.ops.object.delete() == {"FINISHED"}
    bpy.context.view_layer.update()

def undo_and_redo(out, state):
    # A script's operator call pushes no step of its own in the background: push it, as
    # the interface does after Delete.
    bpy.ops.ed.undo_push(message="Delete")
    bpy.ops.ed.undo()
    out["undone"] = state()
    bpy.ops.ed.redo()
    out["redone"] = state()
"""

RED, BLUE, GREEN = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)

SCENARIO = f"""
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import stale_keys
tmp = Path(os.environ["EMM_TMP"])
new_file()
for name, body, color in (("A", "AB", {RED}), ("B", "CD", {BLUE}), ("C", "EF", {GREEN})):
    text(name, body, color=color)
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "deleted.blend"))
settings()

def state():
    scene = bpy.context.scene  # Undo and opening a file replace the scene
    objs = bpy.data.objects
    out = {{n: {{"render": fcurve_keys(objs[n], "hide_render"),
               "viewport": fcurve_keys(objs[n], "hide_viewport"),
               "kept": objs[n].emm_title.kept, "anim": objs[n].animation_data is not None}}
           for n in "ABC"}}
    shown = {{}}
    for f in (0, 5, 15, 25, 35):
        scene.frame_set(f)
        shown[f] = sorted(o.name for o in objs if not o.hide_render and not o.hide_viewport)
    out["shown"] = shown
    out["results"] = sorted(o.name for o in objs if o.emm.is_result)
    return out

out = {{}}
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
out["one"] = state()
bpy.ops.emm.bake(source="B", target="C", start=20, length=10)
out["two"] = state()

# X on the second plane: B and C end as they were with the first morph only.
bpy.ops.ed.undo_push(message="Bake Morph")
delete_with_x("B_to_C", 25)
out["deleted"] = state()
# What the camera sees at frame 25, where the deleted morph was: B and C, as without it.
camera_over(bpy.data.objects["A_to_B"], 128, 128)
render(tmp / "deleted_25.png", 25, "BLENDER_WORKBENCH")
bpy.data.objects.remove(bpy.data.objects["Cam"])
undo_and_redo(out, state)

# bpy.data.objects.remove, then the next depsgraph update.
bpy.data.objects.remove(bpy.data.objects["A_to_B"])
bpy.context.view_layer.update()
out["all_deleted"] = state()

# Without the handler, the next add-on action puts them right.
bpy.ops.emm.bake(source="A", target="B", start=1, length=10, transition_name="First")
bpy.ops.emm.bake(source="B", target="C", start=20, length=10, transition_name="Second")
stale_keys.unregister()
bpy.data.objects.remove(bpy.data.objects["Second"])
bpy.context.view_layer.update()
out["unhandled"] = state()
bpy.ops.emm.rebake(result="First")
out["after_rebake"] = state()

# A file saved with stale keys is put right when it is opened.
bpy.ops.emm.bake(source="B", target="C", start=20, length=10, transition_name="Third")
bpy.data.objects.remove(bpy.data.objects["Third"])
bpy.ops.wm.save_mainfile()
stale_keys.register()
bpy.ops.wm.open_mainfile(filepath=str(tmp / "deleted.blend"))
out["reopened"] = state()
emit(out)
"""


@pytest.fixture(scope="module")
def deleted(blender_module):
    """A -> B at 1, B -> C at 20; planes deleted by X, by a script, Undo and Redo."""
    facts = blender_module(HELPERS + SCENARIO, name="deleted")
    facts["tmp"] = blender_module.tmp
    return facts


def test_x_on_a_result_gives_its_titles_back_as_before_it(deleted):
    one, two, gone = deleted["one"], deleted["two"], deleted["deleted"]
    assert two["B"]["render"] == [[10.0, 1.0, K], [11.0, 0.0, K], [19.0, 0.0, K], [20.0, 1.0, K]]
    assert gone["results"] == ["A_to_B"]
    for title in "ABC":
        assert gone[title] == one[title], title
    assert gone["C"] == {"render": [], "viewport": [], "kept": False, "anim": False}
    assert gone["shown"] == {
        "0": ["A", "C"],
        "5": ["A_to_B", "C"],
        "15": ["B", "C"],
        "25": ["B", "C"],
        "35": ["B", "C"],
    }


def test_the_render_shows_both_titles_where_the_deleted_morph_was(deleted):
    rgba = np.asarray(Image.open(deleted["tmp"] / "deleted_25.png").convert("RGBA")) / 255
    seen = rgba[..., 3] > 0.5
    near = {
        name: int((seen & (np.abs(rgba[..., :3] - colour).max(axis=-1) < 0.2)).sum())
        for name, colour in (("A", RED), ("B", BLUE), ("C", GREEN))
    }
    assert near["A"] == 0 and near["B"] > 100 and near["C"] > 100, near


def test_undo_brings_the_result_back_with_its_keys_and_redo_deletes_them_again(deleted):
    assert deleted["undone"] == deleted["two"]
    assert deleted["undone"]["shown"]["25"] == ["B_to_C"]
    assert deleted["redone"] == deleted["deleted"]


def test_a_result_removed_by_a_script_leaves_no_keys(deleted):
    r = deleted["all_deleted"]
    assert r["results"] == []
    for title in "ABC":
        assert r[title] == {"render": [], "viewport": [], "kept": False, "anim": False}, title
    assert r["shown"]["5"] == ["A", "B", "C"]


def test_the_next_bake_re_derives_keys_a_deleted_result_left(deleted):
    stale = deleted["unhandled"]
    assert stale["results"] == ["First"]
    assert stale["C"]["render"] != []  # nothing ran: the deleted morph's keys are still there
    after = deleted["after_rebake"]
    for title in "ABC":
        assert after[title] == deleted["one"][title], title


def test_opening_a_file_saved_with_stale_keys_re_derives_them(deleted):
    r = deleted["reopened"]
    assert r["results"] == ["First"]
    for title in "ABC":
        assert r[title] == deleted["one"][title], title


GEOMETRY = f"""
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon.curves import FRAME_MARK
tmp = Path(os.environ["EMM_TMP"]) / "geometry"  # its own //emm, apart from the other file's
tmp.mkdir()
new_file()
text("A", "AB", color={RED})
text("B", "CD", color={BLUE})
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "geometry.blend"))
settings()

def state():
    objs, scene = bpy.data.objects, bpy.context.scene
    scene.frame_set(5)
    return {{
        "frames": sorted(o.name for o in objs if o.get(FRAME_MARK)),
        "results": sorted(o.name for o in objs if o.emm.is_result),
        "shown": sorted(o.name for o in objs if not o.hide_render and o.type != "CAMERA"),
        "collections": sorted(c.name for c in bpy.data.collections),
        "curves": len(bpy.data.curves),
    }}

out = {{"before": state()}}
camera_over(bpy.data.objects["A"], 128, 128)
render(tmp / "before_5.png", 5, "BLENDER_WORKBENCH")
bpy.ops.emm.bake(source="A", target="B", start=1, length=10, kind="GEOMETRY")
render(tmp / "baked_5.png", 5, "BLENDER_WORKBENCH")
out["baked"] = state()
bpy.ops.ed.undo_push(message="Bake Morph")
delete_with_x("A_to_B", 5)  # the Empty, which is what the panel and Remove call the result
out["deleted"] = state()
render(tmp / "deleted_5.png", 5, "BLENDER_WORKBENCH")
bpy.data.objects.remove(bpy.data.objects["Cam"])
undo_and_redo(out, state)

# A plane deleted by X, then the same pair baked again: the name is free (the folder
# holds the deleted plane's frames, for Undo).
def result():
    return next(o for o in bpy.data.objects if o.emm.is_result)

bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
first = result().emm.folder
delete_with_x(result().name, 5)
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
out["again"] = state()
out["folders"] = [first, result().emm.folder]
out["on_disk"] = sorted(p.name for p in (tmp / "emm").iterdir())

# A frame object unparented from a result that still exists is the user's to keep.
bpy.ops.emm.bake(source="A", target="B", start=1, length=10, kind="GEOMETRY",
                 transition_name="Keep")
kept = next(o for o in bpy.data.objects["Keep"].children if o.get(FRAME_MARK))
kept.parent = None
bpy.context.scene.collection.objects.link(bpy.data.objects.new("Other", None))
bpy.context.view_layer.update()
out["unparented_kept"] = bpy.data.objects.get(kept.name) is not None
emit(out)
"""


@pytest.fixture(scope="module")
def geometry_deleted(blender_module):
    """A -> B as geometry, its Empty deleted by X, Undo and Redo; then a plane deleted
    by X and the pair baked again."""
    facts = blender_module(HELPERS + GEOMETRY, name="geometry_deleted")
    facts["tmp"] = blender_module.tmp
    return facts


def test_x_on_a_geometry_result_takes_its_frame_objects_with_it(geometry_deleted):
    baked, gone = geometry_deleted["baked"], geometry_deleted["deleted"]
    assert len(baked["frames"]) == 10
    shown_frames = [n for n in baked["shown"] if n in baked["frames"]]
    assert len(shown_frames) == 1 and "A" not in baked["shown"], baked["shown"]
    # Before, the frame objects stayed, unparented and keyed: frame 5 showed the morph's
    # frame over the two titles the deletion had given back.
    assert gone["frames"] == [] and gone["results"] == []
    assert gone["shown"] == ["A", "B"]
    assert gone["collections"] == [] and gone["curves"] == geometry_deleted["before"]["curves"]


def test_the_render_where_a_deleted_geometry_result_was_is_the_one_from_before(geometry_deleted):
    def shot(name):
        path = geometry_deleted["tmp"] / "geometry" / f"{name}_5.png"
        return np.asarray(Image.open(path).convert("RGBA")) / 255

    before, baked, deleted = shot("before"), shot("baked"), shot("deleted")
    assert np.abs(baked - before).max() > 0.5  # the bake changed what frame 5 shows
    assert np.abs(deleted - before).max() < 0.02


def test_undo_brings_a_deleted_geometry_result_back_whole_and_redo_deletes_it(geometry_deleted):
    assert geometry_deleted["undone"] == geometry_deleted["baked"]
    assert geometry_deleted["redone"] == geometry_deleted["deleted"]


def test_a_pair_baked_again_after_x_gets_its_name_and_collection_back(geometry_deleted):
    # ... and frames of its own: the deleted plane's stay where they are, so that Ctrl+Z
    # brings back a plane that still shows them (test_remove_undo.py).
    again = geometry_deleted["again"]
    assert again["results"] == ["A_to_B"]
    assert again["collections"] == ["EMM A_to_B"]
    first, second = geometry_deleted["folders"]
    assert (first, second) == ("//emm/A_to_B", "//emm/A_to_B_2")
    assert geometry_deleted["on_disk"] == ["A_to_B", "A_to_B_2"]


def test_a_frame_object_unparented_from_a_live_result_is_left_alone(geometry_deleted):
    assert geometry_deleted["unparented_kept"]
