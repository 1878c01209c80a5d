"""Per-letter morphing: parts, pairing, staggering, carried letters, flows kept in groups."""

import numpy as np
import pytest
from scipy import ndimage

import core
from core import pipeline
from core.groups import fit_group
from core.similarity import MAX_TURN, fit
from core.topology import hole_sizes
from tools import metrics as q
from tools.samples import pairs, text_parts

pytest.importorskip("PIL")
SIZE = 256


@pytest.fixture(scope="module")
def lemon():
    pair = pairs()["lemon-melon"]
    s, d = pair.masks(SIZE)
    ps, pd = pair.parts(SIZE)
    return s, d, ps, pd


def test_parts_are_letters_in_reading_order_with_dots_joined():
    mask = text_parts("ij l", SIZE) > 0
    labels = core.parts(mask)
    assert labels.max() == 3  # i and its dot, j and its dot, l
    assert np.array_equal(labels > 0, mask)
    xs = [ndimage.center_of_mass(labels == k)[1] for k in (1, 2, 3)]
    assert xs == sorted(xs)
    # Each dot belongs to the stem below it, not to its own part.
    for k in (1, 2):
        assert ndimage.label(labels == k, np.ones((3, 3)))[1] == 2


@pytest.mark.parametrize(
    ("labels", "message"),
    [
        (lambda m: np.zeros((3, 3), int), "shape"),
        (lambda m: np.where(m, 1, 2), "outside the mask"),
        (lambda m: np.where(m, 1, 0) * (np.arange(m.shape[1]) % 2), "without a part"),
        (lambda m: np.where(m, -1, 0), "negative"),
        (lambda m: np.where(m, 1.5, 0.0), "non-integer"),
    ],
)
def test_bad_part_labels_say_what_to_change(lemon, labels, message):
    s, d, _, pd = lemon
    with pytest.raises(ValueError, match=message):
        core.morph(s, d, 3, source_parts=labels(s), target_parts=pd)


def test_shared_letters_pair_with_their_twins_and_travel_as_themselves(lemon):
    s, d, ps, pd = lemon
    m = core.morph(s, d, 9, source_parts=ps, target_parts=pd)
    # LEMON -> MELON: L (1) -> L (3), E -> E, M (3) -> M (1), O -> O, N -> N.
    assert sorted(m.groups) == [
        ((1,), (3,)),
        ((2,), (2,)),
        ((3,), (1,)),
        ((4,), (4,)),
        ((5,), (5,)),
    ]
    # On the way every letter is its own shape moved along a straight line (at 0.5 the L,
    # E and M are stacked on one place, which leaves a union too small to judge by).
    ideal = pairs()["lemon-melon"].ideal(SIZE, 0.375)
    assert q.iou(m.binary[3], ideal) > 0.95


def test_a_shared_letter_is_not_carried_through_letters_that_morph():
    # BLENDER -> MORPH: the R is the one letter both share, but carried from the end of
    # BLENDER to the middle of MORPH it would slide through the D and E on their way to
    # P and H, and the letters would stack. It morphs with its neighbours instead: every
    # group keeps its place in reading order on both sides.
    pair = pairs()["blender-morph"]
    ps, pd = pair.parts(SIZE)
    groups = core.pairing.pair(ps, pd)
    assert not any(g.same for g in groups)
    firsts_s = [min(g.source) for g in groups]
    firsts_d = [min(g.target) for g in groups]
    assert firsts_s == sorted(firsts_s) and firsts_d == sorted(firsts_d)
    # The area is kept mid-way (letters stacking lost up to 13 % of it).
    s, d = pair.masks(SIZE)
    m = core.morph(s, d, 9, source_parts=ps, target_parts=pd)
    assert q.area_error(m.binary, m.alphas, s, d) < 0.05


