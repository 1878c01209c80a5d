"""The morph starts in the colour the title shows: its shown material's surface shader."""

from __future__ import annotations

import pytest

SCENARIO = """
import os
from pathlib import Path
import numpy as np
load_addon()
from emm_src.emm_addon.pngio import frame_name
tmp = Path(os.environ["EMM_TMP"])
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "colors.blend"))
pg = settings(resolution=128, length=6)
out = {}

def new_material(name):
    mat = bpy.data.materials.new(name)
    if bpy.app.version < (5, 0, 0):
        mat.use_nodes = True
    return mat

def first_colour(case, title):
    pg.name = case
    bpy.ops.emm.bake(source=title.name, target="To")
    px = load_png(Path(bpy.path.abspath(bpy.data.objects[case].emm.folder)) / frame_name(0))
    solid = px[..., 3] > 0.9
    out[case] = [round(float(c), 2) for c in px[solid][:, :3].mean(axis=0)]
    bpy.ops.emm.remove(result=case)

text("To", "OK", location=(0.1, 0, 0))

# An Emission shader wired to the output; the new material's Principled left unconnected.
a = text("Emit", "Hi")
m = new_material("RedEmission")
em = m.node_tree.nodes.new("ShaderNodeEmission")
em.inputs["Color"].default_value = (1, 0, 0, 1)
m.node_tree.links.new(em.outputs[0], m.node_tree.nodes["Material Output"].inputs["Surface"])
a.data.materials.append(m)
first_colour("emission", a)

# A Base Color given by an RGB node.
b = text("Rgb", "Hi", location=(0, 3, 0))
m = new_material("GreenRGB")
rgb = m.node_tree.nodes.new("ShaderNodeRGB")
rgb.outputs[0].default_value = (0, 1, 0, 1)
m.node_tree.links.new(rgb.outputs[0], m.node_tree.nodes["Principled BSDF"].inputs["Base Color"])
b.data.materials.append(m)
first_colour("rgb_node", b)

# Every letter on slot 1 (red); slot 2 (blue, used by no letter) is the active slot.
c = text("Slots", "Hi", location=(0, 6, 0))
c.data.materials.append(emission_material("Red", (1, 0, 0)))
c.data.materials.append(emission_material("Blue", (0, 0, 1)))
for f in c.data.body_format:
    f.material_index = 0
c.active_material_index = 1
first_colour("unused_active_slot", c)
emit(out)
"""


@pytest.fixture(scope="module")
def colours(blender_module):
    return blender_module(SCENARIO, name="colours")


@pytest.mark.parametrize(
    ("case", "rgb"),
    [("emission", [1.0, 0.0, 0.0]), ("rgb_node", [0.0, 1.0, 0.0]),
     ("unused_active_slot", [1.0, 0.0, 0.0])],
)  # fmt: skip
def test_the_first_frame_has_the_titles_own_colour(colours, case, rgb):
    # Each came out grey (the unconnected Principled's, the default) or in the unused
    # slot's blue.
    assert colours[case] == pytest.approx(rgb, abs=0.02)
