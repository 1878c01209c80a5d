"""Re-make the README's pictures of the core morph: docs/paper-cases.png, docs/before-after.png.

Usage: python scripts/docs_images.py [--demo out/demo/frames]

With --demo (the rendered frames of `make demo`) it also re-makes
docs/blender-transition.png. Needs the dev tools (Pillow, matplotlib's fonts).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import core  # noqa: E402
from core.imaging import contact_sheet, require_pillow, save_png  # noqa: E402
from tools.samples import pairs  # noqa: E402

DOCS = ROOT / "docs"
# The paper's steps alone: no coherent motion, blur, despeckle, enclosed-NOR cost or pacing.
LITERAL = {
    "coherent": False,
    "blur": 0.0,
    "min_feature": 0.0,
    "smoothness": 1.0,
    "nor_weight": 0.0,
    "pacing": "linear",
}
CASES = (
    ("disk-annulus", "disk > annulus"),
    ("disk-3holes", "disk > 3 holes"),
    ("disk-split", "disk > two disks"),
    ("A-B", "A > B"),
    ("B-C", "B > C"),
)
DEMO_FRAMES = (1, 19, 24, 28, 32, 37, 42, 60)


def alpha_labels(result) -> list[str]:
    """Column labels a=0.00 ... for a contact sheet."""
    return [f"a={a:.2f}" for a in result.alphas]


def paper_cases(size: int = 192) -> None:
    """The paper's experiments, one row each."""
    rows, labels, last = [], [], None
    for name, label in CASES:
        last = core.morph(*pairs()[name].masks(size), 24)
        rows.append(last.frames)
        labels.append(label)
    save_png(
        DOCS / "paper-cases.png",
        contact_sheet(rows, labels, columns=8, column_labels=alpha_labels(last)),
    )


def before_after(size: int = 192) -> None:
    """Hi -> OK by the paper's steps alone, by this project, and by sdf_morph."""
    s, d = pairs()["Hi-OK"].masks(size)
    ours = core.morph(s, d, 24)
    rows = [core.morph(s, d, 24, **LITERAL).frames, ours.frames, core.sdf_morph(s, d, 24).frames]
    sheet = contact_sheet(
        rows,
        ["paper, literal", "this project", "SDF baseline"],
        columns=8,
        column_labels=alpha_labels(ours),
        title="Hi -> OK: before / after",
    )
    save_png(DOCS / "before-after.png", sheet)


def blender_transition(frames: Path, width: int = 240) -> None:
    """Eight rendered frames of the demo, 4 x 2, labelled with their frame numbers."""
    pil = require_pillow()
    files = sorted(frames.glob("*.png"))
    cells = []
    for n in DEMO_FRAMES:
        im = pil.Image.open(files[n - 1]).convert("RGB")
        im = im.resize((width, round(width * im.height / im.width)))
        pil.ImageDraw.Draw(im).text((4, 2), f"frame {n}", fill=(170, 170, 170))
        cells.append(im)
    w, h = cells[0].size
    sheet = pil.Image.new("RGB", (w * 4, h * 2))
    for i, cell in enumerate(cells):
        sheet.paste(cell, ((i % 4) * w, (i // 4) * h))
    sheet.save(DOCS / "blender-transition.png")


def main() -> int:
    """Write the pictures."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--demo", type=Path, help="rendered frames of make demo (out/demo/frames)")
    args = ap.parse_args()
    paper_cases()
    before_after()
    if args.demo:
        blender_transition(args.demo)
    return 0


if __name__ == "__main__":
    sys.exit(main())
