"""A -> B -> C: a title can end one transition and start the next; Remove takes only its keys."""

from __future__ import annotations

SCENARIO = """
import os
load_addon()
new_file()
a, b, c = text("A", "AB"), text("B", "CD"), text("C", "EF")
bpy.ops.wm.save_as_mainfile(filepath=os.path.join(os.environ["EMM_TMP"], "chain.blend"))
settings()
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
bpy.ops.emm.bake(source="B", target="C", start=20, length=10)
p1, p2 = bpy.data.objects["A_to_B"], bpy.data.objects["B_to_C"]
scene = bpy.context.scene
def shown():
    out = {}
    for f in (0, 5, 15, 25, 35):
        scene.frame_set(f)
        names = ("A", "A_to_B", "B", "B_to_C", "C")
        objs = [bpy.data.objects[n] for n in names if n in bpy.data.objects]
        out[f] = [o.name for o in objs if not o.hide_render]
    return out
out = {"keys_b": fcurve_keys(b, "hide_render"), "shown": shown()}
# Re-bake the first with a later start: only its own keys move.
p1.emm.start = 3
bpy.ops.emm.rebake(result="A_to_B")
out["keys_b_rebaked"] = fcurve_keys(b, "hide_render")
bpy.ops.emm.remove(result="A_to_B")
out["after_first_removed"] = {"keys_a": fcurve_keys(a, "hide_render"),
                              "keys_b": fcurve_keys(b, "hide_render"), "shown": shown()}
bpy.ops.emm.remove(result="B_to_C")
out["after_both_removed"] = [o.animation_data is None for o in (a, b, c)]
emit(out)
"""


def test_chain(blender):
    r = blender(SCENARIO, name="chain")
    k = "CONSTANT"
    assert r["keys_b"] == [[10.0, 1.0, k], [11.0, 0.0, k], [19.0, 0.0, k], [20.0, 1.0, k]]
    assert r["shown"] == {"0": ["A"], "5": ["A_to_B"], "15": ["B"], "25": ["B_to_C"], "35": ["C"]}
    assert r["keys_b_rebaked"] == [[12.0, 1.0, k], [13.0, 0.0, k], [19.0, 0.0, k], [20.0, 1.0, k]]
    first = r["after_first_removed"]
    assert first["keys_a"] == []
    assert first["keys_b"] == [[19.0, 0.0, k], [20.0, 1.0, k]]
    assert first["shown"] == {
        "0": ["A", "B"],
        "5": ["A", "B"],
        "15": ["A", "B"],
        "25": ["A", "B_to_C"],
        "35": ["A", "C"],
    }
    assert r["after_both_removed"] == [True, True, True]
