"""Command line: morph two silhouette PNGs into a numbered PNG sequence.

    python -m core SOURCE.png TARGET.png -o DIR --frames 24 [--sheet sheet.png] [--rgba] [--svg]

Silhouettes are read from the alpha channel when the image has one that is not fully
opaque everywhere (inside = alpha >= 50 %), otherwise from the luminance (inside =
lighter than 50 % grey: light shapes on a dark ground, the convention of mattes and of
the frames this command writes, so its output can be fed back in). An image of just two
grey levels is a mask: its lighter level is inside (0/1 masks, label PNGs). `--invert`
swaps inside and outside, for dark shapes on a light ground. Pillow is needed here only.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from . import options
from .imaging import contact_sheet, pick_columns, require_pillow, save_png, to_uint8
from .outline import write_svg


class CliError(Exception):
    """A user-facing error: printed as one line, exit code 2."""


def read_mask(path: str | Path, name: str, invert: bool = False) -> np.ndarray:
    """Read a silhouette (bool H x W) from an image file: alpha if present, else luminance."""
    pil = require_pillow()
    path = Path(path)
    if not path.is_file():
        raise CliError(f"{name} image not found: {path}")
    try:
        with pil.Image.open(path) as img:
            img.load()
            mask = _silhouette(img)
    except (OSError, pil.UnidentifiedImageError, ValueError) as err:
        raise CliError(f"cannot read {name} image {path}: {err}") from None
    return ~mask if invert else mask


def _silhouette(img) -> np.ndarray:
    """Inside pixels of a loaded Pillow image (see the module docstring for the rule)."""
    has_alpha = img.mode in ("RGBA", "LA", "PA", "RGBa", "La") or "transparency" in img.info
    if has_alpha:
        alpha = np.asarray(img.convert("RGBA"))[..., 3]
        if alpha.min() < 255:
            return alpha >= 128
    if img.mode in ("I;16", "I;16B", "I;16L", "I", "F"):
        # 16-bit and float greys: scale by their own range, not Pillow's 8-bit clip; a
        # float image is 0..1 unless it goes above 1 (then 0..255, as core.morph reads it).
        grey = np.asarray(img, np.float64)
        top = grey.max()
        full = 65535.0 if top > 255 else 255.0 if img.mode != "F" or top > 1 else 1.0
        return _two_levels(grey) if _is_two_level(grey) else grey / full > 0.5
    grey = np.asarray(img.convert("L"))
    return _two_levels(grey) if _is_two_level(grey) else grey >= 128


def _is_two_level(grey: np.ndarray) -> bool:
    """True for an image of exactly two grey levels: a mask, whatever the two values."""
    lo, hi = grey.min(), grey.max()
    return bool(lo < hi and ((grey == lo) | (grey == hi)).all())


def _two_levels(grey: np.ndarray) -> np.ndarray:
    """The lighter level of a two-level image: a 0/1 mask or a dark label colour on black."""
    # 0/1 masks and palette label images (index 1 shown dark red) have no pixel above
    # half grey, yet their shape is plain; where one level is light this is the 50 % rule.
    return grey == grey.max()


def frame_name(index: int, count: int) -> str:
    """File name of frame `index` (1-based) of `count`: frame_0001.png, at least 4 digits."""
    return f"frame_{index:0{max(4, len(str(count)))}d}.png"


_FRAME_FILE = re.compile(r"frame_\d{4,}\.png")
_SVG_FILE = re.compile(r"frame_\d{4,}\.svg")


def write_frames(
    frame: Callable[[int], np.ndarray], count: int, out: Path, rgba: bool = False
) -> list[Path]:
    """Write frame(0) .. frame(count - 1) as 8-bit grey PNG (or white RGBA, alpha = coverage).

    Each frame is made, written and dropped in turn (MorphResult.frame), so memory does
    not grow with the number of frames.
    """
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / frame_name(i + 1, count) for i in range(count)]
    for i, path in enumerate(paths):
        grey = to_uint8(frame(i))
        if rgba:
            grey = np.dstack([np.full_like(grey, 255)] * 3 + [grey])
        save_png(path, grey)
    _remove_others(out, _FRAME_FILE, paths)
    return paths


def write_svgs(frame: Callable[[int], np.ndarray], count: int, out: Path) -> list[Path]:
    """Write each frame's outlines as frame_NNNN.svg (one even-odd path), beside the PNGs."""
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / frame_name(i + 1, count).replace(".png", ".svg") for i in range(count)]
    for i, path in enumerate(paths):
        write_svg(path, frame(i))
    _remove_others(out, _SVG_FILE, paths)
    return paths


