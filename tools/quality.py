"""The quality runner: every metric of tools.metrics, EMM next to sdf_morph, per test pair.

Run `python -m tools.quality --out out/quality` for a table of every metric on the test
set of `tools.samples.pairs()` and one contact sheet per pair; it exits non-zero when
EMM breaks a bound beyond KNOWN_MISSES.
"""

from __future__ import annotations

import argparse
import ast
import json
import sys
import time
from pathlib import Path

import numpy as np

from core import morph, sdf_morph
from core.imaging import contact_sheet, save_png

from . import review
from .metrics import evaluate, failures, letter_failures
from .samples import pairs

# The bounds EMM does not meet yet, and the figure each is held to: the worse of 256 and
# 1024 px, plus a margin (a regression guard, not a goal). A disk torn in two distant
# halves: two pieces of half the area have at least sqrt(2) times the disk's perimeter,
# which the bound allows only from alpha 0.55 (see `isoperimetric_floor` and the README):
# geometric, accepted; its wobble likewise (two closed outlines turn by at least 4 pi,
# which the bound allows only from alpha 0.54). A dot grown into a B is 4 % of a B at
# the first step, and no shape of that area has as little edge as the bound asks:
# geometric too (tests/test_quality_bounds.py checks all three). The per-letter misses
# (issue 11, still open) are residual morphs between unrelated letters: thin strokes
# still thinned (EMM -> OK, BLENDER -> MORPH at 1024), ragged outlines where much mass
# converges (8 -> i, whose squeezed 8 keeps a slit where its counters close, and ÷ -> @
# at 256, both morphed by the monotone map since the flows fold them), counters of
# unrelated letters that close and open again (BLENDER -> MORPH: a ring broken for a
# while, its counter too large to fill), a join that moves from one side of
# a torn stroke to the other in one frame (2 -> 3 in v1.2 -> v1.3, at 1024: a larger
# step, where letting the stroke come off instead would tear legs off a walking figure),
# the Q's ring breaking early under the monotone map and its bay turning into the S's
# spine in one step at 1024 (2.1 x sdf_morph's; the flows' 1.3 x),
# the walking figure's and the years' steps at 1024 (1.21 and 1.27 x sdf_morph's,
# against 1.2: a frame held by one area pass next to one cut again; the years' first
# step 1.6 x since the shape blend: the 5 -> 6's first frame already has the smoothed
# outline of the halves' mean shape, 1.8 % of the area in one step), and the four-holed
# disk's outline a little above the wobble bound while its holes open (1.36 against
# 1.30). EMM -> OK at 1024 pairs E -> O and MM -> K (EM -> O and M -> K at 256 and 512:
# a near tie of the alignment that the font's rastering at each size tips), whose outline
# turns 2.06 against 2.04 (1.05 x sdf_morph's) while its thin parts keep 0.44 (0.32).
KNOWN_MISSES = {
    ("disk-split", "perimeter_ratio"): 1.6,
    ("disk-split", "wobble"): 2.6,
    ("dot-B", "perimeter_ratio"): 1.42,
    ("8-i", "wobble"): 2.5,
    ("EMM-OK", "thin"): 0.28,
    ("EMM-OK", "wobble"): 2.15,
    ("blender-morph", "hole_changes"): 6,
    ("deer-mirror", "stability"): 0.135,
    ("divide-at", "wobble"): 1.85,
    ("disk-4holes", "wobble"): 1.45,
    ("Q-S", "stability"): 0.13,
    ("v1.2-v1.3", "stability"): 0.045,
    ("walker", "stability"): 0.038,
    ("2025-2026", "stability"): 0.018,
    # The wider classes added after the outside review: a bare tree's twigs shrinking
    # faster than linear into a cloud that has none (and its outline and steps with
    # them). % -> &'s outline at 1024 px (1.78 against 1.70), since its counters travel
    # to the &'s: holes change once.
    ("percent-and", "wobble"): 1.85,
    # % -> ÷ piece by piece: each ring keeps its counter until it is nearly a dot, and a
    # closed outline turns by 2 pi however small (1.79 at 256 px; within at 1024).
    ("percent-divide", "wobble"): 1.85,
    # The two-holed disk's outline while its holes open, 1.38 at 1024 px on an AMD EPYC
    # (within 1.33 on the machine of the last figures): the same code, other floating-point
    # rounding in the FCM, and a figure that close to the bound (1.33) moves across it.
    ("disk-2holes", "wobble"): 1.45,
    ("tree-cloud", "perimeter_ratio"): 1.3,
    ("tree-cloud", "stability"): 0.25,
    ("tree-cloud", "wobble"): 1.85,
    ("tree-cloud", "thin"): 0.06,
}
# Bounds that are floors: a miss is held to a figure it must stay above.
LOWER = {"thin", "rigid_iou"}


