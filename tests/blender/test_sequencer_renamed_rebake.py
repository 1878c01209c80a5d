"""A renamed morph strip re-bakes into its own folder, whatever its new name: the name
of another morph's folder, or one with a slash or a backslash in it."""

from __future__ import annotations

SCENARIO = """
import hashlib
from pathlib import Path
from seq_helpers import compat, edit, text_strip

def frames(strip):
    folder = Path(bpy.path.abspath(strip.directory))
    return [hashlib.md5(p.read_bytes()).hexdigest() for p in sorted(folder.glob("*.png"))][1:]

scene = edit("renamed")
scene.frame_end = 120
text_strip("A", "EMM", 1, 1, 30, (1, 0, 0))
text_strip("B", "OK", 2, 21, 30, (0, 0, 1))
text_strip("C", "HI", 1, 61, 30, (0, 1, 0))
text_strip("D", "YO", 2, 81, 30, (1, 1, 0))
strips = compat.sequencer_strips(scene)
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
bpy.ops.emm.sequencer_morph(first="C", second="D", length=10)
ab, cd = strips["A_to_B"], strips["C_to_D"]
ab_frames = frames(ab)
ab.name, cd.name = "Intro", "A_to_B"  # C_to_D now bears the name of A_to_B's folder
out = {"ret": sorted(bpy.ops.emm.sequencer_rebake(result="A_to_B"))}
out["dirs"] = [ab.directory, cd.directory]
out["ab_kept"] = frames(ab) == ab_frames
for name in ("a/b", "x\\\\y"):
    cd.name = name
    try:
        out[name] = [sorted(bpy.ops.emm.sequencer_rebake(result=name)), cd.directory]
    except RuntimeError as exc:
        out[name] = str(exc)
emit(out)
"""


def test_a_renamed_morph_strip_rebakes_into_its_own_folder(blender):
    r = blender(SCENARIO, name="seq_renamed_rebake")
    assert r["ret"] == ["FINISHED"]
    # Before the fix the re-bake wrote into //emm/A_to_B/, A_to_B's (now Intro's) folder:
    # Intro played C -> D's frames.
    assert r["dirs"] == ["//emm/A_to_B/", "//emm/C_to_D/"] and r["ab_kept"]
    # ...and the names made folders: //emm/a/b/, and a write that failed at the backslash.
    assert r["a/b"] == [["FINISHED"], "//emm/C_to_D/"]
    assert r["x\\y"] == [["FINISHED"], "//emm/C_to_D/"], r["x\\y"]
