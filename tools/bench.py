"""Benchmark: stage times, peak memory and the targets of the streaming issue, per case.

Run ``python -m tools.bench`` (or ``make bench``). Every case morphs a title-shaped pair
("Earth" -> "Mover") and writes all its frames through ``MorphResult.frame(i)``, in a
fresh process so that its peak resident memory is its own. Needs the dev tools (Pillow
and matplotlib's fonts for the text). Exits 1 when a target is missed.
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
# (width, height, frames): every case of the issue.
CASES = (
    (256, 256, 24),
    (512, 288, 48),
    (1024, 576, 48),
    (1024, 1024, 48),
    (1920, 1080, 48),
    (1920, 1080, 72),
    (3840, 2160, 24),
    (1024, 1024, 240),
    (3840, 2160, 120),
)
WORDS = ("Earth", "Mover")
# The targets: preview speed against sdf_morph, the middle size's seconds, the 4K peak
# memory and its time per frame-megapixel against the 1024² case.
PREVIEW, PREVIEW_RATIO_SDF = (256, 256, 24), 8.0
MIDDLE, MIDDLE_SECONDS = (512, 288, 48), 0.5
LARGE, LARGE_PEAK_MIB, LARGE_RATIO = (3840, 2160, 120), 2048, 1.5
REFERENCE = (1024, 1024, 48)
# The per-letter issue's cost target: the word pair morphed letter by letter costs at most
# this many times the same pair morphed as one shape (`pairing="whole"`).
WORDS_CASE, WORDS_RATIO = (1024, 384, 36), 2.0
# A smaller canvas (same frames) may not cost more than a larger one; this much is noise.
NOISE = 1.1
# Cases up to this many canvas voxels are timed RUNS times (the fastest run counts): a
# first run also pays the operating system for fresh memory pages, and on a shared
# machine another job may take a core for a while.
REPEAT_VOXELS = 100_000_000
RUNS = 3


def title_pair(width: int, height: int):
    """The two words as masks on a width x height canvas, laid out on one line."""
    from tools.samples import glyphs

    a, b = WORDS
    size = (height, width)
    return glyphs(a, size, "sans-bold", fit=[b]), glyphs(b, size, "sans-bold", fit=[a])


def _run(source, target, frames: int, out: Path, pairing: str = "auto"):
    """Morph and write every frame (8-bit, raw) through frame(i); (seconds, result)."""
    import core
    from core.imaging import to_uint8

    t0 = time.perf_counter()
    m = core.morph(source, target, frames, pairing=pairing)
    t1 = time.perf_counter()
    with open(out, "wb") as f:
        for i in range(len(m)):
            to_uint8(m.frame(i)).tofile(f)
    m.timings["frames"] = time.perf_counter() - t1
    return time.perf_counter() - t0, m


def _case(width: int, height: int, frames: int, pairing: str, queue: mp.Queue) -> None:
    """Run one case in this (fresh) process and put its figures on the queue."""
    import numpy as np

    import core

    source, target = title_pair(width, height)
    warm = np.zeros((32, 32), bool)
    warm[8:24, 8:24] = True
    core.morph(warm, warm, 3, clusters=8)  # imports and first-call costs stay out
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "frames.raw"
        total, m = _run(source, target, frames, out, pairing)
        # The process's high-water mark right after the first run is the case's peak.
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        timings = dict(m.timings)
        del m
        for _ in range(RUNS - 1 if width * height * frames <= REPEAT_VOXELS else 0):
            again, m = _run(source, target, frames, out, pairing)
            if again < total:
                total, timings = again, dict(m.timings)
    try:
        sdf = min(_timed_sdf(source, target, frames) for _ in range(RUNS))
    except ValueError:  # beyond sdf_morph's own canvas budget
        sdf = None
    queue.put(
        {
            "case": [width, height, frames],
            "pairing": pairing,
            "total": total,
            "sdf": sdf,
            "peak_mib": peak,
            "per_mpx": total / (width * height * frames / 1e6),
            **{k: float(timings.get(k, float("nan"))) for k in STAGES},
            # Finding, pairing, fitting and carrying the letters: what no stage counts.
            "letters": total - sum(float(timings.get(k, 0.0)) for k in STAGES),
        }
    )


def _timed_sdf(source, target, frames: int) -> float:
    import core

    t0 = time.perf_counter()
    core.sdf_morph(source, target, frames)
    return time.perf_counter() - t0


def run_case(width: int, height: int, frames: int, pairing: str = "auto") -> dict:
    """The figures of one case, measured in a fresh process (an error is kept as text)."""
    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    proc = ctx.Process(target=_case, args=(width, height, frames, pairing, queue))
    proc.start()
    proc.join()
    if queue.empty():
        return {
            "case": [width, height, frames],
            "pairing": pairing,
            "error": f"exit code {proc.exitcode}",
        }
    return queue.get()


def words_ratio(rows: list[dict]) -> float | None:
    """The word pair's time letter by letter over its time as one shape (None: not run)."""
    words = {
        r.get("pairing", "auto"): r
        for r in rows
        if tuple(r["case"]) == WORDS_CASE and "error" not in r
    }
    if "auto" not in words or "whole" not in words:
        return None
    return words["auto"]["total"] / words["whole"]["total"]


