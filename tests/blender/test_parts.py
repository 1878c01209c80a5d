"""Part labels for per-letter morphs: one per character, spline island and mesh piece.

Every case takes its canvas and mask from the bake's own plan, so "agrees with the mask"
means with the silhouette the bake morphs.
"""

from __future__ import annotations

import pytest

SCENARIO = """
from mathutils import Vector
load_addon()
from emm_src.emm_addon import geometry, parts, raster, transition
from emm_src.emm_addon.settings import Settings
from scipy import ndimage
out = {}
new_file()
RES = 256

def plan(obj, as_target=False):
    # A small square inside the object's box keeps the canvas the object's own; as the
    # source of a plan it lies in a plane in front of the object's, parallel to it.
    ref = bpy.data.objects.get("Ref")
    if ref is None:
        me = bpy.data.meshes.new("Ref")
        me.from_pydata([(0, 0, 0), (0.1, 0, 0), (0.1, 0.1, 0), (0, 0.1, 0)], [], [(0, 1, 2, 3)])
        ref = bpy.data.objects.new("Ref", me)
        bpy.context.scene.collection.objects.link(ref)
    bpy.context.view_layer.update()
    ref.location = obj.matrix_world.translation + Vector((0.05, 0.05, 0.5 * as_target))
    s = Settings.from_pg(settings(resolution=RES, clusters=8))
    if as_target:
        return transition.plan(bpy.context, ref, obj, s)
    return transition.plan(bpy.context, obj, ref, s)

def labelled(obj, as_target=False):
    p = plan(obj, as_target)
    mask = p.job.target if as_target else p.job.source
    lab = parts.part_labels(obj, bpy.context.evaluated_depsgraph_get(), p.canvas, mask)
    return lab, mask, p.canvas

def mask_on(obj, canvas):
    tris = geometry.world_triangles(obj, bpy.context.evaluated_depsgraph_get())
    return raster.rasterize(raster.project(tris, canvas.origin, canvas.u, canvas.v), canvas)

def drop(obj):
    data = obj.data
    bpy.data.objects.remove(obj)
    bpy.data.curves.remove(data)

def found(lab, mask):
    ids = [int(k) for k in np.unique(lab) if k > 0]
    centres = ndimage.center_of_mass(mask, lab, ids) if ids else []
    return {
        "dtype": str(lab.dtype), "shape_ok": lab.shape == mask.shape, "ids": ids,
        "mismatch": int(((lab > 0) != mask).sum()), "area": int(mask.sum()),
        "sizes": [int((lab == k).sum()) for k in ids],
        "x": [float(c[1]) for c in centres], "y": [float(c[0]) for c in centres],
        "pieces": [int(ndimage.label(lab == k, np.ones((3, 3)))[1]) for k in ids],
    }

def pixel(canvas, world):
    rel = np.array(world, float) - canvas.origin
    x = (rel @ canvas.u - canvas.u0) / canvas.pixel
    y = canvas.height - (rel @ canvas.v - canvas.v0) / canvas.pixel
    return int(y), int(x)

def disk_labels(lab, canvas, centre, radius):
    # The labels of every pixel whose centre lies within `radius` (world units) of `centre`.
    i, j = np.mgrid[0:canvas.height, 0:canvas.width]
    ci, cj = pixel(canvas, centre)
    r = radius / canvas.pixel
    return sorted({int(k) for k in np.unique(lab[(i - ci) ** 2 + (j - cj) ** 2 < r * r])})

# -- text: one part per character, checked against the text's own prefixes ----------------
word = text("Word", "v1.2")
lab, mask, canvas = labelled(word)
out["v12"] = found(lab, mask)
def prefixes(obj, lab, canvas):
    # Parts 1..k against the text's first k characters alone (same layout): [wrong, area].
    body, res = obj.data.body, []
    for k in range(1, len(body)):
        pre = text("Prefix", body[:k], location=obj.location)
        pre.data.space_character = obj.data.space_character
        bpy.context.view_layer.update()
        pm = mask_on(pre, canvas)
        res.append([int(((lab >= 1) & (lab <= k) != pm).sum()), int(pm.sum())])
        drop(pre)
    return res

out["v12"]["prefix"] = prefixes(word, lab, canvas)

spaced = text("Spaced", "A B")
lab, mask, _ = labelled(spaced)
out["a_b"] = found(lab, mask)
# The target of a bake is seen in the source's plane (here in front of it): the same parts.
lab, mask, _ = labelled(spaced, as_target=True)
out["a_b_target"] = found(lab, mask)

# Squeezed letters overlap; every pixel of the mask still has exactly one part.
squeezed = text("Squeezed", "AVAWAY")
squeezed.data.space_character = 0.2
lab, mask, canvas = labelled(squeezed)
out["squeezed"] = found(lab, mask)
out["squeezed"]["prefix"] = prefixes(squeezed, lab, canvas)
# The letters' own areas, each alone on the same canvas, add up to more than the word.
alone = 0
for ch in "AVAWAY":
    one = text("One", ch)
    bpy.context.view_layer.update()
    alone += int(mask_on(one, canvas).sum())
    drop(one)
out["squeezed"]["alone"] = alone

# -- curves: one part per island (an outline with its holes) -------------------------------
def closed_poly(curve, pts):
    s = curve.splines.new("POLY")
    s.points.add(len(pts) - 1)
    for p, (x, y) in zip(s.points, pts):
        p.co = (x, y, 0, 1)
    s.use_cyclic_u = True

def ring_pts(r, n=48):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return list(zip(r * np.cos(a), r * np.sin(a)))

def filled_curve(name, outlines, location):
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions = "2D"
    cu.fill_mode = "BOTH"
    for pts in outlines:
        closed_poly(cu, pts)
    obj = bpy.data.objects.new(name, cu)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    return obj

letters = filled_curve("Letters", [
    # A "D": its counter listed first, so the outline order alone cannot tell it is a hole.
    [(0.3, -0.5), (0.5, -0.5), (0.8, -0.2), (0.8, 0.2), (0.5, 0.5), (0.3, 0.5)],
    [(0, -1), (0.6, -1), (1.2, -0.4), (1.2, 0.4), (0.6, 1), (0, 1)],
    [(1.6, -1), (2.2, -1), (2.2, 1), (1.6, 1)],  # an "I" beside it
], (0, 0, 0))
lab, mask, canvas = labelled(letters)
out["curve"] = found(lab, mask)
out["curve"]["counter"] = disk_labels(lab, canvas, (0.55, 0.0, 0.0), 0.2)
out["curve"]["stem"] = disk_labels(lab, canvas, (0.15, 0.0, 0.0), 0.1)
out["curve"]["bar"] = disk_labels(lab, canvas, (1.9, 0.0, 0.0), 0.2)

# An outline, its hole, and a dot inside the hole: the dot is an island of its own.
target = filled_curve("Target", [ring_pts(1.0), ring_pts(0.7), ring_pts(0.3)], (10, 0, 0))
lab, mask, canvas = labelled(target)
out["bullseye"] = found(lab, mask)
out["bullseye"]["gap"] = disk_labels(lab, canvas, (10.5, 0.0, 0.0), 0.1)

# The user's own material indices: a counter of another material is filled by Blender (the
# outline and the counter are filled apart), so the mask covers it, and so must the parts.
two_tone = filled_curve("TwoTone", [ring_pts(1.0), ring_pts(0.6)], (20, 0, 0))
two_tone.data.materials.append(emission_material("Ink", (0, 0, 0)))
two_tone.data.materials.append(emission_material("Paper", (1, 1, 1)))
two_tone.data.splines[1].material_index = 1
lab, mask, canvas = labelled(two_tone)
out["two_tone"] = found(lab, mask)
out["two_tone"]["centre"] = disk_labels(lab, canvas, (20.0, 0.0, 0.0), 0.3)

# A text converted to a curve: one island per glyph outline group, the dots of i and j apart.
converted = text("Converted", "Bolo 8e ij", location=(0, 40, 0))
bpy.context.view_layer.update()
for o in bpy.context.view_layer.objects:
    o.select_set(o == converted)
bpy.context.view_layer.objects.active = converted
bpy.ops.object.convert(target="CURVE", keep_original=True)
outlines = next(o for o in bpy.data.objects if o.type == "CURVE" and o.name.startswith("Conv"))
outlines.name = "Outlines"
by_char, _, _ = labelled(converted)
by_island, mask, _ = labelled(outlines)
out["converted"] = found(by_island, mask)
out["converted"]["chars"] = int(by_char.max())
# Which character each island lies on, and how much of it does.
on = []
for k in range(1, int(by_island.max()) + 1):
    under = by_char[by_island == k]
    ids, counts = np.unique(under, return_counts=True)
    on.append([int(ids[np.argmax(counts)]), float(counts.max() / counts.sum())])
out["converted"]["on"] = on

# A 3-D curve has no fill: each bevelled spline is a part.
tube = bpy.data.curves.new("Tubes", "CURVE")
tube.dimensions = "3D"
tube.bevel_depth = 0.1
for y in (0.0, 1.0):
    s = tube.splines.new("POLY")
    s.points.add(1)
    s.points[0].co = (0, y, 0, 1)
    s.points[1].co = (2, y + 0.2, 0, 1)
tubes = bpy.data.objects.new("Tubes", tube)
bpy.context.scene.collection.objects.link(tubes)
tubes.location = (0, 50, 0)
lab, mask, _ = labelled(tubes)
out["tubes"] = found(lab, mask)

# -- meshes: one part per connected piece, of the evaluated mesh ---------------------------
me = bpy.data.meshes.new("Quads")
me.from_pydata(
    [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (2, 0, 0), (3, 0, 0), (3, 1, 0), (2, 1, 0)],
    [], [(0, 1, 2, 3), (4, 5, 6, 7)])
quads = bpy.data.objects.new("Quads", me)
bpy.context.scene.collection.objects.link(quads)
quads.location = (0, 10, 0)
lab, mask, _ = labelled(quads)
out["quads"] = found(lab, mask)
me2 = bpy.data.meshes.new("Strip")
me2.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (2, 0, 0), (2, 1, 0)],
                [], [(0, 1, 2, 3), (1, 4, 5, 2)])
strip = bpy.data.objects.new("Strip", me2)
bpy.context.scene.collection.objects.link(strip)
strip.location = (0, 20, 0)
split = strip.modifiers.new("Split", "EDGE_SPLIT")
split.split_angle = 0.0
lab, mask, _ = labelled(strip)
out["strip"] = found(lab, mask)
arr = quads.modifiers.new("Array", "ARRAY")
arr.count = 2
arr.relative_offset_displace = (0.0, 1.5, 0.0)
lab, mask, _ = labelled(quads)
out["arrayed"] = found(lab, mask)
quads.modifiers.remove(arr)

# -- the user's objects and file are as they were ------------------------------------------
def state(obj):
    d = obj.data
    return {
        "body": d.body, "slots": [m.name if m else None for m in d.materials],
        "formats": [f.material_index for f in d.body_format],
        "hidden": obj.hide_viewport, "data": d.name, "users": d.users,
        "font_users": d.font.users, "mat_users": [m.users for m in d.materials if m],
        "counts": {k: len(getattr(bpy.data, k)) for k in
                   ("objects", "curves", "meshes", "materials", "fonts", "actions")},
        "objects": sorted(o.name for o in bpy.data.objects),
    }

title = text("Title", "Hi there", location=(0, 30, 0))
title.data.materials.append(emission_material("Red", (1, 0, 0)))
title.data.materials.append(emission_material("Blue", (0, 0, 1)))
title.data.body_format[1].material_index = 1
title.data.body_format[4].material_index = 1
before = state(title)
visible, mask, canvas = labelled(title)
after = state(title)
# Hidden (as a baked source is between its keys), the same labels come back, and it stays hidden.
title.hide_viewport = True
hidden = parts.part_labels(title, bpy.context.evaluated_depsgraph_get(), canvas, mask)
out["user"] = {"before": before, "after": after, "hidden_after": state(title),
               "hidden_same": bool((hidden == visible).all()), "n": int(visible.max())}
title.hide_viewport = False

# Undo: the labels leave no step and nothing to undo; the user's last change undoes as before.
bpy.ops.ed.undo_push(message="before move")
title.location.x += 1
bpy.ops.ed.undo_push(message="move")
parts.part_labels(title, bpy.context.evaluated_depsgraph_get(), canvas, mask)
after_labels = state(title)
bpy.ops.ed.undo()
title = bpy.data.objects["Title"]
out["undo"] = {"x": title.location.x, "after_labels": after_labels, "undone": state(title)}
out["objects_end"] = sorted(o.name for o in bpy.data.objects)
out["data_end"] = [len(bpy.data.curves), len(bpy.data.meshes)]
emit(out)
"""


