"""A saved morph whose frames went missing (a .blend copied without its emm/ folder) says so."""

from __future__ import annotations

SCENARIO = """
import io, os, shutil, sys
from pathlib import Path
load_addon()
from emm_src.emm_addon import checks, ui
tmp = Path(os.environ["EMM_TMP"])

def panel_errors():
    errors = []
    ui.EMM_PT_result.draw(Panel([], errors), bpy.context)
    return errors

def render_log():
    # The pre-render check writes to stderr; catch it around one small render.
    scene = bpy.context.scene
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x = scene.render.resolution_y = 16
    scene.frame_set(3)
    caught, sys.stderr = sys.stderr, io.StringIO()
    try:
        bpy.ops.render.render()
        return sys.stderr.getvalue()
    finally:
        sys.stderr = caught

new_file()
text("Title1", "EMM"); text("Title2", "OK")
cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
bpy.context.scene.collection.objects.link(cam)
bpy.context.scene.camera = cam
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "farm.blend"))
settings()
bpy.ops.emm.bake(source="Title1", target="Title2")
result = bpy.context.view_layer.objects.active
folder = Path(bpy.path.abspath(result.emm.folder))
out = {"name": result.name, "count": len(list(folder.glob("*.png")))}
out["intact"] = [checks.scene_problems(bpy.context.scene), panel_errors(), render_log()]

(folder / "emm_0004.png").unlink()
out["one_gone"] = checks.scene_problems(bpy.context.scene)

shutil.move(str(folder), str(tmp / "elsewhere"))
# The panel shows what the last check found (the render's, here).
log = render_log()
out["gone"] = [checks.scene_problems(bpy.context.scene), panel_errors(), log]
shutil.move(str(tmp / "elsewhere"), str(folder))
(folder / "emm_0004.png").write_bytes((folder / "emm_0003.png").read_bytes())

# Save As into a sub-folder: Blender remaps the image's relative path, and the frames,
# still beside the first file, render; they are not reported missing.
(tmp / "shots").mkdir()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "shots" / "farm_v2.blend"))
out["saved_elsewhere"] = [checks.scene_problems(bpy.context.scene), render_log()]
emit(out)
"""


def test_missing_frames_are_reported_before_rendering(blender):
    r = blender(SCENARIO, name="checks")
    name = r["name"]
    assert r["count"] == 10
    problems, errors, log = r["intact"]
    assert problems == [] and errors == [] and "Earth Mover" not in log
    (one,) = r["one_gone"]
    assert name in one and "1 of its 10 frames are missing" in one and "emm_0004.png" in one
    problems, errors, log = r["gone"]
    assert len(problems) == 1 and "frame folder" in problems[0] and "is missing" in problems[0]
    assert f"-c emm rebake --result {name}" in problems[0]
    assert errors == ["Frames missing on disk: copy them back or re-bake"]
    assert f"Earth Mover's Morphing: the morph {name!r}" in log


def test_a_file_saved_into_another_folder_finds_its_frames(blender):
    # Its result kept //emm/<name> and reported the frames missing at every render,
    # though its image (remapped by Save As) rendered them.
    r = blender(SCENARIO, name="checks")
    problems, log = r["saved_elsewhere"]
    assert problems == [] and "Earth Mover" not in log


SOFT = """
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import checks
tmp = Path(os.environ["EMM_TMP"])
new_file()
text("Title1", "EMM"); text("Title2", "OK")
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "preview.blend"))
render = bpy.context.scene.render
render.resolution_x, render.resolution_y, render.resolution_percentage = 400, 200, 50
settings(resolution_mode="RENDER", length=4)
bpy.ops.emm.bake(source="Title1", target="Title2")
out = {"preview": checks.scene_problems(bpy.context.scene)}
render.resolution_percentage = 100  # the final render, after a preview bake
out["final"] = checks.scene_problems(bpy.context.scene)
# A sequencer morph baked for one render size, rendered at another.
from seq_helpers import edit, text_strip
scene = edit("soft_seq")
text_strip("First", "EMM", 1, 1, 30, (1, 1, 1))
text_strip("Second", "OK", 2, 21, 30, (1, 1, 0))
scene.render.resolution_x, scene.render.resolution_y = 128, 72
bpy.ops.emm.sequencer_morph(first="First", second="Second", length=6)
out["strip_same"] = checks.scene_problems(scene)
scene.render.resolution_x, scene.render.resolution_y = 256, 144
out["strip_bigger"] = checks.scene_problems(scene)
emit(out)
"""


def test_a_render_larger_than_the_bake_is_told_to_re_bake(blender):
    # Baked under Resolution: Render at 50 %, the final render at 100 % showed frames of
    # half its size, soft, and nothing said so.
    r = blender(SOFT, name="soft")
    assert r["preview"] == []
    (soft,) = r["final"]
    assert "baked for a render 200 pixels wide, and the render is 400 now" in soft
    assert "re-bake it for this render" in soft
    # The sequencer's panel said so; the render did not.
    assert r["strip_same"] == []
    (strip,) = r["strip_bigger"]
    assert "baked for a 128x72 render, and the render is 256x144 now" in strip


HIDDEN = """
import io, sys
load_addon()
from emm_src.emm_addon import checks, ui
new_file()
scene = bpy.context.scene
text("Title1", "EMM"); text("Title2", "OK")
# The user keeps the titles in a collection of their own, disabled in renders.
titles = bpy.data.collections.new("Titles")
scene.collection.children.link(titles)
for name in ("Title1", "Title2"):
    obj = bpy.data.objects[name]
    titles.objects.link(obj)
    scene.collection.objects.unlink(obj)
titles.hide_render = True
cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
scene.collection.objects.link(cam)
scene.camera = cam
settings(length=4)
bpy.ops.emm.bake(source="Title1", target="Title2")
result = bpy.data.objects[[o.name for o in scene.objects if o.emm.is_result][0]]
errors = []
ui.EMM_PT_result.draw(Panel([], errors), bpy.context)
scene.render.engine = "BLENDER_WORKBENCH"
scene.render.resolution_x = scene.render.resolution_y = 16
caught, sys.stderr = sys.stderr, io.StringIO()
try:
    bpy.ops.render.render()
    log = sys.stderr.getvalue()
finally:
    sys.stderr = caught
out = {"name": result.name, "home": [c.name for c in result.users_collection],
       "hidden": checks.hidden_problems(scene), "panel": errors, "log": log}
# The command line says so as well (a farm's headless bake), and exits 0: it is a warning.
from emm_src.emm_addon import cli
out["cli"] = cli.execute(["rebake", "--result", result.name, "--no-save"])
titles.hide_render = False
out["shown"] = checks.hidden_problems(scene)
emit(out)
"""


def test_a_morph_in_a_collection_disabled_in_renders_says_it_will_not_render(blender):
    # The morph goes into the titles' collection, so that it is hidden, held out and
    # light-linked with them; when that collection is disabled in renders nothing said
    # that the morph would not render either.
    r = blender(HIDDEN, name="hidden")
    (hidden,) = r["hidden"]
    assert f"the morph {r['name']!r} does not render: its collection 'Titles' is disabled" in hidden
    assert f"move the morph's collection {r['home'][0]!r} out of it" in hidden
    assert r["panel"] == ["Not rendered: a collection it is in is disabled in renders"]
    assert f"Earth Mover's Morphing: {hidden}" in r["log"]
    # The bake said so too.
    assert f"The morph {r['name']!r} does not render" in blender.stdout + blender.stderr
    assert r["cli"] == 0 and f"emm: warning: {hidden}" in blender.stdout
    assert r["shown"] == []
