"""Bake "EMM" -> "OK" in a saved file: frames on disk, keys, image user, and renders."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

pytestmark = pytest.mark.blender

RED, BLUE = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)

SCENE = """
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import transition
from emm_src.emm_addon.settings import Settings
tmp = Path(os.environ["EMM_TMP"])
new_file()
a = text("Title1", "EMM", color=(1.0, 0.0, 0.0))
b = text("Title2", "OK", location=(0.3, -0.1, 0.0), color=(0.0, 0.0, 1.0))
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "titles.blend"))
settings(shader="EMISSION")
plan = transition.plan(bpy.context, a, b, Settings.from_pg(bpy.context.scene.emm_settings))
np.save(tmp / "mask_source.npy", plan.job.source)
np.save(tmp / "mask_target.npy", plan.job.target)
assert bpy.ops.emm.bake(source="Title1", target="Title2", start=5) == {"FINISHED"}
plane = bpy.data.objects["Title1_to_Title2"]
"""


@pytest.fixture(scope="module")
def baked(blender_module):
    """Bake once and collect the facts (keys, image user, renders) for the tests below."""
    facts = blender_module(
        SCENE
        + """
tex = transition.texture_node(plane)
user = tex.image_user
vis = {}
for f in (4, 5, 9, 14, 15):
    bpy.context.scene.frame_set(f)
    vis[f] = [a.hide_render, plane.hide_render, b.hide_render, a.hide_viewport,
              plane.hide_viewport, b.hide_viewport]
camera_over(plane, plan.canvas.width, plan.canvas.height)
renders = {}
for engine in ("CYCLES", "BLENDER_WORKBENCH"):
    for f in (4, 9, 15):
        render(tmp / f"{engine}_{f}.png", f, engine)
