"""MorphResult as a researcher handles it: indexing, iteration, numpy, pickling."""

import pickle

import numpy as np
import pytest

import core
from tools import samples

N = 64


@pytest.fixture(scope="module")
def results():
    one = core.morph(samples.disk(N), samples.annulus(N), 5, clusters=40)
    # Two letters that move: made on demand by closures of every group's morph.
    two = core.morph(samples.two_disks(N), np.roll(samples.two_disks(N), 6, axis=1), 5)
    assert len(two.groups) == 2
    return {"one group": one, "two groups": two}


@pytest.mark.parametrize("name", ["one group", "two groups"])
def test_pickles_with_every_stage(results, name):
    m = results[name]
    back = pickle.loads(pickle.dumps(m))
    for field in ("frames", "binary", "blend", "alphas", "times"):
        assert np.array_equal(getattr(back, field), getattr(m, field)), field
    assert back.groups == m.groups and back.timings == m.timings
    assert np.array_equal(back.flows.matrix, m.flows.matrix)
    assert np.array_equal(back.frame(2), m.frame(2)) and back.shape == m.shape


def test_iteration_and_numpy_give_the_frames(results):
    m = results["two groups"]
    frames = list(m)
    assert len(frames) == len(m) == 5
    assert all(np.array_equal(f, m.frames[i]) for i, f in enumerate(frames))
    stack = np.asarray(m)
    assert stack.dtype == np.float32 and stack.shape == (5, N, N)
    assert np.array_equal(stack, m.frames)
    assert np.array_equal(np.asarray(m, bool), m.frames.astype(bool))
    assert repr(m) == f"<MorphResult: 5 frames of {N}x{N}, 2 groups>"


def test_frame_index_must_be_whole(results):
    m = results["one group"]
    assert np.array_equal(m.frame(np.int64(-1)), m.frames[-1])
    with pytest.raises(TypeError, match="frame index must be an int, got float 1.5"):
        m.frame(1.5)
    with pytest.raises(IndexError, match="use 0 to 4"):
        m.frame(5)


@pytest.mark.parametrize("two_groups", [False, True])
def test_reusing_the_input_buffers_leaves_the_result_alone(two_groups):
    # A batch script loads each next pose into the same arrays.
    src = samples.two_disks(N) if two_groups else samples.disk(N)
    dst = np.roll(src, 6, axis=1) if two_groups else samples.annulus(N)
    source, target = src.copy(), dst.copy()
    m = core.morph(source, target, 3, clusters=40)
    source[:] = False
    target[:] = True
    assert np.array_equal(m.frame(0) >= 0.5, src) and np.array_equal(m.frame(-1) >= 0.5, dst)


def test_the_alphas_given_are_kept_as_they_were():
    alphas = np.array([0.0, 0.25, 1.0])
    m = core.morph(samples.disk(N), samples.annulus(N), alphas, clusters=40)
    alphas[:] = 0.5  # the caller's array, reused
    assert m.alphas.tolist() == [0.0, 0.25, 1.0]


def test_a_stack_that_would_not_fit_is_refused_and_frames_still_stream(monkeypatch):
    # An anagram's letters are all carried, so no working-grid budget stops a long 4K
    # morph; its `frames` would be handed out at once and filled until the system kills
    # the process. Beyond the memory there is, the stack is refused with what to do.
    from core import result

    assert (result.available_memory() or 1) > 0
    s = samples.two_disks(N)
    m = core.morph(s, np.roll(s, 6, axis=1), 5)
    monkeypatch.setattr(result, "available_memory", lambda: 5 * N * N - 1)  # < 1 byte a pixel
    for stack in ("frames", "binary", "blend"):
        with pytest.raises(MemoryError, match=r"frame\(i\) or by iterating"):
            getattr(m, stack)
    # One frame at a time still works, and the whole stack once it fits.
    made = [f.copy() for f in m]
    assert len(made) == 5 and made[2].shape == (N, N)
    monkeypatch.setattr(result, "available_memory", lambda: 5 * N * N * 4)
    assert np.array_equal(m.frames[2], made[2])
