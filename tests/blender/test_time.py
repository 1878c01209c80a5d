"""Scenes where time is not simple: NLA strips on the titles, time remapping."""

from __future__ import annotations

# Helpers for the scenarios, and a saved file with a source A (a disk) and a target B.
HEAD = """
load_addon()
from emm_src.emm_addon.compat import action_fcurves as compat_fcurves
tmp = saved_file("{name}")
a, b = circle("A", 0.5), text("B", "T", location=(0.1, 0, 0))
settings(resolution=64, clusters=30)
bpy.context.view_layer.update()  # B's matrix follows its location
"""

TWEAK = """
# The user's own animation of A in an NLA strip, opened in tweak mode (Tab in the NLA).
a.keyframe_insert("location", frame=1)
a.keyframe_insert("location", frame=10)
strip = a.animation_data.nla_tracks.new().strips.new("Walk", 20, a.animation_data.action)
a.animation_data.action = None
a.animation_data.use_tweak_mode = True
bake = lambda: bpy.ops.emm.bake(source="A", target="B", start=5, length=6)
out = {"bake": refusal(bake, tmp)}
a.animation_data.use_tweak_mode = False
bake()
out["keyed"] = fcurve_keys(a, "hide_render")
a.animation_data.use_tweak_mode = True
out["strip_curves"] = sorted(fc.data_path for fc in compat_fcurves(a))
out["remove"] = refusal(lambda: bpy.ops.emm.remove(result="A_to_B"), tmp)
a.animation_data.use_tweak_mode = False
bpy.ops.emm.remove(result="A_to_B")
out["after"] = [o.name for o in bpy.data.objects], fcurve_keys(a, "hide_render"), a.hide_render
emit(out)
"""


def test_a_title_in_nla_tweak_mode_is_refused_and_nothing_changes(blender):
    r = blender(HEAD.format(name="tweak") + TWEAK, name="tweak")
    # Before the fix the bake raised a traceback (AnimData.action is read-only in tweak
    # mode) after the plane was made, leaving a result whose titles had no keys.
    assert "NLA tweak mode" in r["bake"]["message"] and r["bake"]["unchanged"]
    assert [k[:2] for k in r["keyed"]] == [[4.0, 0.0], [5.0, 1.0]]
    # The strip's action (the user's, edited in tweak mode) never got the morph's keys.
    assert r["strip_curves"] == ["location"] * 3
    assert "NLA tweak mode" in r["remove"]["message"] and r["remove"]["unchanged"]
    names, keys, hidden = r["after"]
    assert names == ["A", "B"] and keys == [] and hidden is False


NLA_VISIBILITY = """
# A blinks in at frame 3 by keys of the user's, pushed down into an NLA strip.
a.hide_render = True
a.keyframe_insert("hide_render", frame=1)
a.hide_render = False
a.keyframe_insert("hide_render", frame=3)
a.animation_data.nla_tracks.new().strips.new("Blink", 1, a.animation_data.action)
a.animation_data.action = None
# Location keys alone in a strip are the user's animation, not visibility: they bake.
b.keyframe_insert("location", frame=1)
b.animation_data.nla_tracks.new().strips.new("Slide", 1, b.animation_data.action)
b.animation_data.action = None
bpy.context.scene.frame_set(1)  # Blender writes the strips' values to the objects
out = {"refused": refusal(lambda: bpy.ops.emm.bake(source="A", target="B", start=5, length=6), tmp)}
scene = bpy.context.scene
out["hidden_at"] = []
for f in (1, 2, 3):
    scene.frame_set(f)
    out["hidden_at"].append(a.evaluated_get(bpy.context.evaluated_depsgraph_get()).hide_render)
text("C", "O", location=(0.1, 0, 0))
bpy.ops.emm.bake(source="B", target="C", start=20, length=6)
out["b_keys"] = [k[:2] for k in fcurve_keys(b, "hide_render")]
emit(out)
"""


def test_visibility_keys_of_the_users_in_an_nla_strip_are_refused(blender):
    r = blender(HEAD.format(name="nla_vis") + NLA_VISIBILITY, name="nla_vis")
    # Before the fix the bake went ahead and its keys in the active action overrode the
    # strip's: A showed at frames 1 and 2, where the user had hidden it.
    assert "NLA strip 'Blink'" in r["refused"]["message"] and r["refused"]["unchanged"]
    assert r["hidden_at"] == [True, True, False]
    assert r["b_keys"] == [[19.0, 0.0], [20.0, 1.0]]


