"""The plane is lit like the titles: their metal, roughness, coat and glow, not a plain
Principled's, so that nothing pops where it takes over from a title and hands over."""

from __future__ import annotations

import pytest

SCENARIO = """
load_addon()
from emm_src.emm_addon import compat
tmp = saved_file("surface")
settings(resolution=64, clusters=30)
out = {}

def lit(name, body, location=(0, 0, 0), **inputs):
    obj = text(name, body, location=location)
    mat = principled(name, (1.0, 0.8, 0.2))
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    for key, value in inputs.items():
        bsdf.inputs[key.replace("_", " ")].default_value = value
    obj.data.materials.append(mat)
    return obj

def plane_bsdf(name):
    tree = bpy.data.objects[name].active_material.node_tree
    return tree, next(n for n in tree.nodes if n.type == "BSDF_PRINCIPLED")

# Gold into steel: metal and coat change, roughness stays.
lit("Gold", "Hi", Metallic=1.0, Roughness=0.25, Coat_Weight=0.5)
bpy.data.objects["Gold"].active_material.node_tree.nodes["Principled BSDF"].distribution = "GGX"
lit("Steel", "OK", location=(0.1, 0, 0), Metallic=0.2, Roughness=0.25, Coat_Weight=0.0)
bpy.ops.emm.bake(source="Gold", target="Steel", start=1, length=9)
tree, bsdf = plane_bsdf("Gold_to_Steel")
methods = {"dithered": compat.render_method(bpy.data.objects["Gold_to_Steel"].active_material)}
seen = {}
for f in (1, 5, 9):
    bpy.context.scene.frame_set(f)
    keys = ("Metallic", "Roughness", "Coat Weight")
    seen[f] = [round(bsdf.inputs[k].default_value, 3) for k in keys]
out["gold"] = seen
out["base_linked"] = bsdf.inputs["Base Color"].is_linked
out["distribution"] = bsdf.distribution
keys = tree.animation_data.action.name
bpy.ops.ed.undo_push(message="baked")
bpy.ops.emm.remove(result="Gold_to_Steel")
out["keys_left"] = keys in bpy.data.actions
bpy.ops.ed.undo_push(message="removed")
bpy.ops.ed.undo()
tree, bsdf = plane_bsdf("Gold_to_Steel")
bpy.context.scene.frame_set(9)
out["undone"] = round(bsdf.inputs["Metallic"].default_value, 3)

# A neon title (a Principled glowing in its own colour) and an Emission shader: the plane
# glows as they do, in the frames' colour.
glow = dict(Emission_Strength=4.0, Emission_Color=(1.0, 0.8, 0.2, 1))
lit("Neon", "Hi", location=(0, 3, 0), **glow)
lit("Plain", "OK", location=(0.1, 3, 0), **glow)
bpy.ops.emm.bake(source="Neon", target="Plain", start=11, length=6)
tree, bsdf = plane_bsdf("Neon_to_Plain")
link = bsdf.inputs["Emission Color"].links
out["neon_glow"] = [bool(link) and link[0].from_node.type == "TEX_IMAGE",
                    round(bsdf.inputs["Emission Strength"].default_value, 3)]
# Unlit (no lamp, no world): only the glow shows, the title's before and the plane's after.
plane = bpy.data.objects["Neon_to_Plain"]
camera_over(plane, 64, 40)
def solid_mean(px):
    solid = px[..., 3] > 0.9
    return [round(float(c), 3) for c in px[solid][:, :3].mean(axis=0)] if solid.any() else None
out["neon_renders"] = [solid_mean(render(tmp / f"n{f}.png", f, "CYCLES")) for f in (10, 11)]

em = text("Sign", "Hi", location=(0, 6, 0))
mat = bpy.data.materials.new("Sign")
if bpy.app.version < (5, 0, 0):
    mat.use_nodes = True
node = mat.node_tree.nodes.new("ShaderNodeEmission")
node.inputs["Color"].default_value = (0.2, 0.4, 1.0, 1)
node.inputs["Strength"].default_value = 3.0
mat.node_tree.links.new(node.outputs[0], mat.node_tree.nodes["Material Output"].inputs["Surface"])
em.data.materials.append(mat)
text("Dot", "OK", location=(0.1, 6, 0)).data.materials.append(mat)
bpy.ops.emm.bake(source="Sign", target="Dot", start=21, length=6)
tree, bsdf = plane_bsdf("Sign_to_Dot")
link = bsdf.inputs["Emission Color"].links
base = bsdf.inputs["Base Color"]
out["sign"] = [bool(link), round(bsdf.inputs["Emission Strength"].default_value, 3),
               base.is_linked, list(base.default_value)[:3]]

# A Blended title makes a Blended plane (EEVEE leaves both out of depth of field alike).
compat.set_render_method(bpy.data.objects["Sign"].active_material, "BLENDED")
settings(name="blended")
bpy.ops.emm.bake(source="Sign", target="Dot", start=41, length=6)
methods["blended"] = compat.render_method(bpy.data.objects["blended"].active_material)
out["methods"] = methods

# The user keyed the source's roughness: the geometry output's copy must not key into it.
gold = bpy.data.objects["Gold"].active_material.node_tree
rough = next(n for n in gold.nodes if n.type == "BSDF_PRINCIPLED").inputs["Roughness"]
for frame, value in ((1, 0.1), (100, 0.9)):
    rough.default_value = value
    rough.keyframe_insert("default_value", frame=frame)

def title_curves():
    return sorted((fc.data_path, len(fc.keyframe_points), fc.keyframe_points[0].interpolation)
                  for fc in compat.action_fcurves(gold))

out["title_curves_before"] = title_curves()
# Output: Geometry copies the source's material: its metal goes to the target's too.
settings(name="geo", kind="GEOMETRY")
bpy.ops.emm.bake(source="Gold", target="Steel", start=51, length=9)
holder = bpy.data.objects["geo"]
frame = next(o for o in holder.children if o.data.materials)
mat = frame.data.materials[0]
tree = mat.node_tree
bsdf = next(n for n in tree.nodes if n.type == "BSDF_PRINCIPLED")
geo = []
for f in (51, 55, 59):
    bpy.context.scene.frame_set(f)
    geo.append(round(bsdf.inputs["Metallic"].default_value, 3))
out["geometry"] = geo
out["title_curves_after"] = title_curves()
keys, name = tree.animation_data.action.name, mat.name
bpy.ops.emm.remove(result="geo")
out["geometry_left"] = [keys in bpy.data.actions, name in bpy.data.materials]
settings(kind="PLANE")

# A title without a material renders as a new Principled: metal 0 into the target's 1,
# and a re-bake after the titles lost their metal starts from a new Principled again.
text("Nothing", "Hi", location=(0, 12, 0))
lit("Metal", "OK", location=(0.1, 12, 0), Metallic=1.0)
settings(name="none_to_metal")
bpy.ops.emm.bake(source="Nothing", target="Metal", start=71, length=6)
tree, bsdf = plane_bsdf("none_to_metal")
ends = []
for f in (71, 76):
    bpy.context.scene.frame_set(f)
    ends.append(round(bsdf.inputs["Metallic"].default_value, 3))
bpy.data.objects["Metal"].data.materials.clear()
bpy.ops.emm.rebake(result="none_to_metal")
tree, bsdf = plane_bsdf("none_to_metal")
bpy.context.scene.frame_set(76)
ends.append(round(bsdf.inputs["Metallic"].default_value, 3))
out["none_to_metal"] = ends

# A plane re-baked with the other Shading is wired anew (titles without a material).
text("Bare", "Hi", location=(0, 9, 0))
text("Bare2", "OK", location=(0.1, 9, 0))
settings(name="switch", shader="EMISSION")
bpy.ops.emm.bake(source="Bare", target="Bare2", start=61, length=6)
plane = bpy.data.objects["switch"]

def wiring():
    tree, bsdf = plane_bsdf("switch")
    return [bsdf.inputs["Base Color"].is_linked, bsdf.inputs["Emission Color"].is_linked,
            round(bsdf.inputs["Emission Strength"].default_value, 3)]

switch = [wiring()]
plane.emm.shader = "PRINCIPLED"
bpy.ops.emm.rebake(result="switch")
switch.append(wiring())
plane.emm.shader = "EMISSION"
bpy.ops.emm.rebake(result="switch")
switch.append(wiring())
out["switch"] = switch
settings(shader="PRINCIPLED")

# Flat keeps its own flat emission, whatever the titles are.
settings(shader="EMISSION", name="flat")
bpy.ops.emm.bake(source="Gold", target="Steel", start=31, length=6)
tree, bsdf = plane_bsdf("flat")
out["flat"] = [round(bsdf.inputs["Metallic"].default_value, 3), tree.animation_data is None
               or tree.animation_data.action is None]
emit(out)
"""


