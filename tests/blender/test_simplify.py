"""A title is read as renders show it under Simplify too (its render subdivision)."""

from __future__ import annotations

import pytest

SCENARIO = """
from pathlib import Path
load_addon()
out = {}
for simplify in (False, True):
    tmp = saved_file(f"simplify_{simplify}")
    scene = bpy.context.scene
    mesh = bpy.data.meshes.new("Square")
    mesh.from_pydata([(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)], [], [(0, 1, 2, 3)])
    square = bpy.data.objects.new("Square", mesh)
    scene.collection.objects.link(square)
    sub = square.modifiers.new("Round", "SUBSURF")
    sub.levels, sub.render_levels = 3, 3  # renders as a rounded square
    text("B", "OK", location=(0.1, 0, 0))
    # Simplify: no subdivision in the viewport, full in renders.
    scene.render.use_simplify = simplify
    scene.render.simplify_subdivision, scene.render.simplify_subdivision_render = 0, 6
    settings(resolution=96, clusters=30, length=4)
    bpy.ops.emm.bake(source="Square", target="B", start=1)
    result = next(o for o in bpy.data.objects if o.emm.is_result)
    first = load_png(Path(bpy.path.abspath(result.emm.folder)) / "emm_0001.png")[..., 3] > 0.5
    ys, xs = first.nonzero()
    box = (ys.ptp() + 1) * (xs.ptp() + 1)
    out[str(simplify)] = {"fill": float(first.sum() / box),
                          "limit": scene.render.simplify_subdivision}
emit(out)
"""


def test_simplify_does_not_change_what_is_read(blender):
    r = blender(SCENARIO, name="simplify")
    plain, simplified = r["False"], r["True"]
    assert plain["fill"] < 0.95  # a rounded square fills less of its box than a square
    # Before the fix Simplify's viewport limit made the square read as a square.
    assert simplified["fill"] == pytest.approx(plain["fill"], abs=0.02)
    assert simplified["limit"] == 0  # the user's setting is back