def test_letters_with_no_counterpart_grow_beside_the_kept_ones():
    # Design -> Designer: every letter of Design is kept; the e and r have nothing to
    # morph from, so they grow from nothing where they stand and the kept n stays an n
    # (it used to be paired with "ner" and torn apart).
    size = (108, 192)
    ps = text_parts("Design", size, "serif", fit=["Designer"], align="left")
    pd = text_parts("Designer", size, "serif", fit=["Design"], align="left")
    s, d = ps > 0, pd > 0
    m = core.morph(s, d, 9, source_parts=ps, target_parts=pd)
    assert m.groups[:6] == [((k,), (k,)) for k in range(1, 7)]
    assert sorted(m.groups[6:]) == [((), (7,)), ((), (8,))]
    kept = ps > 0
    new = (pd == 7) | (pd == 8)
    # The e and r grow as a word does, from their foot beside the n: in their box.
    ys, xs = np.nonzero(new)
    room = np.zeros_like(new)
    room[ys.min() - 2 : ys.max() + 3, xs.min() - 2 : xs.max() + 3] = True
    for i, a in enumerate(m.alphas):
        frame = m.binary[i]
        assert q.iou(frame & ~room, kept) > 0.97
        grown = (frame & room).sum()
        assert grown == pytest.approx(a * new.sum(), abs=0.06 * new.sum() + 4)
        if 0 < a < 1:
            # On the baseline, beside the n: the run's lowest row and leftmost column.
            gy, gx = np.nonzero(frame & room)
            assert gy.max() >= ys.max() - 1 and gx.min() <= xs.min() + 2
    assert m.flows.matrix.sum() == pytest.approx(1.0)


def test_the_letters_between_carried_ones_morph_only_with_each_other():
    # go -> stop: the o is carried, the g morphs into the s and t before it and the p
    # grows after it. Aligned over the whole word, the g morphed into "stp" and its mass
    # passed through the o, which then had to morph too.
    size = (108, 192)
    ps = text_parts("go", size, "serif-bold", fit=["stop"])
    pd = text_parts("stop", size, "serif-bold", fit=["go"])
    groups = core.pairing.pair(ps, pd)
    assert [(g.source, g.target, g.same) for g in groups] == [
        ((1,), (1, 2), False),
        ((2,), (3,), True),
        ((), (4,), False),
    ]


def test_a_letter_between_carried_ones_shrinks_where_it_stands():
    # 12:59 -> 1:00 (a clock): the 1 and the colon are carried and 59 -> 00; the 2 has
    # nothing on the other side and shrinks away between them. Aligned over the whole
    # title, the 2 morphed into a 0 past the colon, and the colon into the 2's group.
    size = (108, 192)
    ps = text_parts("12:59", size, "sans-bold", fit=["1:00"])
    pd = text_parts("1:00", size, "sans-bold", fit=["12:59"])
    m = core.morph(ps > 0, pd > 0, 9, source_parts=ps, target_parts=pd)
    assert m.groups == [((1,), (1,)), ((2,), ()), ((3,), (2,)), ((4,), (3,)), ((5,), (4,))]
    # Mid-way the colon is itself, moved half its way.
    colon_s, colon_d = ps == 3, pd == 3 - 1
    (ys, xs), (yd, xd) = np.nonzero(colon_s), np.nonzero(colon_d)
    half = np.round([(yd.mean() - ys.mean()) / 2, (xd.mean() - xs.mean()) / 2]).astype(int)
    ideal = ndimage.shift(colon_s, half, order=0)
    near = ndimage.binary_dilation(ideal, iterations=2)
    assert q.iou(m.binary[4] & near, ideal) > 0.9
    # The 2 shrinks where it stands: at 3/8 it has 5/8 of its area, all near its place.
    two = ps == 2
    around = ndimage.binary_dilation(two, iterations=3) & ~near
    assert (m.binary[3] & around).sum() == pytest.approx(0.625 * two.sum(), rel=0.15)


