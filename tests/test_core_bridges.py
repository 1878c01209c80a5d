"""Pieces torn off mid-way are joined back along the blend (core.bridges)."""

import numpy as np
import pytest

import core
from core import bridges, pipeline
from core.topology import holes, pieces
from tools import drawings
from tools import metrics as q
from tools.samples import pairs


def _torn_stroke(gap: int = 6):
    """A bar with a gap, and a blend that still joins its halves along a curved ridge."""
    h, w = 40, 80
    mask = np.zeros((h, w), bool)
    mask[18:23, 5:35] = True
    mask[18:23, 35 + gap : 75] = True
    # The blend: 1 on the bar, a dimmer arc (0.3) over the gap, 0 elsewhere.
    blend = mask.astype(np.float32)
    for x in range(35, 35 + gap):
        y = 20 - int(round(4 * np.sin(np.pi * (x - 34) / (gap + 1))))
        blend[y - 1 : y + 2, x] = 0.3
    # The straight way across is dimmer still, but within reach of the lowest level.
    blend[20, 35 : 35 + gap] = 0.2
    return mask, blend


def test_a_torn_stroke_is_joined_along_the_blends_ridge():
    mask, blend = _torn_stroke()
    labels = np.stack([mask, mask, mask])
    fixed = np.array([True, False, True])
    out = bridges.join_pieces(labels, blend[None].repeat(3, 0), np.full(3, 0.5), fixed, 1, 10)
    assert pieces(out[1])[1] == 1
    # The bridge follows the ridge (the arc over the gap), not the straight way through
    # the dimmer blend, and is about as thick as the strokes it joins.
    mid = 35 + 6 // 2
    assert out[1][16, mid] and not out[1][20, mid]
    assert 2 <= out[1][:, mid].sum() <= 5
    assert not holes(out[1]).any()
    # Ends are never touched; nothing else is added.
    assert np.array_equal(out[0], mask) and np.array_equal(out[2], mask)
    assert np.array_equal(out[1] & mask, mask)


def test_frames_with_no_more_pieces_than_allowed_are_left_alone():
    mask, blend = _torn_stroke()
    labels = mask[None].repeat(3, 0)
    fixed = np.array([True, False, True])
    out = bridges.join_pieces(labels, blend[None].repeat(3, 0), np.full(3, 0.5), fixed, 2, 10)
    assert np.array_equal(out, labels)
    # Pieces smaller than `least` do not count.
    out = bridges.join_pieces(labels, blend[None].repeat(3, 0), np.full(3, 0.5), fixed, 1, 500)
    assert np.array_equal(out, labels)


def test_pieces_that_merged_do_not_come_apart_again():
    # Two letters (two pieces) morph into one: once merged, a frame that tears them
    # apart again is joined, although the source end has two pieces.
    torn, blend = _torn_stroke()
    whole = torn | (blend > 0.25)
    labels = np.stack([torn, whole, whole, torn, whole, whole])
    fixed = np.array([True, False, False, False, False, True])
    vol = blend[None].repeat(6, 0)

    def labelling(vol, keep, kept):
        # The cut again, standing in: every frame keeps what it was given.
        return np.where(keep[:, None, None], labels, vol >= 0.5), np.full(6, 0.5)

    out, _, _ = bridges.join_torn(labels, np.full(6, 0.5), vol, fixed, 2, 10, labelling)
    assert [pieces(f)[1] for f in out] == [2, 1, 1, 1, 1, 1]
    # A count that rises towards the end with more pieces (a split) is left alone.
    split = labels[::-1].copy()
    split[1:5] = [whole, whole, torn, torn]
    kept, _, _ = bridges.join_torn(split, np.full(6, 0.5), vol, fixed[::-1], 2, 10, labelling)
    assert [pieces(f)[1] for f in kept] == [1, 1, 1, 2, 2, 2]


def test_pieces_the_blend_does_not_join_stay_apart():
    mask, blend = _torn_stroke(gap=10)
    blend[:, 35:45] = 0.0  # nothing of the blend between the halves
    labels = mask[None].repeat(3, 0)
    fixed = np.array([True, False, True])
    out = bridges.join_pieces(labels, blend[None].repeat(3, 0), np.full(3, 0.5), fixed, 1, 10)
    assert np.array_equal(out, labels)


@pytest.mark.parametrize("transport", ["monotone", "flows"])
def test_a_symbol_morphed_into_another_never_shatters(transport):
    # ÷ (3 pieces) -> @ (1): the strokes the flows spread over the @'s arcs used to fly
    # apart mid-way (up to 8 pieces); now a frame has at most one piece beyond the larger
    # end's count, and none beyond when no spare piece is given.
    pair = pairs()["divide-at"]
    s, d = pair.masks(128)
    least = 0.002 * 0.5 * (s.sum() + d.sum())
    ends = max(int((q.piece_sizes(x) >= least).sum()) for x in (s, d))
    for spare in (1, 0):
        m = pipeline.morph(s, d, 12, spare_pieces=spare, transport=transport)
        counts = [int((q.piece_sizes(f >= 0.5) >= least).sum()) for f in m.frames]
        assert max(counts) <= ends + spare
        # The area is still the linear one: the bridges' area is taken from the outline.
        assert q.area_error(m.binary, m.alphas, s, d) < 0.05
    # The pieces were torn: without the joins, the same morph has more (the flows' one
    # up to 8, the monotone map's a stroke or two: it tears only where the @ parts).
    torn = pipeline.morph(s, d, 12, spare_pieces=100, transport=transport)
    assert max(int((q.piece_sizes(f >= 0.5) >= least).sum()) for f in torn.frames) > ends


def test_a_limb_never_comes_off():
    # A stick figure stepping: its back leg's mass moves to the front, and the leg used
    # to come off at the hip and float for most of the step. It stays on now.
    s, d = drawings.stick_figure((216, 384), "A"), drawings.stick_figure((216, 384), "B")
    assert q.piece_sizes(s).size == 1 and q.piece_sizes(d).size == 1
    m = core.morph(s, d, 12)
    least = 0.002 * 0.5 * (s.sum() + d.sum())
    assert all(int((q.piece_sizes(f >= 0.5) >= least).sum()) == 1 for f in m.frames)