def missed(rows: list[dict]) -> list[str]:
    """The targets that `rows` miss, one sentence each (targets whose cases did not run
    are not judged)."""
    by = {tuple(r["case"]): r for r in rows if r.get("pairing", "auto") == "auto"}
    out = [f"{_name(r['case'])}: failed ({r['error']})" for r in rows if "error" in r]
    ok = {k: r for k, r in by.items() if "error" not in r}
    ratio = words_ratio(rows)
    if ratio is not None and ratio > WORDS_RATIO:
        out.append(
            f"{_name(WORDS_CASE)}: letter by letter {ratio:.2f} x the whole-word morph "
            f"> {WORDS_RATIO:g}"
        )
    if PREVIEW in ok and ok[PREVIEW]["sdf"]:
        ratio = ok[PREVIEW]["total"] / ok[PREVIEW]["sdf"]
        if ratio > PREVIEW_RATIO_SDF:
            out.append(f"{_name(PREVIEW)}: {ratio:.1f} x sdf_morph > {PREVIEW_RATIO_SDF:g}")
    if MIDDLE in ok and ok[MIDDLE]["total"] > MIDDLE_SECONDS:
        out.append(f"{_name(MIDDLE)}: {ok[MIDDLE]['total']:.2f} s > {MIDDLE_SECONDS:g} s")
    if LARGE in ok:
        if ok[LARGE]["peak_mib"] > LARGE_PEAK_MIB:
            out.append(f"{_name(LARGE)}: peak {ok[LARGE]['peak_mib']:.0f} MiB > {LARGE_PEAK_MIB}")
        if REFERENCE in ok:
            ratio = ok[LARGE]["per_mpx"] / ok[REFERENCE]["per_mpx"]
            if ratio > LARGE_RATIO:
                out.append(
                    f"{_name(LARGE)}: {ratio:.2f} x the time per frame-megapixel of "
                    f"{_name(REFERENCE)} > {LARGE_RATIO:g}"
                )
    for frames in sorted({k[2] for k in ok}):
        same = sorted((k for k in ok if k[2] == frames), key=lambda k: k[0] * k[1])
        for small, large in zip(same, same[1:], strict=False):
            if ok[small]["total"] > NOISE * ok[large]["total"]:
                out.append(
                    f"{_name(small)} costs more than {_name(large)}: "
                    f"{ok[small]['total']:.2f} s > {ok[large]['total']:.2f} s"
                )
    return out


def _name(case) -> str:
    w, h, t = case
    return f"{w}x{h}x{t}"


def _row(r: dict) -> str:
    label = _name(r["case"]) + (" whole" if r.get("pairing") == "whole" else "")
    name = f"{label:>15}"
    if "error" in r:
        return f"{name}  failed: {r['error']}"
    sdf = r["sdf"]
    return (
        name
        + "".join(f"{r[k]:>10.3f}" for k in STAGES)
        + f"{r['letters']:>9.3f}"
        + f"{r['total']:>8.2f}{r['peak_mib']:>10.0f}"
        + (f"{sdf:>8.3f}{r['total'] / sdf:>7.1f}" if sdf else f"{'-':>8}{'-':>7}")
        + f"{r['per_mpx'] * 1000:>9.1f}"
    )


def main(argv: list[str] | None = None) -> int:
    """Print the benchmark table; exit 1 if a target of the streaming issue is missed."""
    ap = argparse.ArgumentParser(prog="python -m tools.bench", description=__doc__.split("\n")[0])
    ap.add_argument(
        "--cases",
        default=",".join(_name(c) for c in CASES),
        help="comma-separated WxHxFRAMES (default: every case of the issue)",
    )
    ap.add_argument(
        "--no-words",
        action="store_true",
        help=f"skip the word pair {_name(WORDS_CASE)} letter by letter against whole",
    )
    ap.add_argument("--json", type=Path, help="also write the rows as JSON here")
    args = ap.parse_args(argv)
    try:
        cases = [tuple(int(v) for v in c.split("x")) for c in args.cases.split(",")]
        if any(len(c) != 3 for c in cases):
            raise ValueError
    except ValueError:
        ap.error(f"--cases wants WxHxFRAMES items such as 512x288x48, got {args.cases!r}")
    head = (
        f"{'case':>15}"
        + "".join(f"{k:>10}" for k in STAGES)
        + f"{'letters':>9}"
        + f"{'total':>8}{'peak MiB':>10}{'sdf':>8}{'x sdf':>7}{'ms/fMpx':>9}"
    )
    print(head, flush=True)
    rows = []
    runs = [(case, "auto") for case in cases]
    if not args.no_words:
        runs += [(WORDS_CASE, "auto"), (WORDS_CASE, "whole")]
    for case, pairing in runs:
        rows.append(run_case(*case, pairing=pairing))
        print(_row(rows[-1]), flush=True)
    print(
        "seconds per stage (frames: making and writing every frame through frame(i); "
        "letters: finding, pairing and fitting the letters, which no stage counts); "
        "total = morph + frames; peak = the process's peak resident memory; x sdf = total "
        "over sdf_morph ('-': beyond its canvas budget); ms/fMpx = total per frame-megapixel"
    )
    by = {
        tuple(r["case"]): r for r in rows if "error" not in r and r.get("pairing", "auto") == "auto"
    }
    if LARGE in by and REFERENCE in by:
        ratio = by[LARGE]["per_mpx"] / by[REFERENCE]["per_mpx"]
        print(f"{_name(LARGE)} per frame-megapixel: {ratio:.2f} x {_name(REFERENCE)}")
    words = words_ratio(rows)
    if words is not None:
        print(f"{_name(WORDS_CASE)} letter by letter: {words:.2f} x the whole-word morph")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))
    bad = missed(rows)
    if bad:
        print("targets missed: " + "; ".join(bad))
        return 1
    print("targets met (of the cases run)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