@pytest.mark.parametrize(("side", "grow"), [(1, 1), (2, 1), (1, 2), (2, 2)])
def test_a_dot_of_a_pixel_or_two_that_moves_keeps_its_area(side, grow):
    # A period or a particle 1-2 px wide, smoothed and carried by a fraction of a pixel,
    # peaked below one half and vanished mid-way (a 1 px dot in every middle frame).
    s = np.zeros((64, 64), bool)
    d = np.zeros((64, 64), bool)
    s[10 : 10 + side, 10 : 10 + side] = True
    end = side * grow
    d[40 : 40 + end, 47 : 47 + end] = True
    m = core.morph(s, d, 8)
    for a, frame in zip(m.alphas, m.binary, strict=True):
        want = (1 - a) * side**2 + a * end**2
        # (Within a pixel and a half: pixels of one value tie at the outline.)
        assert abs(int(frame.sum()) - want) <= max(1.5, 0.2 * want), (a, frame.sum())
        assert ndimage.label(frame)[1] == 1


def test_a_letter_with_hairlines_carried_at_its_size_keeps_its_counter():
    # A "p" whose bowl joins its stem by hairlines about a pixel wide, moved 23.3 px (a
    # thin italic's letters carried along a word): smoothed and blended with the target's
    # own rastering a pixel off, the hairlines broke and the counter was open for six
    # of the seven middle frames.
    yy, xx = np.mgrid[0:64, 0:160].astype(float)

    def p(cx, cy=30.0):
        stem = (np.abs(xx - (cx - 9)) <= 3.0) & (np.abs(yy - (cy + 6)) <= 16)
        thickness = 0.55 + 3.0 * np.maximum(0, np.cos(np.arctan2(yy - cy, xx - cx)))
        return stem | (np.abs(np.hypot(yy - cy, xx - cx) - 8.0) <= thickness)

    s, d = p(30.0), p(53.3)
    m = core.morph(s, d, 9)
    for frame in m.binary:
        assert len(hole_sizes(frame)) == 1
        assert ndimage.label(frame, np.ones((3, 3)))[1] == 1
    # And it is carried: every frame is the letter moved (up to its rastering).
    for a, frame in zip(m.alphas, m.binary, strict=True):
        assert q.iou(frame, p(30.0 + 23.3 * a)) > 0.8


@pytest.mark.parametrize("font", ["sans-bold", "serif"])
def test_a_change_of_case_pairs_letter_with_letter(font):
    # hello -> HELLO: h -> H, e -> E, ... Lowercase centres differ in height by a few
    # pixels, which (each axis scaled to [0, 1] on its own) set the e far from the E, and
    # the alignment paired e -> ELL and llo -> O.
    size = (108, 192)
    ps = text_parts("hello", size, font, fit=["HELLO"])
    pd = text_parts("HELLO", size, font, fit=["hello"])
    groups = core.pairing.pair(ps, pd)
    assert [(g.source, g.target) for g in groups] == [((k,), (k,)) for k in range(1, 6)]


def test_words_swapped_move_as_words():
    # RED BLUE -> BLUE RED: every letter is carried, and each E with its own word. Paired
    # by the title's middle move, the two E's swapped words and crossed the others.
    size = (108, 192)
    ps = text_parts("RED BLUE", size, "sans-bold", fit=["BLUE RED"])
    pd = text_parts("BLUE RED", size, "sans-bold", fit=["RED BLUE"])
    groups = core.pairing.pair(ps, pd)
    assert all(g.same for g in groups)
    # R E D -> the last three letters, B L U E -> the first four, in order.
    assert [(g.source, g.target) for g in groups] == [
        ((1,), (5,)),
        ((2,), (6,)),
        ((3,), (7,)),
        ((4,), (1,)),
        ((5,), (2,)),
        ((6,), (3,)),
        ((7,), (4,)),
    ]


def test_flows_never_leave_their_group():
    pair = pairs()["earth-moon"]
    s, d = pair.masks(SIZE)
    ps, pd = pair.parts(SIZE)
    m = core.morph(s, d, 5, source_parts=ps, target_parts=pd)
    assert len(m.groups) >= 3
    f = m.flows
    assert f.matrix.sum() == pytest.approx(1.0)

    def group_of(labels, means, sides):
        # The part nearest each cluster mean (a mean may fall in a counter or a gap).
        _, (iy, ix) = ndimage.distance_transform_edt(labels == 0, return_indices=True)
        y = np.clip(np.round(means[:, 0]).astype(int), 0, SIZE - 1)
        x = np.clip(np.round(means[:, 1]).astype(int), 0, SIZE - 1)
        ids = labels[iy[y, x], ix[y, x]]
        return np.array([next(g for g, side in enumerate(sides) if k in side) for k in ids])

    gs = group_of(ps, f.source_means, [g[0] for g in m.groups])
    gd = group_of(pd, f.target_means, [g[1] for g in m.groups])
    j, k = np.nonzero(f.matrix)
    assert np.all(gs[j] == gd[k])


