"""The paper's experiments as properties of core.morph, on small canvases."""

import numpy as np
import pytest
from scipy import ndimage

import core
from core import denoise
from core.progress import Progress, Stopwatch
from tools import metrics as q
from tools.samples import annulus, disk, holed_disk, pairs, text_parts

N = 128
FRAMES = 16


def _morph(source, target, **kwargs):
    return core.morph(source, target, FRAMES, **kwargs)


@pytest.fixture(scope="module")
def ring():
    s, d = disk(N), annulus(N)
    return s, d, _morph(s, d)


@pytest.fixture(scope="module")
def split():
    s, d = pairs()["disk-split"].masks(N)
    return s, d, _morph(s, d)


def test_disk_to_annulus_opens_one_hole_early_and_keeps_it(ring):
    s, d, m = ring
    holes = q.hole_counts(m.binary)
    first = int(np.argmax(holes > 0))
    assert holes[first] == 1 and m.alphas[first] < 0.4
    assert (holes[first:] == 1).all(), f"hole closes again: {holes}"
    assert (q.piece_counts(m.binary) == 1).all()


@pytest.mark.parametrize("k", [2, 3, 4])
def test_disk_to_k_holes_has_k_holes_in_the_second_half(k):
    s, d = disk(N), holed_disk(N, k)
    m = _morph(s, d)
    holes = q.hole_counts(m.binary)
    assert (holes[m.alphas >= 0.5] == k).all(), f"holes per frame: {holes}"
    assert (q.piece_counts(m.binary) == 1).all()


def test_disk_to_two_disks_splits_once_without_pop_up_or_empty_frame(split):
    s, d, m = split
    pieces = q.piece_counts(m.binary)
    assert q.empty_frames(m.binary) == 0
    assert pieces[0] == 1 and pieces[-1] == 2
    changes = np.flatnonzero(np.diff(pieces))
    assert len(changes) == 1 and pieces[changes[0] + 1] == 2, f"pieces per frame: {pieces}"
    assert q.popups(m.binary) == 0


def test_emm_beats_sdf_on_pop_ups_and_area_for_a_split(split):
    s, d, m = split
    base = core.sdf_morph(s, d, FRAMES)
    assert q.popups(m.binary) < q.popups(base.binary)
    assert q.area_error(m.binary, m.alphas, s, d) < q.area_error(base.binary, base.alphas, s, d)


@pytest.mark.parametrize("name", ["A-B", "B-C"])
def test_nor_term_keeps_mass_out_of_the_shared_counter(name):
    # At 256 px, as in the paper's Fig. 9: without the NOR term the bar of the A (the
    # middle bar of the B) dives through the counters the two letters enclose together
    # (the holes of their union); with it, the flows go round, and less of the blend
    # passes through them.
    s, d = pairs()[name].masks(256)
    counter = ndimage.binary_erosion(ndimage.binary_fill_holes(s | d) & ~(s | d), iterations=2)
    assert counter.sum() > 50

    # The NOR term is the flows' (a monotone map goes round no counter).
    def through(nor_weight):
        blend = _morph(s, d, nor_weight=nor_weight, transport="flows").blend
        return float(blend[:, counter].sum())

    assert through(20.0) < 0.8 * through(0.0)


@pytest.mark.parametrize(
    "name", ["disk-annulus", "disk-2holes", "disk-3holes", "disk-4holes", "disk-split", "A-B"]
)
def test_area_follows_linear_interpolation_and_ends_are_exact(name):
    s, d = pairs()[name].masks(N)
    m = _morph(s, d)
    assert q.area_error(m.binary, m.alphas, s, d) <= 0.05
    assert np.array_equal(m.binary[0], s) and np.array_equal(m.binary[-1], d)


def test_the_frames_of_a_long_morph_keep_their_area_up_to_the_end():
    # 150 frames of a disk into a square on a grid of 2 x 2 pixel blocks: just before the
    # end a frame's threshold is far below the blend's middle, and the edges' smoothing
    # grew the shape by a working pixel all round (6 % too large, then the square).
    yy, xx = np.mgrid[:256, :256]
    s = (yy - 128) ** 2 + (xx - 128) ** 2 < 80**2
    d = np.zeros_like(s)
    d[64:192, 64:192] = True
    m = core.morph(s, d, 150)
    off = np.abs(q.areas(m.frames) / q.linear_areas(s, d, m.alphas) - 1)
    assert off.max() <= 0.03, (off.max(), off.argmax())