def beyond(key: str, value: float, held: float) -> bool:
    """Whether a known miss got worse than the figure it is held to."""
    return value < held if key in LOWER else value > held


def _runs(counts: np.ndarray) -> str:
    """A count sequence with repeats collapsed, e.g. 1-2-1-2 (shows flicker at a glance)."""
    keep = np.r_[True, counts[1:] != counts[:-1]] if len(counts) else []
    return "-".join(str(int(c)) for c in np.asarray(counts)[keep])


# Table columns: (header, metrics key, format).
COLUMNS = (
    ("area", "area_error", "{:.3f}"),
    ("ends", "ends_exact", "{}"),
    ("empty", "empty_frames", "{}"),
    ("popup", "popups", "{}"),
    ("speck", "specks", "{}"),
    ("pinhl", "pinholes", "{}"),
    ("small", "small_pieces", "{}"),
    ("smhol", "small_holes", "{}"),
    ("holeΔ", "hole_changes", "{}"),
    ("perim", "perimeter_ratio", "{:.3f}"),
    ("iou", "rigid_iou", "{:.3f}"),
    ("stab", "stability", "{:.3f}"),
    ("wobbl", "wobble", "{:.2f}"),
    ("shatr", "shatter", "{}"),
    ("thin", "thin", "{:.2f}"),
    ("swell", "swelling", "{:.2f}"),
)


def _cell(metrics: dict, key: str, fmt: str) -> str:
    value = metrics[key]
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "ok" if value else "NO"
    text = fmt.format(value)
    if key == "hole_changes":
        text += f"/{metrics['hole_change_bound']}"
    return text


def table_rows(name: str, runs: dict[str, dict]) -> list[list[str]]:
    """Rows of the side-by-side table for one pair; a failed bound is marked with '!'."""
    rows = []
    base = runs.get("sdf")
    for method, m in runs.items():
        bad = all_failures(m, base if method != "sdf" else None)
        cells = [name, method]
        cells += [_cell(m, key, fmt) + ("!" if key in bad else "") for _, key, fmt in COLUMNS]
        cells += [
            f"{m['stability_floor']:.3f}",
            _runs(np.array(m["pieces"])),
            _runs(np.array(m["holes"])),
            f"{m['seconds']:.2f}",
        ]
        rows.append(cells)
    return rows


HEADERS = ["pair", "method", *(c[0] for c in COLUMNS), "floor", "pieces", "holes", "sec"]


def format_table(rows: list[list[str]]) -> str:
    """Align rows under HEADERS as plain text."""
    widths = [max(len(r[i]) for r in [HEADERS, *rows]) for i in range(len(HEADERS))]
    lines = ["  ".join(h.ljust(w) for h, w in zip(HEADERS, widths, strict=True))]
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    return "\n".join(lines)


def all_failures(metrics: dict, baseline: dict | None = None) -> dict[str, str]:
    """Every bound a method's metrics break: the title-grade ones and the per-letter ones."""
    return {**failures(metrics, baseline), **letter_failures(metrics, baseline)}


def run_pair(pair, size: int, frames: int, morph_kwargs: dict | None = None, stage: str = "frames"):
    """Morph one pair by EMM per letter, EMM whole and sdf_morph: (metrics per method, results)."""
    s, d = pair.masks(size)
    ps, pd = pair.parts(size)
    ideal = None if pair.ideal is None else (lambda a: pair.ideal(size, a))
    kwargs = morph_kwargs or {}
    runs, results = {}, {}
    for method, fn in (
        ("emm", lambda: morph(s, d, frames, source_parts=ps, target_parts=pd, **kwargs)),
        ("whole", lambda: morph(s, d, frames, pairing="whole", **kwargs)),
        ("sdf", lambda: sdf_morph(s, d, frames)),
    ):
        t0 = time.perf_counter()
        result = fn()
        seconds = time.perf_counter() - t0
        m = evaluate(result, s, d, ideal, stage=stage, partial=pair.partial)
        m["rigid_bound"] = pair.rigid_bound
        m["seconds"] = seconds
        runs[method], results[method] = m, result
    return runs, results


def pair_sheet(name: str, results: dict, columns: int = 8) -> np.ndarray:
    """Contact sheet of one pair: EMM per letter, EMM whole, SDF frames."""
    emm, whole, sdf = results["emm"], results["whole"], results["sdf"]
    alphas = [f"a={a:.2f}" for a in emm.alphas]
    return contact_sheet(
        [emm.frames, whole.frames, sdf.frames],
        ["EMM letters", "EMM whole", "SDF frames"],
        columns=columns,
        column_labels=alphas,
        title=name,
    )


