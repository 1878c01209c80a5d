"""Output: Geometry of a title whose world matrix is sheared: frames with its silhouette.

A text parented to an Empty scaled 4 x wide, itself turned 45 degrees, has X and Y axes
that are not square to each other: its bevel grows the outline by an ellipse turned off
them. The frames took the lengths of the title's axes as their scale (a disk of 2.9 x the
bevel for an ellipse of 4 x 1), shrank the outlines by that disk and lost the strokes
thinner than it. Rendered in Workbench from the front and from 35 degrees above the
titles' plane: the title on the frame before the transition against the first frame,
the last frame against the target on the frame after it.
"""

from __future__ import annotations

import pytest

START, LENGTH = 5, 3
VIEWS = ("front", "above")

SCENE = f"""
import math
new_file()
load_addon()
from emm_src.emm_addon import curves, transition
from emm_src.emm_addon.settings import Settings

tmp = Path(os.environ["EMM_TMP"])
src, tgt = bevelled_titles()
parent = bpy.data.objects.new("Parent", None)
bpy.context.scene.collection.objects.link(parent)
parent.scale = (4.0, 1.0, 1.0)
for obj in (src, tgt):
    obj.data.bevel_depth = 0.05
    obj.parent = parent
    obj.rotation_euler.z = math.radians(45)
bpy.context.view_layer.update()
pg = settings(start={START}, length={LENGTH}, resolution=256, clusters=60, kind="GEOMETRY")
c = transition.plan(bpy.context, src, tgt, Settings.from_pg(pg), name="x").canvas
base = curves.frame_matrix(c)
sun, cam = sun_and_camera()
assert sorted(bpy.ops.emm.bake(source="Src", target="Tgt")) == ["FINISHED"]
facts = {{}}
for view, (angle, res) in {{"front": (0, (c.width, c.height)), "above": (55, (256, 160))}}.items():
    aim(sun, cam, base, c, angle, res)
    for end, fact in handoffs(tmp / view, {START}, {LENGTH}).items():
        facts[f"{{view}} {{end}}"] = fact
emit(facts)
"""


@pytest.fixture(scope="module")
def handoffs(blender_module):
    """[title pixels, geometry frame pixels, IoU] per view and end of the transition."""
    return blender_module(SCENE, name="sheared_title")


@pytest.mark.parametrize("view", VIEWS)
@pytest.mark.parametrize("end", ("start", "end"))
def test_the_frame_next_to_a_sheared_title_has_its_silhouette(handoffs, view, end):
    title, geometry, iou = handoffs[f"{view} {end}"]
    assert title > 1000  # the title is in the picture
    # Before: IoU 0.59 from the front, the frames 35 % smaller than the title.
    assert abs(geometry / title - 1) <= 0.03, (title, geometry)
    assert iou >= 0.95, iou
