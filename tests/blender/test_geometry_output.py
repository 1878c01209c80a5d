"""Output: Geometry, baked through the operators and the command line, in real Blender.

Two extruded, bevelled texts are baked with kind GEOMETRY (bpy.ops.emm.bake, then
``-c emm bake --kind geometry``): an Empty holding the result, one curve per frame.
Rendered with Cycles: from the front the mid frame has the plane output's silhouette,
at a grazing angle it is solid and lit; outside the transition the renders are the
ones from before the bake. Re-bake switches Plane <-> Geometry in one step, Remove and
Undo leave the file as it was, and the saved file renders without the add-on.
"""

from __future__ import annotations

import numpy as np
import pytest

LENGTH = 10
START = 5
MID = LENGTH // 2
BEFORE, AFTER = START - 2, START + LENGTH + 2

SETUP = f"""
new_file()
load_addon()
from emm_src.emm_addon import cli, curves, transition
from emm_src.emm_addon.settings import Settings

scene = bpy.context.scene
tmp = Path(os.environ["EMM_TMP"])

src, tgt = bevelled_titles()
settings(start={START})
# The canvas a bake makes (planning changes nothing), to aim the camera.
c = transition.plan(bpy.context, src, tgt, Settings.from_pg(scene.emm_settings), name="x").canvas
base = curves.frame_matrix(c)

sun, cam = sun_and_camera()

def view(angle, res):
    aim(sun, cam, base, c, angle, res)

FRONT, GRAZING = (0, (c.width, c.height)), (80, (256, 96))

def shot(name, frame, where):
    view(*where)
    return render(tmp / f"{{name}}.png", frame, "CYCLES")

def titles():
    # Everything of the titles but their visibility (which the transitions key).
    return {{
        o.name: [o.data.body, o.data.extrude, o.data.bevel_depth, o.data.offset,
                 [m.name for m in o.data.materials], [round(x, 6) for x in o.matrix_world.col[3]]]
        for o in (src, tgt)
    }}

def counts():
    # Renders add a Render Result image; every other data block counts.
    return {{k: v for k, v in fingerprint()["counts"].items() if k != "images"}}

bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "scene.blend"))
"""

