"""Unsaved files: re-bakes write over their temporary frames folder, and folders results
left are deleted once Undo can no longer bring the result back (never a user's folder)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SCENARIO = """
import hashlib, os, tempfile
from pathlib import Path
load_addon()
tmp = Path(os.environ["EMM_TMP"])

def files(folder):
    folder = Path(bpy.path.abspath(folder))
    return sorted(p.name for p in folder.iterdir()) if folder.is_dir() else None

def hashes(folder):
    folder = Path(bpy.path.abspath(folder))
    return {p.name: hashlib.sha1(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}

def holder(folder):
    return sorted(os.listdir(Path(folder).parent)) if Path(folder).parent.is_dir() else None

def result(name):
    return bpy.data.objects[name]

out = {}
new_file()
text("A", "AB"); text("B", "CD")
settings()

# Re-bake in the unsaved file: the same temporary folder, its frames replaced.
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
first = result("A_to_B").emm.folder
before = hashes(first)
result("A_to_B").emm.seed, result("A_to_B").emm.length = 5, 8
bpy.ops.emm.rebake(result="A_to_B")
out["rebake"] = {"temp": first.startswith(str(Path(tempfile.gettempdir()))),
                 "folder": result("A_to_B").emm.folder == first, "files": files(first),
                 "holder": holder(first), "changed": hashes(first) != before}

# A copy (Shift+D) re-baked gets a folder of its own; the original's stays as it was.
copy = result("A_to_B").copy()
bpy.context.scene.collection.objects.link(copy)
kept = hashes(first)
bpy.ops.emm.rebake(result=copy.name)
out["copy"] = {"own": copy.emm.folder != first, "original_same": hashes(first) == kept,
               "copy_files": len(files(copy.emm.folder))}
copy_folder = copy.emm.folder
bpy.ops.emm.remove(result=copy.name)
out["copy_removed_kept"] = files(copy_folder) is not None  # Undo may bring it back

# Saved, then re-baked: the frames go beside the .blend; the temporary folder stays
# while Undo can bring it back, and Undo does.
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "saved.blend"))
from emm_src.emm_addon import checks
out["saved_warning"] = checks.scene_problems(bpy.context.scene)
bpy.ops.ed.undo_push(message="saved")
bpy.ops.emm.rebake(result="A_to_B")
out["rebaked_warning"] = checks.scene_problems(bpy.context.scene)
bpy.ops.ed.undo_push(message="Re-bake Morph")
out["saved_rebake"] = {"folder": result("A_to_B").emm.folder, "temp_kept": files(first)}
bpy.ops.ed.undo()
out["undone"] = {"folder": result("A_to_B").emm.folder == first, "files": files(first)}
bpy.ops.ed.redo()
out["redone"] = result("A_to_B").emm.folder
# Another file opened: the temporary folders no result uses are gone; the frames beside
# the saved .blend are not.
new_file()
out["closed"] = {"first": files(first), "first_holder": holder(first),
                 "copy": files(copy_folder), "saved": len(files(str(tmp / "emm" / "A_to_B")))}

# Remove in an unsaved file: Undo brings the frames back; closing the file deletes them,
# but not a folder holding a file of the user's, nor a folder the user picked.
text("A", "AB"); text("B", "CD")
settings()
bpy.ops.emm.bake(source="A", target="B", start=1, length=10, transition_name="X")
bpy.ops.emm.bake(source="B", target="A", start=30, length=10, transition_name="Y")
settings(output_dir=str(tmp / "mine"))
bpy.ops.emm.bake(source="A", target="B", start=50, length=10, transition_name="Z")
x, y, z = (result(n).emm.folder for n in "XYZ")
bpy.ops.ed.undo_push(message="baked")
bpy.ops.emm.remove(result="X")
bpy.ops.ed.undo_push(message="Remove Morph")
out["removed"] = files(x) is not None
bpy.ops.ed.undo()
out["remove_undone"] = {"result": "X" in bpy.data.objects, "files": len(files(x))}
bpy.ops.ed.redo()
for name in "YZ":
    bpy.ops.emm.remove(result=name)
