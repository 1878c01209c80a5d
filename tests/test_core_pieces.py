"""Letters with as many pieces on both sides morph piece by piece (core.pieces)."""

import numpy as np
import pytest
from scipy import ndimage

import core
from core import pieces
from core.pairing import Group
from tools import metrics as q
from tools.samples import glyphs, text_parts

pytest.importorskip("PIL")
SIZE = 192


def _gap_rows(s: np.ndarray, d: np.ndarray) -> slice:
    """The rows between the upper pieces of both ends and the lower ones (a ; and a :)."""
    tops, bottoms = [], []
    for mask in (s, d):
        lab, n = ndimage.label(mask, np.ones((3, 3)))
        assert n == 2
        rows = sorted(ndimage.find_objects(lab), key=lambda b: b[0].start)
        tops.append(rows[0][0].stop)
        bottoms.append(rows[1][0].start)
    return slice(max(tops) + 1, min(bottoms) - 1)


def test_a_semicolon_becomes_a_colon_with_no_mass_crossing_the_gap():
    s = glyphs(";", SIZE, fit=[":"])
    d = glyphs(":", SIZE, fit=[";"])
    gap = _gap_rows(s, d)
    assert gap.stop - gap.start > 5
    # One part a character, as a Blender title gives.
    m = core.morph(s, d, 13, source_parts=s.astype(np.int32), target_parts=d.astype(np.int32))
    frames = m.binary
    # Nothing in the gap between the dots at any frame: the comma shrinks into the lower
    # dot, the upper dot stays a dot.
    assert not frames[:, gap].any()
    assert all(q.piece_counts(frames[i : i + 1])[0] == 2 for i in range(len(frames)))
    # One part each side: the groups are told in the parts' ids, not the pieces'.
    assert m.groups == [((1,), (1,))]
    # Morphed whole, the comma's mass rides up to the dot across the gap.
    whole = core.morph(s, d, 13, pairing="whole").binary
    assert whole[:, gap].any()


def test_pieces_pair_by_place_not_by_size():
    labels_s = np.zeros((40, 20), np.int32)
    labels_d = np.zeros((40, 20), np.int32)
    labels_s[2:6, 8:12] = 1  # a small dot on top
    labels_s[20:38, 6:14] = 1  # a large piece below
    labels_d[2:14, 5:15] = 1  # a large piece on top
    labels_d[30:34, 8:12] = 1  # a small dot below
    labels_s[2:6, 0:2] = 2  # a second part, one piece: left as it is
    labels_d[30:36, 0:3] = 2
    groups = [Group((1,), (1,)), Group((2,), (2,))]
    out_s, out_d, units, parents = pieces.split(labels_s, labels_d, groups, 0.005)
    assert parents == [0, 0, 1]
    assert units[2] == groups[1]
    (top_s,), (top_d,) = units[0].source, units[0].target
    (low_s,), (low_d,) = units[1].source, units[1].target
    assert {top_s, low_s}.isdisjoint({1, 2}) and {top_d, low_d}.isdisjoint({1, 2})
    # Top with top, bottom with bottom, though the sizes are the other way round.
    assert np.array_equal(out_s == top_s, (labels_s == 1) & (np.arange(40) < 10)[:, None])
    assert np.array_equal(out_d == top_d, (labels_d == 1) & (np.arange(40) < 20)[:, None])
    assert np.array_equal(out_s == low_s, (labels_s == 1) & (np.arange(40) >= 10)[:, None])
    # Every pixel keeps a label; the second part keeps its own.
    assert np.array_equal(out_s > 0, labels_s > 0) and np.array_equal(out_d > 0, labels_d > 0)
    assert np.array_equal(out_s == 2, labels_s == 2)


