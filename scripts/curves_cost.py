"""What the geometry output costs against the image plane, for one word at 1024 px.

Runs in a Python with bpy (`.venv/bin/python scripts/curves_cost.py`, or `.venv42`):
two extruded, bevelled texts are planned and morphed as a bake would, then timed:
the plane's part (48 RGBA PNGs through Blender's image API) against the geometry's
(outlines, curve objects with keys, and Blender evaluating every frame's extrusion),
and the .blend's growth with the curves. Prints one line per figure.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import bpy

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "blender"))

from bscene import load_addon  # noqa: E402  (the add-on loaded as the tests load it)


def title(name: str, body: str, x: float) -> bpy.types.Object:
    """An extruded, bevelled text with a material of its own."""
    cu = bpy.data.curves.new(name, "FONT")
    cu.body, cu.extrude, cu.bevel_depth, cu.bevel_resolution = body, 0.1, 0.02, 4
    cu.materials.append(bpy.data.materials.new(name))
    obj = bpy.data.objects.new(name, cu)
    obj.location.x = x
    bpy.context.scene.collection.objects.link(obj)
    return obj


def main(argv: list[str] | None = None) -> None:
    """Measure and print the figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=int, default=1024)
    ap.add_argument("--frames", type=int, default=48)
    ap.add_argument("--source", default="Title")
    ap.add_argument("--target", default="Morph")
    ap.add_argument(
        "--repeat", type=int, default=3, help="time each part this often, keep the best"
    )
    args = ap.parse_args(argv)

    bpy.ops.wm.read_factory_settings(use_empty=True)
    load_addon()
    from emm_src.core import morph
    from emm_src.emm_addon import curves, pngio, transition
    from emm_src.emm_addon.settings import Settings

    src, tgt = title("Src", args.source, 0.0), title("Tgt", args.target, 0.2)
    tmp = Path(tempfile.mkdtemp(prefix="emm-cost-"))
    bare = tmp / "titles.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(bare))
    settings = Settings(resolution=args.resolution, length=args.frames)
    t0 = time.perf_counter()
    plan = transition.plan(bpy.context, src, tgt, settings, name="Cost")
    t_plan = time.perf_counter() - t0
    job = plan.job
    t0 = time.perf_counter()
    result = morph(job.source, job.target, job.alphas, **job.morph_options)
    t_morph = time.perf_counter() - t0

    # The machine may be shared: the best of a few runs of each part is its cost.
    writer = pngio.FrameWriter(plan.canvas.width, plan.canvas.height)
    t_png = t_outline = float("inf")
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        for i, frame in enumerate(result.frames):
            writer.write(tmp / pngio.frame_name(i), frame, job.colors[i])
        t_png = min(t_png, time.perf_counter() - t0)
    writer.close()
    png_bytes = sum(p.stat().st_size for p in tmp.glob("emm_*.png"))

    look = curves.look_of(src)
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        polygons = curves.frame_outlines(result.frames, plan.canvas, look)
        t_outline = min(t_outline, time.perf_counter() - t0)
    coll = bpy.data.collections.new("EMM Cost geometry")
    bpy.context.scene.collection.children.link(coll)
    t0 = time.perf_counter()
    objs = curves.build(polygons, plan.canvas, look, coll, 1, "Cost", job.colors)
    t_build = time.perf_counter() - t0
    # Blender extrudes and bevels a curve when it is first shown: every frame once.
    scene = bpy.context.scene
    t0 = time.perf_counter()
    faces = 0
    for i, obj in enumerate(objs):
        scene.frame_set(1 + i)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        faces += len(obj.evaluated_get(depsgraph).to_mesh().polygons)
        obj.evaluated_get(depsgraph).to_mesh_clear()
    t_eval = time.perf_counter() - t0
    full = tmp / "geometry.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(full))
    points = sum(len(r) for rings in polygons for r in rings)

    c = plan.canvas
    print(f"bpy {bpy.app.version_string}, canvas {c.width}x{c.height}, {len(objs)} frames")
    print(f"common: plan (rasterize) {t_plan:.2f} s, core.morph {t_morph:.2f} s")
    print(f"plane: {len(objs)} PNGs written in {t_png:.2f} s ({png_bytes / 1e6:.1f} MB on disk)")
    print(
        f"geometry: outlines {t_outline:.2f} s + curve objects and keys {t_build:.2f} s "
        f"= {t_outline + t_build:.2f} s ({(t_outline + t_build) / t_png:.2f} x the PNGs); "
        f"Blender's extrude/bevel of every frame {t_eval:.2f} s"
    )
    print(f"geometry: {points} outline points, {faces} evaluated faces in all frames")
    grow = full.stat().st_size - bare.stat().st_size
    print(
        f".blend grows by {grow / 1e6:.2f} MB with the curves, from "
        f"{bare.stat().st_size / 1e6:.2f} MB (the plane's PNGs stay outside the file)"
    )
    sys.stdout.flush()
    os._exit(0)  # skip bpy's GPU teardown at exit (4.2 can crash there)


if __name__ == "__main__":
    main()
