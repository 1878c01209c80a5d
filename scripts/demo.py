"""The main job, end to end: build the extension, make a .blend with two titles, bake it
headless with the installed extension's `emm` command, render the transition to out/.

The bake uses Correspondence Letters (the default). With --whole the same titles are also
baked with Correspondence Whole, in a copy of the .blend, and its transition rendered to
out/demo/whole/frames/, for the README's picture of the two side by side.

Each Blender step runs in its own Python (bpy keeps global state), as separate `blender`
runs would: `-c emm bake ...` for the bake, `-a` for the render.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

import build_extension  # noqa: E402
import fetch_wheels  # noqa: E402

EXT_MODULE = "bl_ext.user_default.earth_movers_morphing"
SOURCE, TARGET = "BLENDER", "MORPH"
START, LENGTH, LAST = 13, 36, 60


def host_platform() -> str:
    """This machine's Blender platform name (linux-x64, macos-arm64, ...)."""
    system = {"Linux": "linux", "Darwin": "macos", "Windows": "windows"}[platform.system()]
    arch = "arm64" if platform.machine().lower() in {"arm64", "aarch64"} else "x64"
    return f"{system}-{arch}"


def extension_zip(dist: Path) -> Path:
    """The host's extension zip from `dist`, built (with its wheels) if it is not there."""
    tag = host_platform().replace("-", "_")
    found = sorted(dist.glob(f"earth_movers_morphing-*-{tag}.zip"))
    if found:
        return found[-1]
    wheels = ROOT / "wheels"
    try:
        build_extension.pick_wheels(wheels, host_platform())
    except SystemExit:
        fetch_wheels.fetch(wheels, [host_platform()])
    return build_extension.build(wheels, dist, [host_platform()])[0]


def blender(step: str, code: str, env: dict | None = None) -> None:
    """Run `code` in a fresh Python with bpy, as one `blender -b` run."""
    t0 = time.perf_counter()
    print(f"demo: {step} ...", flush=True)
    full = "import sys, os\nimport bpy\n" + textwrap.dedent(code)
    full += "\nsys.stdout.flush()\nos._exit(0)\n"  # skip bpy's GPU teardown at exit
    proc = subprocess.run(
        [sys.executable, "-c", full],
        env={**os.environ, **(env or {})},
        capture_output=True,
        text=True,
    )
    for line in proc.stdout.splitlines():
        if line.startswith(("emm:", "demo:")):
            print("   ", line, flush=True)
    if proc.returncode != 0:
        sys.stderr.write(proc.stdout[-3000:] + proc.stderr[-3000:])
        raise SystemExit(f"demo: {step} failed (exit {proc.returncode})")
    print(f"demo: {step} done in {time.perf_counter() - t0:.1f} s", flush=True)


MAKE_BLEND = """
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
def title(name, body, color, y):
    curve = bpy.data.curves.new(name, "FONT")
    curve.body, curve.align_x, curve.align_y = body, "CENTER", "CENTER"
    curve.extrude, curve.bevel_depth = 0.02, 0.01
    obj = bpy.data.objects.new(name, curve)
    obj.location.y = y
    scene.collection.objects.link(obj)
    mat = bpy.data.materials.new(name)
    if bpy.app.version < (5, 0, 0):
        mat.use_nodes = True
    p = mat.node_tree.nodes["Principled BSDF"]
    p.inputs["Base Color"].default_value = (*color, 1)
    p.inputs["Emission Color"].default_value = (*color, 1)
    p.inputs["Emission Strength"].default_value = 1.0
    curve.materials.append(mat)
title({source!r}, {source!r}, (1.0, 0.33, 0.05), 0.0)
title({target!r}, {target!r}, (0.1, 0.45, 1.0), 0.0)
cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
cam.data.type, cam.data.ortho_scale = "ORTHO", 5.6
cam.location = (0, 0, 10)
scene.collection.objects.link(cam)
scene.camera = cam
world = bpy.data.worlds.new("World")
world.color = (0.02, 0.02, 0.025)
if bpy.app.version < (5, 0, 0):
    world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.02, 0.02, 0.025, 1)
scene.world = world
scene.frame_start, scene.frame_end = 1, {last}
r = scene.render
r.engine = "CYCLES"
scene.cycles.samples, scene.cycles.use_denoising, scene.cycles.device = 16, False, "CPU"
r.resolution_x, r.resolution_y, r.resolution_percentage = {width}, {height}, 100
r.image_settings.file_format = "PNG"
r.filepath = "//frames/"
scene.view_settings.view_transform = "Standard"
bpy.ops.wm.save_as_mainfile(filepath={blend!r})
"""

# What `blender -b demo.blend -c emm bake ...` does, with the zip installed like a user would.
BAKE = """
import importlib
bpy.ops.extensions.package_install_files(filepath={zip!r}, repo="user_default",
                                         enable_on_install=True)
bpy.ops.wm.open_mainfile(filepath={blend!r})
cli = importlib.import_module({module!r} + ".emm_addon.cli")
code = cli.execute(["bake", "--source", {source!r}, "--target", {target!r},
                    "--start", "{start}", "--length", "{length}", "--shader", "EMISSION",
                    "--easing", "EASE_IN_OUT", "--resolution", "{resolution}",
                    "--correspondence", {correspondence!r}])
if code:
    raise SystemExit(code)
"""