emit({
    "keys": {o.name: {p: fcurve_keys(o, p) for p in ("hide_render", "hide_viewport")}
             for o in (a, b, plane)},
    "vis": vis,
    "image": [tex.image.source, tex.image.filepath, list(tex.image.size)],
    "user": [user.frame_start, user.frame_duration, user.frame_offset, user.use_auto_refresh,
             user.use_cyclic],
    "collections": [c.name for c in plane.users_collection],
    "coll_objects": [o.name for o in plane.users_collection[0].objects],
    "folder": plane.emm.folder,
    "settings": [plane.emm.start, plane.emm.length, plane.emm.clusters, plane.emm.is_result,
                 plane.emm.source.name, plane.emm.target.name],
    "plane_size": list(plane.dimensions)[:2],
    "render_method": getattr(plane.active_material, "surface_render_method", None),
    "titles_unchanged": [tuple(a.location), a.data.body, tuple(b.location), b.data.body,
                         len(a.data.materials), len(b.data.materials)],
})
""",
        name="bake",
    )
    facts["tmp"] = blender_module.tmp
    return facts


def alpha(path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGBA"), np.float64)[..., 3] / 255


def iou(a: np.ndarray, b: np.ndarray) -> float:
    return float((a & b).sum() / max(1, (a | b).sum()))


def test_frames_on_disk(baked):
    folder = baked["tmp"] / "emm" / "Title1_to_Title2"
    files = sorted(p.name for p in folder.iterdir())
    assert files == [f"emm_{i:04d}.png" for i in range(1, 11)]
    # No staging or old folders left beside the frames.
    assert sorted(p.name for p in folder.parent.iterdir()) == ["Title1_to_Title2"]
    src = np.load(baked["tmp"] / "mask_source.npy")
    tgt = np.load(baked["tmp"] / "mask_target.npy")
    for i in range(1, 11):
        im = Image.open(folder / f"emm_{i:04d}.png")
        assert im.mode == "RGBA" and im.size == (src.shape[1], src.shape[0])
        assert (folder / f"emm_{i:04d}.png").stat().st_size > 100
        assert alpha(folder / f"emm_{i:04d}.png").sum() > 50  # every frame shows something
    assert ((alpha(folder / "emm_0001.png") > 0.5) == src).all()
    assert ((alpha(folder / "emm_0010.png") > 0.5) == tgt).all()
    mid = alpha(folder / "emm_0005.png") > 0.5
    assert iou(mid, src) < 0.9 and iou(mid, tgt) < 0.9  # really in between
    # Colour goes from red to blue, stored in the PNG as sRGB.
    rgb1 = np.asarray(Image.open(folder / "emm_0001.png").convert("RGBA"))[src][:, :3]
    rgb10 = np.asarray(Image.open(folder / "emm_0010.png").convert("RGBA"))[tgt][:, :3]
    assert (rgb1 == [255, 0, 0]).all() and (rgb10 == [0, 0, 255]).all()


def test_keys_and_visibility(baked):
    keys = baked["keys"]
    for path in ("hide_render", "hide_viewport"):
        assert keys["Title1"][path] == [[4.0, 0.0, "CONSTANT"], [5.0, 1.0, "CONSTANT"]]
        assert keys["Title1_to_Title2"][path] == [
            [4.0, 1.0, "CONSTANT"],
            [5.0, 0.0, "CONSTANT"],
            [15.0, 1.0, "CONSTANT"],
        ]
        assert keys["Title2"][path] == [[14.0, 1.0, "CONSTANT"], [15.0, 0.0, "CONSTANT"]]
    # (source, plane, target) hidden flags, render then viewport.
    vis = baked["vis"]
    assert vis["4"] == [False, True, True] * 2
    assert vis["5"] == vis["9"] == vis["14"] == [True, False, True] * 2
    assert vis["15"] == [True, True, False] * 2


def test_result_data(baked):
    assert baked["image"][0] == "SEQUENCE"
    assert baked["image"][1] == "//emm/Title1_to_Title2/emm_0001.png"
    assert baked["user"] == [5, 10, 0, True, False]
    assert baked["collections"] == ["EMM Title1_to_Title2"]
    assert baked["coll_objects"] == ["Title1_to_Title2"]
    assert baked["folder"] == "//emm/Title1_to_Title2"
    assert baked["settings"] == [5, 10, 60, True, "Title1", "Title2"]
    w, h = baked["image"][2]
    sw, sh = baked["plane_size"]
    assert abs(sw / sh - w / h) < 0.02 and sw > 1.0
    if baked["render_method"] is not None:
        # As the titles' new materials render, and as Blender's Image as Planes makes them.
        assert baked["render_method"] == "DITHERED"
    loc_a, body_a, loc_b, body_b, n_a, n_b = baked["titles_unchanged"]
    assert np.allclose(loc_a, [0, 0, 0]) and np.allclose(loc_b, [0.3, -0.1, 0.0], atol=1e-6)
    assert (body_a, body_b, n_a, n_b) == ("EMM", "OK", 1, 1)


def _rendered(baked, engine, frame):
    return (
        np.asarray(Image.open(baked["tmp"] / f"{engine}_{frame}.png").convert("RGBA"), np.float64)
        / 255
    )


@pytest.mark.parametrize("engine", ["CYCLES", "BLENDER_WORKBENCH"])
def test_renders(baked, engine):
    src = np.load(baked["tmp"] / "mask_source.npy")
    tgt = np.load(baked["tmp"] / "mask_target.npy")
    mid = alpha(baked["tmp"] / "emm" / "Title1_to_Title2" / "emm_0005.png") > 0.5
    before, during, after = (_rendered(baked, engine, f) for f in (4, 9, 15))
    # Before: the source's own shape; after: the target's; in the middle: the morph's frame.
    assert iou(before[..., 3] > 0.5, src) > 0.9
    assert iou(after[..., 3] > 0.5, tgt) > 0.9
    if engine == "BLENDER_WORKBENCH":
        # Workbench cuts textures out instead of blending: every pixel with alpha shows.
        mid = alpha(baked["tmp"] / "emm" / "Title1_to_Title2" / "emm_0005.png") > 0.1
    assert iou(during[..., 3] > 0.5, mid) > 0.9
    assert iou(during[..., 3] > 0.5, src) < 0.9 and iou(during[..., 3] > 0.5, tgt) < 0.9
    # Colour half-way from red to blue at frame 9 (alpha 4/9), flat under 'Standard'.
    inner = during[..., 3] > 0.99
    a = 4 / 9
    expected = (1 - a) * np.array(RED) + a * np.array(BLUE)
    srgb = np.where(expected <= 0.0031308, 12.92 * expected, 1.055 * expected ** (1 / 2.4) - 0.055)
    assert np.abs(np.median(during[inner][:, :3], axis=0) - srgb).max() < 0.03
    if engine == "CYCLES":
        # The titles' own emission colours, before and after.
        assert np.abs(np.median(before[before[..., 3] > 0.99][:, :3], axis=0) - RED).max() < 0.03
        assert np.abs(np.median(after[after[..., 3] > 0.99][:, :3], axis=0) - BLUE).max() < 0.03
    # No halo: partly covered pixels keep the colour (straight alpha, colour everywhere).
    edge = (during[..., 3] > 0.2) & (during[..., 3] < 0.8)
    if edge.sum() > 10:
        assert np.abs(np.median(during[edge][:, :3], axis=0) - srgb).max() < 0.08