def _setting(text: str) -> tuple[str, object]:
    """NAME=VALUE from the command line, the value read as a Python literal if it is one."""
    name, sep, value = text.partition("=")
    if not sep or not name.isidentifier():
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    try:
        return name, ast.literal_eval(value)
    except (ValueError, SyntaxError):
        return name, value


def main(argv: list[str] | None = None) -> int:
    """The quality runner: a table of every metric per pair and method, and contact sheets."""
    known = pairs()
    ap = argparse.ArgumentParser(prog="python -m tools.quality", description=main.__doc__)
    ap.add_argument(
        "--review",
        action="store_true",
        help="run the outside review set (tools.review: other fonts and shapes) instead; "
        "for looking: it exits 0 whatever bounds break",
    )
    ap.add_argument("--out", default="out/quality", help="folder for sheets and metrics.json")
    ap.add_argument("--size", type=int, default=256, help="canvas side in pixels")
    ap.add_argument("--frames", type=int, default=24, help="frames per morph")
    ap.add_argument(
        "--pairs",
        nargs="+",
        metavar="NAME",
        help=f"pairs to run (default all): {' '.join(known)}; with --review, of that set",
    )
    ap.add_argument("--no-sheets", action="store_true", help="print the table only")
    ap.add_argument(
        "--stage",
        choices=("frames", "binary"),
        default="frames",
        help="judge the final frames (default) or the graph-cut labels",
    )
    ap.add_argument(
        "--set",
        nargs="+",
        default=[],
        metavar="NAME=VALUE",
        type=_setting,
        help="core.morph keyword arguments, e.g. --set nor_weight=0.2 clusters=300",
    )
    args = ap.parse_args(argv)
    if args.review:
        known = review.pairs()
    args.pairs = args.pairs or list(known)
    unknown = [p for p in args.pairs if p not in known]
    if unknown:
        ap.error(f"unknown pair(s) {', '.join(unknown)}; known: {' '.join(known)}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows, everything = [], {}
    for name in args.pairs:
        try:
            runs, results = run_pair(
                known[name], args.size, args.frames, dict(args.set), args.stage
            )
        except (TypeError, ValueError, ImportError) as err:
            ap.exit(2, f"error: {name}: {err}\n")
        rows += table_rows(name, runs)
        everything[name] = runs
        if not args.no_sheets:
            save_png(out / f"{name}.png", pair_sheet(name, results))
        secs = ", ".join(f"{k} {v['seconds']:.2f} s" for k, v in runs.items())
        print(f"{name}: {secs}", file=sys.stderr, flush=True)
    extra = "".join(f", {k}={v!r}" for k, v in args.set)
    canvas = f"{args.size} px wide (words 16:9)" if args.review else f"{args.size}x{args.size}"
    print(
        f"{canvas}, {args.frames} frames, {args.stage}{extra}. '!': breaks a "
        "bound of the title-grade issue (stab: > 1.2 x sdf, where sdf has no empty frame or "
        "pop-up). floor: the least stab any morph can have. pieces/holes: per-frame counts, "
        "repeats collapsed."
    )
    print(format_table(rows))
    unexpected, known = [], []
    for method in ("emm", "whole", "sdf"):
        base = {n: r["sdf"] for n, r in everything.items()} if method != "sdf" else {}
        broken = {n: all_failures(r[method], base.get(n)) for n, r in everything.items()}
        total = sum(len(b) for b in broken.values())
        clean = sum(not b for b in broken.values())
        print(f"{method}: {clean}/{len(broken)} pairs within every bound, {total} bounds broken")
        if method == "emm" and not args.set and not args.review:
            unexpected, known = unexpected_failures(everything, broken)
    (out / "metrics.json").write_text(json.dumps(everything, indent=1))
    for line in known:
        print(f"known miss: {line} (see README, Quality)")
    for line in unexpected:
        print(f"FAILED: {line}")
    return 1 if unexpected else 0


def unexpected_failures(
    everything: dict, broken: dict[str, dict[str, str]]
) -> tuple[list[str], list[str]]:
    """EMM's broken bounds beyond KNOWN_MISSES (or beyond their held figure), and the rest."""
    unexpected, known = [], []
    for name, bad in broken.items():
        for key, message in bad.items():
            held = KNOWN_MISSES.get((name, key))
            if held is None:
                unexpected.append(f"{name}: {message}")
            elif beyond(key, everything[name]["emm"][key], held):
                unexpected.append(f"{name}: {key} beyond even the held {held:g}")
            else:
                known.append(f"{name}: {message}, held to {held:g}")
    return unexpected, known


if __name__ == "__main__":
    raise SystemExit(main())
