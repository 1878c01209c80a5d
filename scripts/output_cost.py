"""What the Geometry output costs against the image plane: one word, 48 frames, 1024 px.

Runs in a Python with bpy (`.venv/bin/python scripts/output_cost.py`, or `.venv42`):
two extruded, bevelled texts are baked through ``bpy.ops.emm.bake`` with Output Plane
and with Output Geometry, each in a fresh copy of the same saved file, and timed end to
end (plan, morph, PNGs or outlines, the scene); then Blender's extrusion of every frame,
and the .blend's growth. Prints one line per figure.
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


def bake(bare: Path, kind: str, args) -> tuple[float, float, int]:
    """Open `bare`, bake with Output `kind`; (seconds, seconds to evaluate every frame, bytes
    the saved file grew by)."""
    bpy.ops.wm.open_mainfile(filepath=str(bare))
    scene = bpy.context.scene
    pg = scene.emm_settings
    pg.resolution, pg.length, pg.start = args.resolution, args.frames, 1
    t0 = time.perf_counter()
    assert bpy.ops.emm.bake(source="Src", target="Tgt", kind=kind) == {"FINISHED"}
    seconds = time.perf_counter() - t0
    # What a render pays once per frame: Blender extrudes and bevels the frame's curve.
    t0 = time.perf_counter()
    for f in range(1, args.frames + 1):
        scene.frame_set(f)
        bpy.context.evaluated_depsgraph_get()
    t_eval = time.perf_counter() - t0
    out = bare.with_name(f"{kind.lower()}.blend")
    bpy.ops.wm.save_as_mainfile(filepath=str(out))
    return seconds, t_eval, out.stat().st_size - bare.stat().st_size


def main(argv: list[str] | None = None) -> None:
    """Measure and print the figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=int, default=1024)
    ap.add_argument("--frames", type=int, default=48)
    ap.add_argument("--source", default="Title")
    ap.add_argument("--target", default="Morph")
    ap.add_argument("--repeat", type=int, default=2, help="bake each this often, keep the best")
    args = ap.parse_args(argv)

    bpy.ops.wm.read_factory_settings(use_empty=True)
    load_addon()
    title("Src", args.source, 0.0)
    title("Tgt", args.target, 0.2)
    tmp = Path(tempfile.mkdtemp(prefix="emm-cost-"))
    bare = tmp / "titles.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(bare))
    # The machine may be shared: the best of a few bakes is the cost.
    runs = {
        kind: min((bake(bare, kind, args) for _ in range(args.repeat)), key=lambda r: r[0])
        for kind in ("PLANE", "GEOMETRY")
    }
    png = sum(p.stat().st_size for p in (tmp / "emm").rglob("*.png"))
    (t_plane, e_plane, g_plane), (t_geo, e_geo, g_geo) = runs["PLANE"], runs["GEOMETRY"]
    print(f"bpy {bpy.app.version_string}, {args.source} -> {args.target}, "
          f"{args.frames} frames at {args.resolution} px")  # fmt: skip
    print(f"bake, Output Plane: {t_plane:.2f} s (PNGs {png / 1e6:.1f} MB on disk)")
    print(f"bake, Output Geometry: {t_geo:.2f} s = {t_geo / t_plane:.2f} x the plane's")
    print(f"every frame evaluated once: plane {e_plane:.2f} s, geometry {e_geo:.2f} s")
    print(f".blend grows by {g_plane / 1e6:.2f} MB (plane), {g_geo / 1e6:.2f} MB (geometry), "
          f"from {bare.stat().st_size / 1e6:.2f} MB")  # fmt: skip
    sys.stdout.flush()
    os._exit(0)  # skip bpy's GPU teardown at exit (4.2 can crash there)


if __name__ == "__main__":
    main()