SCENE = (
    SETUP
    + f"""
facts = {{"canvas": [c.width, c.height]}}
# Before the bake, what the frames outside the transition will show: the source alone
# before it, the target alone after it.
VIEWS = (("front", FRONT), ("grazing", GRAZING))
tgt.hide_render = True
before = {{k: shot("before_" + k, {BEFORE}, w) for k, w in VIEWS}}
tgt.hide_render, src.hide_render = False, True
after = {{k: shot("after_" + k, {AFTER}, w) for k, w in VIEWS}}
src.hide_render = False
grazing_areas = {{
    "src": int((before["grazing"][..., 3] >= 0.5).sum()),
    "tgt": int((after["grazing"][..., 3] >= 0.5).sum()),
}}
src_light = before["grazing"][..., :3][before["grazing"][..., 3] >= 0.5].mean()
titles_before, counts_before = titles(), counts()
state_before = fingerprint()

# Bake, then undo it: the file is as before.
bpy.ops.ed.undo_push(message="before the bake")
facts["bake"] = list(bpy.ops.emm.bake(source="Src", target="Tgt", kind="GEOMETRY"))
facts["baked_counts"] = counts()
# A script's operator call pushes no step of its own in the background: push it, as the
# interface does after an operator with the UNDO flag.
bpy.ops.ed.undo_push(message="Bake Morph")
bpy.ops.ed.undo()
facts["undone"] = [fingerprint() == state_before, counts() == counts_before]
src, tgt = bpy.data.objects["Src"], bpy.data.objects["Tgt"]
cam, sun, scene = bpy.data.objects["Cam"], bpy.data.objects["Sun"], bpy.context.scene

facts["bake_again"] = list(bpy.ops.emm.bake(source="Src", target="Tgt", kind="GEOMETRY"))
results = [o for o in bpy.data.objects if o.emm.is_result]
holder = results[0]
name = holder.name
frames = sorted(o.name for o in holder.children)
facts["result"] = {{
    "count": len(results), "type": holder.type, "kind": holder.emm.kind,
    "folder": holder.emm.folder, "frames": len(frames),
    "curves": sorted({{(o.type, o.data.extrude, round(o.data.bevel_depth, 4))
                       for o in holder.children}}),
    "files": sorted(p.name for p in (tmp / "emm").rglob("*")) if (tmp / "emm").exists() else [],
}}

geometry_front = shot("geometry_front_mid", {START + MID}, FRONT)
grazing = shot("geometry_grazing_mid", {START + MID}, GRAZING)
cover = grazing[..., 3] >= 0.5
rgb = grazing[..., :3][cover]
facts["grazing"] = {{
    **grazing_areas, "mid": int(cover.sum()),
    "light": [float(rgb.mean()), float(src_light), float((rgb.max(axis=1) < 0.05).mean())],
}}
# Outside the transition: exactly the renders from before the bake.
facts["outside"] = {{}}
for label, frame, old in (("before", {BEFORE}, before), ("after", {AFTER}, after)):
    for k, w in VIEWS:
        img = shot(f"{{label}}_{{k}}_baked", frame, w)
        facts["outside"][f"{{label}} {{k}}"] = float(np.abs(img - old[k]).max())
facts["titles"] = titles() == titles_before

# Re-bake as a plane, then as geometry again: each replaces the result in one step.
facts["to_plane"] = list(bpy.ops.emm.rebake(result=name, kind="PLANE"))
results = [o for o in bpy.data.objects if o.emm.is_result]
plane = results[0]
facts["plane"] = {{
    "count": len(results), "type": plane.type, "kind": plane.emm.kind, "name": plane.name,
    "curves": len(bpy.data.curves), "frames": len(list((tmp / "emm" / name).glob("*.png"))),
}}
plane_front = shot("plane_front_mid", {START + MID}, FRONT)
a, b = geometry_front[..., 3] >= 0.5, plane_front[..., 3] >= 0.5
facts["iou"] = float((a & b).sum() / (a | b).sum())
facts["to_geometry"] = list(bpy.ops.emm.rebake(result=name, kind="GEOMETRY"))
results = [o for o in bpy.data.objects if o.emm.is_result]
facts["geometry_again"] = {{
    "count": len(results), "type": results[0].type, "name": results[0].name,
    "frames": len(results[0].children), "meshes": len(bpy.data.meshes),
    "materials": len(bpy.data.materials),
}}
facts["meshes_before"] = counts_before["meshes"]
facts["materials_before"] = counts_before["materials"]
again = shot("geometry_again_front_mid", {START + MID}, FRONT)
facts["again_same"] = float(np.abs(again - geometry_front).max())

# Saved for a Blender without the add-on (the farm test).
view(*FRONT)
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "geometry.blend"))

facts["remove"] = list(bpy.ops.emm.remove(result=name))
facts["removed"] = [counts(), counts_before, titles() == titles_before,
                    {{n: fingerprint()["objects"][n] for n in ("Src", "Tgt")}}
                    == {{n: state_before["objects"][n] for n in ("Src", "Tgt")}}]
emit(facts)
"""
)


@pytest.fixture(scope="module")
def baked(blender_module):
    """The scene's facts, and the runner holding its renders and saved file."""
    return blender_module(SCENE, name="geometry_output", timeout=600), blender_module


def test_bake_makes_one_holder_with_a_curve_per_frame_and_writes_no_frames(baked):
    facts, _ = baked
    assert facts["bake"] == ["FINISHED"] and facts["bake_again"] == ["FINISHED"]
    r = facts["result"]
    assert r["count"] == 1 and r["type"] == "EMPTY" and r["kind"] == "GEOMETRY"
    assert r["frames"] == LENGTH and r["folder"] == "" and r["files"] == []
    # The titles' extrude and bevel, on every frame.
    assert r["curves"] == [["CURVE", pytest.approx(0.1), 0.02]]