@pytest.fixture(scope="module")
def found(blender_module):
    """Everything the scenario measured, from one Blender process."""
    return blender_module(SCENARIO, name="parts")


def _agrees(f):
    """int32 labels of the mask's shape, > 0 exactly on the mask, numbered 1..n."""
    assert f["dtype"] == "int32" and f["shape_ok"]
    assert f["mismatch"] == 0, f
    assert f["ids"] == list(range(1, len(f["ids"]) + 1))
    assert sum(f["sizes"]) == f["area"]


def test_text_one_part_per_character_in_reading_order(found):
    f = found["v12"]
    _agrees(f)
    assert len(f["ids"]) == 4
    assert f["x"] == sorted(f["x"])  # v, 1, ., 2 from left to right
    # Parts 1..k are where the text's first k characters are, to the pixel.
    for k, (wrong, area) in enumerate(f["prefix"], start=1):
        assert wrong == 0, f"parts 1..{k} differ from the first {k} characters"
        assert area == sum(f["sizes"][:k])
    # The dot is a part of its own: one small blob on the baseline between 1 and 2.
    dot = f["sizes"][2]
    assert f["pieces"] == [1, 1, 1, 1]
    assert dot < 0.3 * min(f["sizes"][0], f["sizes"][1], f["sizes"][3])
    assert f["y"][2] > max(f["y"][0], f["y"][1], f["y"][3])  # lower on the canvas


