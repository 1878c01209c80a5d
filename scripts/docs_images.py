"""Re-make the README's pictures of the core morph: paper-cases, before-after, transports,
pieces, limbs (docs/).

Usage: python scripts/docs_images.py [--demo out/demo]

With --demo (the folder of `scripts/demo.py --whole`, which `make docs` runs) it also
re-makes docs/blender-transition.png: the demo's transition baked with Correspondence
Letters above the same titles baked with Whole. Needs the dev tools (Pillow).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import core  # noqa: E402
import core.pipeline  # noqa: E402
from core.imaging import contact_sheet, require_pillow, save_png  # noqa: E402
from tools import review  # noqa: E402
from tools.samples import pairs  # noqa: E402

DOCS = ROOT / "docs"
# The paper's steps alone: its cluster flows, no coherent motion, blur, despeckle,
# enclosed-NOR cost or pacing.
LITERAL = {
    "transport": "flows",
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
# The middle of the demo's transition (frames 13-48, eased): where Letters and Whole differ.
DEMO_FRAMES = (24, 28, 31, 34, 38)
DEMO_ROWS = (("Letters", "frames"), ("Whole", "whole/frames"))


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
    # The paper's steps on the two words as one shape: no letters, no similarity.
    literal = core.pipeline.morph(s, d, 24, **LITERAL)
    rows = [literal.frames, ours.frames, core.sdf_morph(s, d, 24).frames]
    sheet = contact_sheet(
        rows,
        ["paper, literal", "this project", "SDF baseline"],
        columns=8,
        column_labels=alpha_labels(ours),
        title="Hi -> OK: before / after",
    )
    save_png(DOCS / "before-after.png", sheet)


def blender_transition(demo: Path, width: int = 360) -> None:
    """The demo's middle frames, Letters above Whole, cropped to the titles and labelled."""
    pil = require_pillow()
    rows = []
    for label, folder in DEMO_ROWS:
        files = [demo / folder / f"{n:04d}.png" for n in DEMO_FRAMES]
        missing = [f for f in files if not f.is_file()]
        if missing:
            raise SystemExit(
                f"docs_images: no {missing[0]}: run `make docs` (or scripts/demo.py --whole) "
                "to render both bakes of the demo first"
            )
        rows.append((label, [pil.Image.open(f).convert("RGB") for f in files]))
    box = _titles_box([im for _, ims in rows for im in ims])
    font = pil.ImageFont.load_default(size=20)
    cw = width
    ch = round(cw * (box[3] - box[1]) / (box[2] - box[0]))
    left, top, gap = 96, 30, 4
    sheet = pil.Image.new(
        "RGB", (left + len(DEMO_FRAMES) * (cw + gap), top + len(rows) * (ch + gap)), (16, 16, 19)
    )
    draw = pil.ImageDraw.Draw(sheet)
    for c, n in enumerate(DEMO_FRAMES):
        draw.text((left + c * (cw + gap) + 4, 4), f"frame {n}", fill=(170, 170, 170), font=font)
    for r, (label, ims) in enumerate(rows):
        y = top + r * (ch + gap)
        draw.text((8, y + ch // 2 - 12), label, fill=(230, 230, 230), font=font)
        for c, im in enumerate(ims):
            cell = im.crop(box).resize((cw, ch), pil.Image.LANCZOS)
            sheet.paste(cell, (left + c * (cw + gap), y))
    sheet.save(DOCS / "blender-transition.png")


def _titles_box(images: list, margin: int = 12) -> tuple[int, int, int, int]:
    """The box (left, top, right, bottom) holding every image's non-background pixels."""
    stack = np.stack([np.asarray(im, np.int16) for im in images])
    # The world colour is the corner pixel; the titles differ from it by far more than noise.
    ink = (np.abs(stack - stack[:, :1, :1]).max(axis=3) > 40).any(axis=0)
    ys, xs = np.nonzero(ink)
    h, w = ink.shape
    return (
        max(0, xs.min() - margin),
        max(0, ys.min() - margin),
        min(w, xs.max() + 1 + margin),
        min(h, ys.max() + 1 + margin),
    )


# Unrelated shapes, where the flows' folds show: each by the flows, then the monotone map.
TRANSPORT_CASES = (
    ("8-i", "8 > i"),
    ("divide-at", "divide > at"),
    ("B-C", "B > C"),
    ("A-B", "A > B"),
)


def _variants(file: str, cases, variants, size: int) -> None:
    """A sheet of each case morphed once per variant: rows (case, variant label), in order.

    variants: (label, core.morph keyword arguments) pairs.
    """
    rows, labels, last = [], [], None
    known = {**pairs(), **review.pairs()}
    for name, label in cases:
        p = known[name]
        s, d = p.masks(size)
        ps, pd = p.parts(size)
        for how, kwargs in variants:
            last = core.morph(s, d, 24, source_parts=ps, target_parts=pd, **kwargs)
            rows.append(last.frames)
            labels.append(f"{label}, {how}")
    save_png(DOCS / file, contact_sheet(rows, labels, columns=8, column_labels=alpha_labels(last)))


def transports(size: int = 384) -> None:
    """Unrelated shapes morphed with each transport, the flows' row above the monotone's."""
    variants = [(t, {"transport": t}) for t in core.TRANSPORTS]
    _variants("transports.png", TRANSPORT_CASES, variants, size)


# Letters of as many pieces on both sides: morphed whole, then piece by piece.
PIECE_CASES = (("semi-colon", "; > :"), ("percent-divide", "% > divide"))


def pieces(size: int = 256) -> None:
    """Glyphs of several pieces morphed whole (upper row of each) and piece by piece."""
    variants = [("whole", {"pairing": "whole"}), ("pieces", {"pairing": "auto"})]
    _variants("pieces.png", PIECE_CASES, variants, size)


# Figures whose limbs swing or slide: morphed whole, then with the limbs swung about
# their joints (or slid into them, a limb only one end has).
LIMB_CASES = (("dancer-kick", "kick"), ("wave-down", "wave"), ("bird-fly", "bird"))


def limbs(size: int = 256) -> None:
    """Figures morphed whole (upper row of each) and with their limbs swung or slid
    (core.limbs)."""
    variants = [("whole", {"pairing": "whole"}), ("limbs", {"pairing": "auto"})]
    _variants("limbs.png", LIMB_CASES, variants, size)


def main() -> int:
    """Write the pictures."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--demo", type=Path, help="folder of scripts/demo.py --whole (out/demo)")
    args = ap.parse_args()
    paper_cases()
    before_after()
    transports()
    pieces()
    limbs()
    if args.demo:
        blender_transition(args.demo)
    return 0


if __name__ == "__main__":
    sys.exit(main())