def _remove_others(out: Path, pattern: re.Pattern, paths: list[Path]) -> None:
    """Delete frame files of `pattern` not in `paths`."""
    # Frames left from a longer earlier run would join this sequence in any image loader.
    for old in out.iterdir():
        if pattern.fullmatch(old.name) and old not in paths:
            old.unlink()


def _nearest_existing(path: Path) -> Path:
    """`path` itself or its closest ancestor that exists."""
    path = path.absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def _check_creatable(path: Path, what: str) -> None:
    """Raise CliError if folder `path` cannot be made or written (checked before the morph)."""
    base = _nearest_existing(path)
    if not base.is_dir():
        raise CliError(f"cannot write {what} to {path}: {base} is a file, not a folder")
    if not os.access(base, os.W_OK | os.X_OK):
        raise CliError(f"cannot write {what} to {path}: {base} is not writable")


def check_outputs(out: Path, sheet: str | None, inputs: dict[str, str]) -> None:
    """Raise CliError if the frames or the sheet could not be written, before any work."""
    _check_creatable(out, "the frames")
    for name, path in inputs.items():
        given = Path(path)
        # Frames fed back in: this run would overwrite or delete its own input.
        frame_like = _FRAME_FILE.fullmatch(given.name) or _SVG_FILE.fullmatch(given.name)
        if frame_like and given.resolve().parent == out.resolve():
            raise CliError(
                f"{name} {path} is a frame file in -o {out}, which this run replaces: "
                "write the frames to another folder"
            )
    if sheet:
        pil = require_pillow()
        name = Path(sheet)
        kind = pil.Image.registered_extensions().get(name.suffix.lower())
        if name.is_dir() or kind not in pil.Image.SAVE:
            raise CliError(
                f"--sheet {sheet}: give the contact sheet a file name with an image "
                f"extension, e.g. {name.stem or 'sheet'}.png"
            )
        _check_creatable(name.parent, "the contact sheet")


class _Parser(argparse.ArgumentParser):
    """argparse, with its errors as one line like the command's own (not usage + error)."""

    def error(self, message: str):
        self.exit(2, f"error: {message} (python -m core -h lists the options)\n")


def parser() -> argparse.ArgumentParser:
    """The argument parser of `python -m core`."""
    ap = _Parser(
        prog="python -m core",
        description="Morph silhouette SOURCE into TARGET (Earth Mover's Morphing) and write "
        "DIR/frame_0001.png ... Silhouettes come from the alpha channel if it is not fully "
        "opaque, else from luminance (light = inside; --invert for dark shapes on light; "
        "in an image of two grey levels, such as a 0/1 mask, the lighter one).",
        epilog="Exit status: 0 when the frames are written; 2 for bad input, settings or an "
        "output that cannot be written (one line on stderr); 130 when interrupted.",
    )
    ap.add_argument("source", help="source silhouette image (PNG or any format Pillow reads)")
    ap.add_argument("target", help="target silhouette image, the same size as the source")
    ap.add_argument(
        "-o",
        "--out",
        required=True,
        help="folder for the frames (created; older frame_NNNN.png and .svg files in it are "
        "replaced or removed)",
    )
    ap.add_argument(
        "--frames",
        type=int,
        default=24,
        help="number of frames, ends included (at least 2; default 24)",
    )
    ap.add_argument("--sheet", help="also write a contact sheet PNG of the frames here")
    ap.add_argument(
        "--rgba",
        action="store_true",
        help="write white RGBA frames with alpha = coverage instead of grey",
    )
    ap.add_argument(
        "--svg",
        action="store_true",
        help="also write each frame's outlines as DIR/frame_0001.svg ... (even-odd filled path)",
    )
    ap.add_argument(
        "--invert",
        action="store_true",
        help="dark shapes on a light ground: swap inside and outside of both inputs",
    )
    ap.add_argument(
        "--sdf",
        action="store_true",
        help="use signed-distance interpolation (the baseline) instead of Earth Mover's Morphing",
    )
    # The same flags, labels, help and ranges as the Blender add-on's (core/options.py).
    morph = ap.add_argument_group("Earth Mover's Morphing settings (the Blender add-on's too)")
    options.add_flags(morph, options.ROWS, defaults=True)
    return ap