@pytest.mark.parametrize(
    "font, a, b", [("thin", "S", "F"), ("thin", "m", "a"), ("stix", "e", "l"), ("serif", "m", "a")]
)
def test_a_small_hairline_letter_keeps_its_area_at_every_frame(font, a, b):
    # Letters of 190-290 px, as a small title's are: a cut's area jumps where a hairline
    # comes and goes, and full corrections of the aim swung across the jump (6-8 % off).
    pytest.importorskip("PIL")
    s = text_parts(a, (44, 44), font, fit=[b]) > 0
    d = text_parts(b, (44, 44), font, fit=[a]) > 0
    m = core.morph(s, d, 24)
    off = np.abs(q.areas(m.frames) / q.linear_areas(s, d, m.alphas) - 1)
    assert off.max() <= 0.05, (off.max(), off.argmax())


def test_result_types_and_ranges(ring):
    s, d, m = ring
    assert m.frames.dtype == np.float32 and m.blend.dtype == np.float32
    assert m.binary.dtype == bool and m.alphas.dtype == np.float64
    assert m.frames.shape == m.binary.shape == m.blend.shape == (FRAMES, N, N)
    assert m.frames.min() >= 0.0 and m.frames.max() <= 1.0
    assert np.allclose(m.alphas, np.linspace(0, 1, FRAMES))
    assert np.isclose(m.flows.matrix.sum(), 1.0)
    assert np.allclose(m.flows.matrix.sum(1), m.flows.source_weights)
    assert np.allclose(m.flows.matrix.sum(0), m.flows.target_weights)


def test_same_input_and_seed_give_bit_identical_output(ring):
    s, d, m = ring
    again = _morph(s, d)
    for name in ("frames", "binary", "blend"):
        assert np.array_equal(getattr(m, name), getattr(again, name)), name
    other = _morph(s, d, seed=1)
    assert not np.array_equal(m.blend, other.blend)


def test_dithering_softens_edge_pixels_and_never_moves_an_edge(ring):
    s, d, m = ring
    hard = _morph(s, d, dither=False)
    assert set(np.unique(hard.frames)) <= {0.0, 1.0}
    # Read at 0.5, the dithered frames are exactly the undithered ones.
    assert np.array_equal(m.frames >= 0.5, hard.frames == 1.0)
    soft = (m.frames > 0) & (m.frames < 1)
    assert soft.sum() > 4 * FRAMES  # every inner frame has soft edges
    assert len(np.unique(m.frames[soft])) > 20  # graded by the blend, not one grey
    # Every soft pixel is a 4-neighbour of a pixel with the other label.
    inside = m.frames >= 0.5
    for t in range(FRAMES):
        to_out = ndimage.distance_transform_edt(inside[t])
        to_in = ndimage.distance_transform_edt(~inside[t])
        assert (np.where(inside[t], to_out, to_in)[soft[t]] == 1).all()


def test_frames_are_made_one_at_a_time_and_match_the_stack(ring):
    s, d, m = ring
    fresh = _morph(s, d)
    one = [fresh.frame(i) for i in range(FRAMES)]
    assert all(f.dtype == np.float32 and f.shape == (N, N) for f in one)
    assert fresh.shape == (N, N) and len(fresh) == FRAMES
    assert np.array_equal(np.stack(one), m.frames)
    assert np.array_equal(fresh.frame(-1), d.astype(np.float32))
    assert np.array_equal(fresh.binary, m.binary)  # built frame by frame too
    with pytest.raises(IndexError, match="0 to 15"):
        fresh.frame(FRAMES)


def test_a_4k_canvas_has_no_voxel_cap():
    s, d = pairs()["A-B"].masks((2160, 3840))
    m = core.morph(s, d, 72)
    mid = m.frame(36)
    assert mid.shape == (2160, 3840) and mid.dtype == np.float32
    lin = 0.5 * (s.sum() + d.sum())
    assert abs((mid >= 0.5).sum() - lin) < 0.05 * lin
    assert np.array_equal(m.frame(0), s.astype(np.float32))


def test_alpha_values_can_be_given_for_easing(ring):
    s, d, m = ring
    eased = [0.0, 0.05, 0.2, 0.5, 0.8, 0.95, 1.0]
    e = core.morph(s, d, eased)
    assert np.array_equal(e.alphas, eased)
    assert np.array_equal(e.binary[0], s) and np.array_equal(e.binary[-1], d)
    areas = e.binary.sum(axis=(1, 2))
    assert np.all(np.diff(areas) < 0)  # the annulus is smaller: area falls with alpha
    # Order does not matter: frames come back in the order asked for.
    shuffled = core.morph(s, d, eased[::-1])
    assert np.array_equal(shuffled.binary[::-1], e.binary)


