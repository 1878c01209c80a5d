"""What gets rasterized: evaluated geometry (bevel, modifiers), meshes, tilted planes, sizes."""

from __future__ import annotations

import math

import pytest

SCENARIO = """
import math
from mathutils import Vector
load_addon()
from emm_src.emm_addon import transition
from emm_src.emm_addon.settings import Settings
out = {}
new_file()
def plan(a, b, **kw):
    s = Settings.from_pg(settings(**kw))
    return transition.plan(bpy.context, a, b, s)

# A 1 x 1 mesh square and a 2 x 0.5 mesh strip (meshes with faces).
sq = bpy.data.meshes.new("Sq")
sq.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [], [(0, 1, 2, 3)])
square = bpy.data.objects.new("Square", sq); bpy.context.scene.collection.objects.link(square)
st = bpy.data.meshes.new("St")
st.from_pydata([(0, 0, 0), (2, 0, 0), (2, 0.5, 0), (0, 0.5, 0)], [], [(0, 1, 2, 3)])
strip = bpy.data.objects.new("Strip", st); bpy.context.scene.collection.objects.link(strip)
strip.location = (0.5, 2, 0)
p = plan(square, strip, resolution=200)
px = p.canvas.pixel
out["mesh"] = [int(p.job.source.sum()), int(p.job.target.sum()), px, p.canvas.width,
               p.canvas.height]

# Evaluated geometry: a bevel widens the letters, a modifier on a mesh changes its outline.
word = text("Word", "HI")
plain = plan(word, square, resolution=200).job.source.sum()
word.data.bevel_depth = 0.03
word.data.extrude = 0.1
bevelled = plan(word, square, resolution=200).job.source.sum()
word.data.bevel_depth = 0.0
word.data.extrude = 0.0
solid = square.modifiers.new("Array", "ARRAY")
solid.count = 2
arrayed = plan(square, strip, resolution=200)
out["eval"] = [int(plain), int(bevelled), int(arrayed.job.source.sum()) * arrayed.canvas.pixel**2]
# Off in the viewport (for speed), on in renders: the render's shape is the title's, and
# the modifier stays off in the viewport.
solid.show_viewport = False
hidden_array = plan(square, strip, resolution=200)
out["render_only"] = [int(hidden_array.job.source.sum()) * hidden_array.canvas.pixel**2,
                      int((hidden_array.job.source_parts > 0).sum()) * hidden_array.canvas.pixel**2,
                      solid.show_viewport]
square.modifiers.remove(solid)

# Text on a curve: the letters follow a circle, so the canvas is no longer a long strip.
line = text("Line", "ABCDEFGHIJ")
straight = plan(line, square, resolution=200).canvas
ring = circle("Ring", radius=1.0)
line.data.follow_curve = ring
bpy.context.view_layer.update()
curved = plan(line, square, resolution=200).canvas
out["on_curve"] = [straight.width / straight.height, curved.width / curved.height]
line.data.follow_curve = None

# Titles in a tilted plane: the result lies in that plane, over them.
rot = (math.radians(60), 0, math.radians(30))
a = text("TiltA", "AB", location=(1, 2, 3)); a.rotation_euler = rot
b = text("TiltB", "C", location=(1.5, 2, 3)); b.rotation_euler = rot
bpy.context.view_layer.update()
bpy.ops.emm.bake(source="TiltA", target="TiltB")
plane = bpy.data.objects["TiltA_to_TiltB"]
n_text = a.matrix_world.to_3x3().col[2].normalized()
n_plane = plane.matrix_world.to_3x3().col[2].normalized()
out["tilt"] = [abs(n_text.dot(n_plane)), (plane.matrix_world.translation - a.location).dot(n_text)]

# A title converted to a mesh (Object > Convert > Mesh), extruded deeper than its strokes
# are wide: its side walls hold most of its area, yet it lies in its own plane, and its
# silhouette is the text's. A cube lies in the plane of its own Z axis.
deep = text("Deep", "HI", location=(0, -2, 0))
deep.data.extrude = 0.4
bpy.context.view_layer.update()
ev = deep.evaluated_get(bpy.context.evaluated_depsgraph_get())
converted = bpy.data.objects.new("Converted", bpy.data.meshes.new_from_object(ev))
converted.matrix_world = deep.matrix_world
bpy.context.scene.collection.objects.link(converted)
cube = bpy.data.meshes.new("Cube")
corners = [(x, y, z) for z in (0, 1) for x, y in ((0, 0), (1, 0), (1, 1), (0, 1))]
sides = [(0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
cube.from_pydata(corners, [], [(0, 1, 2, 3), (4, 5, 6, 7), *sides])
box = bpy.data.objects.new("Box", cube); bpy.context.scene.collection.objects.link(box)
box.location = (3, -2, 0)
bpy.context.view_layer.update()
walls = sum(p.area for p in converted.data.polygons if abs(p.normal.z) < 0.5)
as_text = plan(deep, box, resolution=200).job.source
as_mesh = plan(converted, box, resolution=200).job
out["converted"] = [walls / sum(p.area for p in converted.data.polygons),
                    int((as_text & as_mesh.source).sum()), int((as_text | as_mesh.source).sum()),
                    int(as_mesh.target.sum())]

# Letters made by Geometry Nodes (String to Curves, Fill Curve) are instances unless
# realized; both kinds rasterize alike, one part per letter.
def gn_title(name, realize):
    obj = bpy.data.objects.new(name, bpy.data.meshes.new(name))
    bpy.context.scene.collection.objects.link(obj)
    tree = bpy.data.node_groups.new(name, "GeometryNodeTree")
    tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    letters = tree.nodes.new("GeometryNodeStringToCurves")
    letters.inputs["String"].default_value = "AB"
    fill = tree.nodes.new("GeometryNodeFillCurve")
    tree.links.new(fill.inputs["Curve"], letters.outputs["Curve Instances"])
    last = fill.outputs["Mesh"]
    if realize:
        real = tree.nodes.new("GeometryNodeRealizeInstances")
        tree.links.new(real.inputs["Geometry"], last)
        last = real.outputs["Geometry"]
    tree.links.new(tree.nodes.new("NodeGroupOutput").inputs["Geometry"], last)
    obj.modifiers.new("GN", "NODES").node_group = tree
    return obj

gn = {}
for realize in (False, True):
    job = plan(gn_title(f"GN{realize}", realize), box, resolution=200).job
    gn[realize] = job
out["gn"] = [int(gn[False].source.sum()), int((gn[False].source & gn[True].source).sum()),
             int((gn[False].source | gn[True].source).sum()), int(gn[False].source_parts.max())]

# A text under a parent scaled unevenly (its plane sheared), and one flattened by a Z
# scale of 0: the canvas lies in the plane its letters really are in.
squash = bpy.data.objects.new("Squash", None)
bpy.context.scene.collection.objects.link(squash)
squash.scale = (1, 1, 3)
leaning = text("Leaning", "AB", location=(0, 5, 0))
leaning.parent, leaning.rotation_euler = squash, (0.7, 0, 0)
flat_text = text("FlatText", "AB", location=(0, 8, 0))
flat_text.data.extrude, flat_text.scale = 0.2, (1, 1, 0)
bpy.context.view_layer.update()
out["planes"] = []
for title in (leaning, flat_text):
    p = plan(title, title, resolution=200)
    with transition.at_frame(bpy.context, 1):
        tris = transition._triangles_at(bpy.context, title)
    e1, e2 = tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    n = np.cross(e1, e2)
    n = n[np.linalg.norm(n, axis=1) > 1e-12]
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    out["planes"].append(float(np.abs(n @ p.canvas.normal).min()))

# Resolution from the render settings: the canvas's long side.
r = bpy.context.scene.render
r.resolution_x, r.resolution_y, r.resolution_percentage = 300, 200, 50
rp = plan(square, strip, resolution_mode="RENDER")
out["render_res"] = max(rp.canvas.width, rp.canvas.height)

# The default Principled material: texture colour into Base Color, its alpha into Alpha.
bpy.ops.emm.bake(source="Square", target="Strip", transition_name="Lit")
tree = bpy.data.objects["Lit"].active_material.node_tree
out["links"] = sorted([l.from_node.type, l.from_socket.name, l.to_node.type, l.to_socket.name]
                      for l in tree.links)
emit(out)
"""


