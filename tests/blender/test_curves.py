"""The morph as real geometry: one extruded, bevelled curve object per frame, in real Blender.

Two extruded, bevelled texts are planned and morphed as a bake does; each frame's
outlines become a curve object (emm_addon.curves). Rendered with Cycles: from the front
the mid frame is the morph's labelling, at a grazing angle it is solid and lit, and the
saved file renders the same in a Blender without the add-on (Cycles, Workbench, EEVEE).
"""

from __future__ import annotations

import numpy as np
import pytest

from core import outline

LENGTH = 10
START = 5
MID = LENGTH // 2

SCENE = f"""
new_file()
load_addon()
from emm_src.core import morph
from dataclasses import replace
from emm_src.emm_addon import curves, geometry, transition
from emm_src.emm_addon.settings import Settings

scene = bpy.context.scene
tmp = Path(os.environ["EMM_TMP"])

src, tgt = bevelled_titles()
titles_before = fingerprint()["objects"]

plan = transition.plan(
    bpy.context, src, tgt, Settings(resolution=128, clusters=60, length={LENGTH}, start={START}),
    name="T",
)
job = plan.job
result = morph(job.source, job.target, job.alphas, **job.morph_options)
coll = bpy.data.collections.new("EMM T geometry")
scene.collection.children.link(coll)
counts_before = fingerprint()["counts"]
look = curves.look_of(src)
polygons = curves.frame_outlines(result.frames, plan.canvas, look)
blend = curves.blend_material(look.materials[0], geometry.object_color(src), "EMM T geometry")
look = replace(look, materials=(blend,))
scene.frame_current = {START} + 2
objs = curves.build(polygons, plan.canvas, look, coll, {START}, "T", job.colors)
# Before any frame change the static values show: the current frame's object alone.
static = [[o.name for o in objs if not getattr(o, p)] for p in ("hide_viewport", "hide_render")]
scene.frame_set({START})

# Which frame objects each frame shows, in the viewport and in renders.
shown = {{}}
for f in range({START} - 2, {START} + {LENGTH} + 2):
    scene.frame_set(f)
    shown[f] = [
        [o.name for o in objs if not o.hide_viewport and o.visible_get()],
        [o.name for o in objs if not o.hide_render],
    ]

c = plan.canvas
sun, cam = sun_and_camera()
base = curves.frame_matrix(c)

def view(angle, res):
    aim(sun, cam, base, c, angle, res)

def shot(name, frame, *only, engine="CYCLES"):
    # Titles have no keys here: hide them by hand; frame objects follow their keys.
    src.hide_render, tgt.hide_render = src not in only, tgt not in only
    return render(tmp / f"{{name}}.png", frame, engine)

after = {START} + {LENGTH} + 3  # a frame without any frame object
facts = {{"shown": shown, "static": static, "canvas": [c.width, c.height]}}
view(0, (c.width, c.height))
front = shot("front_mid", {START} + {MID})
labels = result.frames[{MID}] >= 0.5
sil = front[..., 3] >= 0.5
facts["front_iou"] = float((sil & labels).sum() / (sil | labels).sum())
facts["labels"] = labels.tolist()
# 2048 px wide: 16 render pixels to a morph pixel, where a pixel staircase would show.
view(0, (2048, round(2048 * c.height / c.width)))
shot("front_2048", {START} + {MID}, engine="BLENDER_WORKBENCH")
view(0, (c.width, c.height))
# Colour: green over red of the lit pixels, frame by frame, against the colours asked for.
facts["green_red"] = []
for i in (0, {MID}, {LENGTH} - 1):
    img = shot(f"front_{{i}}", {START} + i)
    srgb = img[..., :3][img[..., 3] >= 0.99].mean(axis=0)
    rgb = np.where(srgb <= 0.04045, srgb / 12.92, ((srgb + 0.055) / 1.055) ** 2.4)
    facts["green_red"].append([float(rgb[1] / rgb[0]), float(job.colors[i][1] / job.colors[i][0])])
view(80, (256, 96))
areas, light = {{}}, {{}}
for name, frame, only in (
    ("src", after, (src,)), ("tgt", after, (tgt,)), ("mid", {START} + {MID}, ()),
):
    img = shot("grazing_" + name, frame, *only)
    cover = img[..., 3] >= 0.5
    rgb = img[..., :3][cover]
    areas[name] = int(cover.sum())
    light[name] = [float(rgb.mean()), float((rgb.max(axis=1) < 0.05).mean())]
facts["grazing_areas"], facts["grazing_light"] = areas, light
src.hide_render = tgt.hide_render = False
now = fingerprint()["objects"]
facts["titles"] = [[now[n], titles_before[n]] for n in ("Src", "Tgt")]
facts["types"] = sorted({{o.type for o in objs}})
facts["fill_modes"] = sorted({{o.data.fill_mode for o in objs}})
tgt.data.fill_mode = "FRONT"
facts["front_only"] = curves.look_of(tgt).fill_mode
tgt.data.fill_mode = "BOTH"
facts["spline_types"] = sorted({{s.type for o in objs for s in o.data.splines}})
facts["materials"] = sorted({{m.name for o in objs for m in o.data.materials}})
src.hide_render = tgt.hide_render = True  # so the farm render below shows the morph alone
view(0, (c.width, c.height))
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "geometry.blend"))
curves.remove(objs)
bpy.data.objects.remove(sun)  # added after counts_before, for the renders
bpy.data.objects.remove(cam)
# Renders add a Render Result image; everything else must be as before build().
facts["counts"] = [
    {{k: v for k, v in counts.items() if k != "images"}}
    for counts in (fingerprint()["counts"], counts_before)
]
emit(facts)
"""

