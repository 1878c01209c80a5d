"""Render docs/sequencer-transition.png: two text strips and the morph between them.

    .venv/bin/python scripts/sequencer_example.py [--out docs/sequencer-transition.png]

Builds a small edit in a temporary folder, runs emm.sequencer_morph, renders frames
before, inside and after the transition through the sequencer and puts them in a row.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import tempfile
from pathlib import Path

import bpy
import numpy as np
from PIL import Image

REPO = Path(__file__).resolve().parents[1]
W, H = 256, 144
FRAMES = (20, 23, 26, 28, 31)  # the transition covers frames 21-30


def load_addon():
    """Import the repository as the add-on package `emm_src` and register it."""
    spec = importlib.util.spec_from_file_location(
        "emm_src", REPO / "__init__.py", submodule_search_locations=[str(REPO)]
    )
    mod = importlib.util.module_from_spec(spec)
    sys.modules["emm_src"] = mod
    spec.loader.exec_module(mod)
    mod.register()
    return mod


def main() -> None:
    """Build the edit, morph, render, and write the row of frames."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=REPO / "docs" / "sequencer-transition.png")
    args = ap.parse_args()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    load_addon()
    from emm_src.emm_addon import compat

    tmp = Path(tempfile.mkdtemp(prefix="emm-seq-example-"))
    scene = bpy.context.scene
    r = scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = W, H, 100
    r.use_sequencer = True
    r.image_settings.file_format, r.image_settings.color_mode = "PNG", "RGBA"
    scene.view_settings.view_transform = "Standard"
    scene.sequence_editor_create()
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "edit.blend"))
    strips = compat.sequencer_strips(scene)
    for name, body, ch, start, color in (
        ("Title1", "EMM", 1, 1, (1.0, 0.45, 0.1)),
        ("Title2", "OK", 2, 21, (0.2, 0.6, 1.0)),
    ):
        s = compat.new_effect_strip(strips, name, "TEXT", ch, start, 30)
        s.text, s.font_size, s.use_bold, s.color = body, 90, True, (*color, 1.0)
    assert bpy.ops.emm.sequencer_morph(first="Title1", second="Title2") == {"FINISHED"}
    row = Image.new("RGBA", (W * len(FRAMES), H), (24, 24, 28, 255))
    for i, f in enumerate(FRAMES):
        scene.frame_set(f)
        r.filepath = str(tmp / f"frame_{f}.png")
        bpy.ops.render.render(write_still=True)
        tile = Image.new("RGBA", (W, H), (24, 24, 28, 255))
        tile.alpha_composite(Image.open(r.filepath).convert("RGBA"))
        px = np.asarray(tile).copy()
        px[:, -1] = (70, 70, 78, 255)  # a thin divider between frames
        row.paste(Image.fromarray(px), (i * W, 0))
    row.convert("RGB").save(args.out, optimize=True)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