@pytest.fixture(scope="module")
def surface(blender_module):
    return blender_module(SCENARIO, name="surface")


def test_a_metal_title_makes_a_metal_plane_that_turns_into_the_targets(surface):
    # Before, the plane was a plain Principled (metal 0, roughness 0.5, no coat) all along.
    gold = surface["gold"]
    assert gold["1"] == pytest.approx([1.0, 0.25, 0.5], abs=1e-3)
    assert gold["9"] == pytest.approx([0.2, 0.25, 0.0], abs=1e-3)
    assert 0.2 < gold["5"][0] < 1.0 and 0.0 < gold["5"][2] < 0.5
    assert surface["base_linked"]  # the colour still comes from the frames
    assert surface["distribution"] == "GGX"  # a new Principled's is Multiscatter GGX


def test_remove_drops_the_surface_keys_and_undo_brings_them_back(surface):
    assert surface["keys_left"] is False
    assert surface["undone"] == pytest.approx(0.2, abs=1e-3)


def test_a_glowing_title_makes_a_glowing_plane_in_the_frames_colour(surface):
    linked, strength = surface["neon_glow"]
    assert linked and strength == pytest.approx(4.0)
    title, plane = surface["neon_renders"]
    # Unlit, a plain plane renders black where the title glowed.
    assert title is not None and plane is not None
    assert min(title) > 0.5 and plane == pytest.approx(title, abs=0.08), surface["neon_renders"]


