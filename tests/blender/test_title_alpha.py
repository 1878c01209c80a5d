"""A title of part opacity (its material's Alpha) is met at it: the plane does not flash to
full opacity where it takes over."""

from __future__ import annotations

import pytest

SCENARIO = """
load_addon()
tmp = saved_file("alpha")
a, b = text("A", "AB"), text("B", "OK", location=(0.2, 0, 0))
for obj, alpha in ((a, 0.5), (b, 1.0)):
    mat = emission_material(obj.name, (0.8, 0.3, 0.1))
    mat.node_tree.nodes["Principled BSDF"].inputs["Alpha"].default_value = alpha
    if bpy.app.version < (5, 0, 0):
        mat.blend_method = "BLEND"
    obj.data.materials.append(mat)
settings(resolution=64, clusters=30, shader="EMISSION")
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
plane = bpy.data.objects["A_to_B"]
folder = tmp / "emm" / "A_to_B"
out = {"files": [float(load_png(folder / f"emm_{i:04d}.png")[..., 3].max()) for i in (1, 10)]}
camera_over(plane, 64, 40)
out["renders"] = {f: float(render(tmp / f"r{f}.png", f, "CYCLES")[..., 3].max()) for f in (0, 1)}
emit(out)
"""


def test_a_half_transparent_title_is_met_at_its_opacity(blender):
    r = blender(SCENARIO, name="alpha")
    first, last = r["files"]
    # Before the fix every frame was fully opaque.
    assert first == pytest.approx(0.5, abs=0.01) and last == pytest.approx(1.0, abs=0.01)
    title, plane = r["renders"]["0"], r["renders"]["1"]
    assert title == pytest.approx(0.5, abs=0.1) and plane == pytest.approx(title, abs=0.1), r