# What `blender -b demo.blend -s FIRST -e LAST -a` does: no add-on needed to render.
RENDER = """
bpy.ops.wm.open_mainfile(filepath={blend!r})
bpy.context.scene.frame_start, bpy.context.scene.frame_end = {first}, {last}
bpy.ops.render.render(animation=True)
"""


def bake_and_render(work: Path, fmt: dict, label: str) -> None:
    """Bake the .blend in `work` with the installed extension, then render it to work/frames."""
    # A private user folder, so the demo never touches the user's own Blender setup.
    env = {"BLENDER_USER_RESOURCES": str(work / "blender_user")}
    blender(f"bake headless with the installed extension ({label})", BAKE.format(**fmt), env=env)
    blender(f"render the transition ({label})", RENDER.format(**fmt))


def contact_sheet(frames: list[Path], dest: Path, columns: int = 6, width: int = 1440) -> None:
    """A grid of every n-th frame with its number, for a quick look at the transition."""
    from PIL import Image, ImageDraw

    picks = frames[:: max(1, len(frames) // (columns * 2))][: columns * 2]
    first = Image.open(picks[0])
    tile_w = width // columns
    tile_h = round(first.height * tile_w / first.width)
    rows = -(-len(picks) // columns)
    sheet = Image.new("RGB", (tile_w * columns, tile_h * rows), (20, 20, 24))
    for i, path in enumerate(picks):
        tile = Image.open(path).convert("RGB").resize((tile_w, tile_h), Image.LANCZOS)
        ImageDraw.Draw(tile).text((6, 4), path.stem.lstrip("0") or "0", fill=(200, 200, 200))
        sheet.paste(tile, ((i % columns) * tile_w, (i // columns) * tile_h))
    sheet.save(dest)


def main(argv: list[str] | None = None) -> int:
    """Command line: demo.py [--out out] [--dist dist] [--size 960x540]."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=ROOT / "out")
    p.add_argument("--dist", type=Path, default=ROOT / "dist")
    p.add_argument("--size", default="960x540", help="render size WIDTHxHEIGHT")
    p.add_argument("--resolution", type=int, default=1024, help="long side of the morph frames")
    p.add_argument(
        "--whole",
        action="store_true",
        help="also bake with Correspondence Whole and render its transition to "
        "OUT/demo/whole/frames (for scripts/docs_images.py)",
    )
    args = p.parse_args(argv)
    width, height = (int(x) for x in args.size.lower().split("x"))
    out = args.out.resolve()
    work = out / "demo"
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    blend = str(work / "demo.blend")
    zip_path = extension_zip(args.dist.resolve())
    print(f"demo: extension {zip_path.name}", flush=True)
    fmt = dict(
        source=SOURCE,
        target=TARGET,
        blend=blend,
        last=LAST,
        width=width,
        height=height,
        zip=str(zip_path),
        module=EXT_MODULE,
        start=START,
        length=LENGTH,
        resolution=args.resolution,
        correspondence="auto",
        first=1,
    )
    blender("make the demo .blend", MAKE_BLEND.format(**fmt))
    if args.whole:
        # Copied before the bake, so the Whole bake starts from the same unbaked titles.
        (work / "whole").mkdir()
        shutil.copy(blend, work / "whole" / "demo.blend")
    bake_and_render(work, fmt, "Letters")
    frames = sorted((work / "frames").glob("*.png"))
    if len(frames) != LAST:
        raise SystemExit(f"demo: expected {LAST} rendered frames, found {len(frames)}")
    contact_sheet(frames, out / "contact_sheet.png")
    print(
        f"demo: {len(frames)} frames in {work / 'frames'}; contact sheet "
        f"{out / 'contact_sheet.png'}",
        flush=True,
    )
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg:
        mp4 = out / "demo.mp4"
        subprocess.run(
            [
                ffmpeg,
                "-y",
                "-loglevel",
                "error",
                "-framerate",
                "24",
                "-i",
                str(work / "frames" / "%04d.png"),
                "-pix_fmt",
                "yuv420p",
                str(mp4),
            ],
            check=True,
        )
        print(f"demo: video {mp4}", flush=True)
    else:
        print("demo: no ffmpeg on this system, so no MP4 (the PNG frames are the result)")
    if args.whole:
        whole = work / "whole"
        # Only the transition's frames: before and after it both bakes show the titles.
        span = dict(first=START, last=START + LENGTH - 1)
        blend_whole = str(whole / "demo.blend")
        bake_and_render(
            whole, {**fmt, **span, "blend": blend_whole, "correspondence": "whole"}, "Whole"
        )
        count = len(list((whole / "frames").glob("*.png")))
        if count != LENGTH:
            raise SystemExit(f"demo: expected {LENGTH} Whole frames, found {count}")
        print(f"demo: {count} Whole frames in {whole / 'frames'}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