def test_explicit_groups_are_used_and_checked(lemon):
    s, d, ps, pd = lemon
    groups = [((1, 2), (1, 2)), ((3,), (3,)), ((4, 5), (4, 5))]
    m = core.morph(s, d, 3, source_parts=ps, target_parts=pd, pairing=groups)
    assert m.groups == [((1, 2), (1, 2)), ((3,), (3,)), ((4, 5), (4, 5))]
    with pytest.raises(ValueError, match="exactly once"):
        core.morph(s, d, 3, source_parts=ps, target_parts=pd, pairing=[((1,), (1,))])
    with pytest.raises(ValueError, match="pairing must be"):
        core.morph(s, d, 3, pairing="letters")


def test_stagger_starts_groups_in_reading_order_and_keeps_the_ends(lemon):
    s, d, ps, pd = lemon
    m = core.morph(s, d, 11, source_parts=ps, target_parts=pd, stagger=0.6)
    assert np.array_equal(m.binary[0], s) and np.array_equal(m.binary[-1], d)
    # At alpha 0.1 the last letter (N, unmoved in place) and the O have not started: the
    # O's group starts at 0.45; the first letter (L) is already on its way.
    early = m.binary[1]
    o_src = ps == 4
    assert q.iou(early & ndimage.binary_dilation(o_src, iterations=3), o_src) > 0.97
    l_src = ps == 1
    assert q.iou(early & ndimage.binary_dilation(l_src, iterations=3), l_src) < 0.9
    with pytest.raises(ValueError, match="stagger"):
        core.morph(s, d, 3, stagger=1.0)


def test_a_shape_that_does_not_move_morphs_as_before():
    pair = pairs()["disk-annulus"]
    s, d = pair.masks(128)
    a = core.morph(s, d, 6)
    b = pipeline.morph(s, d, 6)
    assert np.array_equal(a.frames, b.frames)
    assert a.groups == [((1,), (1,))]


@pytest.mark.parametrize("pairing", ["auto", "whole"])
def test_the_same_shape_at_both_ends_stays_as_it_is(pairing):
    # A repeated pose of a gait: the plain morph softened the deer's legs mid-way
    # (IoU 0.958 with itself at 256 px).
    s, _ = pairs()["deer-mirror"].masks(SIZE)
    m = core.morph(s, s, 7, pairing=pairing)
    for frame in m.frames:
        assert np.array_equal(frame >= 0.5, s)


def _comb(longer: bool) -> np.ndarray:
    """A spine with 17 teeth 3 px wide and 4 px apart; `longer`: the fifth is 8 px longer."""
    m = np.zeros((160, 160), bool)
    m[40:60, 20:140] = True
    for k, x in enumerate(range(24, 140, 7)):
        m[60 : 110 + (8 if longer and k == 4 else 0), x : x + 3] = True
    return m


@pytest.mark.parametrize("pairing", ["auto", "whole"])
def test_a_shape_retouched_keeps_its_fine_detail(pairing):
    # A shape and the same shape a little changed (IoU 0.995, a pose of a gait a frame
    # later): the plain morph's blur filled the gaps between the teeth mid-way (no tooth
    # apart from frame 2 to 6 of 9); carried, every tooth stays apart, the longer one
    # grows steadily, and no frame shows the two ends half transparent over each other.
    s, d = _comb(False), _comb(True)
    m = core.morph(s, d, 9, pairing=pairing)
    teeth = [ndimage.label(f[70:100] >= 0.5)[1] for f in m.frames]
    assert teeth == [17] * 9
    grown = [int((f[110:118, 52:55] >= 0.5).sum()) for f in m.frames]
    assert grown[0] == 0 and grown[-1] == 24
    assert all(b >= a for a, b in zip(grown, grown[1:], strict=False))
    # Where the ends differ (the tooth's 8 px more), the tooth's end moves down, a few
    # soft pixels at its edge; a cross-fade would show all 24 px half transparent.
    soft = [int(((f > 0.2) & (f < 0.8))[108:120, 50:57].sum()) for f in m.frames]
    assert soft[4] <= 6 and max(soft) <= 12


