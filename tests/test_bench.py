"""The benchmark runs its cases, prints every stage and judges the streaming targets."""

from tools import bench


def test_bench_prints_stages_memory_and_ratios(capsys):
    code = bench.main(["--cases", "128x72x6,256x144x6", "--no-words"])
    out = capsys.readouterr().out
    head, *rest = out.splitlines()
    for column in (*bench.STAGES, "letters", "total", "peak MiB", "sdf", "x sdf", "ms/fMpx"):
        assert column in head
    rows = [r for r in rest if r.split()[0] in ("128x72x6", "256x144x6")]
    assert len(rows) == 2
    for row in rows:
        values = [float(v) for v in row.split()[1:]]
        assert len(values) == len(bench.STAGES) + 6 and all(v >= 0 for v in values)
        assert values[len(bench.STAGES) + 1] > 0 and values[len(bench.STAGES) + 2] > 50  # s, MiB
    assert code == (1 if "targets missed" in out else 0)


def _row(case, total, sdf=1.0, peak=500.0):
    w, h, t = case
    return {"case": list(case), "total": total, "sdf": sdf, "peak_mib": peak,
            "per_mpx": total / (w * h * t / 1e6)}  # fmt: skip


def test_every_target_is_judged():
    good = [
        _row(bench.PREVIEW, 0.1, sdf=0.02),
        _row(bench.MIDDLE, 0.4),
        _row((1024, 576, 48), 0.9),
        _row(bench.REFERENCE, 1.0),
        _row(bench.LARGE, 25.0, peak=1500),
    ]
    assert bench.missed(good) == []
    slow = [dict(r) for r in good]
    slow[0]["total"] = 0.5  # 25 x sdf_morph
    slow[1]["total"] = 1.0  # 512x288 over 0.5 s, and dearer than 1024x576
    slow[4]["peak_mib"] = 3000
    slow[4]["per_mpx"] *= 2
    text = " | ".join(bench.missed(slow))
    assert "256x256x24: 25.0 x sdf_morph" in text
    assert "512x288x48: 1.00 s > 0.5 s" in text
    assert "512x288x48 costs more than 1024x576x48" in text
    assert "peak 3000 MiB" in text and "time per frame-megapixel" in text
    assert bench.missed([{"case": [64, 64, 4], "error": "exit code 1"}]) == [
        "64x64x4: failed (exit code 1)"
    ]
    # The word pair letter by letter against the same pair as one shape.
    words = [dict(_row(bench.WORDS_CASE, 3.0), pairing="auto"),
             dict(_row(bench.WORDS_CASE, 2.0), pairing="whole")]  # fmt: skip
    assert bench.missed(good + words) == []
    words[0]["total"] = 5.0
    assert "1024x384x36: letter by letter 2.50 x the whole-word morph > 2" in " | ".join(
        bench.missed(good + words)
    )
