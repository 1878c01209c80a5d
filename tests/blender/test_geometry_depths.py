"""Output: Geometry between titles of different depths: the frames go from one to the other.

The frames had the source's extrude and bevel all the way, so into a title three times as
large (object scale), or one extruded three times as deep, the last frame was a third as
thick as the title that replaces it: seen from 35 degrees above the titles' plane its
silhouette had 0.63 of the target's area. Each frame now takes the depths between the
source's and the target's by its alpha.
"""

from __future__ import annotations

import pytest

START, LENGTH = 5, 4
CASES = ("scaled", "extruded")

SCENE = f"""
new_file()
load_addon()
from emm_src.emm_addon import curves, geometry_result, transition
from emm_src.emm_addon.settings import Settings

tmp = Path(os.environ["EMM_TMP"])
facts = {{}}
for case in {CASES!r}:
    new_file()
    src, tgt = bevelled_titles()
    if case == "scaled":
        tgt.scale = (3.0, 3.0, 3.0)
    else:
        tgt.data.extrude, tgt.data.bevel_depth = 0.3, 0.04
    bpy.context.view_layer.update()
    pg = settings(start={START}, length={LENGTH}, resolution=256, clusters=60, kind="GEOMETRY")
    c = transition.plan(bpy.context, src, tgt, Settings.from_pg(pg), name="x").canvas
    base = curves.frame_matrix(c)
    sun, cam = sun_and_camera()
    assert sorted(bpy.ops.emm.bake(source="Src", target="Tgt")) == ["FINISHED"]
    holder = bpy.context.view_layer.objects.active
    frames = geometry_result.frame_objects(holder)
    facts[case + " depths"] = [[o.data.extrude, o.data.bevel_depth] for o in frames]
    aim(sun, cam, base, c, 55, (256, 160))
    facts[case] = handoffs(tmp / case, {START}, {LENGTH})["end"]
emit(facts)
"""


@pytest.fixture(scope="module")
def depths(blender_module):
    return blender_module(SCENE, name="geometry_depths")


@pytest.mark.parametrize("case", CASES)
def test_the_frames_go_from_the_sources_depth_to_the_targets(depths, case):
    steps = depths[case + " depths"]
    # In the source's units: the target's 0.1 x 3 (or 0.3) deep, bevelled 0.02 x 3 (0.04).
    end = (0.3, 0.06) if case == "scaled" else (0.3, 0.04)
    assert steps[0] == pytest.approx([0.1, 0.02]) and steps[-1] == pytest.approx(end)
    assert all(a[0] <= b[0] for a, b in zip(steps, steps[1:], strict=False))


@pytest.mark.parametrize("case", CASES)
def test_the_last_frame_seen_from_above_has_the_targets_silhouette(depths, case):
    title, frame, iou = depths[case]
    assert title > 1000
    # Before: 0.63 of the target's area (scaled) from 35 degrees above.
    assert abs(frame / title - 1) <= 0.03 and iou >= 0.93, depths[case]
