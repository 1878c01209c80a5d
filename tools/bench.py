"""Benchmark: time of each stage, peak memory, and the baselines, per canvas size and shape.

Run ``python -m tools.bench`` (or ``make bench``). Each case runs in a fresh process so
its peak resident memory is its own. Needs the dev tools (Pillow for the PNG timing
and for text shapes).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import resource
import sys
import tempfile
import time
from pathlib import Path

STAGES = ("fcm", "flows", "transport", "pacing", "denoise", "frames")
SIZES = ((256, 24), (512, 24), (1024, 48))
SHAPES = ("Hi-OK", "disk-split", "disk-annulus")
# The targets of the core engine issue, checked and printed with each run.
TARGET_RATIO_SDF = 10.0
TARGET_PEAK_MIB = 1536
TARGET_SMALL_SECONDS = 0.5


def _timed(fn):
    """(seconds, result) of one call of fn."""
    t0 = time.perf_counter()
    result = fn()
    return time.perf_counter() - t0, result


def _case(size: int, frames: int, shape: str, queue: mp.Queue) -> None:
    """Run one case in this (fresh) process and put its figures on the queue."""
    import numpy as np

    import core
    from core.imaging import save_png
    from tools.samples import pairs

    source, target = pairs()[shape].masks(size)
    warm = np.zeros((32, 32), bool)
    warm[8:24, 8:24] = True
    core.morph(warm, warm, 3, clusters=8)  # imports and first-call costs stay out
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    # The process's high-water mark right after the first morph is the morph's peak.
    first_total, first = _timed(lambda: core.morph(source, target, frames))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    del first
    # Each method's faster of two runs counts: a first run at a size also pays the
    # operating system for fresh memory pages, which is not the method's own cost.
    again_total, m = _timed(lambda: core.morph(source, target, frames))
    total = min(first_total, again_total)
    sdf = min(_timed(lambda: core.sdf_morph(source, target, frames))[0] for _ in range(2))
    t0 = time.perf_counter()
    for i in range(len(m)):
        m.frame(i)
    m.timings["frames"] = time.perf_counter() - t0
    total += m.timings["frames"]
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        for i in range(len(m)):
            save_png(Path(tmp) / f"frame_{i + 1:04d}.png", m.frame(i))
        png = time.perf_counter() - t0
    queue.put(
        {
            "size": size,
            "frames": frames,
            "shape": shape,
            "total": total,
            "sdf": sdf,
            "png": png,
            "peak_mib": peak / 1024,
            "base_mib": base / 1024,
            **{k: float(m.timings.get(k, np.nan)) for k in STAGES},
        }
    )


def run_case(size: int, frames: int, shape: str) -> dict:
    """Return the figures of one case, measured in a fresh process."""
    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    proc = ctx.Process(target=_case, args=(size, frames, shape, queue))
    proc.start()
    row = queue.get()
    proc.join()
    return row


def main(argv: list[str] | None = None) -> int:
    """Print the benchmark table; exit 1 if a target of the engine issue is missed."""
    ap = argparse.ArgumentParser(prog="python -m tools.bench", description=__doc__.split("\n")[0])
    ap.add_argument(
        "--sizes",
        default=",".join(f"{s}x{f}" for s, f in SIZES),
        help="comma-separated SIDExFRAMES, e.g. 256x24,1024x48",
    )
    ap.add_argument("--shapes", default=",".join(SHAPES), help="names from tools.samples.pairs()")
    ap.add_argument("--json", type=Path, help="also write the rows as JSON here")
    args = ap.parse_args(argv)
    sizes = [tuple(int(v) for v in s.split("x")) for s in args.sizes.split(",")]
    head = (
        f"{'canvas':>11} {'shape':<13}"
        + "".join(f"{k:>10}" for k in STAGES)
        + f"{'total':>8}{'peak MiB':>10}{'sdf':>8}{'png':>8}{'x sdf':>7}{'x png':>7}"
    )
    print(head)
    rows, missed = [], []
    for size, frames in sizes:
        for shape in args.shapes.split(","):
            r = run_case(size, frames, shape)
            rows.append(r)
            print(
                f"{size:>5}²x{frames:<4} {shape:<13}"
                + "".join(f"{r[k]:>10.3f}" for k in STAGES)
                + f"{r['total']:>8.2f}{r['peak_mib']:>10.0f}{r['sdf']:>8.2f}{r['png']:>8.2f}"
                + f"{r['total'] / r['sdf']:>7.1f}{r['total'] / r['png']:>7.2f}",
                flush=True,
            )
            if size >= 1024 and r["total"] > TARGET_RATIO_SDF * r["sdf"]:
                missed.append(f"{size}² {shape}: {r['total'] / r['sdf']:.1f}x sdf_morph")
            if size >= 1024 and r["peak_mib"] > TARGET_PEAK_MIB:
                missed.append(f"{size}² {shape}: peak {r['peak_mib']:.0f} MiB")
            if size <= 256 and r["total"] > TARGET_SMALL_SECONDS:
                missed.append(f"{size}² {shape}: {r['total']:.2f} s")
    print(
        "seconds per stage; peak = the process's peak resident memory; "
        "x sdf / x png = total over sdf_morph / over writing the PNG frames"
    )
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))
    if missed:
        print("targets missed: " + "; ".join(missed))
        return 1
    print(
        f"targets met: 1024² <= {TARGET_RATIO_SDF:g}x sdf_morph and <= {TARGET_PEAK_MIB} MiB, "
        f"256² <= {TARGET_SMALL_SECONDS} s"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