USER_KEYS_AFTER = """
bpy.ops.emm.bake(source="A", target="B", start=5, length=6)
# After the bake the user hides B from frame 40 on: a key in the morph's own curve.
scene = bpy.context.scene
scene.frame_set(40)
b.hide_render = True
b.keyframe_insert("hide_render", frame=40)
scene.frame_set(1)
out = {"user": [k[:2] for k in fcurve_keys(b, "hide_render")]}
text("C", "O", location=(0.1, 0, 0))
bpy.context.view_layer.update()
calls = {
    "rebake": lambda: bpy.ops.emm.rebake(result="A_to_B"),
    "remove": lambda: bpy.ops.emm.remove(result="A_to_B"),
    "bake": lambda: bpy.ops.emm.bake(source="B", target="C", start=30, length=6),
}
for name, call in calls.items():
    out[name] = refusal(call, tmp)
out["kept"] = [k[:2] for k in fcurve_keys(b, "hide_render")]
# Without the user's key the remove goes ahead and gives back B as it was.
fc = next(fc for fc in compat_fcurves(b) if fc.data_path == "hide_render")
fc.keyframe_points.remove(fc.keyframe_points[-1])
bpy.ops.emm.remove(result="A_to_B")
out["after"] = fcurve_keys(b, "hide_render"), b.hide_render
emit(out)
"""


def test_visibility_keys_the_user_adds_after_the_bake_are_not_lost(blender):
    r = blender(HEAD.format(name="user_keys") + USER_KEYS_AFTER, name="user_keys")
    assert r["user"] == [[10.0, 1.0], [11.0, 0.0], [40.0, 1.0]]
    # Before the fix each of these rebuilt B's keys from the morphs and dropped frame 40.
    for name in ("rebake", "remove", "bake"):
        assert "did not make or that were moved since (frame 40)" in r[name]["message"], name
        assert r[name]["unchanged"], name
    assert r["kept"] == r["user"]
    assert r["after"] == [[], False]


REMAP = """
scene = bpy.context.scene
a.data.materials.append(emission_material("A", (1, 0, 0)))
b.data.materials.append(emission_material("B", (0, 0, 1)))
settings(shader="EMISSION", resolution=64, clusters=30)
bpy.ops.emm.bake(source="A", target="B", start=5, length=6, kind="GEOMETRY", transition_name="G")
camera_over(bpy.data.objects["A"], 48, 48)
scene.camera.data.ortho_scale = 1.6
scene.render.resolution_percentage = 50
out = {}
# Geometry follows the remapped time: frame 14 of a 100 -> 200 remap is frame 7.
out["plain_7"] = render(tmp / "g7.png", 7, "CYCLES").round(3).tolist()
scene.render.frame_map_old, scene.render.frame_map_new = 100, 200
px = render(tmp / "g14.png", 14, "CYCLES")
out["remap_14"], out["drawn"] = px.round(3).tolist(), int((px[..., 3] > 0.5).sum())
print("EMM-MARK geometry rendered", file=sys.stderr, flush=True)
bpy.ops.emm.remove(result="G")
bpy.ops.emm.bake(source="A", target="B", start=5, length=6)
folder = Path(bpy.path.abspath(bpy.data.objects["A_to_B"].emm.folder))
disk = [load_png(folder / f"emm_{i:04d}.png")[..., 3] > 0.5 for i in range(1, 7)]
camera_over(bpy.data.objects["A_to_B"], disk[0].shape[1], disk[0].shape[0])


def shown(png, engine):
    mask = render(tmp / png, 14, engine)[..., 3] > 0.5
    return [round(float((d & mask).sum() / max(1, (d | mask).sum())), 2) for d in disk]


out["cycles"] = shown("p14.png", "CYCLES")
print("EMM-MARK cycles rendered", file=sys.stderr, flush=True)
out["eevee"] = shown("e14.png", compat.eevee_engine_id())
out["workbench"] = shown("w14.png", "BLENDER_WORKBENCH")
emit(out)
"""


def test_time_remapping_warns_where_a_plane_would_show_the_wrong_frames(blender):
    head = HEAD.format(name="remap") + "from emm_src.emm_addon import compat\n"
    r = blender(head + REMAP, name="remap")
    assert r["plain_7"] == r["remap_14"] and r["drawn"] > 50
    geometry, cycles, others = blender.stderr.split("EMM-MARK")[:3]
    # Before the fix nothing said that Cycles showed the plane's last frame at frames
    # 10-21 (the transition's remapped frames), while its keys showed it there.
    warning = "Time Remapping (100 -> 200) is on, and Cycles shows the frames of the morph"
    assert warning in cycles and "'A_to_B'" in cycles
    assert "Time Remapping" not in geometry and "Time Remapping" not in others
    # What the warning is about: at frame 14 (remapped 7, the morph's 3rd frame) Cycles
    # shows the plane's last frame, while EEVEE and Workbench show the 3rd.
    best = {k: r[k].index(max(r[k])) + 1 for k in ("cycles", "eevee", "workbench")}
    assert best == {"cycles": 6, "eevee": 3, "workbench": 3}, r


