"""Output: Geometry takes over from a bevelled title, and hands over to one, without a jump.

Two extruded, bevelled texts (size 1, extrude 0.1, bevel 0.02 and 0.05), and the same
converted to curve objects (bevel 0.05), are baked with kind GEOMETRY. Rendered in
Workbench from the front and from 35 degrees above the titles' plane (as
scripts/geometry_example.py looks at them): the source title on the frame before the
transition against the first geometry frame, and the last geometry frame against the
target title on the frame after it. Their silhouettes (pixels a render covers) have the
same area and overlap, where shrinking the frames a fifth of the bevel more than the
bevel grows them made them 5-14 % smaller.
"""

from __future__ import annotations

import pytest

START, LENGTH = 5, 10
# (title kind, bevel depth): texts, and texts converted to curves (Blender bevels both
# alike, outwards from the outline with sharp corners, in 4.2 and 5.0), and texts scaled
# 1.6 x wide and 0.8 x tall, whose bevel is stretched as they are.
CASES = (("FONT", 0.02), ("FONT", 0.05), ("CURVE", 0.05), ("STRETCHED", 0.05))
VIEWS = ("front", "above")

SCENE = f"""
new_file()
load_addon()
from emm_src.emm_addon import curves, transition
from emm_src.emm_addon.settings import Settings

tmp = Path(os.environ["EMM_TMP"])
facts = {{}}
for kind, bevel in {CASES!r}:
    new_file()
    src, tgt = bevelled_titles()
    for obj in (src, tgt):
        obj.data.bevel_depth = bevel
        if kind == "STRETCHED":
            obj.scale = (1.6, 0.8, 1.0)
        if kind == "CURVE":
            bpy.ops.object.select_all(action="DESELECT")
            obj.select_set(True)
            bpy.context.view_layer.objects.active = obj
            bpy.ops.object.convert(target="CURVE")
    src, tgt = bpy.data.objects["Src"], bpy.data.objects["Tgt"]
    bpy.context.view_layer.update()
    assert src.type == tgt.type == ("CURVE" if kind == "CURVE" else "FONT")
    pg = settings(start={START}, length={LENGTH}, resolution=512, kind="GEOMETRY")
    c = transition.plan(bpy.context, src, tgt, Settings.from_pg(pg), name="x").canvas
    base = curves.frame_matrix(c)
    sun, cam = sun_and_camera()
    assert sorted(bpy.ops.emm.bake(source="Src", target="Tgt")) == ["FINISHED"]
    # The titles' and the frames' renders on the frames where one takes over from the
    # other: the keys show the source before the start, the target after the last frame.
    # 55 degrees off the normal: 35 above the titles' plane.
    views = {{"front": (0, (c.width, c.height)), "above": (55, (512, 320))}}
    for view, (angle, res) in views.items():
        aim(sun, cam, base, c, angle, res)
        for end, fact in handoffs(tmp / f"{{kind}}{{bevel}}_{{view}}", {START}, {LENGTH}).items():
            facts[f"{{kind}} {{bevel}} {{view}} {{end}}"] = fact
emit(facts)
"""


@pytest.fixture(scope="module")
def handoffs(blender_module):
    """[title pixels, geometry frame pixels, IoU] per case, view and end of the transition."""
    return blender_module(SCENE, name="geometry_handoff", timeout=600)


@pytest.mark.parametrize("view", VIEWS)
@pytest.mark.parametrize(("kind", "bevel"), CASES)
@pytest.mark.parametrize("end", ("start", "end"))
def test_the_frame_next_to_a_bevelled_title_has_its_silhouette(handoffs, kind, bevel, view, end):
    title, geometry, iou = handoffs[f"{kind} {bevel} {view} {end}"]
    assert title > 1000  # the title is in the picture
    # Before: 5-14 % smaller (IoU 0.86-0.95); now within 1 % (IoU 0.99). Stretched, the
    # bevel was shrunk by its mean width each way, 3 % too little across and 6 % too much
    # down.
    assert abs(geometry / title - 1) <= 0.02, (title, geometry)
    assert iou >= 0.97, iou
