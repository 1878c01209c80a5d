"""Small fragments torn off mid-way that no end keeps are dropped (core.fragments)."""

import numpy as np

from core import fragments
from core.topology import pieces


def _tearing(fate: str, size: int = 3, frames: int = 9) -> np.ndarray:
    """A bar whose end bead tears off at frame 2 and then vanishes, merges or stays."""
    vol = np.zeros((frames, 30, 60), bool)
    vol[:, 10:20, 5:40] = True
    for t in range(frames):
        if t < 2:
            vol[t, 13 : 13 + size, 40 : 40 + size] = True  # still part of the bar
        elif fate == "stays" or (fate == "vanishes" and t < frames - 3):
            x = 39 + t
            vol[t, 13 : 13 + size, x : x + size] = True  # flying off on its own
        elif fate == "merges":
            x = 43 - abs(t - 4) if t < 7 else 40  # out and back, joined at frame 7
            vol[t, 13 : 13 + size, x : x + size] = True
    return vol


def _fixed(frames: int = 9) -> np.ndarray:
    fixed = np.zeros(frames, bool)
    fixed[[0, -1]] = True
    return fixed


def test_a_small_fragment_that_vanishes_is_dropped_for_its_whole_life():
    vol = _tearing("vanishes")
    merging, vanishing = fragments.doomed_fragments(vol, _fixed(), least=4)
    assert not merging.any()
    assert vanishing[2:6].any(axis=(1, 2)).all()
    out = fragments.drop_fragments(vol, _fixed(), least=4, drop=20)
    # Every frame keeps only the bar: the bead never floats on its own.
    assert all(pieces(frame)[1] == 1 for frame in out)
    assert (out[:, 10:20, 5:40]).all()


def test_a_small_fragment_that_merges_again_is_dropped():
    vol = _tearing("merges")
    merging, _ = fragments.doomed_fragments(vol, _fixed(), least=4)
    assert merging.any()
    out = fragments.drop_fragments(vol, _fixed(), least=4, drop=40)
    assert all(pieces(frame)[1] == 1 for frame in out)


def test_a_fragment_that_an_end_has_is_kept():
    vol = _tearing("stays")
    merging, vanishing = fragments.doomed_fragments(vol, _fixed(), least=4)
    assert not (merging | vanishing).any()
    assert (fragments.drop_fragments(vol, _fixed(), least=4, drop=20) == vol).all()


def test_large_fragments_and_halves_are_not_dropped():
    # A bead too large to drop, and one that merges again above MERGING_SHARE of drop.
    big = _tearing("vanishes", size=6)
    assert (fragments.drop_fragments(big, _fixed(), least=4, drop=20) == big).all()
    merging = _tearing("merges", size=4)
    assert (fragments.drop_fragments(merging, _fixed(), least=4, drop=40) == merging).all()
    # A bar torn in two halves is a split, not a fragment.
    halves = np.zeros((6, 20, 60), bool)
    halves[:, 5:15, 5:55] = True
    halves[2:5, :, 29:31] = False
    merging, vanishing = fragments.doomed_fragments(halves, _fixed(6), least=4)
    assert not (merging | vanishing).any()


def test_a_fast_fragment_is_followed_across_a_gap():
    # The bead jumps 3 pixels a frame (no overlap with itself) and reaches the end.
    vol = np.zeros((7, 20, 70), bool)
    vol[:, 5:15, 5:30] = True
    vol[:2, 8:10, 30:32] = True
    for t in range(2, 7):
        vol[t, 8:10, 33 + 3 * (t - 2) : 35 + 3 * (t - 2)] = True
    merging, vanishing = fragments.doomed_fragments(vol, _fixed(7), least=2)
    assert not (merging | vanishing).any()


def test_no_small_fragment_flies_off_mid_morph():
    # 8 -> i tore a small bit off the 8's waist that flew for a few frames and vanished.
    from core import morph
    from core.bridges import torn_piece_size
    from tools.samples import pairs

    pair = pairs()["8-i"]
    s, d = pair.masks(256)
    ps, pd = pair.parts(256)
    binary = morph(s, d, 24, source_parts=ps, target_parts=pd).binary
    fixed = np.zeros(len(binary), bool)
    fixed[[0, -1]] = True
    merging, vanishing = fragments.doomed_fragments(binary, fixed, torn_piece_size(s, d, 0.005))
    assert not (merging | vanishing).any()