def test_undo_after_the_bake_gives_back_the_file(baked):
    facts, _ = baked
    added = {k: v for k, v in facts["baked_counts"].items()}
    assert added["objects"] > facts["removed"][1]["objects"]  # the bake did add something
    assert facts["undone"] == [True, True]


def test_front_silhouette_of_the_mid_frame_matches_the_planes(baked):
    facts, _ = baked
    assert facts["iou"] >= 0.9, facts["iou"]


def test_at_a_grazing_angle_the_mid_frame_is_solid_and_its_walls_lit(baked):
    facts, _ = baked
    g = facts["grazing"]
    mean = (g["src"] + g["tgt"]) / 2
    assert g["mid"] >= 0.7 * mean, g
    brightness, src_brightness, black = g["light"]
    assert brightness >= 0.6 * src_brightness and black <= 0.1, g


def test_outside_the_transition_the_renders_are_as_before_and_titles_untouched(baked):
    facts, _ = baked
    for where, diff in facts["outside"].items():
        assert diff == 0.0, (where, diff)
    assert facts["titles"]


def test_rebake_switches_between_plane_and_geometry_in_one_step(baked):
    facts, _ = baked
    assert facts["to_plane"] == ["FINISHED"] and facts["to_geometry"] == ["FINISHED"]
    p = facts["plane"]
    assert p["count"] == 1 and p["type"] == "MESH" and p["kind"] == "PLANE"
    assert p["curves"] == 2 and p["frames"] == LENGTH  # the titles' curves only
    g = facts["geometry_again"]
    assert g["count"] == 1 and g["type"] == "EMPTY" and g["name"] == p["name"]
    assert g["frames"] == LENGTH and g["meshes"] == facts["meshes_before"]
    assert g["materials"] == facts["materials_before"] + 1  # the one blend material
    assert facts["again_same"] <= 0.02


def test_remove_leaves_the_data_blocks_and_titles_as_before_the_bake(baked):
    facts, _ = baked
    assert facts["remove"] == ["FINISHED"]
    after, before, titles, objects = facts["removed"]
    assert after == before, (after, before)
    assert titles and objects


FARM = f"""
# A Blender that never loaded the add-on, and the file moved to another folder (a farm).
import shutil
moved = Path(os.environ["EMM_TMP"]) / "farm" / "moved.blend"
moved.parent.mkdir(exist_ok=True)
shutil.copy(Path(os.environ["EMM_TMP"]) / "geometry.blend", moved)
bpy.ops.wm.open_mainfile(filepath=str(moved))
assert "emm_src" not in sys.modules
facts = {{}}
eevee = "BLENDER_EEVEE" if bpy.app.version >= (5, 0, 0) else "BLENDER_EEVEE_NEXT"
for key, frame, engine in (
    ("mid", {START + MID}, "CYCLES"), ("before", {BEFORE}, "CYCLES"),
    ("mid_workbench", {START + MID}, "BLENDER_WORKBENCH"), ("mid_eevee", {START + MID}, eevee),
):
    img = render(Path(os.environ["EMM_TMP"]) / f"farm_{{key}}.png", frame, engine)
    facts[key] = (img[..., 3] >= 0.5).tolist()
emit(facts)
"""


def test_the_saved_file_renders_the_morph_without_the_add_on(baked):
    from PIL import Image

    _, run = baked
    facts = run(FARM, name="farm")
    with Image.open(run.tmp / "geometry_front_mid.png") as img:
        before = np.asarray(img)[..., 3] >= 128
    with Image.open(run.tmp / "before_front.png") as img:
        source = np.asarray(img)[..., 3] >= 128
    for key, want in (
        ("mid", before),
        ("before", source),
        ("mid_workbench", before),
        ("mid_eevee", before),
    ):
        got = np.array(facts[key])
        iou = (got & want).sum() / (got | want).sum()
        assert iou >= 0.98, (key, iou)