def test_text_spaces_have_no_part(found):
    for f in (found["a_b"], found["a_b_target"]):
        _agrees(f)
        assert len(f["ids"]) == 2
        assert f["x"][0] < f["x"][1]
    # (Another canvas: the pixel grid may fall a fraction of a pixel apart.)
    for a, b in zip(found["a_b_target"]["sizes"], found["a_b"]["sizes"], strict=True):
        assert abs(a - b) < 0.03 * b


def test_overlapping_letters_label_every_pixel(found):
    f = found["squeezed"]
    _agrees(f)
    # The letters do overlap (alone they cover more than the word) ...
    assert f["alone"] > 1.03 * f["area"]
    # ... and each still has its own part, in order.
    assert len(f["ids"]) == 6
    assert f["x"] == sorted(f["x"])
    # Where two letters overlap, the earlier one has the pixel: parts 1..k are the first k.
    for k, (wrong, _area) in enumerate(f["prefix"], start=1):
        assert wrong == 0, f"parts 1..{k} differ from the first {k} letters"


def test_curve_islands_keep_their_holes(found):
    f = found["curve"]
    _agrees(f)
    assert len(f["ids"]) == 2  # the D (outline and counter) and the I
    assert f["counter"] == [0]  # the counter stays empty
    assert f["stem"] == [1] and f["bar"] == [2]
    # A counter the user filled with another material is in the mask: it gets a part too.
    t = found["two_tone"]
    _agrees(t)
    assert t["centre"] == [1] and len(t["ids"]) == 1
    b = found["bullseye"]
    _agrees(b)
    assert len(b["ids"]) == 2  # the ring, and the dot inside its hole
    assert b["gap"] == [0]
    assert b["sizes"][0] > b["sizes"][1]


