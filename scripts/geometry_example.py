"""Render docs/geometry-transition.png: a bevelled title morphing as geometry, at an angle.

    .venv/bin/python scripts/geometry_example.py [--out docs/geometry-transition.png]
        [--bevel 0.05 --frames 0,1,2,3,20,21,22,23 --width 720]  (a closer look at the bevel)

Two extruded, bevelled texts are baked with Output Geometry (``bpy.ops.emm.bake``): each
frame is an extruded, bevelled curve with the source's material blended to the target's
colour. A camera 35 degrees above the titles renders a row of frames, the
titles themselves at both ends. Needs Pillow (a dev tool).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
from pathlib import Path

import bpy
import numpy as np
from mathutils import Vector
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "blender"))

from bscene import load_addon, load_png  # noqa: E402  (the add-on as the tests load it)

W, H = 360, 200
LENGTH = 24
SHOWN = (0, 6, 10, 13, 17, 23)  # frame indices in the row (0 and 23: the titles' shapes)


def principled(name: str, color, roughness: float = 0.3) -> bpy.types.Material:
    """A plain Principled material of `color`."""
    mat = bpy.data.materials.new(name)
    if bpy.app.version < (5, 0, 0):
        mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*color, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    return mat


def title(name: str, body: str, color, x: float = 0.0, bevel: float = 0.02) -> bpy.types.Object:
    """An extruded, bevelled text in the XY plane."""
    cu = bpy.data.curves.new(name, "FONT")
    cu.body, cu.extrude, cu.bevel_depth, cu.bevel_resolution = body, 0.1, bevel, 4
    cu.align_x = "CENTER"
    cu.materials.append(principled(name, color))
    obj = bpy.data.objects.new(name, cu)
    obj.location.x = x
    bpy.context.scene.collection.objects.link(obj)
    return obj


def main() -> None:
    """Build the scene, render the row, write the picture."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "geometry-transition.png")
    ap.add_argument("--samples", type=int, default=32)
    ap.add_argument("--bevel", type=float, default=0.02, help="the titles' bevel depth")
    ap.add_argument("--frames", default=",".join(map(str, SHOWN)), help="frame indices shown")
    ap.add_argument("--width", type=int, default=W, help="width of each frame's picture")
    args = ap.parse_args()
    shown = [int(i) for i in args.frames.split(",")]
    w, h = args.width, round(args.width * H / W)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    load_addon()

    scene = bpy.context.scene
    title("Source", "Title", (0.85, 0.85, 0.8), bevel=args.bevel)
    title("Target", "Morph", (0.9, 0.25, 0.05), bevel=args.bevel)
    # Baked as a user would: Output Geometry, through the add-on's own operator.
    pg = scene.emm_settings
    pg.length, pg.start = LENGTH, 1
    bpy.ops.emm.bake(source="Source", target="Target", kind="GEOMETRY", transition_name="Example")
    centre = bpy.data.objects["Example"].matrix_world.translation.copy()

    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(cam)
    cam.data.lens = 45
    cam.location = centre + Vector((0.4, -3.3, 2.3))  # about 35 degrees above the titles
    cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    key = bpy.data.objects.new("Key", bpy.data.lights.new("Key", "SUN"))
    key.data.energy, key.data.angle = 3.5, math.radians(8)
    key.rotation_euler = (math.radians(40), math.radians(-25), math.radians(-30))
    scene.collection.objects.link(key)
    scene.world = bpy.data.worlds.new("World")
    scene.world.color = (0.06, 0.07, 0.09)
    r = scene.render
    r.engine, r.resolution_x, r.resolution_y, r.resolution_percentage = "CYCLES", w, h, 100
    r.image_settings.file_format = "PNG"
    scene.cycles.samples, scene.cycles.use_denoising = args.samples, False
    scene.view_settings.view_transform = "AgX"

    tmp = Path(tempfile.mkdtemp(prefix="emm-geometry-"))
    tiles = []
    for i in shown:
        scene.frame_set(1 + i)
        r.filepath = str(tmp / f"f{i}.png")
        bpy.ops.render.render(write_still=True)
        tiles.append(np.clip(load_png(tmp / f"f{i}.png")[..., :3] * 255, 0, 255).astype(np.uint8))
    gap = np.full((h, 4, 3), 255, np.uint8)
    row = np.concatenate([t for tile in tiles for t in (tile, gap)][:-1], axis=1)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(row).save(args.out)
    print(f"wrote {args.out} ({row.shape[1]}x{row.shape[0]}, frames {shown})")
    sys.stdout.flush()
    os._exit(0)  # skip bpy's GPU teardown at exit (4.2 can crash there)


if __name__ == "__main__":
    main()