def test_letters_left_unchanged_in_place_stay_exact():
    # v1.2 -> v1.3: the v, the 1 and the dot were carried smoothed (IoU 0.9989).
    pair = pairs()["v1.2-v1.3"]
    s, d = pair.masks(SIZE)
    ps, pd = pair.parts(SIZE)
    m = core.morph(s, d, 7, source_parts=ps, target_parts=pd)
    kept = np.isin(ps, [k for k in np.unique(ps) if k and np.array_equal(ps == k, pd == k)])
    assert kept.sum() > 0.5 * s.sum()
    for frame in m.frames:
        inside = frame >= 0.5
        assert np.array_equal(inside[kept], s[kept]), "a kept letter changed"


def test_unrelated_letters_of_one_size_morph_in_place():
    # A Q (with its tail) and an S have boxes of other sizes; a similarity between them
    # explains nothing, so the pair morphs where it stands, as the plain morph does.
    s, d = pairs()["Q-S"].masks(128)
    assert np.array_equal(core.morph(s, d, 6).frames, pipeline.morph(s, d, 6).frames)
    # A dot that becomes a large letter is carried by its growth instead.
    s, d = pairs()["dot-B"].masks(256)
    grown = core.morph(s, d, 6, clusters=100)
    assert not np.array_equal(grown.frames, pipeline.morph(s, d, 6, clusters=100).frames)


def test_progress_covers_every_group_and_can_cancel(lemon):
    s, d, ps, pd = lemon
    seen = []
    core.morph(s, d, 5, source_parts=ps, target_parts=pd, progress=seen.append)
    assert seen[-1] == 1.0 and all(b >= a - 1e-9 for a, b in zip(seen, seen[1:], strict=False))

    def stop(f):
        return f < 0.3

    pair = pairs()["earth-moon"]
    s2, d2 = pair.masks(SIZE)
    with pytest.raises(core.CancelledError):
        core.morph(s2, d2, 5, progress=stop)


def test_a_long_text_aligns_within_a_band_of_the_diagonal():
    # 160 letters against 120: the alignment compares only parts near each other's place
    # (a paragraph cost minutes of shape comparisons), and finds what the full one finds.
    from core import pairing

    rng = np.random.default_rng(3)
    weights = rng.random((161, 121))
    calls = []

    def cost(a, b):
        calls.append((a, b))
        i, j = a[0], b[0]
        return weights[i, j] + abs(i / 160 - j / 120) * 10 + 0.25 * (len(a) + len(b) - 2)

    groups = pairing._align(list(range(160)), list(range(120)), cost)
    assert groups is not None
    assert [k for a, _ in groups for k in a] == list(range(160))
    assert [k for _, b in groups for k in b] == list(range(120))
    band = (2 * pairing.BAND + 2) * 161 * len(pairing.STEPS)
    assert len(calls) <= band < 161 * 121 * len(pairing.STEPS) / 2
    # A title's alignment is the full one: the band reaches every cell.
    short = pairing._align(list(range(9)), list(range(7)), cost)
    old_band, pairing.BAND = pairing.BAND, 100
    try:
        assert pairing._align(list(range(9)), list(range(7)), cost) == short
    finally:
        pairing.BAND = old_band