CLI = (
    SETUP
    + """
facts = {"bake": cli.execute(["bake", "--source", "Src", "--target", "Tgt", "--kind", "geometry"])}
bpy.ops.wm.open_mainfile(filepath=str(tmp / "scene.blend"))
results = [o for o in bpy.data.objects if o.emm.is_result]
facts["results"] = [[o.type, o.emm.kind, len(o.children)] for o in results]
facts["rebake"] = cli.execute(["rebake", "--result", results[0].name, "--kind", "plane"])
bpy.ops.wm.open_mainfile(filepath=str(tmp / "scene.blend"))
facts["rebaked"] = [[o.type, o.emm.kind] for o in bpy.data.objects if o.emm.is_result]
facts["bad_kind"] = cli.execute(["bake", "--source", "Src", "--target", "Tgt", "--kind", "x"])
emit(facts)
"""
)


def test_command_line_bakes_geometry_and_rebakes_it_as_a_plane(blender):
    facts = blender(CLI, name="cli")
    assert facts["bake"] == 0
    assert facts["results"] == [["EMPTY", "GEOMETRY", LENGTH]]
    assert "nothing written to disk" in blender.stdout
    assert facts["rebake"] == 0 and facts["rebaked"] == [["MESH", "PLANE"]]
    assert facts["bad_kind"] != 0


LIFE = f"""
new_file()
load_addon()
from emm_src.emm_addon import geometry_result, operators
tmp = Path(os.environ["EMM_TMP"])
src, tgt = bevelled_titles()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "life.blend"))
settings(kind="GEOMETRY", start={START})
ctx = bpy.context
out = {{}}

def modal(op):
    result = {{"RUNNING_MODAL"}}
    while result == {{"RUNNING_MODAL"}}:
        result = op.modal(ctx, Event("TIMER"))
        if op._task._thread is not None:
            op._task._thread.join(0.01)
    return sorted(result)

# Esc while the outlines are traced (after the morph): cancelled, nothing changed.
before = fingerprint(tmp)
op = driven(operators.EMM_OT_bake, source="Src", target="Tgt")
op.start_modal(ctx)
while op._task._computed < op._task.COMPUTE_SHARE:
    op._task._thread.join(0.005)
out["esc"] = sorted(op.modal(ctx, Event("ESC", "PRESS")))
out["esc_unchanged"] = fingerprint(tmp) == before

# The modal bake, to the end; then a second transition of the same pair later on.
op = driven(operators.EMM_OT_bake, source="Src", target="Tgt")
op.start_modal(ctx)
out["modal"] = modal(op)
out["progress"] = op._task.progress
first = ctx.view_layer.objects.active
settings(kind="GEOMETRY", start={START} + 30)
bpy.ops.emm.bake(source="Src", target="Tgt")
second = ctx.view_layer.objects.active
out["two"] = [first.type, second.type, first.name != second.name,
              len(geometry_result.frame_objects(first)),
              len(geometry_result.frame_objects(second))]
out["files"] = sorted(p.name for p in tmp.iterdir())

# Re-baking one geometry result is not taken for re-baking a copy (neither has a folder).
out["rebake"] = sorted(bpy.ops.emm.rebake(result=first.name))
out["rebaked_names"] = [first.name, second.name, len(first.children), len(second.children)]

# A frame object stands for its result: in the panel and for the operators.
from emm_src.emm_addon import ui
frame = geometry_result.frame_objects(second)[0]
ctx.view_layer.objects.active = frame
out["by_frame"] = [ui.EMM_PT_result.poll(ctx), sorted(bpy.ops.emm.rebake(result=frame.name))]
# A frame object is no title to morph.
frame = geometry_result.frame_objects(second)[0]  # the re-bake made new ones
out["frame_as_title"] = refusal(lambda: bpy.ops.emm.bake(source=frame.name, target="Tgt"), tmp)
out["by_frame_after"] = [[o.name for o in bpy.data.objects if o.emm.is_result].count(second.name),
                         len(geometry_result.frame_objects(second))]

# A user's own object parented to a result stays, in place, when the result goes.
mine = text("Mine", "x")
mine.parent = second
mine.location = (0.1, 0.2, 0.3)
ctx.view_layer.update()
where = [round(v, 5) for v in mine.matrix_world.translation]

# A copy of the holder (Shift+D) re-baked: it becomes a result of its own.
copy = first.copy()
first.users_collection[0].objects.link(copy)
out["copy_rebake"] = sorted(bpy.ops.emm.rebake(result=copy.name))
out["copy"] = [copy.name != first.name, copy.emm.uid != first.emm.uid,
               len(geometry_result.frame_objects(copy)),
               len(geometry_result.frame_objects(first))]
bpy.ops.emm.remove(result=copy.name)
out["after_copy_removed"] = [len(geometry_result.frame_objects(first)), first.emm.is_result]
bpy.ops.emm.remove(result=second.name)
out["mine"] = [mine.name in bpy.data.objects, mine.parent is None,
               [round(v, 5) for v in mine.matrix_world.translation] == where]
bpy.ops.emm.remove(result=first.name)
bpy.data.objects.remove(mine)
bpy.data.curves.remove(bpy.data.curves["Mine"])
out["all_removed"] = fingerprint(tmp)["counts"] == before["counts"]
emit(out)
"""