(Path(y) / "notes.txt").write_text("mine")
bpy.ops.wm.read_homefile(use_empty=True)
out["remove_closed"] = {"x": files(x), "x_holder": holder(x), "y": files(y), "z": files(z),
                        "z_picked": z}
emit(out)
"""


@pytest.fixture(scope="module")
def temp(blender_module):
    """Bakes, re-bakes and removes in unsaved files, then other files opened."""
    facts = blender_module(SCENARIO, name="temp")
    facts["tmp"] = str(blender_module.tmp)
    return facts


FRAMES = [f"emm_{i:04d}.png" for i in range(1, 11)]


def test_a_rebake_of_an_unsaved_file_writes_over_its_temporary_folder(temp):
    r = temp["rebake"]
    assert r["temp"] and r["folder"] and r["changed"]
    assert r["files"] == FRAMES[:8]
    assert r["holder"] == ["A_to_B"]  # no staging or old folders beside it


def test_a_copy_rebakes_into_a_folder_of_its_own(temp):
    assert temp["copy"] == {"own": True, "original_same": True, "copy_files": 8}


def test_a_left_temporary_folder_stays_while_undo_can_bring_it_back(temp):
    assert temp["copy_removed_kept"]
    assert temp["saved_rebake"]["folder"] == "//emm/A_to_B"
    assert temp["saved_rebake"]["temp_kept"] == FRAMES[:8]
    assert temp["undone"] == {"folder": True, "files": FRAMES[:8]}
    assert temp["redone"] == "//emm/A_to_B"
    assert temp["removed"]
    assert temp["remove_undone"] == {"result": True, "files": 10}


def test_closing_the_file_deletes_the_temporary_folders_results_left(temp):
    c = temp["closed"]
    assert c["first"] is None and c["first_holder"] is None and c["copy"] is None
    assert c["saved"] == 8  # frames beside a saved .blend stay
    r = temp["remove_closed"]
    assert r["x"] is None and r["x_holder"] is None


def test_a_folder_with_a_users_file_or_picked_by_the_user_is_never_deleted(temp):
    r = temp["remove_closed"]
    assert r["y"] == [*FRAMES, "notes.txt"]
    assert r["z_picked"].startswith(temp["tmp"]) and r["z"] == FRAMES


QUIT = """
import sys
sys.path[:0] = [{here!r}]
from bscene import *
load_addon()
new_file()
text("A", "AB"); text("B", "CD")
settings()
bpy.ops.emm.bake(source="A", target="B", start=1, length=10, transition_name="Q")
folder = bpy.data.objects["Q"].emm.folder
bpy.ops.emm.remove(result="Q")
print("EMM-FOLDER", folder, Path(folder).is_dir(), flush=True)
"""  # ends as Blender does when it quits: Python's exit handlers run


def test_quitting_deletes_the_temporary_folders_results_left(tmp_path):
    script = tmp_path / "quit.py"
    script.write_text(QUIT.format(here=str(Path(__file__).parent)))
    proc = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=300
    )
    line = next(ln for ln in proc.stdout.splitlines() if ln.startswith("EMM-FOLDER "))
    _, folder, there = line.split(" ")
    assert there == "True"  # removed, but Undo could still bring it back
    # (bpy 4.2 may crash tearing down its GPU context after that: the code is not checked)
    assert not Path(folder).exists() and not Path(folder).parent.exists()


def test_a_saved_file_whose_morph_is_in_a_temporary_folder_says_so(temp):
    # Baked before the first save, the frames stayed in /tmp after it, silently: a farm
    # (or the system emptying /tmp) would lose them. The re-bake moves them, and the
    # warning goes.
    (warning,) = temp["saved_warning"]
    assert "'A_to_B': its frames are in the temporary folder" in warning
    assert "re-bake it to keep them beside the .blend" in warning
    assert temp["rebaked_warning"] == []
