"""A strip on a channel between the two strips' that covers the lower one is refused:
the morph strip above both would bring that strip out in front of it. One that lies
clear of the titles is no reason to refuse."""

from __future__ import annotations

SCENARIO = """
from seq_helpers import compat, edit, text_strip
out = {}
for case in ("covering", "corner"):
    scene = edit(case)
    strips = compat.sequencer_strips(scene)
    text_strip("A", "EMM", 1, 1, 30, (1, 0, 0))
    text_strip("B", "OK", 5, 21, 30, (0, 0, 1))
    bg = compat.new_effect_strip(strips, "BG", "COLOR", 3, 1, 60)  # hides A, under B
    if case == "corner":
        bg.transform.scale_x = bg.transform.scale_y = 0.1
        bg.transform.offset_x, bg.transform.offset_y = -55, -30
    try:
        out[case] = sorted(bpy.ops.emm.sequencer_morph(first="A", second="B", length=10))
    except RuntimeError as exc:
        out[case] = str(exc)
    out[case + "_strips"] = sorted(s.name for s in strips)
emit(out)
"""


def test_a_strip_between_the_two_that_covers_the_lower_one_is_refused(blender):
    r = blender(SCENARIO, name="seq_between")
    # Before the fix the morph went to channel 6 and its first frame showed A, which BG
    # had hidden until then, popping out in front of BG.
    assert "'BG' on channel 3 lies between the two strips and covers 'A'" in r["covering"]
    assert r["covering_strips"] == ["A", "B", "BG"]
    assert r["corner"] == ["FINISHED"]