def test_modal_bake_esc_twins_copies_and_the_users_children(blender):
    out = blender(LIFE, name="life")
    assert out["esc"] == ["CANCELLED"] and out["esc_unchanged"]
    assert out["modal"] == ["FINISHED"] and out["progress"] == 1.0
    assert out["two"] == ["EMPTY", "EMPTY", True, LENGTH, LENGTH]
    assert "emm" not in out["files"]  # geometry writes no frames folder
    assert out["rebake"] == ["FINISHED"]
    names = out["rebaked_names"]
    assert names[0] != names[1] and names[2] == names[3] == LENGTH
    assert out["copy_rebake"] == ["FINISHED"]
    assert out["copy"] == [True, True, LENGTH, LENGTH]
    assert out["after_copy_removed"] == [LENGTH, True]
    assert out["by_frame"] == [True, ["FINISHED"]] and out["by_frame_after"] == [1, LENGTH]
    refused = out["frame_as_title"]
    assert "is a frame of the morph result" in refused["message"] and refused["unchanged"]
    assert out["mine"] == [True, True, True]
    assert out["all_removed"]


ODD = f"""
# Titles the geometry output must not trip over: no material, a material without nodes
# (4.2), a mesh; the bake finishes and the frames take their colour from their objects.
new_file()
load_addon()
from emm_src.emm_addon import geometry_result
import bmesh
plain = text("Plain", "Hi")
mesh = bpy.data.meshes.new("Sq")
bm = bmesh.new()
bmesh.ops.create_grid(bm, x_segments=1, y_segments=1, size=0.4)
bm.to_mesh(mesh)
sq = bpy.data.objects.new("Sq", mesh)
bpy.context.scene.collection.objects.link(sq)
flat = bpy.data.materials.new("Flat")
flat.diffuse_color = (0.2, 0.4, 0.9, 1.0)
if bpy.app.version < (5, 0, 0):
    flat.use_nodes = False  # renders its viewport colour
else:  # every material has nodes
    flat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.2, 0.4, 0.9, 1)
sq.data.materials.append(flat)
settings(kind="GEOMETRY", start={START})
out = {{}}
# There and back, one after the other (a title cannot come in and go away at once).
for name, (s, t), start in (("plain", ("Plain", "Sq"), {START}),
                            ("flat", ("Sq", "Plain"), {START} + {LENGTH})):
    ok = sorted(bpy.ops.emm.bake(source=s, target=t, start=start))
    holder = bpy.context.view_layer.objects.active
    frames = geometry_result.frame_objects(holder)
    mat = frames[0].data.materials[0]
    linked = [n.type for n in mat.node_tree.nodes if n.type == "ATTRIBUTE" and
              any(link.is_valid for out_ in n.outputs for link in out_.links)]
    out[name] = [ok, len(frames), linked, frames[0].data.extrude, mat.name,
                 [round(c, 3) for c in frames[0].color[:3]],
                 [round(c, 3) for c in frames[-1].color[:3]]]
out["flat_untouched"] = [flat.node_tree is None if bpy.app.version < (5, 0, 0) else True,
                         len(flat.users_collection) if hasattr(flat, "users_collection") else 0]
emit(out)
"""


