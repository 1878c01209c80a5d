"""An input whose opacity a driver or the NLA animates is refused: the morph's hiding keys
would be overridden (the strip showing under the morph) or would override the user's fade."""

from __future__ import annotations

import pytest

SCENARIO = """
from seq_helpers import compat, edit, text_strip
def attempt(scene):
    before = (len(compat.sequencer_strips(scene)), len(compat.action_fcurves(scene)))
    try:
        bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
        message = "FINISHED"
    except RuntimeError as exc:
        message = str(exc).strip().splitlines()[-1]
    after = (len(compat.sequencer_strips(scene)), len(compat.action_fcurves(scene)))
    return {"message": message, "unchanged": before == after}
out = {}
scene = edit("driver")
a = text_strip("A", "EMM", 1, 1, 30, (1, 1, 1))
text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
a.driver_add("blend_alpha").driver.expression = "1.0"  # a rig's control
out["driver"] = attempt(scene)
scene = edit("nla")
a = text_strip("A", "EMM", 1, 1, 30, (1, 1, 1))
text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
a.blend_alpha = 0.0
a.keyframe_insert("blend_alpha", frame=1)
a.blend_alpha = 1.0
a.keyframe_insert("blend_alpha", frame=10)
anim = scene.animation_data
anim.nla_tracks.new().strips.new("Fade", 1, anim.action)  # pushed down
anim.action = None
out["nla"] = attempt(scene)
scene.frame_set(5)
out["nla_fade_at_5"] = a.blend_alpha
# The second strip fades out slowly over frames 10-50, across the morph (21-30): fine as
# a Bezier fade, refused where the curve's modifier, extrapolation or easing would break.
def fading(label, change):
    scene = edit(label)
    text_strip("A", "EMM", 1, 1, 30, (1, 1, 1))
    b = text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
    b.blend_alpha = 1.0
    b.keyframe_insert("blend_alpha", frame=10)
    b.blend_alpha = 0.0
    b.keyframe_insert("blend_alpha", frame=50)
    fc = next(f for f in compat.action_fcurves(scene) if f.data_path.endswith("blend_alpha"))
    change(fc)
    out[label] = attempt(scene)
fading("noise", lambda fc: fc.modifiers.new("NOISE"))
fading("extrapolated", lambda fc: setattr(fc, "extrapolation", "LINEAR"))
fading("sine", lambda fc: setattr(fc.keyframe_points[0], "interpolation", "SINE"))
fading("bezier", lambda fc: None)
emit(out)
"""


@pytest.fixture(scope="module")
def refusals(blender_module):
    return blender_module(SCENARIO, name="animated_opacity")


def test_driven_or_nla_opacity_is_refused(refusals):
    r = refusals
    # Before the fix both baked: the driver kept A on screen under the morph, and the
    # morph's keys in the scene's action replaced the NLA fade at every frame.
    assert "opacity of 'A' has a driver" in r["driver"]["message"]
    assert "keyed in the NLA strip 'Fade'" in r["nla"]["message"]
    assert r["driver"]["unchanged"] and r["nla"]["unchanged"]
    assert 0.2 < r["nla_fade_at_5"] < 0.8  # the fade still plays


def test_fades_the_hiding_keys_would_break_are_refused(refusals):
    r = refusals
    # Before the fix: Noise showed B under the morph, linear extrapolation hid it for 9
    # frames after, and a Sine fade split in two eased twice (0.25 off outside the morph).
    assert "F-curve modifier (Noise)" in r["noise"]["message"]
    assert "extrapolates linearly" in r["extrapolated"]["message"]
    assert "with Sine easing (from frame 10)" in r["sine"]["message"]
    assert all(r[k]["unchanged"] for k in ("noise", "extrapolated", "sine"))
    assert r["bezier"]["message"] == "FINISHED"
