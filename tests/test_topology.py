"""The pipeline removes exactly what the metrics count: one meaning per topology word."""

import numpy as np
import pytest

import core
from core import topology
from core.despeckle import despeckle, fill_blinking_holes, open_flashing_rings, remove_popups
from core.flows import enclosed_nor
from tools import metrics
from tools.samples import pairs

N = 128


def _box(y0: int, y1: int, x0: int, x1: int) -> np.ndarray:
    """A filled rectangle on an N x N canvas."""
    m = np.zeros((N, N), bool)
    m[y0:y1, x0:x1] = True
    return m


@pytest.mark.parametrize(
    ("dy", "dx", "pops"),
    [(0, 4, False), (0, 5, True), (2, 2, False), (2, 3, True)],
    ids=["beside-in-reach", "beside-beyond", "corner-in-reach", "corner-beyond"],
)
def test_a_pop_up_is_the_same_piece_for_the_pipeline_and_the_metrics(dy, dx, pops):
    n = 512
    assert topology.popup_radius(n) == 4  # L/128
    body = np.zeros((n, n), bool)
    body[100:200, 100:200] = True
    # A blob from dy rows below and dx columns right of the body's corner pixel (199, 199):
    # at most 4 steps to the 4 neighbours away is within reach; (2, 3) is 5 steps though
    # only 3.6 px away, where a Euclidean reach would disagree with the pipeline.
    blob = np.zeros_like(body)
    blob[199 + dy : 204 + dy, 199 + dx : 204 + dx] = True
    frames = np.stack([body, body | blob, body])
    fixed = np.array([True, False, True])
    removed = not remove_popups(frames, fixed, topology.popup_radius(n), 100)[1][blob].any()
    assert metrics.popups(frames[:2]) == int(pops)
    assert removed == pops


def test_a_piece_of_the_end_shape_born_away_from_the_rest_grows_in():
    # Rock & Roll -> Rock'n'Roll: an apostrophe out of the & is born away from every
    # piece before it. Removed as a pop-up in every frame it was small, it popped in
    # whole at the end; it is the end's own piece arriving, and stays.
    n = 512
    body = np.zeros((n, n), bool)
    body[100:200, 100:200] = True
    mark = np.zeros_like(body)
    mark[100:130, 260:270] = True
    seed = np.zeros_like(body)
    seed[110:116, 262:268] = True
    frames = np.stack([body, body, body | seed, body | (mark & ~seed) | seed, body | mark])
    fixed = np.array([True, False, False, False, True])
    out = remove_popups(frames, fixed, topology.popup_radius(n), 100)
    assert np.array_equal(out, frames)
    # A piece born away where the end has nothing is still removed.
    stray = np.roll(seed, 150, axis=0)
    frames = np.stack([body, body, body | stray, body, body | mark])
    assert not remove_popups(frames, fixed, topology.popup_radius(n), 100)[2][stray].any()


def test_holes_and_specks_have_one_definition():
    ring = _box(20, 100, 20, 100) & ~_box(40, 80, 40, 80)
    ring[60, 20:40] = False  # a 4-connected slit to the hole: not enclosed any more
    assert not topology.holes(ring).any() and not enclosed_nor(ring, ring).any()
    ring[60, 20] = True  # closed again: a hole, for the metrics and the flows' NOR term
    hole = topology.holes(ring)
    assert hole.sum() == 40 * 40 + 19
    assert np.array_equal(enclosed_nor(ring, ring), hole)
    assert metrics.hole_counts(ring[None]).tolist() == [1]
    # A speck below speck_size in every frame is removed, and the metrics call it a speck.
    body, dot = _box(20, 60, 20, 60), _box(90, 92, 90, 92)
    speck = topology.speck_size(body, body)
    assert dot.sum() < speck
    frames = np.stack([body, body | dot, body | dot, body])
    fixed = np.array([True, False, False, True])
    assert metrics.specks(frames, speck) == 1
    assert metrics.specks(despeckle(frames, fixed, speck), speck) == 0


def test_a_hole_that_opens_and_closes_mid_way_is_filled_and_others_are_kept():
    y, x = np.mgrid[:40, :40]
    disk = (y - 20) ** 2 + (x - 20) ** 2 <= 15**2
    blink = (y - 12) ** 2 + (x - 20) ** 2 <= 2**2  # opens at frame 1, gone at frame 4
    opens = (y - 26) ** 2 + (x - 20) ** 2 <= 3**2  # opens at frame 2 and stays: the target's
    frames = np.stack([disk] * 6)
    frames[1:4] &= ~blink
    frames[2:] &= ~opens
    fixed = np.array([True, False, False, False, False, True])
    out = fill_blinking_holes(frames, fixed, max_size=100)
    assert out[1:4][:, blink].all(), "the blinking hole stays"
    assert not out[2:][:, opens].any(), "the target's hole was filled"
    # A blinking hole larger than max_size (a ring broken for a while) is left open.
    assert not fill_blinking_holes(frames, fixed, max_size=5)[1:4][:, blink].any()


@pytest.mark.parametrize("name", ["Hi-OK", "Q-S"])
def test_counters_of_unrelated_letters_do_not_blink(name):
    # Hi -> OK opens the O's counter once; Q -> S closes the Q's once. A counter that
    # opened and closed again in between (3 changes at 256 px) is filled.
    pair = pairs()[name]
    s, d = pair.masks(256)
    ps, pd = pair.parts(256)
    m = core.morph(s, d, 24, source_parts=ps, target_parts=pd)
    small = topology.speck_size(s, d)
    assert metrics.hole_changes(m.binary, small) == metrics.hole_change_bound(s, d, small) - 2


def _ring(gap_at: float | None, n: int = 64) -> np.ndarray:
    """An annulus, opened by a wedge at angle gap_at (degrees) if given: a bay."""
    yy, xx = np.mgrid[:n, :n] - n / 2
    ring = (yy**2 + xx**2 < 28**2) & (yy**2 + xx**2 > 20**2)
    if gap_at is not None:
        angle = np.degrees(np.arctan2(yy, xx))
        ring &= np.abs((angle - gap_at + 180) % 360 - 180) > 12
    return ring


def test_a_ring_sealed_for_a_frame_is_opened_again():
    # A counter that has become a bay (its ring open, the mouth moving) and is sealed
    # for one frame flashes shut; that frame is opened again where a neighbour is open.
    solid = _ring(None) | (np.hypot(*(np.mgrid[:64, :64] - 32)) < 21)
    frames = np.stack([solid, _ring(0), _ring(None), _ring(40), _ring(60), solid])
    fixed = np.array([True, False, False, False, False, True])
    out = open_flashing_rings(frames, fixed, min_size=20)
    assert not topology.holes(out[2]).any(), "the flash is opened"
    assert out[2].sum() > 0.9 * frames[2].sum(), "by a gap, not more"
    assert np.array_equal(out[[0, 1, 3, 4, 5]], frames[[0, 1, 3, 4, 5]])
    # Sealed for longer than a flash (three frames), the counter is a counter: kept.
    held = np.stack([solid, _ring(0), _ring(None), _ring(None), _ring(None), solid])
    assert np.array_equal(open_flashing_rings(held, fixed, min_size=20), held)
    # An end's counter, open for a frame before it breaks, is kept too.
    ends = np.stack([_ring(None), _ring(None), _ring(0), _ring(40), _ring(60), solid])
    assert np.array_equal(open_flashing_rings(ends, fixed, min_size=20), ends)
