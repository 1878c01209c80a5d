"""Bad input to core.morph and core.sdf_morph fails early with a message that says what to do."""

import numpy as np
import pytest
from scipy import ndimage

import core


def _disk(n: int = 32, r: float = 10.0) -> np.ndarray:
    yy, xx = np.mgrid[:n, :n]
    return (yy - n / 2) ** 2 + (xx - n / 2) ** 2 < r**2


GOOD = _disk()
# A shape that GOOD morphs into (the same shape at both ends is carried, never morphed).
RING = GOOD & ~_disk(r=5.0)


@pytest.mark.parametrize(
    ("source", "target", "kwargs", "error", "words"),
    [
        (np.zeros((32, 32), bool), GOOD, {}, ValueError, "source is empty"),
        (GOOD, np.zeros((32, 32)), {}, ValueError, "target is empty"),
        (GOOD, _disk(40), {}, ValueError, "same shape"),
        (GOOD[None], GOOD, {}, ValueError, "2-D"),
        (np.full((32, 32), np.nan), GOOD, {}, ValueError, "NaN"),
        (np.dstack([GOOD] * 4), GOOD, {}, ValueError, "pass one channel, e.g. image[..., 0]"),
        (GOOD.astype(complex), GOOD, {}, TypeError, "must be a real array"),
        # A 0..1 mask resized with cubic overshoot (1.1 at its brightest) is read as 0..255.
        (GOOD * 0.4 + (GOOD & (np.arange(32) == 16)) * 0.7, GOOD, {}, ValueError, "clip"),
        (GOOD.astype(np.uint8) * 38, GOOD, {}, ValueError, "largest value is 38"),
        (GOOD, GOOD, {"frames": 1}, ValueError, "at least 2"),
        (
            GOOD,
            GOOD,
            {"frames": [0.0, 1.5]},
            ValueError,
            "frames as alpha values must lie in [0, 1]",
        ),
        (GOOD, GOOD, {"frames": [0.0, float("nan")]}, ValueError, "NaN"),
        (GOOD, GOOD, {"frames": True}, TypeError, "not a bool"),
        (GOOD, GOOD, {"frames": 24.0}, TypeError, "got float 24.0: pass int(frames)"),
        (GOOD, GOOD, {"frames": "5"}, TypeError, "int (the number of frames)"),
        (GOOD, GOOD, {"stagger": -0.1}, ValueError, "stagger must be >= 0 and < 1"),
        (GOOD, GOOD, {"stagger": 1.0}, ValueError, "stagger must be >= 0 and < 1"),
        (GOOD, GOOD, {"progress": 3}, TypeError, "progress must be a function"),
        (GOOD, GOOD, {"clusters": 0}, ValueError, "clusters must be >= 1"),
        (GOOD, GOOD, {"dither": None}, TypeError, "dither must be True or False"),
        (GOOD, GOOD, {"coherent": "no"}, TypeError, "coherent must be True or False"),
        (GOOD, GOOD, {"pairing": None}, ValueError, "pairing must be one of 'auto', 'whole'"),
        (GOOD, GOOD, {"fuzziness": 1.0}, ValueError, "fuzziness must be > 1"),
        (
            GOOD,
            RING,
            {"transport": "emd"},
            ValueError,
            "transport must be one of 'auto', 'flows', 'monotone'",
        ),
        (GOOD, GOOD, {"nor_weight": -1}, ValueError, "nor_weight"),
        (GOOD, GOOD, {"smoothness": "a lot"}, TypeError, "smoothness must be a number"),
        (np.array([["a", "b"], ["c", "d"]]), GOOD, {}, TypeError, "numeric or boolean"),
    ],
)
def test_bad_input_says_what_is_wrong(source, target, kwargs, error, words):
    with pytest.raises(error) as info:
        core.morph(source, target, **kwargs)
    assert words in str(info.value)


