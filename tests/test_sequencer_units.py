"""Where a sequencer morph lies in time (emm_addon/overlap.py), imported without bpy."""

from __future__ import annotations

import numpy as np
import pytest
from emm_src.emm_addon import crop, overlap


def test_overlap_decides_the_span_and_ignores_the_length():
    s = overlap.span((1, 31), (21, 51), length=99)
    assert (s.start, s.end, s.length, s.overlapping) == (21, 31, 10, True)
    assert (s.first_frame, s.second_frame) == (21, 30)


def test_contained_second_strip_morphs_over_itself():
    s = overlap.span((1, 100), (20, 40), length=5)
    assert (s.start, s.end) == (20, 40)


@pytest.mark.parametrize(
    "first, second, length, expect",
    [
        ((1, 21), (21, 41), 10, (16, 26, 16, 25)),  # touching: centred on the cut
        ((1, 21), (21, 41), 9, (17, 26, 17, 25)),  # odd: the extra frame goes after
        ((1, 21), (25, 45), 10, (18, 28, 18, 27)),  # a 4-frame gap inside the transition
        ((1, 21), (31, 51), 10, (21, 31, 20, 31)),  # the gap fills it: edges of the strips
        ((1, 21), (22, 41), 2, (21, 23, 20, 22)),  # extra 1: nothing taken from the first
    ],
)
def test_touching_or_gapped_strips_use_the_length(first, second, length, expect):
    s = overlap.span(first, second, length)
    assert (s.start, s.end, s.first_frame, s.second_frame) == expect
    assert s.length == length and not s.overlapping
    assert first[0] <= s.first_frame < first[1] and second[0] <= s.second_frame < second[1]


@pytest.mark.parametrize(
    "first, second, length, words",
    [
        ((1, 21), (32, 51), 10, "11 empty frames between 'first' and 'second'"),
        ((1, 5), (5, 40), 12, "needs 6 frames of 'first' but it is only 4 frames long"),
        ((1, 40), (40, 43), 12, "needs 6 frames of 'second' but it is only 3 frames long"),
        ((1, 21), (20, 41), 10, "overlap by only 1 frame"),
        ((1, 21), (21, 41), 1, "length must be between 2 and 1000"),
        ((5, 21), (1, 41), 10, "must start after"),
    ],
)
def test_impossible_spans_say_why(first, second, length, words):
    with pytest.raises(overlap.SpanError) as exc:
        overlap.span(first, second, length)
    assert words in str(exc.value)


def _masks(H, W, boxes):
    out = []
    for y0, y1, x0, x1 in boxes:
        m = np.zeros((H, W), bool)
        m[y0:y1, x0:x1] = True
        out.append(m)
    return out


@pytest.mark.parametrize("H, W", [(72, 128), (1080, 1920), (73, 127)])
def test_box_holds_both_shapes_with_margin_and_the_frames_parity(H, W):
    a, b = _masks(H, W, [(H // 3, H // 2, W // 5, W // 3), (H // 2, H // 2 + 5, W // 2, W - 20)])
    box = crop.frame_box(a, b)
    assert box.take(a).sum() == a.sum() and box.take(b).sum() == b.sum()
    assert box.h % 2 == H % 2 and box.w % 2 == W % 2
    assert box.h < H and box.w <= W
    assert box.y0 >= 0 and box.y0 + box.h <= H and box.x0 >= 0 and box.x0 + box.w <= W
    m = max(crop.MIN_MARGIN, round(crop.MARGIN * max(H, W)))
    assert box.y0 <= H // 3 - min(m, H // 3) and box.y0 + box.h >= H // 2 + 5 + m


def test_offset_puts_the_centred_box_back_in_place():
    # A w x h image centred in a W x H frame, moved by (dx right, dy up), covers the box.
    a, b = _masks(72, 128, [(5, 20, 10, 30), (8, 12, 40, 50)])
    box = crop.frame_box(a, b)
    dx, dy = box.offset()
    left = (box.W - box.w) // 2 + dx
    top = (box.H - box.h) // 2 - dy
    assert (left, top) == (box.x0, box.y0)
    assert dx < 0 and dy > 0  # up and to the left of the centre


def test_full_frame_shapes_and_empty_masks_keep_the_frame():
    full = np.ones((36, 64), bool)
    assert crop.frame_box(full, full) == crop.Box(0, 0, 36, 64, 36, 64)
    empty = np.zeros((36, 64), bool)
    assert crop.frame_box(empty, empty) == crop.Box(0, 0, 36, 64, 36, 64)