FARM = f"""
# A Blender that never loaded the add-on, and the file moved to another folder (a farm).
import shutil
moved = Path(os.environ["EMM_TMP"]) / "farm" / "moved.blend"
moved.parent.mkdir(exist_ok=True)
shutil.copy(Path(os.environ["EMM_TMP"]) / "geometry.blend", moved)
bpy.ops.wm.open_mainfile(filepath=str(moved))
assert "emm_src" not in sys.modules
scene = bpy.context.scene
facts = {{}}
eevee = "BLENDER_EEVEE" if bpy.app.version >= (5, 0, 0) else "BLENDER_EEVEE_NEXT"
for key, engine in (("CYCLES", "CYCLES"), ("WORKBENCH", "BLENDER_WORKBENCH"), ("EEVEE", eevee)):
    img = render(Path(os.environ["EMM_TMP"]) / f"farm_{{key}}.png", {START} + {MID}, engine)
    facts[key] = (img[..., 3] >= 0.5).tolist()
first = render(Path(os.environ["EMM_TMP"]) / "farm_first.png", {START}, "CYCLES")
facts["first"] = (first[..., 3] >= 0.5).tolist()
emit(facts)
"""


@pytest.fixture(scope="module")
def built(blender_module):
    """The scene's facts, and the folder holding its renders and saved file."""
    return blender_module(SCENE, name="curves"), blender_module


def test_exactly_one_frame_object_shows_on_each_frame_of_the_transition(built):
    facts, _ = built
    for frame, (viewport, rendered) in facts["shown"].items():
        frame = int(frame)
        inside = START <= frame < START + LENGTH
        expected = [f"T {frame - START + 1:04d}"] if inside else []
        assert viewport == expected and rendered == expected, frame
    assert facts["static"] == [["T 0003"], ["T 0003"]]


def test_frame_objects_are_plain_filled_curves_with_the_source_material(built):
    facts, _ = built
    assert facts["types"] == ["CURVE"] and facts["spline_types"] == ["POLY"]
    assert facts["fill_modes"] == ["BOTH"] and facts["front_only"] == "FRONT"  # the title's
    assert facts["materials"] == ["EMM T geometry"]
    for now, before in facts["titles"]:
        assert now == before


