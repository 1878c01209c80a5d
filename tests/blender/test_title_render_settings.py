"""The morph renders as its titles do: their holdout, ray visibility, pass indices and
light linking."""

from __future__ import annotations

import pytest

SCENARIO = """
import os
from pathlib import Path
import numpy as np
load_addon()
tmp = Path(os.environ["EMM_TMP"])
out = {}

def titles(case, **flags):
    new_file()
    # Each file in a folder of its own, so that each result is named S_to_T.
    (tmp / case).mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp / case / "titles.blend"))
    settings(resolution=96, clusters=30, length=4)
    s, t = text("S", "Hi", color=(1, 1, 1)), text("T", "OK", location=(0.1, 0, 0), color=(1, 1, 1))
    for name, value in flags.items():
        setattr(s, name, value)
        setattr(t, name, value)
    return s, t

# Holdout titles cut a hole in the render: the morph between them must too.
titles("holdout", is_holdout=True)
bpy.ops.emm.bake(source="S", target="T", start=5, length=4)
camera_over(bpy.data.objects["S_to_T"], 96, 72)
alpha = {f: render(tmp / f"h{f}.png", f, "CYCLES")[..., 3].sum() for f in (4, 5, 8)}
out["holdout_alpha"] = {f: float(a) for f, a in alpha.items()}

# A holdout keyed off before the morph, baked with the playhead on frame 1 (holdout on):
# the morph is met where the titles meet it, not at the playhead.
s, t = titles("keyed", is_holdout=True)
for title in (s, t):
    title.keyframe_insert("is_holdout", frame=1)
    title.is_holdout = False
    title.keyframe_insert("is_holdout", frame=3)
bpy.context.scene.frame_set(1)
bpy.ops.emm.bake(source="S", target="T", start=5, length=4)
camera_over(bpy.data.objects["S_to_T"], 96, 72)
out["keyed_alpha"] = float(render(tmp / "k5.png", 5, "CYCLES")[..., 3].sum())

# Titles that cast no shadow, picked by an Object Index matte, through Output: Geometry;
# a card of the user's parented to the result keeps its own settings through a re-bake.
titles("geometry", visible_shadow=False, pass_index=7)
settings(kind="GEOMETRY")
bpy.ops.emm.bake(source="S", target="T", start=5, length=4)
holder = bpy.data.objects["S_to_T"]
card = text("Card", "card", location=(0, -2, 0))
card.parent, card.pass_index = holder, 9
bpy.ops.emm.rebake(result="S_to_T")
out["frames"] = [[o.visible_shadow, o.pass_index] for o in holder.children if o != card]
out["card"] = [card.visible_shadow, card.pass_index]

# A glowing title that lights only some objects (its own light linking), and a Material
# Index matte: the plane takes both.
s, t = titles("glow")
links = bpy.data.collections.new("Light Linking for S")
for title in (s, t):
    title.light_linking.receiver_collection = links
    title.active_material.pass_index = 3
bpy.ops.emm.bake(source="S", target="T", start=5, length=4)
plane = bpy.data.objects["S_to_T"]
out["glow"] = [plane.light_linking.receiver_collection == links, plane.active_material.pass_index]

# Titles that differ: the morph is one object, so it takes the source's, and says so.
s, t = titles("differ", pass_index=7)
t.pass_index = 3
out["differ"] = sorted(bpy.ops.emm.bake(source="S", target="T", start=5, length=4))
out["differ_index"] = bpy.data.objects["S_to_T"].pass_index
emit(out)
"""


@pytest.fixture(scope="module")
def rendered(blender_module):
    facts = blender_module(SCENARIO, name="render_settings")
    facts["stdout"] = blender_module.stdout
    return facts


def test_holdout_titles_stay_a_hole_while_they_morph(rendered):
    # The plane rendered solid (alpha sum 381) between two holdout titles.
    assert rendered["holdout_alpha"] == {"4": 0.0, "5": 0.0, "8": 0.0}


def test_a_keyed_holdout_is_read_where_the_titles_meet_the_morph(rendered):
    # Read at the playhead (holdout on), the whole morph rendered as a hole.
    assert rendered["keyed_alpha"] > 100


def test_frame_objects_carry_shadow_visibility_and_pass_index(rendered):
    assert rendered["frames"] and all(f == [False, 7] for f in rendered["frames"])
    assert rendered["card"] == [True, 9]  # the user's own child: a re-bake gave it 7


def test_a_glowing_title_s_light_linking_and_material_index_carry(rendered):
    assert rendered["glow"] == [True, 3]


def test_titles_that_differ_give_the_source_s_settings_with_a_warning(rendered):
    assert rendered["differ"] == ["FINISHED"] and rendered["differ_index"] == 7
    assert "titles' Pass Index differ: the morph takes the source's" in rendered["stdout"]