def test_groups_whose_piece_counts_differ_by_large_pieces_or_of_one_shape_stay_whole():
    # (A disk split in two morphs whole: its halves are no accent or dot.)
    labels_s = np.zeros((30, 30), np.int32)
    labels_d = np.zeros((30, 30), np.int32)
    labels_s[2:8, 2:8] = 1
    labels_s[20:28, 2:8] = 1
    labels_d[2:28, 2:8] = 1  # one piece: 2 -> 1
    labels_s[2:8, 20:26] = 2
    labels_s[20:26, 20:26] = 2
    labels_d[3:9, 20:26] = 2
    labels_d[21:27, 20:26] = 2
    groups = [Group((1,), (1,)), Group((2,), (2,), same=True)]
    out_s, out_d, units, parents = pieces.split(labels_s, labels_d, groups, 0.005)
    assert units == groups and parents == [0, 1]
    assert np.array_equal(out_s, labels_s) and np.array_equal(out_d, labels_d)


def test_specks_go_with_their_nearest_piece():
    labels_s = np.zeros((40, 20), np.int32)
    labels_d = np.zeros((40, 20), np.int32)
    labels_s[2:8, 6:12] = 1
    labels_s[20:38, 6:14] = 1
    labels_s[10, 9] = 1  # a one-pixel crumb nearer the top piece
    labels_d[2:8, 6:12] = 1
    labels_d[24:34, 6:14] = 1
    out_s, _, units, _ = pieces.split(labels_s, labels_d, [Group((1,), (1,))], 0.02)
    assert len(units) == 2
    top = units[0].source[0]
    assert out_s[10, 9] == top


def test_the_pieces_of_one_letter_start_together_when_staggered():
    # Two letters of two pieces each: with stagger 0.5 the second starts half-way, both
    # of its pieces (had each piece its own turn, its first would start at a third).
    ps = text_parts(";i", SIZE, fit=["j:"])
    pd = text_parts("j:", SIZE, fit=[";i"])
    s, d = ps > 0, pd > 0
    m = core.morph(s, d, [0.0, 0.45, 1.0], source_parts=ps, target_parts=pd, stagger=0.5)
    second = ndimage.binary_dilation(ps == 2, iterations=2)
    frame = m.binary[1]
    assert np.array_equal(frame & second, ps == 2)
    first = ndimage.binary_dilation(ps == 1, iterations=2)
    assert q.iou(frame & first, ps == 1) < 0.95
    assert sorted(m.groups) == [((1,), (1,)), ((2,), (2,))]


def test_a_group_that_merges_letters_is_not_split_into_pieces():
    # Two letters (two pieces) into an i (two pieces): a letter would pair with the dot.
    labels_s = np.zeros((30, 30), np.int32)
    labels_d = np.zeros((30, 30), np.int32)
    labels_s[10:25, 2:10] = 1
    labels_s[10:25, 18:26] = 2
    labels_d[2:6, 12:16] = 1
    labels_d[10:28, 12:16] = 1
    groups = [Group((1, 2), (1,))]
    out_s, out_d, units, parents = pieces.split(labels_s, labels_d, groups, 0.005)
    assert units == groups and parents == [0]
    assert out_s is labels_s and out_d is labels_d


def test_an_accent_with_no_counterpart_shrinks_away_over_the_whole_morph():
    # café -> cafe: the é is one part of two pieces, the e of one. Morphed whole, the
    # accent's mass ran into the e's body in the first few frames; now the body morphs
    # into the e and the accent shrinks away where it is, its area linear.
    size = (108, 192)
    ps = text_parts("café", size, "serif", fit=["cafe"])
    pd = text_parts("cafe", size, "serif", fit=["café"])
    m = core.morph(ps > 0, pd > 0, 9, source_parts=ps, target_parts=pd)
    lab, n = ndimage.label(ps == 4, np.ones((3, 3)))
    sizes = np.bincount(lab.ravel())[1:]
    accent = lab == 1 + int(np.argmin(sizes))
    near = ndimage.binary_dilation(accent, iterations=2) & ~ndimage.binary_dilation(pd > 0)
    for a, frame in zip(m.alphas, m.binary, strict=True):
        have = int((frame & near).sum())
        assert have == pytest.approx((1 - a) * accent.sum(), abs=0.15 * accent.sum() + 3)
