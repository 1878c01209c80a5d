"""Counters both shapes have stay counters on the way (core.counters)."""

import numpy as np

import core
from core import counters, threads
from core.sdf import signed_distance
from core.topology import holes
from tools import metrics as q
from tools.samples import pairs


def _ring(n=60, mouth=0):
    """A square ring with a counter in the middle and, if mouth > 0, a gap in its wall."""
    y, x = np.mgrid[:n, :n]
    outer = (abs(y - n // 2) <= 20) & (abs(x - n // 2) <= 20)
    inner = (abs(y - n // 2) <= 10) & (abs(x - n // 2) <= 10)
    ring = outer & ~inner
    if mouth:
        ring[n // 2 - mouth // 2 : n // 2 + mouth - mouth // 2, n // 2 + 10 :] = False
    return ring, inner


def test_a_broken_ring_is_dammed_across_its_mouth():
    broken, counter = _ring(mouth=4)
    blend = broken.astype(np.float32)
    blend[~broken & ~counter] = 0.2  # the mouth and outside: some ink, below threshold
    sd = signed_distance(counter)
    core_ = counters.counter_cores([(sd, sd, np.zeros(2))], np.array([0.5]), counter.shape)
    out = counters.seal_counters(
        broken[None], blend[None], np.array([0.5]), np.array([False]), core_
    )[0]
    # The counter is enclosed again, by a dam as short as the mouth is wide.
    assert holes(out)[counter].all()
    added = out & ~broken
    assert 0 < added.sum() <= 4 * 3
    assert not (added & counter).any()


def test_a_dam_held_for_many_frames_thickens_like_a_stroke_and_back():
    broken, counter = _ring(mouth=4)
    frames = 2 * threads.RAMP + 5
    blend = np.repeat(broken.astype(np.float32)[None], frames, axis=0)
    blend[:, ~broken & ~counter] = 0.2
    sd = signed_distance(counter)
    times = np.linspace(0.1, 0.9, frames)
    core_ = counters.counter_cores([(sd, sd, np.zeros(2))], times, counter.shape)
    out = counters.seal_counters(
        np.repeat(broken[None], frames, axis=0), blend, np.full(frames, 0.5),
        np.zeros(frames, bool), core_,
    )  # fmt: skip
    added = (out & ~broken[None]).sum(axis=(1, 2))
    assert all(holes(f)[counter].all() for f in out)
    assert not (out & counter[None]).any()
    # A thread where the dam is first and last needed, a plug about as thick as the
    # ring's wall (10 px) in the middle ...
    assert added[0] <= 4 * 3 and added[-1] <= 4 * 3
    assert added[frames // 2] >= 4 * 6
    # ... reached step by step, no step more than half of the way.
    ramp = added[: threads.RAMP]
    assert (np.diff(ramp) >= 0).all()
    assert np.diff(ramp).max() <= 0.5 * (added[frames // 2] - added[0])
    assert (added[::-1] == added).all()


def test_the_core_is_carved_and_the_ends_have_none():
    _, counter = _ring()
    sd = signed_distance(counter)
    cores = counters.counter_cores(
        [(sd, sd, np.zeros(2))], np.array([0.0, 0.5, 1.0]), counter.shape
    )
    assert not cores[0].any() and not cores[2].any()
    # The core lies well inside the counter (half its inradius in).
    assert cores[1].any() and (counter | ~cores[1].astype(bool)).all()
    assert cores[1].sum() < counter.sum() / 2
    vol = np.ones((3, *counter.shape), np.float32)
    carved = counters.carve(vol, cores)
    assert (carved[1][cores[1] > 0] == 0).all() and carved[0].all()


def test_a_counter_travels_between_counters_that_do_not_overlap():
    # D -> P: the counters lie side by side; half-way the counter is between them, whole.
    left, right = np.zeros((40, 100), bool), np.zeros((40, 100), bool)
    left[10:30, 10:30] = True
    right[10:30, 50:70] = True
    sd_l, sd_r = signed_distance(left), signed_distance(right)
    pairs = [(sd_l, sd_r, np.array([0.0, 40.0]))]
    cores = counters.counter_cores(pairs, np.array([0.5]), left.shape)[0] > 0
    ys, xs = np.nonzero(cores)
    assert abs(xs.mean() - 39.5) < 1 and abs(ys.mean() - 19.5) < 1
    assert cores.sum() >= 0.2 * left.sum()
    # A plain blend of the two signed distances has no core there at all.
    assert not ((0.5 * sd_l + 0.5 * sd_r) >= 5).any()


def test_counters_are_matched_nearest_first_one_to_one():
    a, ca = _ring()
    b = np.roll(a, 3, axis=1)
    two = a.copy()
    two[20:40, 5:12] = True
    two[25:35, 7:10] = False  # a second, small counter far from the first
    pairs = counters.matched_counters(two, b, least=10)
    assert len(pairs) == 1
    # The big counter (nearest b's) is the one matched.
    assert (pairs[0][0] > 0).sum() == ca.sum()


def test_unrelated_letters_keep_the_counters_both_have():
    # Hello -> World: e -> o and o -> d each keep a counter; it used to close mid-way.
    pair = pairs()["hello-world"]
    s, d = pair.masks(256)
    ps, pd = pair.parts(256)
    m = core.morph(s, d, 24, source_parts=ps, target_parts=pd)
    small = q.speck_size(s, d)
    assert (q.hole_counts(m.binary, small) == 2).all()


def test_counters_far_apart_are_not_matched():
    # A whole word's B and O: a counter carried that far would cut through other strokes.
    a, _ = _ring(n=200)
    far = np.roll(a, 90, axis=1)  # the counter moved about 8 radii
    assert counters.matched_counters(a, far, least=10) == []
    near = np.roll(a, 15, axis=1)
    assert len(counters.matched_counters(a, near, least=10)) == 1
