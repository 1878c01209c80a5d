"""A strip over both inputs during the morph (an adjustment layer, an overlay) is not
stepped over: the morph would go above it and escape the grade or cover the overlay."""

from __future__ import annotations

SCENARIO = """
from seq_helpers import compat, edit, text_strip
scene = edit("stack")
strips = compat.sequencer_strips(scene)
a = text_strip("A", "EMM", 1, 1, 30, (1, 1, 1))
b = text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
grade = compat.new_effect_strip(strips, "Grade", "ADJUSTMENT", 3, 1, 50)
def attempt():
    try:
        bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
    except RuntimeError as exc:
        return str(exc).strip().splitlines()[-1]
    result = next(s for s in compat.sequencer_strips(scene) if s.emm.is_result)
    channel = result.channel
    bpy.ops.emm.sequencer_remove(result=result.name)
    return channel
out = {"graded": attempt(), "names": sorted(s.name for s in strips)}
out["a_keys"] = len(list(compat.action_fcurves(scene)))
grade.mute = True  # a muted strip draws nothing: the morph may go above it
out["muted"] = attempt()
grade.mute = False
grade.frame_start = 40  # past the transition: channel 3 is free over frames 21-30
out["after"] = attempt()
# An opaque bar over the titles' upper half, on the channel above them.
bar = compat.new_effect_strip(strips, "Bar", "COLOR", 3, 1, 50)
bar.crop.min_y = 36
out["bar"] = attempt()
# The same bar cropped to a corner far from the titles is stepped over.
bar.crop.min_y, bar.crop.max_x = 64, 100
out["corner"] = attempt()
# A three-frame flash over everything in the middle of the morph (frames 25-27).
bar.crop.min_y = bar.crop.max_x = 0
bar.frame_final_duration = 3  # first, so that it never overlaps the grade at 40
bar.frame_start = 25
out["flash_at"] = [bar.channel, bar.frame_final_start, bar.frame_final_end]
out["flash"] = attempt()
emit(out)
"""


def test_a_strip_over_the_inputs_is_not_stepped_over(blender):
    r = blender(SCENARIO, name="stack")
    # Before the fix the morph went to channel 4, above the adjustment layer, so the
    # grade stopped applying during the morph.
    assert "adjustment strip 'Grade' on channel 3" in r["graded"], r["graded"]
    assert "move 'Grade' up a channel" in r["graded"]
    assert r["names"] == ["A", "B", "Grade"] and not r["a_keys"]  # nothing changed
    assert r["muted"] == 4
    assert r["after"] == 3
    # Before the fix the morph drew over the bar that covers the titles.
    assert "'Bar' on channel 3 covers the two strips" in r["bar"], r["bar"]
    assert r["corner"] == 4
    assert r["flash_at"] == [3, 25, 28]
    assert "'Bar' on channel 3 covers the two strips during the morph (frame 25)" in r["flash"]