def test_front_view_of_the_mid_frame_is_the_morphs_labelling(built):
    facts, _ = built
    assert facts["front_iou"] >= 0.9, facts["front_iou"]


def _stair_corners(mask: np.ndarray, step: int) -> int:
    """Turns of over 40 degrees between two edges shorter than 1.5 steps: a staircase's.

    The outline is simplified within a quarter step first, so the render's own pixels
    (aliasing) do not count, only steps of `step` pixels.
    """
    count = 0
    for ring in outline.trace(mask.astype(float)):
        ring = outline.simplify(ring, step / 4)
        d0 = ring - np.roll(ring, 1, axis=0)
        d1 = np.roll(ring, -1, axis=0) - ring
        short = (np.hypot(*d0.T) < 1.5 * step) & (np.hypot(*d1.T) < 1.5 * step)
        cross, dot = d0[:, 0] * d1[:, 1] - d0[:, 1] * d1[:, 0], (d0 * d1).sum(axis=1)
        count += int((short & (np.abs(np.arctan2(cross, dot)) > np.radians(40))).sum())
    return count


def test_no_staircase_of_the_morphs_pixels_at_2048_px(built):
    from PIL import Image

    facts, run = built
    labels = np.array(facts["labels"])
    with Image.open(run.tmp / "front_2048.png") as img:
        render = np.asarray(img)[..., 3] >= 128
    step = render.shape[1] // labels.shape[1]
    assert step >= 8
    # What the morph's pixels look like blown up: square steps (the image plane up
    # close), or the steps cut at 45 degrees (outlines traced from the hard labels).
    blocky = np.kron(labels, np.ones((step, step), bool))
    chamfered = outline.fill([r * step for r in outline.trace(labels.astype(float))], blocky.shape)
    assert _stair_corners(blocky, step) >= 30 and _stair_corners(chamfered, step) >= 20
    # The geometry, rendered: its outline is vector, from the soft frame.
    assert _stair_corners(render, step) <= 3


def test_the_colour_goes_from_the_sources_to_the_targets_as_on_the_plane(built):
    facts, _ = built
    (first, want_first), (mid, want_mid), (last, want_last) = facts["green_red"]
    assert want_first > want_mid > want_last  # white to orange
    for got, want in facts["green_red"]:
        assert got == pytest.approx(want, abs=0.05), facts["green_red"]


def test_remove_deletes_the_objects_curves_keys_and_blend_material(built):
    facts, _ = built
    after, before = facts["counts"]
    assert after == before


def test_at_a_grazing_angle_the_mid_frame_is_solid_and_its_walls_lit(built):
    facts, _ = built
    areas, light = facts["grazing_areas"], facts["grazing_light"]
    mean = (areas["src"] + areas["tgt"]) / 2
    # A flat plane would cover about cos(80) of the face area, some 30 % of the titles'.
    assert areas["mid"] >= 0.7 * mean, areas
    mid_brightness, mid_black = light["mid"]
    src_brightness, _ = light["src"]
    # Lit like the source title (same material, same light), hardly any black pixel.
    assert mid_brightness >= 0.6 * src_brightness, light
    assert mid_black <= 0.1, light


def test_the_saved_file_renders_the_morph_without_the_add_on(built):
    _, run = built
    facts = run(FARM, name="farm")
    from PIL import Image

    with Image.open(run.tmp / "front_mid.png") as img:
        before = np.asarray(img)[..., 3] >= 128
    for engine in ("CYCLES", "WORKBENCH", "EEVEE"):
        after = np.array(facts[engine])
        iou = (after & before).sum() / (after | before).sum()
        assert iou >= 0.98, (engine, iou)
    first = np.array(facts["first"])
    assert first.any() and (first & before).sum() < first.sum()  # another frame's shape


