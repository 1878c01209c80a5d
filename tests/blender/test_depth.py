"""Titles in parallel planes at different depths, seen through a perspective camera: the
morph goes from the source's plane to the target's, so neither end jumps."""

from __future__ import annotations

import pytest

SCENARIO = """
load_addon()
from emm_src.emm_addon import compat
tmp = saved_file("depth")
scene = bpy.context.scene
a = text("A", "AB", color=(1.0, 0.0, 0.0))
b = text("B", "OK", location=(0.2, 0.0, 2.0), color=(0.0, 0.0, 1.0))  # 2 nearer the camera
cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
cam.location = (0.8, -0.5, 6.0)
scene.collection.objects.link(cam)
scene.camera = cam
r = scene.render
r.resolution_x, r.resolution_y, r.resolution_percentage = 96, 64, 100
r.film_transparent = True
r.image_settings.file_format, r.image_settings.color_mode = "PNG", "RGBA"
scene.view_settings.view_transform = "Standard"
scene.world = None
out = {}

def masks(tag):
    return {f: render(tmp / f"{tag}_{f}.png", f, "CYCLES")[..., 3] > 0.5 for f in (5, 6, 15, 16)}

def iou(m, f, g):
    return float((m[f] & m[g]).sum() / max(1, (m[f] | m[g]).sum()))

for kind in ("PLANE", "GEOMETRY"):
    settings(resolution=64, clusters=30, shader="EMISSION", kind=kind)
    bpy.ops.emm.bake(source="A", target="B", start=6, length=10, transition_name=kind)
    result = bpy.data.objects[kind]
    m = masks(kind)
    zs = []
    for f in (6, 11, 15):
        scene.frame_set(f)
        zs.append(round(result.matrix_world.translation.z, 4))
    out[kind] = {"start": iou(m, 5, 6), "end": iou(m, 15, 16), "z": zs,
                 "area": [int(m[f].sum()) for f in (5, 6, 15, 16)]}
    bpy.ops.emm.remove(result=kind)

# Back in one plane, a re-bake leaves the plane where it is (no location keys).
bpy.ops.emm.bake(source="A", target="B", start=6, length=10, transition_name="Moved")
b.location.z = 0.0
bpy.ops.emm.rebake(result="Moved")
out["rebaked_keys"] = [fc.data_path for fc in compat.action_fcurves(bpy.data.objects["Moved"])]
emit(out)
"""


@pytest.fixture(scope="module")
def depth(blender_module):
    return blender_module(SCENARIO, name="depth")


@pytest.mark.parametrize("kind", ["PLANE", "GEOMETRY"])
def test_a_nearer_target_is_met_where_it_stands(depth, kind):
    r = depth[kind]
    # The nearer "OK" looks larger: before the fix the last frame showed it at the source's
    # depth, a third smaller and off its place (IoU 0.08 with the title right after).
    assert r["area"][3] > 1.3 * r["area"][0]
    assert r["start"] > 0.85 and r["end"] > 0.85, r
    # The result starts in the source's plane, ends in the target's, half-way between.
    start, middle, end = r["z"]
    assert start == pytest.approx(0.0, abs=1e-4) and end == pytest.approx(2.0, abs=1e-4)
    assert 0.5 < middle < 1.5


def test_titles_in_one_plane_leave_the_result_unkeyed_in_place(depth):
    assert "location" not in depth["rebaked_keys"]
    assert set(depth["rebaked_keys"]) == {"hide_viewport", "hide_render"}