def test_many_pieces_of_one_shape_drop_their_crossing_pairs_at_once(monkeypatch):
    # 80 dots scattered into 80 others: the pairs that cross morphing groups were dropped
    # one alignment at a time (64 alignments here, 160 for 200 dots: 30-40 s).
    from core import pairing

    rng = np.random.default_rng(1)
    s = np.zeros((160, 160), bool)
    d = np.zeros_like(s)
    for _ in range(80):
        y, x = rng.integers(4, 156, 2)
        s[y - 1 : y + 2, x - 1 : x + 2] = True
        y, x = rng.integers(4, 156, 2)
        d[y - 1 : y + 2, x - 1 : x + 2] = True
    calls = []
    groups_of = pairing._groups
    monkeypatch.setattr(pairing, "_groups", lambda *a: calls.append(1) or groups_of(*a))
    groups = pairing.pair(core.parts(s), core.parts(d))
    assert len(calls) <= 8
    # Every piece is still in one group.
    assert sorted(k for g in groups for k in g.source) == list(range(1, core.parts(s).max() + 1))
    assert sorted(k for g in groups for k in g.target) == list(range(1, core.parts(d).max() + 1))


def test_a_morph_can_be_cancelled_while_its_letters_pair():
    # Pairing a long text takes seconds before the first group morphs; a False from the
    # progress callback stops it there.
    a = text_parts("abcdefgh", (96, 640), "sans")
    b = text_parts("stuvwxyz", (96, 640), "sans")
    seen = []

    def stop(fraction):
        seen.append(fraction)
        return False

    with pytest.raises(core.CancelledError):
        core.morph(a > 0, b > 0, 5, source_parts=a, target_parts=b, progress=stop)
    assert seen == [0.0]


