"""Bad input to core.morph and core.sdf_morph fails early with a message that says what to do."""

import numpy as np
import pytest

import core


def _disk(n: int = 32, r: float = 10.0) -> np.ndarray:
    yy, xx = np.mgrid[:n, :n]
    return (yy - n / 2) ** 2 + (xx - n / 2) ** 2 < r**2


GOOD = _disk()


@pytest.mark.parametrize(
    ("source", "target", "kwargs", "error", "words"),
    [
        (np.zeros((32, 32), bool), GOOD, {}, ValueError, "source is empty"),
        (GOOD, np.zeros((32, 32)), {}, ValueError, "target is empty"),
        (GOOD, _disk(40), {}, ValueError, "same shape"),
        (GOOD[None], GOOD, {}, ValueError, "2-D"),
        (np.full((32, 32), np.nan), GOOD, {}, ValueError, "NaN"),
        (GOOD, GOOD, {"frames": 1}, ValueError, "at least 2"),
        (GOOD, GOOD, {"frames": [0.0, 1.5]}, ValueError, "[0, 1]"),
        (GOOD, GOOD, {"frames": [0.0, float("nan")]}, ValueError, "NaN"),
        (GOOD, GOOD, {"frames": True}, TypeError, "not a bool"),
        (GOOD, GOOD, {"clusters": 0}, ValueError, "clusters must be >= 1"),
        (GOOD, GOOD, {"clusters": 10_000}, ValueError, "at most"),
        (GOOD, GOOD, {"fuzziness": 1.0}, ValueError, "fuzziness must be > 1"),
        (GOOD, GOOD, {"nor_weight": -1}, ValueError, "nor_weight"),
        (GOOD, GOOD, {"smoothness": "a lot"}, TypeError, "smoothness must be a number"),
        (np.array([["a", "b"], ["c", "d"]]), GOOD, {}, TypeError, "numeric or boolean"),
    ],
)
def test_bad_input_says_what_is_wrong(source, target, kwargs, error, words):
    with pytest.raises(error) as info:
        core.morph(source, target, **kwargs)
    assert words in str(info.value)


def _square(n: int) -> np.ndarray:
    m = np.zeros((n, n), bool)
    m[n // 4 : 3 * n // 4, n // 4 : 3 * n // 4] = True
    return m


@pytest.mark.parametrize(
    "run",
    [
        # core.morph's cap is on its working grid (the canvas has none) ...
        lambda: core.morph(_square(1024), _square(1024), frames=20_000),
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