@pytest.mark.parametrize(
    ("name", "pairing", "rel", "overlap"),
    # Letter by letter each group is cut out with a margin of whole pixels and at least a
    # few clusters, which moves its flows' cost by a few per cent between sizes. EMM -> OK
    # as one shape tears into 6-7 pieces mid-way; the joins that bring it back to 3 are a
    # choice of paths, which the two sizes can make differently (IoU 0.71 mid-way).
    [("A-B", "whole", 0.05, 0.8), ("EMM-OK", "whole", 0.05, 0.65), ("EMM-OK", "auto", 0.1, 0.8)],
)
def test_settings_are_scale_free(name, pairing, rel, overlap):
    pair = pairs()[name]
    runs = {n: core.morph(*pair.masks(n), [0.0, 0.5, 1.0], pairing=pairing) for n in (256, 512)}

    def motion(m, side):
        f = m.flows
        d = (f.target_means[None] - f.source_means[:, None]) / side
        return (f.matrix * (d**2).sum(-1)).sum(), (f.matrix * f.cost).sum()

    (move_a, cost_a), (move_b, cost_b) = motion(runs[256], 256), motion(runs[512], 512)
    assert move_b == pytest.approx(move_a, rel=rel)  # the same flows, relative to the canvas
    assert cost_b == pytest.approx(cost_a, rel=rel)  # NOR term included
    down = runs[512].binary[1].reshape(256, 2, 256, 2).mean(axis=(1, 3)) >= 0.5
    assert q.iou(runs[256].binary[1], down) > overlap  # thin strokes: a pixel of edge is much


def test_pure_translation_keeps_the_shape():
    p = pairs()["slide"]
    s, d = p.masks(N)
    m = _morph(s, d)
    assert q.rigid_iou(m.binary, m.alphas, lambda a: p.ideal(N, a)) >= 0.93


def _diagonal_over_axis_reach(hole: np.ndarray) -> float:
    """How far a hole reaches along its diagonals over along its axes (a square: 1.41)."""
    cy, cx = ndimage.center_of_mass(hole)
    ys, xs = np.nonzero(hole)
    r, a = np.hypot(ys - cy, xs - cx), np.arctan2(ys - cy, xs - cx)

    def reach(angles):
        return np.mean([r[np.abs(np.angle(np.exp(1j * (a - t)))) < 0.2].max() for t in angles])

    quarter = np.arange(4) * np.pi / 2
    return reach(quarter + np.pi / 4) / reach(quarter)


def test_a_hole_opens_round_not_square():
    # With only 4 neighbours in the Potts term a 45-degree edge costs 41 % more than an
    # axis one, and a hole opening on a coarse working grid came out a rounded square
    # (diagonal reach 1.06-1.13 x the axis reach at 512 px).
    n = 512
    s, d = disk(n), annulus(n, 0.3, 0.1)
    m = core.morph(s, d, 12)
    ratios = []
    for i in range(1, 11):
        inside = m.frame(i) >= 0.5
        hole = ndimage.binary_fill_holes(inside) & ~inside
        if hole.sum() >= 30:
            ratios.append(_diagonal_over_axis_reach(hole))
    assert len(ratios) >= 8
    assert all(abs(r - 1) < 0.04 for r in ratios), ratios


def test_banded_cut_equals_the_full_volume_cut():
    s, d = pairs()["A-B"].masks(64)
    m = core.morph(s, d, 8, clusters=60)
    areas = q.linear_areas(s, d, m.alphas)
    thr = denoise.thresholds_for_area(m.blend, areas)
    fixed = (m.alphas == 0) | (m.alphas == 1)
    ends = np.stack([s, d])
    kwargs = {"weight_xy": 0.5, "weight_t": 0.5}
    band = denoise.graph_cut(m.blend, thr, fixed, ends, band_radius=1, **kwargs)
    full = denoise.graph_cut(m.blend, thr, fixed, ends, band_radius=64, **kwargs)
    assert np.array_equal(band, full)