INSTANCE = """
scene = bpy.context.scene
a.data.materials.append(emission_material("A", (1, 0, 0)))
b.data.materials.append(emission_material("B", (0, 0, 1)))
settings(shader="EMISSION")
titles = bpy.data.collections.new("Titles")
scene.collection.children.link(titles)
for o in (a, b):
    scene.collection.objects.unlink(o)
    titles.objects.link(o)
# Shot 2 shows the titles through a collection instance, moved aside by 3 units.
shot2 = bpy.data.scenes.new("Shot2")
inst = bpy.data.objects.new("Inst", None)
inst.instance_type, inst.instance_collection = "COLLECTION", titles
inst.location.x = 3.0
shot2.collection.objects.link(inst)
out = {}
for kind in ("PLANE", "GEOMETRY"):
    bpy.ops.emm.bake(source="A", target="B", start=5, length=6, kind=kind, transition_name=kind)
    bpy.context.window.scene = shot2
    cam = camera_over(bpy.data.objects["A"], 48, 48)
    cam.location.x += 3.0
    shot2.camera.data.ortho_scale = 1.6
    out[kind] = []
    for f in (3, 7, 12):
        px = render(tmp / f"{kind}_{f}.png", f, "CYCLES")
        inside = px[..., 3] > 0.5
        out[kind].append([int(inside.sum()), px[..., :3][inside].mean(0).round(2).tolist()])
    bpy.context.window.scene = scene
    bpy.ops.emm.remove(result=kind)
out["left"] = [c.name for c in titles.children], sorted(titles.objects.keys())
emit(out)
"""


def test_a_collection_instance_of_the_titles_shows_the_morph(blender):
    r = blender(HEAD.format(name="instance") + INSTANCE, name="instance")
    # Before the fix Shot2 showed nothing at frame 7: both titles hidden by their keys,
    # and the morph only in the baking scene.
    for kind in ("PLANE", "GEOMETRY"):
        (before, red), (during, mixed), (after, blue) = r[kind]
        assert before > 100 and during > 100 and after > 50, (kind, r[kind])
        assert red[0] > 0.9 > red[2] + 0.5 and blue[2] > 0.9 > blue[0] + 0.5, (kind, r[kind])
        # Half-way from red to blue. Geometry frames came out the Empty's white (Object
        # Info's colour in an instance is the instancer's) before the second fix.
        assert 0.3 < mixed[0] < 0.95 and mixed[1] < 0.1 and 0.3 < mixed[2] < 0.95, r[kind]
    assert r["left"] == [[], ["A", "B"]]


FED = """
from seq_helpers import compat, edit, keys, mask_of, seq_render, text_strip

scene = edit("fed")
a = text_strip("A", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
b = text_strip("B", "OK", 3, 21, 30, (0.0, 0.0, 1.0))
kw = {"length": 30, "input1": a} if bpy.app.version >= (5, 0, 0) else {"frame_end": 31, "seq1": a}
# The user retimes A with a Speed effect above it: the cut shows A through the effect.
speed = compat.sequencer_strips(scene).new_effect(
    name="Retime", type="SPEED", channel=2, frame_start=1, **kw
)
before = sorted(s.name for s in compat.all_strips(scene)), keys(scene, a)
try:
    bpy.ops.emm.sequencer_morph(first="A", second="B")
    message = None
except RuntimeError as exc:
    message = str(exc)
out = {"message": message,
       "unchanged": before == (sorted(s.name for s in compat.all_strips(scene)), keys(scene, a))}
speed.mute = True
bpy.ops.emm.sequencer_morph(first="A", second="B")
solo_b = int(mask_of(seq_render(35, "b")).sum())
out["last"] = int(mask_of(seq_render(30, "last")).sum()), solo_b
emit(out)
"""


def test_a_strip_an_effect_shows_is_refused_as_a_morph_input(blender):
    r = blender(FED, name="fed")
    # Before the fix the morph went ahead and A stayed on screen through its Speed
    # effect: its last frame showed A and B stacked (2083 pixels where B has 1061).
    assert "input of the speed effect strip 'Retime'" in r["message"], r["message"]
    assert r["unchanged"]
    last, solo_b = r["last"]
    assert abs(last - solo_b) <= 0.05 * solo_b


GROUPED = """
from seq_helpers import compat, edit, keys, text_strip

scene = edit("grouped")
a = text_strip("A", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
b = text_strip("B", "OK", 2, 21, 30, (0.0, 0.0, 1.0))
bpy.ops.emm.sequencer_morph(first="A", second="B")
morph = compat.all_strips(scene)["A_to_B"]
out = {"keyed": keys(scene, a) != [] and keys(scene, b) != []}
# The user groups the edit afterwards (Ctrl+G): all three go into one meta strip.
meta = compat.sequencer_strips(scene).new_meta("Group", 1, 1)
for s in (a, b, morph):
    s.move_to_meta(meta)
out["inside"] = sorted(s.name for s in meta.strips) if hasattr(meta, "strips") else None
ret = bpy.ops.emm.sequencer_remove(result="A_to_B")
out["ret"] = sorted(ret)
out["left"] = sorted(s.name for s in compat.all_strips(scene))
out["keys"] = keys(scene, a), keys(scene, b)
emit(out)
"""