def test_titles_without_material_or_nodes_and_meshes_bake_as_geometry(blender):
    out = blender(ODD, name="odd")
    for name, first, last in (
        ("plain", [0.8, 0.8, 0.8], [0.2, 0.4, 0.9]),
        ("flat", [0.2, 0.4, 0.9], [0.8, 0.8, 0.8]),
    ):
        ok, count, linked, extrude, _, c0, c1 = out[name]
        assert ok == ["FINISHED"] and count == LENGTH and linked == ["ATTRIBUTE"], out[name]
        assert extrude == 0.0  # text without extrude, or a flat mesh: flat frames
        assert c0 == pytest.approx(first, abs=0.01) and c1 == pytest.approx(last, abs=0.01)
    assert out["flat_untouched"][0]  # the user's own material keeps its (no) nodes


STROKES = """
import os
from pathlib import Path
load_addon()
tmp = Path(os.environ["EMM_TMP"])
out = {}
for case in ("open_3d", "closed_3d", "open_2d", "into_stroke"):
    new_file()
    (tmp / case).mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp / case / "titles.blend"))
    settings(kind="GEOMETRY", resolution=128, clusters=30, length=3)
    # A neon stroke: a path that its bevel draws (open, or a 3-D curve, which has no fill).
    cu = bpy.data.curves.new("Stroke", "CURVE")
    cu.dimensions = "2D" if case == "open_2d" else "3D"
    spline = cu.splines.new("BEZIER")
    spline.bezier_points.add(3)
    for bp, co in zip(spline.bezier_points, ((0.5, 0, 0), (0, 0.5, 0), (-0.5, 0, 0), (0, -0.5, 0))):
        bp.co = co
        bp.handle_left_type = bp.handle_right_type = "AUTO"
    spline.use_cyclic_u = case == "closed_3d"
    cu.bevel_depth = 0.03 if case == "into_stroke" else 0.06
    stroke = bpy.data.objects.new("Stroke", cu)
    stroke.location = (0.3, 0.2, 0)
    bpy.context.scene.collection.objects.link(stroke)
    cu.materials.append(emission_material("White", (1, 1, 1)))
    ok = text("OK", "OK", location=(0.1, 0, 0), color=(1, 1, 1))
    if case == "into_stroke":
        # From a filled, bevelled text into the stroke: the frames are met at the end.
        ok.data.bevel_depth = 0.03
        bpy.ops.emm.bake(source="OK", target="Stroke", start=5, length=3)
    else:
        bpy.ops.emm.bake(source="Stroke", target="OK", start=5, length=3)
    # The holder is an Empty (no size): a camera over both titles instead.
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    cam.data.type, cam.data.ortho_scale = "ORTHO", 2.2
    cam.location = (0.5, 0.3, 5)
    bpy.context.scene.collection.objects.link(cam)
    scene = bpy.context.scene
    scene.camera = cam
    scene.render.resolution_x = scene.render.resolution_y = 128
    scene.render.film_transparent = True
    frames = (8, 7) if case == "into_stroke" else (4, 5)  # the title's, the morph's
    title, first = (
        render(tmp / case / f"{f}.png", f, "BLENDER_WORKBENCH")[..., 3] > 0.5 for f in frames
    )
    union = max(1, (title | first).sum())
    out[case] = [int(title.sum()), int(first.sum()), float((title & first).sum() / union)]
emit(out)
"""


@pytest.fixture(scope="module")
def strokes(blender_module):
    return blender_module(STROKES, name="strokes")


@pytest.mark.parametrize("case", ["open_3d", "closed_3d", "open_2d", "into_stroke"])
def test_a_title_its_bevel_draws_is_met_by_its_first_frame(strokes, case):
    # Its outlines were shrunk by the bevel's depth to nothing: the first frame was empty;
    # into_stroke's last frame was shrunk by the text's bevel, to nothing or nearly.
    title, _, iou = strokes[case]
    assert title > 200 and iou > 0.85, strokes[case]