def test_shapes(blender):
    r = blender(SCENARIO, name="shapes")
    src, tgt, px, w, h = r["mesh"]
    assert abs(src * px * px - 1.0) < 0.03  # the unit square's area
    assert abs(tgt * px * px - 1.0) < 0.03  # 2 x 0.5
    assert max(w, h) == 200
    plain, bevelled, arrayed_area = r["eval"]
    assert bevelled > plain * 1.15  # the evaluated (bevelled) outline is rasterized
    assert abs(arrayed_area - 2.0) < 0.08  # the Array modifier doubled the square
    render_only, labelled, shown = r["render_only"]
    assert abs(render_only - 2.0) < 0.08 and not shown
    assert labelled == pytest.approx(render_only)  # and its parts cover all of it
    parallel, offset = r["tilt"]
    assert math.isclose(parallel, 1.0, abs_tol=1e-6) and abs(offset) < 1e-5
    assert r["render_res"] == 150
    walls, inter, union, cube = r["converted"]
    assert walls > 0.6 and inter / union > 0.99 and cube > 0
    # Each triangle of the sheared and the flattened text lies in the canvas's plane.
    assert min(r["planes"]) > 0.9999, r["planes"]
    area, inter, union, letters = r["gn"]
    assert area > 0 and inter / union > 0.99 and letters == 2
    straight, curved = r["on_curve"]
    assert straight > 2.0 and curved < 0.7 * straight
    assert r["links"] == [
        ["BSDF_PRINCIPLED", "BSDF", "OUTPUT_MATERIAL", "Surface"],
        ["TEX_IMAGE", "Alpha", "BSDF_PRINCIPLED", "Alpha"],
        ["TEX_IMAGE", "Color", "BSDF_PRINCIPLED", "Base Color"],
    ]