def test_removing_a_morph_strip_grouped_into_a_meta_strip(blender):
    r = blender(GROUPED, name="grouped")
    assert r["keyed"] and r["inside"] in (None, ["A", "A_to_B", "B"])
    # Before the fix Remove raised "Strip 'A_to_B' not in scene" after it had taken the
    # keys off both inputs, so both showed under the morph strip that stayed.
    assert r["ret"] == ["FINISHED"]
    assert r["left"] == ["A", "B", "Group"] and r["keys"] == [[], []]


REMAP_READ = """
scene = bpy.context.scene
# A slides right by 0.1 a frame (linear keys), B stays.
a.location.x = 0.0
a.keyframe_insert("location", index=0, frame=1)
a.location.x = 2.0
a.keyframe_insert("location", index=0, frame=21)
for kp in compat_fcurves(a)[0].keyframe_points:
    kp.interpolation = "LINEAR"
b.location.x = 0.5
out = {}
for name, remap in (("plain", (100, 100)), ("remap", (100, 200))):
    scene.render.frame_map_old, scene.render.frame_map_new = remap
    bpy.ops.emm.bake(source="A", target="B", start=5, length=6, transition_name=name)
    out[name] = round(bpy.data.objects[name].matrix_world.translation.x, 4)
    bpy.ops.emm.remove(result=name)
# Where a bake reading A at scene frame 5 (time 2.5 under the remap) would put it.
scene.render.frame_map_old = scene.render.frame_map_new = 100
bpy.ops.emm.bake(source="A", target="B", start=3, length=6, transition_name="early")
out["early"] = round(bpy.data.objects["early"].matrix_world.translation.x, 4)
emit(out)
"""


def test_under_time_remapping_a_title_is_read_where_it_meets_the_morph(blender):
    r = blender(HEAD.format(name="remap_read") + REMAP_READ, name="remap_read")
    # At 100 -> 200 the morph starts at scene frame 10, where A has reached its place at
    # time 5; before the fix A was read at scene frame 5 (time 2.5), 0.25 further left.
    assert r["remap"] == r["plain"] and r["early"] < r["plain"] - 0.05, r


MOVED = """
from emm_src.emm_addon import checks

bpy.ops.emm.bake(source="A", target="B", start=5, length=6)
plane = bpy.data.objects["A_to_B"]
out = {"baked": checks.moved_problems(bpy.context.scene)}
# The user retimes the shot in the Dope Sheet: every key 10 frames later.
for obj in (a, b, plane):
    for fc in compat_fcurves(obj):
        for kp in fc.keyframe_points:
            kp.co.x += 10
            kp.handle_left.x += 10
            kp.handle_right.x += 10
        fc.update()
folder = Path(bpy.path.abspath(plane.emm.folder))
disk = [load_png(folder / f"emm_{i:04d}.png")[..., 3] > 0.5 for i in range(1, 7)]
camera_over(plane, disk[0].shape[1], disk[0].shape[0])
mask = render(tmp / "moved.png", 17, "CYCLES")[..., 3] > 0.5
out["ious"] = [float((d & mask).sum() / max(1, (d | mask).sum())) for d in disk]
# Following the advice: Start 15, the titles' moved keys deleted, re-bake.
plane.emm.start = 15
for obj in (a, b):
    obj.animation_data.action = None
bpy.ops.emm.rebake(result="A_to_B")
out["after"] = checks.moved_problems(bpy.context.scene), fcurve_keys(a, "hide_render")
emit(out)
"""


def test_a_render_warns_when_a_morphs_keys_were_moved_off_its_frames(blender):
    r = blender(HEAD.format(name="moved") + MOVED, name="moved")
    assert r["baked"] == []
    # Before the fix nothing said that the plane, shown over frames 15 to 20 by its moved
    # keys, held its last image there (its image sequence still starts at frame 5).
    assert (
        "the keys of the morph 'A_to_B' were moved (it shows from frame 15), but its "
        "frames are for frames 5 to 10" in blender.stderr
    )
    assert "set its Start to 15, delete its titles' moved visibility keys" in blender.stderr
    # What it warns of: frame 17, the 3rd of the moved span, shows the plane's last image.
    assert r["ious"].index(max(r["ious"])) == 5 and max(r["ious"]) > 0.95, r["ious"]
    problems, a_keys = r["after"]
    assert problems == [] and [k[:2] for k in a_keys] == [[14.0, 0.0], [15.0, 1.0]]
