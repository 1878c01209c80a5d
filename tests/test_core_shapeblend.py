"""The shape blend (core.shapeblend): unrelated letters keep their strokes, or fall back."""

import numpy as np
import pytest

import core
from core import shapeblend
from tools import metrics as q
from tools.samples import disk, text_parts


def _word_pair(a, b, size, font):
    pytest.importorskip("PIL")
    ps = text_parts(a, size, font, fit=[b])
    pd = text_parts(b, size, font, fit=[a])
    return ps, pd


def _points(mask):
    pts = np.argwhere(mask)
    return pts.astype(np.float32), np.ones(len(pts), np.float32)


def test_stroke_half_width_is_the_stroke_s_half_width():
    bar = np.zeros((40, 60), bool)
    bar[10:19, 5:55] = True  # 9 px thick
    assert shapeblend.stroke_half_width(*_points(bar), bar.shape) == pytest.approx(5.0)


def test_the_shape_blend_applies_to_strokes_not_to_bulk_or_hairlines():
    bar = np.zeros((60, 60), bool)
    bar[20:29, 5:55] = True  # half-width 5
    hair = np.zeros_like(bar)
    hair[20:22, 5:55] = True  # half-width 1: a signed distance cannot hold it
    blob = disk(60)  # half-width ~ 22: the density blend keeps it
    at = bar.shape
    assert shapeblend.applies(_points(bar), _points(bar.T), 4.0, at)
    assert not shapeblend.applies(_points(bar), _points(hair), 4.0, at)
    assert not shapeblend.applies(_points(bar), _points(blob), 4.0, at)
    # blur 0 is the paper's literal blend: nothing to keep the strokes from.
    assert not shapeblend.applies(_points(bar), _points(bar.T), 0.0, at)


def _frames(counts, size=40):
    """Frames of `counts` separate squares each (pieces), in time order."""
    out = np.zeros((len(counts), size, size), bool)
    for t, n in enumerate(counts):
        for k in range(n):
            out[t, 5:12, 3 + 9 * k : 10 + 9 * k] = True
    return out


def _ringed(holes, size=40):
    """Frames of one square with `holes` holes each."""
    out = np.zeros((len(holes), size, size), bool)
    out[:, 4:20, 4:36] = True
    for t, n in enumerate(holes):
        for k in range(n):
            out[t, 9:14, 8 + 8 * k : 13 + 8 * k] = False
    return out


def _check(frames, allowed):
    return shapeblend.keeps_topology(frames, (frames[0], frames[-1]), 10, allowed)


def test_topology_check_refuses_extra_pieces_and_flickering_holes():
    assert _check(_frames([1, 1, 2, 2]), 2)
    torn = _frames([1, 2, 3, 2, 2])
    assert not _check(torn, 2)
    assert _check(torn, 3)  # one spare piece
    # Small bits (under `least`) do not count.
    specked = _frames([1, 1, 1])
    specked[1, 30, 30] = True
    assert _check(specked, 1)
    assert _check(_ringed([0, 1, 1, 2]), 1)
    assert not _check(_ringed([0, 1, 0, 1, 1]), 1)
    # Judged against the ends even when the frames do not hold them.
    opening = _ringed([0, 1, 1, 2])
    assert not shapeblend.keeps_topology(opening[1:], (opening[0], opening[0]), 10, 1)


def test_unrelated_letters_keep_more_of_their_strokes_than_with_the_density_blend(
    monkeypatch,
):
    ps, pd = _word_pair("Bold", "type", (96, 256), "sans")
    s, d = ps > 0, pd > 0
    shaped = core.morph(s, d, 24, source_parts=ps, target_parts=pd)
    monkeypatch.setattr(shapeblend, "MIN_HALF_WIDTH", np.inf)  # the density blend only
    density = core.morph(s, d, 24, source_parts=ps, target_parts=pd)
    kept = [q.thin_kept(m.frames, m.alphas, s, d) for m in (shaped, density)]
    assert kept[0] >= kept[1] + 0.05, kept
    # As every morph does: the ends exact, the pieces never more than the larger end's.
    assert np.array_equal(shaped.binary[0], s) and np.array_equal(shaped.binary[-1], d)
    assert q.piece_counts(shaped.binary).max() <= 4
    # Alphas given without the ends (an eased middle section): the check still runs.
    middle = core.morph(s, d, [0.25, 0.5, 0.75], source_parts=ps, target_parts=pd)
    assert len(middle.frames) == 3 and q.piece_counts(middle.binary).max() <= 4


def test_where_the_shape_blend_would_tear_a_letter_the_density_blend_is_used(monkeypatch):
    # Sans N -> S: the N's stems and the S's arcs average into three pieces.
    ps, pd = _word_pair("N", "S", (160, 160), "sans")
    s, d = ps > 0, pd > 0
    m = core.morph(s, d, 24)
    assert (q.piece_counts(m.binary) == 1).all()
    monkeypatch.setattr(shapeblend, "keeps_topology", lambda *args, **kwargs: True)
    torn = core.morph(s, d, 24)
    assert q.piece_counts(torn.binary).max() > 1  # what the check caught