def test_further_area_passes_only_bring_frames_closer():
    s, d = pairs()["earth-moon"].masks(128)
    m = core.morph(s, d, 12)
    areas = q.linear_areas(s, d, m.alphas)
    fixed = (m.alphas == 0) | (m.alphas == 1)
    ends = np.stack([s, d])
    vol = m.blend.astype(np.float32)
    one, _, _ = denoise.area_keeping_cut(vol, areas, fixed, ends, 0.25, passes=1)
    three, _, _ = denoise.area_keeping_cut(vol, areas, fixed, ends, 0.25, passes=3)
    miss_one = np.abs(one.sum(axis=(1, 2)) - areas)
    miss_three = np.abs(three.sum(axis=(1, 2)) - areas)
    assert (miss_three <= miss_one + 1e-9).all()
    assert miss_three.sum() < miss_one.sum()
    # A frame already within the tolerance after the first pass is held as it was.
    close = ~fixed & (miss_one / areas <= denoise.AREA_TOLERANCE)
    assert close.any() and np.array_equal(three[close], one[close])


def test_progress_is_reported_and_can_cancel():
    s, d = pairs()["A-B"].masks(64)
    seen = []
    core.morph(s, d, 8, clusters=40, progress=seen.append)
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) > 8

    def stop_half_way(fraction):
        return fraction < 0.5

    with pytest.raises(core.CancelledError):
        core.morph(s, d, 8, clusters=40, progress=stop_half_way)


def test_progress_never_goes_back_and_laps_add_up():
    seen = []
    report = Progress(seen.append)
    for fraction in (0.2, 0.5, 0.3, 0.6, 1.4):
        report(fraction)
    assert seen == [0.2, 0.5, 0.5, 0.6, 1.0]
    clock = Stopwatch()
    clock.lap("transport")
    first = clock.timings["transport"]
    clock.lap("transport")
    assert clock.timings["transport"] >= first
    assert set(clock.total()) == {"transport", "total"}


def test_linear_pacing_moves_the_clusters_at_constant_speed(ring):
    s, d, _ = ring
    m = _morph(s, d, pacing="linear")
    assert np.array_equal(m.times, m.alphas)


def test_even_pacing_keeps_the_ends_the_order_and_the_areas():
    s, d = pairs()["3-8"].masks(N)
    m = _morph(s, d)
    assert m.times[0] == 0.0 and m.times[-1] == 1.0
    assert np.all(np.diff(m.times) > 0)
    assert not np.allclose(m.times, m.alphas)  # this pair has events to spread
    assert np.abs(m.times - m.alphas).max() < 0.15  # re-timed, not re-ordered
    assert q.area_error(m.binary, m.alphas, s, d) <= q.BOUNDS["area_error"]
    assert q.ends_exact(m.binary, m.alphas, s, d)


def test_even_pacing_evens_out_the_largest_step_where_a_neck_breaks():
    # The walker's back foot parts from the front shin; with constant-speed transport
    # that frame step jumps.
    s, d = pairs()["walker"].masks(512)
    linear = q.stability(core.morph(s, d, 24, pacing="linear").binary)
    even = q.stability(core.morph(s, d, 24).binary)
    assert even < 0.9 * linear


def test_even_pacing_leaves_rigid_motion_at_constant_speed():
    p = pairs()["slide-grow"]
    s, d = p.masks(N)
    m = _morph(s, d)
    assert np.abs(m.times - m.alphas).max() < 0.01
    assert q.rigid_iou(m.binary, m.alphas, lambda a: p.ideal(N, a)) >= 0.95


def test_unknown_pacing_is_a_clear_error(ring):
    s, d, _ = ring
    with pytest.raises(ValueError, match="pacing must be one of 'even', 'linear'"):
        _morph(s, d, pacing="fast")


def test_no_dither_gives_hard_frames_when_the_shape_moves_and_grows():
    # A moving, growing shape is morphed in its own frame and warped back (soft edges
    # from the warp), or carried (an outline blend): without dither, 0 or 1 all the same.
    s = disk(64, 0.15, (0.5, 0.3))
    square = np.zeros((64, 64), bool)
    square[20:44, 30:54] = True
    for d in (disk(64, 0.25, (0.5, 0.65)), square):
        hard = core.morph(s, d, 5, dither=False).frames
        assert set(np.unique(hard)) <= {0.0, 1.0}
        soft = core.morph(s, d, 5).frames
        assert np.array_equal(hard == 1.0, soft >= 0.5)


def test_sdf_morph_of_a_full_canvas_shrinks_from_every_edge():
    # With no outline inside the canvas, its edge is the outline (not one corner).
    full = np.ones((48, 48), bool)
    mid = core.sdf_morph(full, disk(48, 0.3), 3).binary[1]
    assert mid[24, 24] and np.array_equal(mid, mid[::-1, ::-1])