# A silhouette covering more than this share of its image, and all four edges, is more
# likely the image's background than its shape.
GROUND_SHARE = 0.5


def _looks_like_ground(mask: np.ndarray) -> bool:
    """Whether a silhouette is more likely the background: most of the image, every edge."""
    edges = (mask[0], mask[-1], mask[:, 0], mask[:, -1])
    return bool(mask.mean() > GROUND_SHARE and all(e.any() for e in edges))


def run(args: argparse.Namespace) -> str:
    """Do what the parsed arguments say; return the summary line. Raises CliError."""
    from . import morph, sdf_morph

    try:
        settings = options.given_flags(args, options.ROWS)
    except options.FlagError as err:
        raise CliError(str(err)) from None
    if args.sdf and settings:
        flags = ", ".join(o.flag for o in options.ROWS if o.name in settings)
        raise CliError(f"{flags}: Earth Mover's Morphing settings, not used with --sdf")
    src = read_mask(args.source, "source", args.invert)
    dst = read_mask(args.target, "target", args.invert)
    if src.shape != dst.shape:
        raise CliError(
            f"source is {src.shape[1]}x{src.shape[0]} pixels but target is "
            f"{dst.shape[1]}x{dst.shape[0]}: both images must have the same size"
        )
    for name, mask, path in (("source", src, args.source), ("target", dst, args.target)):
        if not mask.any() or mask.all():
            # --invert cannot help here: it would turn "no pixel" into "every pixel".
            what = "no pixel" if not mask.any() else "every pixel"
            rule = "darker" if args.invert else "lighter"
            raise CliError(
                f"{name} image {path} has {what} inside the silhouette (inside is where "
                f"alpha is 50 % or more if the image has transparency, else {rule} than "
                f"50 % grey): draw the shape and its background apart"
            )
        if _looks_like_ground(mask):
            # A black drawing on white reads as a white silhouette with a black hole:
            # the morph runs, and morphs the paper. Say so, but do as told.
            other = "without" if args.invert else "with"
            print(
                f"warning: the {name} silhouette covers {mask.mean():.0%} of {path} and "
                f"touches all four edges: if the shape is the other tone, run {other} "
                "--invert",
                file=sys.stderr,
            )
    out = Path(args.out)
    check_outputs(out, args.sheet, {"source": args.source, "target": args.target})
    t0 = time.perf_counter()
    try:
        result = (
            sdf_morph(src, dst, args.frames)
            if args.sdf
            else morph(src, dst, args.frames, **settings)
        )
    except (ValueError, TypeError) as err:
        raise CliError(str(err)) from None
    seconds = time.perf_counter() - t0
    try:
        write_frames(result.frame, len(result), out, args.rgba)
        if args.svg:
            write_svgs(result.frame, len(result), out)
        else:
            # An earlier run's outlines would sit beside these frames as if they were theirs.
            _remove_others(out, _SVG_FILE, [])
    except OSError as err:
        raise CliError(f"cannot write the frames: {err}") from None
    try:
        if args.sheet:
            # Only the frames on the sheet are made again, not the whole stack.
            picked = pick_columns(len(result), 8)
            sheet = contact_sheet(
                [np.stack([result.frame(i) for i in picked])],
                ["SDF" if args.sdf else "EMM"],
                columns=len(picked),
                column_labels=[f"a={result.alphas[i]:.2f}" for i in picked],
            )
            Path(args.sheet).parent.mkdir(parents=True, exist_ok=True)
            save_png(args.sheet, sheet)
    except OSError as err:
        raise CliError(f"cannot write the contact sheet: {err}") from None
    h, w = src.shape
    kinds = "frames and SVGs" if args.svg else "frames"
    return f"wrote {len(result)} {kinds} ({w}x{h}) to {out} in {seconds:.2f} s"


def main(argv: list[str] | None = None) -> int:
    """Entry point of `python -m core`: 0 on success, 2 with a one-line error (130: Ctrl-C)."""
    args = parser().parse_args(argv)
    try:
        print(run(args))
    except (CliError, ImportError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        # Ctrl-C in a farm or shell script: a line and the shell's code, not a traceback.
        print("error: interrupted (frames written so far are left in place)", file=sys.stderr)
        return 130
    return 0
