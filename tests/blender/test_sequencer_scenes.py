"""A sequencer morph asked of a scene without strips says which scene has them."""

from __future__ import annotations

SCENARIO = """
from seq_helpers import compat, edit, text_strip
scene = edit("scenes")
scene.name = "Edit"
text_strip("A", "EMM", 1, 1, 30, (1, 1, 1))
text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
shot = bpy.data.scenes.new("Shot")
shot.sequence_editor_create()  # an editor, but empty
out = {}
try:
    with bpy.context.temp_override(scene=shot, sequencer_scene=shot):
        bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
    out["shot"] = "FINISHED"
except RuntimeError as exc:
    out["shot"] = str(exc).strip().splitlines()[-1]
# The command line in a scene with no sequencer at all (the panel's operator is greyed).
import contextlib, io
from emm_src.emm_addon import cli
fresh = bpy.data.scenes.new("Fresh")
buf = io.StringIO()
with bpy.context.temp_override(scene=fresh), contextlib.redirect_stdout(buf):
    out["fresh_rc"] = cli.execute(["sequencer", "--first", "A", "--second", "B", "--no-save"])
out["fresh"] = buf.getvalue()
emit(out)
"""


def test_a_scene_without_strips_names_the_one_with_them(blender):
    r = blender(SCENARIO, name="seq_scenes")
    # Before the fix: "The scene has no sequencer strips; add two strips first".
    assert "scene 'Shot' has no sequencer strips; the scene 'Edit' has strips" in r["shot"]
    assert "-S 'Edit' -c emm" in r["shot"]
    assert "scene 'Fresh' has no sequencer strips; the scene 'Edit'" in r["fresh"]
    assert r["fresh_rc"] == 1