LIGHT_LINKING = """
import os
from pathlib import Path
import numpy as np
load_addon()
tmp = Path(os.environ["EMM_TMP"])
out = {}
for case, state in (("only", "INCLUDE"), ("off", "EXCLUDE")):
    new_file()
    (tmp / case).mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp / case / "titles.blend"))
    settings(resolution=96, clusters=30, length=4, shader="PRINCIPLED")
    s, t = text("S", "Hi"), text("T", "OK", location=(0.1, 0, 0))
    for o in (s, t):
        o.data.materials.append(principled(o.name, (0.8, 0.8, 0.8)))
    scene = bpy.context.scene
    white = bpy.data.objects.new("White", bpy.data.lights.new("White", "SUN"))
    red = bpy.data.objects.new("Red", bpy.data.lights.new("Red", "SUN"))
    red.data.color = (1, 0.1, 0.1)
    white.data.energy = red.data.energy = 1.0  # each far from white out in a render
    for light in (white, red):
        scene.collection.objects.link(light)
    # Object > Light Linking: the white light lights the titles only ("only"), or the red
    # one is kept off them ("off").
    light = white if state == "INCLUDE" else red
    links = bpy.data.collections.new("Light Linking for " + light.name)
    light.light_linking.receiver_collection = links
    for o in (s, t):
        links.objects.link(o)
    for member in links.collection_objects:
        member.light_linking.link_state = state
    bpy.ops.emm.bake(source="S", target="T", start=5, length=4)
    camera_over(bpy.data.objects["S_to_T"], 96, 72)
    colours = {}
    for f in (4, 5, 8, 9):
        px = render(tmp / case / f"{f}.png", f, "CYCLES")
        colours[f] = [float(c) for c in px[px[..., 3] > 0.999][:, :3].mean(axis=0)]
    out[case] = colours
    # The user changes the titles' link (only -> off, off -> only) and re-bakes.
    for member in links.collection_objects:
        member.light_linking.link_state = "EXCLUDE" if state == "INCLUDE" else "INCLUDE"
    bpy.ops.emm.rebake(result="S_to_T")
    out[case + "_rebaked"] = [c.light_linking.link_state for c in links.collection_children]
    # Then renames the light's collection, takes the titles out of it, and re-bakes.
    links.name = "Renamed " + case
    for o in (s, t):
        links.objects.unlink(o)
    bpy.ops.emm.rebake(result="S_to_T")
    out[case + "_unlinked"] = [c.name for c in links.children]
    bpy.ops.emm.remove(result="S_to_T")
    # What the bakes record on the light's collection holds no user of it (its light
    # alone does) and goes with the result.
    out[case + "_left"] = [c.name for c in links.children]
    out[case + "_after"] = [links.users, sorted(links.keys())]

# The user links the morph by hand into a light's collection that holds neither title, and
# each title is in a light's collection of its own, in another state.
new_file()
(tmp / "mixed").mkdir()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "mixed" / "titles.blend"))
settings(resolution=96, clusters=30, length=4)
s, t = text("S", "Hi"), text("T", "OK", location=(0.1, 0, 0))
lights = {}
for name, holds, state in (("Fill", s, "EXCLUDE"), ("Rim", t, "INCLUDE"), ("Wall", None, None)):
    light = bpy.data.objects.new(name, bpy.data.lights.new(name, "SUN"))
    bpy.context.scene.collection.objects.link(light)
    lights[name] = bpy.data.collections.new("Light Linking for " + name)
    light.light_linking.receiver_collection = lights[name]
    if holds is not None:
        lights[name].objects.link(holds)
        lights[name].collection_objects[0].light_linking.link_state = state
bpy.ops.emm.bake(source="S", target="T", start=5, length=4)
lights["Wall"].children.link(bpy.data.collections["EMM S_to_T"])
bpy.ops.emm.rebake(result="S_to_T")
out["mixed"] = {}
for name, coll in lights.items():
    states = [entry.light_linking.link_state for entry in coll.collection_children]
    out["mixed"][name] = [[child.name, state] for child, state in zip(coll.children, states)]
emit(out)
"""


@pytest.fixture(scope="module")
def linked(blender_module):
    return blender_module(LIGHT_LINKING, name="light_linking")


def test_the_morph_is_linked_as_its_source_and_keeps_the_user_s_own_links(linked):
    # The result went into Rim too (the target's state): an object in two linking
    # collections is lit as neither title is. A re-bake took it out of Wall, where the
    # user had put it.
    assert linked["mixed"] == {
        "Fill": [["EMM S_to_T", "EXCLUDE"]],
        "Rim": [],
        "Wall": [["EMM S_to_T", "INCLUDE"]],
    }


@pytest.mark.parametrize("case", ["only", "off"])
def test_a_light_linked_to_the_titles_lights_their_morph(linked, case):
    # The plane was lit by the red light alone ("only": 0.44, 0.21, 0.21) or by both
    # ("off": pink), while the titles were white.
    by_frame = linked[case]
    assert by_frame["5"] == pytest.approx(by_frame["4"], abs=0.02)
    assert by_frame["8"] == pytest.approx(by_frame["9"], abs=0.02)
    # A re-bake follows the titles' link, and leaves a collection that no longer has them.
    assert linked[case + "_rebaked"] == ["EXCLUDE" if case == "only" else "INCLUDE"]
    assert linked[case + "_unlinked"] == []
    assert linked[case + "_left"] == []  # Remove takes the result out again
    assert linked[case + "_after"] == [1, []]