def _arrow(h: int = 96, w: int = 224, x0: int = 20, barbs: int = 2) -> np.ndarray:
    y, x = np.mgrid[:h, :w]
    shaft = (np.abs(y - h // 2) <= 6) & (x >= x0) & (x <= x0 + 45)
    head = (x >= x0 + 45) & (x <= x0 + 70) & (np.abs(y - h // 2) <= x0 + 70 - x)
    if barbs == 1:  # a harpoon: no mirror of it is it turned
        head &= y <= h // 2 + 6
    return shaft | head


@pytest.mark.parametrize("angle", [90, 150, 180])
def test_a_shape_turned_past_45_degrees_turns_whole(angle):
    # An icon turned upside down (a mirrored arrow) turns as itself, moved on the way,
    # where a residual morph melted it into a blob with two heads.
    s = _arrow(barbs=1)
    d = np.zeros_like(s)
    d[:, 110:206] = ndimage.rotate(s[:, :96].astype(float), angle, reshape=False, order=1) > 0.5
    m = core.morph(s, d, 5)
    for i in range(1, 4):
        frame = m.frame(i) >= 0.5
        assert ndimage.label(frame)[1] == 1
        assert abs(frame.sum() / s.sum() - 1) < 0.05  # the title-grade area bound
    # Half-way it is the arrow turned half as far (either way round).
    ideal = [
        ndimage.rotate(s[:, :96].astype(float), sign * angle / 2, reshape=False, order=1) > 0.5
        for sign in (1, -1)
    ]
    assert max(_centred_iou(m.frame(2) >= 0.5, im) for im in ideal) >= 0.9


def _centred_iou(a: np.ndarray, b: np.ndarray) -> float:
    """IoU of two shapes laid on each other by their centroids."""

    def centred(m: np.ndarray) -> np.ndarray:
        rows, cols = np.nonzero(m)
        cy, cx = int(round(rows.mean())), int(round(cols.mean()))
        return np.pad(m, 64)[cy : cy + 128, cx : cx + 128]

    return q.iou(centred(a), centred(b))


def test_a_mirror_image_is_not_spun_and_a_letter_in_a_word_does_not_tumble():
    # A play sign into rewind (its mirror) morphs in place, not spinning through up and
    # down: mid-way it is as symmetric top to bottom as both ends are.
    s = _arrow()
    mid = core.morph(s, s[:, ::-1].copy(), 5).frame(2) >= 0.5
    assert q.iou(mid, np.roll(mid[::-1], 1, axis=0)) >= 0.9  # mirrored about row 48
    # A harpoon beside a dot, into itself turned upside down: a letter of a title (a 6
    # into a 9 beside a 0) keeps within 45 degrees, so it never sweeps through the dot.
    s = _arrow(barbs=1)
    d = np.zeros_like(s)
    d[:, :96] = ndimage.rotate(s[:, :96].astype(float), 180, reshape=False, order=1) > 0.5
    dot = np.zeros_like(s)
    dot[44:53, 96:105] = True
    ls, ld = s.astype(np.int32) + 2 * dot, d.astype(np.int32) + 2 * dot
    m = core.morph(s | dot, d | dot, 7, source_parts=ls, target_parts=ld)
    assert all(ndimage.label(m.frame(i) >= 0.5)[1] == 2 for i in range(7))


def test_unrelated_shapes_do_not_spin():
    # A turn past MAX_TURN only where the turned source nearly is the target.
    bar = np.zeros((64, 64), bool)
    bar[28:36, 8:56] = True
    plus = bar | bar.T
    assert abs(np.degrees(fit(bar, plus, wide=True)[0].angle)) <= MAX_TURN


def test_a_thin_bar_turned_a_quarter_turns_whole():
    # The fit's working size thins a 5-px bar below its overlap with itself turned:
    # the wide turn is judged at full size, so the bar turns instead of balling up.
    s = np.zeros((128, 128), bool)
    s[61:66, 10:118] = True
    m = core.morph(s, s.T.copy(), 9)
    areas = np.array([(m.frame(i) >= 0.5).sum() for i in range(9)]) / s.sum()
    assert np.abs(areas - 1).max() < 0.03
    assert all(ndimage.label(m.frame(i) >= 0.5)[1] == 1 for i in range(9))


def test_a_turn_that_would_leave_the_canvas_is_not_taken():
    # A long harpoon turned end over end in a letterbox canvas would be cut off mid-way.
    s = np.zeros((64, 200), bool)
    s[30:35, 40:160] = True
    s[22:30, 150:160] = True  # one barb: only a turn (not a mirror) lays it on the target
    d = s[::-1, ::-1].copy()
    assert abs(np.degrees(fit_group(s, d, wide=True)[0].angle)) > 90  # it is a turn ...
    m = core.morph(s, d, 7)
    for i in range(7):  # ... that is not taken: nothing is cut off at the canvas's edge
        f = m.frame(i) >= 0.5
        assert not (f[0].any() or f[-1].any())


def _titles(a: str, b: str, size=(96, 288)):
    la = text_parts(a, size, "sans-bold", fit=[b])
    lb = text_parts(b, size, "sans-bold", fit=[a])
    return la > 0, la, lb > 0, lb


def test_the_copy_of_a_letter_that_moves_with_its_word_is_carried():
    # THE END -> END: the word END stays a word; THE's E (the first in reading order)
    # used to be carried over to END's place, sliding through N and D, while END's own
    # E shrank away inside them.
    s, ls, d, ld = _titles("THE END", "END")
    m = core.morph(s, d, 9, source_parts=ls, target_parts=ld)
    assert ((4,), (1,)) in m.groups and ((3,), ()) in m.groups
    for i in range(1, 8):  # T, H, E shrinking beside E, N, D: six letters apart
        assert ndimage.label(m.frame(i) >= 0.5)[1] == 6


@pytest.mark.parametrize(
    ("a", "b", "kept"), [("X", "MAX", ((1,), (3,))), ("HELLO", "H", ((1,), (1,)))]
)
def test_one_letter_on_one_side_is_carried_and_the_others_ride_beside_it(a, b, kept):
    # Before, one part on either side made one group: the whole word melted from the X.
    # Now the X is carried, and M and A grow moving with it, so it never passes over
    # them, and they stay on the canvas (never cut off at its edge).
    s, ls, d, ld = _titles(a, b)
    m = core.morph(s, d, 9, source_parts=ls, target_parts=ld)
    assert kept in m.groups
    letters = max(len(a), len(b))
    for i in range(1, 8):
        f = m.frame(i) >= 0.5
        assert ndimage.label(f)[1] == letters
        assert not (f[:, 0].any() or f[:, -1].any() or f[0].any() or f[-1].any())