NESTED = """
# Rings inside holes inside rings: Blender's fill must agree with the even-odd labelling,
# and the canvas -> object mapping must put every pixel where the image plane shows it.
new_file()
load_addon()
from mathutils import Vector
from emm_src.core import outline
from emm_src.emm_addon import curves, raster

h, w = 48, 64
y, x = np.mgrid[0:h, 0:w] + 0.5
r = np.hypot(x - 30, y - 22)
# A disk with a ring-shaped hole, the island in that hole, and a box apart.
labels = ((r < 20) & ~((r >= 9) & (r < 14))) | ((x > 56) & (y > 38))
canvas = raster.Canvas(
    origin=np.array([1.0, 2.0, 0.5]), u=np.array([0.0, 1.0, 0.0]), v=np.array([0.0, 0.0, 1.0]),
    normal=np.array([1.0, 0.0, 0.0]), u0=-0.3, v0=0.1, pixel=0.05, width=w, height=h,
)
coll = bpy.context.scene.collection
rings = outline.outlines(labels.astype(float))
facts = {"labels": labels.tolist()}
# A title scaled unevenly keeps its scale on the frames, and a parent somewhere else
# (a result's holder) leaves them in place: the same pixels must come out.
holder = bpy.data.objects.new("Holder", None)
coll.objects.link(holder)
holder.location, holder.rotation_euler = (3.0, 1.0, -2.0), (0.3, 0.2, 1.0)
bpy.context.view_layer.update()
for frame, scale, parent in (
    (1, (1.0, 1.0, 1.0), None), (2, (2.0, 0.5, 3.0), None), (3, (1.0, 1.0, 1.0), holder),
):
    look = curves.Look(extrude=0.02, scale=scale)
    (obj,) = curves.build([rings], canvas, look, coll, frame, f"N{frame}", parent=parent)
    bpy.context.scene.frame_set(frame)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(depsgraph)
    inv = obj.matrix_world.inverted()
    hits = np.zeros((h, w), bool)
    for i in range(h):
        for j in range(w):
            # The world point of pixel (i, j) on the canvas, as raster.rasterize maps it.
            pu = canvas.u0 + (j + 0.5) * canvas.pixel
            pv = canvas.v0 + (h - i - 0.5) * canvas.pixel
            p = canvas.origin + pu * canvas.u + pv * canvas.v
            start = inv @ Vector(p + canvas.normal)
            direction = (inv.to_3x3() @ Vector(-canvas.normal)).normalized()
            hits[i, j] = ev.ray_cast(start, direction)[0]
    facts[str(frame)] = [hits.tolist(), len(obj.data.splines)]

# A title bevelled with a custom profile: the frames get the same profile.
title = bpy.data.objects.new("Title", bpy.data.curves.new("Title", "FONT"))
title.data.body, title.data.extrude, title.data.bevel_depth = "A", 0.05, 0.02
title.data.bevel_mode = "PROFILE"
prof = title.data.bevel_profile
prof.points.add(0.8, 0.6).handle_type_1 = "VECTOR"
prof.points.add(0.3, 0.9)
prof.update()
(obj,) = curves.build([rings], canvas, curves.look_of(title), coll, 4, "P")

def points(profile):
    return [[*map(lambda v: round(v, 4), p.location), p.handle_type_1, p.handle_type_2]
            for p in profile.points]

facts["profiles"] = [points(prof), points(obj.data.bevel_profile), obj.data.bevel_mode]
emit(facts)
"""


def test_nested_outlines_fill_even_odd_where_the_plane_shows_the_pixels(blender):
    facts = blender(NESTED, name="nested")
    labels = np.array(facts["labels"])
    for frame in ("1", "2", "3"):
        hits, splines = np.array(facts[frame][0]), facts[frame][1]
        assert splines == 4  # the disk, its hole, the island in the hole, the box
        assert (hits != labels).sum() <= 2, (frame, (hits != labels).sum())
    title, frame, mode = facts["profiles"]
    assert len(title) == 4 and "VECTOR" in title[1] + title[2]
    assert frame == title and mode == "PROFILE"