def test_converted_text_islands_are_its_glyphs(found):
    f = found["converted"]
    _agrees(f)
    # B o l o 8 e i j: eight characters; as outlines the dots of i and j are islands too.
    assert f["chars"] == 8 and len(f["ids"]) == 10
    on = f["on"]
    assert all(share > 0.99 for _, share in on), on
    # In reading order, each on one character: i and its dot on the 7th, j and its on the 8th.
    assert [char for char, _ in on] == [1, 2, 3, 4, 5, 6, 7, 7, 8, 8]


def test_3d_curve_one_part_per_spline(found):
    _agrees(found["tubes"])
    assert len(found["tubes"]["ids"]) == 2
    assert found["tubes"]["y"][0] < found["tubes"]["y"][1]  # the upper tube first


def test_mesh_one_part_per_piece(found):
    _agrees(found["quads"])
    assert len(found["quads"]["ids"]) == 2
    assert found["quads"]["x"][0] < found["quads"]["x"][1]
    # Faces sharing an edge are one piece, even with the edge split by a modifier.
    _agrees(found["strip"])
    assert len(found["strip"]["ids"]) == 1
    # The evaluated mesh counts: an Array modifier doubles the pieces.
    _agrees(found["arrayed"])
    assert len(found["arrayed"]["ids"]) == 4


def test_user_text_unchanged(found):
    u = found["user"]
    assert u["n"] == 7  # "Hi there": seven letters, no part for the space
    assert u["after"] == u["before"]
    assert u["before"]["formats"][1] == 1 and len(u["before"]["slots"]) == 2
    assert u["hidden_same"]
    assert u["hidden_after"] == {**u["before"], "hidden": True}
    undo = found["undo"]
    assert undo["after_labels"]["objects"] == u["before"]["objects"]
    assert undo["x"] == 0.0  # the move before the labels is what Undo takes back
    assert undo["undone"]["counts"] == u["before"]["counts"]
    assert undo["undone"]["slots"] == u["before"]["slots"]
    # No temporary object or data is left, after every kind of object.
    made = ["Converted", "Letters", "Outlines", "Quads", "Ref", "Spaced", "Squeezed", "Strip"]
    assert found["objects_end"] == sorted([*made, "Target", "Title", "Tubes", "TwoTone", "Word"])
    assert found["data_end"] == [10, 3]  # the texts and curves above; Ref, Quads, Strip