def test_an_emission_shader_title_makes_a_plane_that_emits_at_its_strength(surface):
    linked, strength, base_linked, base = surface["sign"]
    assert linked and strength == pytest.approx(3.0)
    assert not base_linked and base == pytest.approx([0, 0, 0])


def test_eevee_renders_the_plane_as_it_renders_the_source(surface):
    # Before, every plane was Blended: no depth, so no depth of field or motion blur.
    assert surface["methods"] == {"dithered": "DITHERED", "blended": "BLENDED"}


def test_the_geometry_output_goes_from_the_sources_surface_to_the_targets(surface):
    first, mid, last = surface["geometry"]
    # Before, it kept the source's gold metal to the end, then popped.
    assert first == pytest.approx(1.0) and last == pytest.approx(0.2) and 0.2 < mid < 1.0
    assert surface["geometry_left"] == [False, False]


def test_a_rebake_with_the_other_shading_rewires_the_plane(surface):
    # Before, a re-bake kept the first bake's wiring: Flat stayed flat under Principled.
    flat, lit, flat_again = surface["switch"]
    assert flat == [False, True, 1.0] and flat_again == flat
    assert lit == [True, False, 0.0]


def test_the_geometry_output_leaves_the_titles_own_keys_alone(surface):
    # Its copy of the material shared the title's action: the bake keyed metal into the
    # title and made the user's Bezier roughness constant.
    before = surface["title_curves_before"]
    assert len(before) == 1 and before[0][1:] == [2, "BEZIER"]
    assert surface["title_curves_after"] == before


def test_a_title_without_a_material_meets_the_plane_as_a_new_principled(surface):
    # Before: metal 0 at both ends (then the target's 1 popped in), and a re-bake kept the
    # last bake's metal.
    assert surface["none_to_metal"] == [0.0, 1.0, 0.0]


def test_flat_shading_keeps_its_own_surface(surface):
    metallic, unkeyed = surface["flat"]
    assert metallic == pytest.approx(0.0) and unkeyed