def test_more_clusters_than_pixels_means_one_per_pixel():
    # As in every group of a title: a dot has fewer pixels than the default 200 clusters.
    fewest = int(min(GOOD.sum(), RING.sum()))
    many = core.morph(GOOD, RING, 5, clusters=10_000).frames
    assert np.array_equal(many, core.morph(GOOD, RING, 5, clusters=fewest).frames)
    assert not np.array_equal(many, core.morph(GOOD, RING, 5, clusters=fewest // 2).frames)


def test_frames_may_be_a_generator_of_alphas():
    made = core.morph(GOOD, RING, (a / 4 for a in range(5)))
    assert np.array_equal(made.alphas, np.linspace(0, 1, 5))


def test_part_ids_of_any_size_are_kept_and_cost_nothing():
    # RGB colours or database keys as ids: 10**12 wrapped in int32 and lost a letter.
    big = np.array([10**12, 2**40, 5, 7], np.int64)
    src, dst = np.zeros((40, 160), bool), np.zeros((40, 160), bool)
    ls, ld = np.zeros(src.shape, np.int64), np.zeros(src.shape, np.int64)
    for k, ident in enumerate(big):
        src[10:30, 10 + 40 * k : 25 + 40 * k] = True
        ls[10:30, 10 + 40 * k : 25 + 40 * k] = ident
        dst[12:32, 12 + 40 * k : 30 + 40 * k] = True
        ld[12:32, 12 + 40 * k : 30 + 40 * k] = ident
    m = core.morph(src, dst, 5, source_parts=ls, target_parts=ld)
    assert sorted(g for g, _ in m.groups) == sorted((int(i),) for i in big)
    mid = m.frame(2) >= 0.5
    assert abs(mid.sum() / (0.5 * src.sum() + 0.5 * dst.sum()) - 1) < 0.05
    # Every letter is there mid-way: four pieces.
    assert ndimage.label(mid)[1] == 4
    # An explicit pairing is given, and reported, in the caller's ids.
    groups = [((int(i),), (int(i),)) for i in big]
    assert (
        core.morph(src, dst, 3, source_parts=ls, target_parts=ld, pairing=groups).groups == m.groups
    )
    as_array = np.array([[i, i] for i in big])
    assert core.morph(src, dst, 3, source_parts=ls, target_parts=ld, pairing=as_array).groups


def _square(n: int) -> np.ndarray:
    m = np.zeros((n, n), bool)
    m[n // 4 : 3 * n // 4, n // 4 : 3 * n // 4] = True
    return m


@pytest.mark.parametrize(
    "run",
    [
        # core.morph's cap is on its working grid (the canvas has none) ...
        lambda: core.morph(_square(1024), _disk(1024, 400.0) & ~_disk(1024, 200.0), frames=20_000),
        # ... sdf_morph's on its canvas stack.
        lambda: core.sdf_morph(_square(4096), _square(4096), frames=48),
    ],
    ids=["morph-working-grid", "sdf-canvas"],
)
def test_beyond_the_memory_budget_says_how_large_is_allowed(run):
    with pytest.raises(ValueError) as info:
        run()
    message = str(info.value)
    assert "M voxels" in message and "allowed" in message and "fewer frames" in message


def test_sdf_morph_checks_its_input_too():
    with pytest.raises(ValueError, match="same shape"):
        core.sdf_morph(GOOD, _disk(40), 4)


@pytest.mark.parametrize("kind", ["bool", "01", "uint8", "float"])
def test_accepts_the_usual_mask_encodings(kind):
    enc = {
        "bool": GOOD,
        "01": GOOD.astype(np.int64),
        "uint8": GOOD.astype(np.uint8) * 255,
        "float": GOOD.astype(np.float32),
    }[kind]
    m = core.morph(enc, enc, frames=3, clusters=20)
    assert np.array_equal(m.binary[0], GOOD)
    assert np.array_equal(m.binary[-1], GOOD)


def _soft_disks(n: int = 48, shift: int = 0) -> np.ndarray:
    """Two disks with anti-aliased 0..255 edges (grey levels all round), as a scan gives."""
    yy, xx = np.mgrid[:n, : 2 * n].astype(float)
    inside = np.zeros((n, 2 * n))
    for cx in (n / 2 + shift, 1.5 * n + shift):
        depth = 9.0 - np.hypot(yy - n / 2, xx - cx)
        inside = np.maximum(inside, np.clip(depth / 3 + 0.5, 0, 1))
    return np.round(inside * 255).astype(np.uint8)


def test_parts_labels_exactly_what_the_morph_takes_as_inside():
    soft, moved = _soft_disks(), _soft_disks(shift=3)
    assert ((soft > 0) & (soft < 128)).sum() > 50  # edge pixels below half grey
    labels = core.parts(soft)
    assert np.array_equal(labels > 0, soft > 127.5)
    # The README's use: the masks and their parts, as given.
    m = core.morph(soft, moved, 3, source_parts=labels, target_parts=core.parts(moved))
    assert m.groups == [((1,), (1,)), ((2,), (2,))]
    assert np.array_equal(m.binary[0], soft > 127.5)


def test_parts_refuses_what_morph_refuses():
    with pytest.raises(ValueError, match="2-D"):
        core.parts(np.zeros((8, 8, 3)))
    with pytest.raises(ValueError, match="NaN"):
        core.parts(np.full((8, 8), np.nan))


def test_canvas_sides_are_capped_but_a_letters_own_frame_is_not():
    from core import pipeline
    from core.inputs import MAX_SIDE

    wide = MAX_SIDE + 808
    s = np.zeros((40, wide), bool)
    d = np.zeros((40, wide), bool)
    s[10:30, 100:130] = True
    d[12:32, 160:186] = True
    with pytest.raises(ValueError, match=f"the largest side allowed is {MAX_SIDE}"):
        core.morph(s, d, 4, clusters=30)
    # A letter grown or turned in its own frame (core.letters passes the title's canvas
    # length) may reach past the cap: its work is bounded by the working grid. At the
    # panel's largest resolution (8192) a bake failed after a minute before.
    r = pipeline.morph(s, d, 4, clusters=30, canvas_length=float(MAX_SIDE))
    assert r.frame(2).shape == (40, wide) and (r.frame(2) >= 0.5).any()
