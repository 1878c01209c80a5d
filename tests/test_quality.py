"""The quality metrics on hand-made frame sequences whose right answer is known, and the samples."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from tools import metrics as q
from tools import quality, review, samples

N = 64


def box(y0: int, y1: int, x0: int, x1: int, n: int = N) -> np.ndarray:
    m = np.zeros((n, n), bool)
    m[y0:y1, x0:x1] = True
    return m


def stack(*frames: np.ndarray) -> np.ndarray:
    return np.stack(frames)


# ---------------------------------------------------------------- pieces and holes


def test_pieces_are_8_connected_and_holes_4_connected():
    m = box(10, 20, 10, 20) | box(20, 30, 20, 30)  # touching at one corner: one piece
    assert len(q.piece_sizes(m)) == 1
    assert sorted(q.piece_sizes(m | box(40, 42, 40, 42))) == [4, 200]
    ring = box(10, 30, 10, 30) & ~box(15, 25, 15, 25)
    assert q.hole_sizes(ring).tolist() == [100]
    # A hole that leaks only through a diagonal gap is still a hole (background 4-connected).
    leaky = box(1, 4, 1, 4)
    leaky[2, 2] = leaky[1, 1] = False
    assert q.hole_sizes(leaky).tolist() == [1]
    # A notch open to the border is not a hole.
    assert len(q.hole_sizes(box(0, 30, 0, 30) & ~box(0, 10, 5, 10))) == 0


def test_counts_per_frame_with_min_size():
    ring = box(10, 30, 10, 30) & ~box(15, 25, 15, 25)
    pin = box(10, 30, 10, 30)
    pin[20, 20] = False
    frames = stack(box(10, 30, 10, 30), pin, ring)
    assert q.hole_counts(frames).tolist() == [0, 1, 1]
    assert q.hole_counts(frames, min_size=5).tolist() == [0, 0, 1]
    assert q.piece_counts(stack(ring, ring | box(50, 52, 50, 52))).tolist() == [1, 2]


# ---------------------------------------------------------------- area and empty frames


def test_area_error_and_empty_frames():
    s, d = box(0, 10, 0, 10), box(0, 10, 0, 30)  # 100 and 300 px
    alphas = np.array([0.0, 0.5, 1.0])
    exact = stack(s, box(0, 10, 0, 20), d)
    assert q.area_error(exact, alphas, s, d) == 0.0
    short = stack(s, box(0, 10, 0, 15), d)  # 150 instead of 200
    assert q.area_error(short, alphas, s, d) == pytest.approx(0.25)
    assert q.empty_frames(short) == 0
    assert q.empty_frames(stack(s, np.zeros_like(s), d)) == 1
    assert q.area_error(stack(s, np.zeros_like(s), d), alphas, s, d) == 1.0


def test_float_frames_are_read_at_half():
    f = np.zeros((2, 4, 4), np.float32)
    f[0, 0, 0], f[0, 0, 1], f[1, 1, 1] = 0.51, 0.5, 1.0
    assert q.as_masks(f).sum(axis=(1, 2)).tolist() == [1, 1]


# ---------------------------------------------------------------- pop-ups


def test_popup_far_from_previous_frame_is_caught():
    a = box(10, 20, 10, 20)
    frames = stack(a, a | box(40, 41, 40, 41), a | box(40, 45, 40, 45))
    assert q.popup_events(frames) == [(1, 1)]
    assert q.popups(frames) == 1


def test_growth_and_near_births_are_not_popups():
    a = box(10, 20, 10, 20)
    grow = stack(a, box(10, 22, 10, 22), box(10, 30, 10, 30))
    assert q.popups(grow) == 0
    # Split: a piece breaking off and moving away stays in touch frame to frame.
    split = stack(
        box(10, 20, 10, 30),
        box(10, 20, 8, 18) | box(10, 20, 21, 31),
        box(10, 20, 5, 15) | box(10, 20, 24, 34),
    )
    assert q.popups(split) == 0
    # Radius L/128 is at least 1 px: a piece next to the previous frame is not a pop-up,
    # one across a 1-px gap is, unless the radius is 2.
    assert q.popup_radius((N, N)) == 1
    assert q.popups(stack(a, box(10, 20, 20, 22))) == 0
    assert q.popups(stack(a, box(10, 20, 21, 23))) == 1
    assert q.popups(stack(a, box(10, 20, 21, 23)), radius=2) == 0
    assert q.popup_radius((1024, 1024)) == 8


def test_everything_after_an_empty_frame_pops_up():
    a = box(10, 20, 10, 20)
    assert q.popups(stack(a, np.zeros_like(a), a)) == 1


# ---------------------------------------------------------------- specks and pinholes


def test_flickering_speck_is_counted_but_a_vanishing_dot_is_not():
    body = box(10, 40, 10, 30)
    speck = body | box(50, 52, 50, 52)
    assert q.specks(stack(body, speck, body), min_size=20) == 1
    assert q.small_pieces(stack(body, speck, body), min_size=20) == 1
    # An i-dot shrinking to nothing passes through small sizes but is not a speck.
    dot = [body | box(50, 50 + k, 50, 50 + k) for k in (8, 4, 2, 0)]
    assert q.specks(stack(*dot, body), min_size=20) == 0
    assert q.small_pieces(stack(*dot, body), min_size=20) == 2


def test_pinhole_is_counted_but_a_growing_hole_is_not():
    disk = box(10, 40, 10, 40)
    pin = disk.copy()
    pin[25, 25] = False
    assert q.pinholes(stack(disk, pin, disk), min_size=20) == 1
    opening = [disk & ~box(25 - k, 25 + k + 1, 25 - k, 25 + k + 1) for k in (0, 1, 3, 5)]
    opening[0] = disk
    seq = stack(*opening)
    assert q.small_holes(seq, min_size=20) == 1  # the 3x3 hole of the second frame
    assert q.pinholes(seq, min_size=20) == 0


def test_specks_in_the_end_frames_are_not_judged():
    s = box(10, 20, 10, 20) | box(40, 41, 40, 41)
    assert q.specks(stack(s, s, s), min_size=20, alphas=np.array([0.0, 0.5, 1.0])) == 0
    assert q.specks(stack(s, s, box(10, 20, 10, 20)), min_size=20) == 0


def test_speck_size_is_half_a_percent_of_mean_area():
    assert q.speck_size(box(0, 10, 0, 10), box(0, 10, 0, 30)) == pytest.approx(1.0)


# ---------------------------------------------------------------- hole changes


def test_hole_changes_total_variation_and_bound():
    disk = box(10, 40, 10, 40)
    ring = disk & ~box(20, 30, 20, 30)
    two = disk & ~box(15, 22, 15, 22) & ~box(28, 35, 28, 35)
    assert q.hole_changes(stack(disk, ring, disk, ring), min_size=5) == 3
    assert q.hole_changes(stack(disk, two, ring), min_size=5) == 3
    assert q.hole_change_bound(disk, two, min_size=5) == 4
    assert q.hole_change_bound(ring, ring, min_size=5) == 2


# ---------------------------------------------------------------- perimeter


@pytest.mark.parametrize("r", [0.08, 0.2, 0.4])
@pytest.mark.parametrize("size", [64, 128])
def test_disk_perimeter_is_two_pi_r(size, r):
    m = samples.disk(size, r)
    assert q.perimeter(m) == pytest.approx(2 * np.pi * r * size, rel=0.03)


@pytest.mark.parametrize("angle", [0, 10, 22.5, 45])
def test_square_perimeter_at_any_angle(angle):
    y, x = np.mgrid[:128, :128] + 0.5 - 64
    a = np.deg2rad(angle)
    u, v = x * np.cos(a) + y * np.sin(a), -x * np.sin(a) + y * np.cos(a)
    m = (np.abs(u) <= 30) & (np.abs(v) <= 30)
    assert q.perimeter(m) == pytest.approx(240, rel=0.03)


def test_perimeter_counts_holes_and_ragged_edges():
    assert q.perimeter(np.zeros((8, 8), bool)) == 0.0
    disk = samples.disk(128, 0.3)
    ring = samples.annulus(128, 0.3, 0.1)
    assert q.perimeter(ring) == pytest.approx(2 * np.pi * 0.4 * 128, rel=0.03)
    ragged = disk.copy()
    ragged[::4] &= ~np.roll(disk, 3, axis=1)[::4]  # torn, comb-like edge
    assert q.perimeter(ragged) > 1.3 * q.perimeter(disk)


def test_perimeter_ratio_is_one_for_linear_growth():
    s, d = samples.disk(128, 0.1), samples.disk(128, 0.3)
    alphas = np.linspace(0, 1, 5)
    frames = np.stack([samples.disk(128, 0.1 + 0.2 * a) for a in alphas])
    assert q.perimeter_ratio(frames, alphas, s, d) == pytest.approx(1.0, abs=0.02)


# ---------------------------------------------------------------- rigid motion, stability


def test_rigid_iou():
    alphas = np.linspace(0, 1, 5)
    ideal = [samples.slide_disk(N, a) for a in alphas]
    assert q.rigid_iou(np.stack(ideal), alphas, lambda a: samples.slide_disk(N, a)) == 1.0
    squashed = list(ideal)
    squashed[2] = ideal[2] & box(28, 36, 0, N)  # flattened mid-way
    got = q.rigid_iou(np.stack(squashed), alphas, lambda a: samples.slide_disk(N, a))
    assert got == pytest.approx(squashed[2].sum() / ideal[2].sum())
    assert q.iou(box(0, 10, 0, 10), box(0, 10, 5, 15)) == pytest.approx(50 / 150)


def test_ideal_shapes_start_and_end_on_the_pair():
    for name in ("slide", "slide-grow"):
        pair = samples.pairs()[name]
        s, d = pair.masks(N)
        assert np.array_equal(pair.ideal(N, 0.0), s)
        assert np.array_equal(pair.ideal(N, 1.0), d)
    # The growing disk keeps the linear area (so the area bound and IoU agree).
    s, d = samples.grow_disk(256, 0.0), samples.grow_disk(256, 1.0)
    mid = samples.grow_disk(256, 0.5)
    assert mid.sum() == pytest.approx((s.sum() + d.sum()) / 2, rel=0.01)


def test_stability_is_largest_xor_over_max_area():
    a, b, c = box(0, 10, 0, 10), box(0, 10, 0, 20), box(0, 10, 5, 25)
    assert q.step_changes(stack(a, b, c)).tolist() == pytest.approx([0.5, 0.5])
    assert q.stability(stack(a, b, b)) == pytest.approx(0.5)
    assert q.stability(stack(a, a)) == 0.0
    assert q.stability_floor(a, c, steps=4) == pytest.approx(200 / 4 / 200)


def test_swelling_is_the_thickest_frame_stroke_over_the_ends():
    bar, wide = box(10, 14, 2, 40), box(10, 14, 2, 60)
    assert q.swelling(stack(bar, wide, bar), bar, wide) == pytest.approx(1.0)
    # A frame whose strokes melt into a lump three times as thick.
    lump = box(6, 18, 10, 30)
    assert q.swelling(stack(bar, lump, wide), bar, wide) == pytest.approx(3.0)


def test_ends_exact():
    s, d = box(0, 10, 0, 10), box(0, 10, 0, 20)
    alphas = np.array([0.0, 0.5, 1.0])
    assert q.ends_exact(stack(s, s, d), alphas, s, d)
    assert not q.ends_exact(stack(s, s, s), alphas, s, d)


# ---------------------------------------------------------------- evaluate and failures


def fake_result(frames, alphas):
    frames = np.asarray(frames, np.float32)
    return SimpleNamespace(frames=frames, binary=frames >= 0.5, alphas=np.asarray(alphas))


def test_evaluate_sorts_by_alpha_and_reports_every_metric():
    s, d = box(10, 20, 10, 20), box(10, 20, 10, 30)
    mid = box(10, 20, 10, 25)
    # Frames given out of alpha order: evaluate must sort them, or the area error shows.
    r = fake_result(stack(d, s, mid), [1.0, 0.0, 0.5])
    m = q.evaluate(r, s, d)
    assert m["area_error"] == 0.0 and m["ends_exact"] and m["popups"] == 0
    assert m["pieces"] == [1, 1, 1] and m["holes"] == [0, 0, 0] and m["rigid_iou"] is None
    assert q.failures(m) == {}
    keys = {
        "area_error",
        "empty_frames",
        "popups",
        "specks",
        "pinholes",
        "small_pieces",
        "small_holes",
        "hole_changes",
        "hole_change_bound",
        "perimeter_ratio",
        "rigid_iou",
        "stability",
        "stability_floor",
        "pieces",
        "holes",
        "ends_exact",
    }
    assert keys <= set(m)


def test_failures_name_the_broken_bounds():
    s, d = box(10, 20, 10, 20), box(10, 20, 10, 30)
    bad = q.evaluate(fake_result(stack(s, np.zeros_like(s), d), [0, 0.5, 1]), s, d)
    assert {"area_error", "empty_frames", "popups"} <= set(q.failures(bad))
    good = q.evaluate(fake_result(stack(s, box(10, 20, 10, 25), d), [0, 0.5, 1]), s, d)
    jumpy = dict(good, stability=2 * good["stability"])
    assert "stability" in q.failures(jumpy, baseline=good)
    assert "stability" not in q.failures(jumpy, baseline=bad)  # a degenerate baseline


def test_sdf_baseline_on_a_slide_is_degenerate():
    import core

    pair = samples.pairs()["slide"]
    s, d = pair.masks(N)
    m = q.evaluate(core.sdf_morph(s, d, 9), s, d, lambda a: pair.ideal(N, a))
    assert m["empty_frames"] > 0 and m["popups"] >= 1 and m["rigid_iou"] == 0.0


# ---------------------------------------------------------------- samples


def test_every_pair_builds_scale_free():
    pytest.importorskip("PIL")
    reg = samples.pairs()
    assert len(reg) >= 14
    for name, pair in reg.items():
        # Words of thin letters need 128 px to keep their strokes.
        s64, d64 = pair.masks(128)
        s128, d128 = pair.masks(256)
        for a, b in ((s64, s128), (d64, d128)):
            assert a.dtype == bool and a.shape == (128, 128) and b.shape == (256, 256)
            assert a.any(), name
            assert b.sum() / a.sum() == pytest.approx(4, rel=0.12), name
        ps, pd = pair.parts(256)
        if ps is not None:
            # One part per letter, covering the mask exactly.
            assert np.array_equal(ps > 0, s128) and np.array_equal(pd > 0, d128), name


@pytest.mark.parametrize(
    ("name", "pieces", "holes"),
    [
        ("disk-annulus", (1, 1), (0, 1)),
        ("disk-2holes", (1, 1), (0, 2)),
        ("disk-3holes", (1, 1), (0, 3)),
        ("disk-4holes", (1, 1), (0, 4)),
        ("disk-split", (1, 2), (0, 0)),
        ("walker", (1, 1), (1, 0)),
        ("A-B", (1, 1), (1, 2)),
        ("8-i", (1, 2), (2, 0)),
        ("percent-and", (3, 1), (2, 1)),
        ("Hi-OK", (3, 2), (0, 1)),
        ("semi-colon", (2, 2), (0, 0)),
        ("percent-divide", (3, 3), (2, 0)),
    ],
)
def test_pair_topology(name, pieces, holes):
    pair = samples.pairs()[name]
    if pair.needs_fonts:
        pytest.importorskip("PIL")
    s, d = pair.masks(128)
    assert (len(q.piece_sizes(s)), len(q.piece_sizes(d))) == pieces
    assert (len(q.hole_sizes(s)), len(q.hole_sizes(d))) == holes


def test_split_targets_are_clear_of_the_source():
    s, d = samples.pairs()["disk-split"].masks(128)
    assert not (s & d).any()
    assert d.sum() == pytest.approx(s.sum(), rel=0.02)


def test_words_share_a_baseline_and_font_size():
    pytest.importorskip("PIL")
    hi = samples.glyphs("Hi", 128, "sans-bold", fit=["OK"])
    ok = samples.glyphs("OK", 128, "sans-bold", fit=["Hi"])
    rows_hi, rows_ok = np.flatnonzero(hi.any(axis=1)), np.flatnonzero(ok.any(axis=1))
    # H and K sit on the baseline; O overshoots it by a pixel or so.
    assert abs(rows_hi[-1] - rows_ok[-1]) <= 2
    alone = samples.glyphs("Hi", 128, "sans-bold")
    assert alone.sum() >= hi.sum()  # fitted alone it may only grow
    cols = np.flatnonzero(hi.any(axis=0))
    assert abs((cols[0] + cols[-1]) / 2 - 63.5) <= 1.5  # centred on its ink
    with pytest.raises(ValueError, match="font must be one of"):
        samples.glyphs("A", 64, "comic")
    with pytest.raises(ValueError, match="visible character"):
        samples.glyphs("  ", 64)


# ---------------------------------------------------------------- sheets and the runner


def test_contact_sheet():
    pytest.importorskip("PIL")
    from core.imaging import contact_sheet

    frames = np.stack([samples.disk(N, r) for r in np.linspace(0.1, 0.4, 12)])
    sheet = contact_sheet([frames, frames > 0.5], ["one", "two"], columns=8)
    assert sheet.dtype == np.uint8 and sheet.ndim == 2
    assert sheet.shape[1] > 8 * N and sheet.shape[0] > 2 * N
    assert (sheet == 255).sum() > 8 * frames[0].sum()  # the frames are on it
    with pytest.raises(ValueError, match="labels"):
        contact_sheet([frames], ["a", "b"])


def test_runner_prints_the_table_and_writes_sheets(tmp_path, capsys):
    pytest.importorskip("PIL")
    assert (
        quality.main(
            [
                "--out",
                str(tmp_path),
                "--size",
                "128",
                "--frames",
                "6",
                "--pairs",
                "walker",
                "slide",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    lines = [ln for ln in out.splitlines() if ln.startswith(("walker", "slide"))]
    methods = ["emm", "whole", "sdf"]
    assert [ln.split()[1] for ln in lines] == methods + methods
    assert "perim" in out and "popup" in out and "wobbl" in out and "thin" in out
    assert "swell" in out
    assert (tmp_path / "walker.png").is_file() and (tmp_path / "slide.png").is_file()
    assert (tmp_path / "metrics.json").is_file()


def test_evaluate_on_a_cropped_canvas_agrees_with_the_full_frames():
    import core

    s, d = samples.walker(N, "crossed"), samples.walker(N, "stride")
    s[:, :4] = d[:, :4] = True  # a bar on the border: the crop must keep outside outside
    r = core.sdf_morph(s, d, 7)
    m = q.evaluate(r, s, d)
    small = q.speck_size(s, d)
    assert m["holes"] == q.hole_counts(r.binary, small).tolist()
    assert m["pieces"] == q.piece_counts(r.binary).tolist()
    assert m["popups"] == q.popups(r.binary)
    assert m["perimeter_ratio"] == pytest.approx(q.perimeter_ratio(r.binary, r.alphas, s, d))
    assert m["stability"] == pytest.approx(q.stability(r.binary))


def test_letters_kept_in_place_are_found_past_a_space():
    # Labels count only the characters that draw: in "v 1.2" -> "v 1.3" the kept letters
    # are labels 1, 2 and 3 (v, 1, .), not the text's indices 0, 2 and 3.
    pytest.importorskip("PIL")
    pair = samples._word_pair("spaced", "v 1.2", "v 1.3", "sans", align="left", kept="same")
    size = (64, 160)
    la, lb = pair.labels(size)
    want = np.isin(la, [1, 2, 3]) & np.isin(lb, [1, 2, 3])
    assert want.any()
    assert np.array_equal(pair.ideal(size, 0.5), want)


def test_the_review_set_runs_for_looking_and_exits_0_whatever_breaks(tmp_path, capsys):
    # The drawn silhouettes need no system fonts; the bird loses thin legs (a broken
    # bound), and the review still exits 0 and writes its sheet.
    assert (
        quality.main(
            [
                "--review",
                "--out",
                str(tmp_path),
                "--size",
                "96",
                "--frames",
                "6",
                "--pairs",
                "bird-fly",
            ]
        )  # fmt: skip
        == 0
    )
    out = capsys.readouterr().out
    assert "96 px wide" in out
    assert [ln.split()[1] for ln in out.splitlines() if ln.startswith("bird-fly")] == [
        "emm",
        "whole",
        "sdf",
    ]
    assert (tmp_path / "bird-fly.png").is_file()


def test_review_silhouettes_build_scale_free_and_words_are_laid_wide():
    reg = review.pairs()
    assert len(reg) >= 20 and {"STAR-RATS", "bird-fly", "wave-down"} <= set(reg)
    for name in ("bird-fly", "wave-down", "bicycle-glasses"):
        (s1, d1), (s2, d2) = reg[name].masks(96), reg[name].masks(192)
        for a, b in ((s1, s2), (d1, d2)):
            assert a.shape == (96, 96) and b.shape == (192, 192)
            assert b.sum() / a.sum() == pytest.approx(4, rel=0.15), name
        assert not np.array_equal(s2, d2)
    assert review._wide(512) == (288, 512) and review._wide((100, 200)) == (100, 200)


def test_a_missing_system_font_says_which_package_to_install(monkeypatch, tmp_path):
    monkeypatch.setattr(samples, "SYSTEM_FONT_DIRS", (tmp_path,))
    samples.font_path.cache_clear()
    with pytest.raises(ImportError, match="apt-get install fonts-urw-base35"):
        samples.font_path("script")
    # Found where it is installed.
    (tmp_path / "urw").mkdir()
    (tmp_path / "urw" / "Z003-MediumItalic.otf").write_bytes(b"")
    assert samples.font_path("script") == tmp_path / "urw" / "Z003-MediumItalic.otf"
    samples.font_path.cache_clear()
    with pytest.raises(ValueError, match="font must be one of"):
        samples.font_path("comic")
