"""Limbs both shapes have swing about their joints (core.limbs) instead of melting in."""

import numpy as np
import pytest
from matplotlib.path import Path

import core
from core import limbs

N = 160
# Canvas units: x in [-1, 4], y in [0, 5], y up.
_YS, _XS = np.mgrid[0:N, 0:N]
X = -1.0 + _XS / N * 5.0
Y = 5.0 - _YS / N * 5.0
# A torso with its arm straight up, and the same torso with the arm held out sideways.
ARM_UP = [(0, 0), (1, 0), (1, 4.5), (0.7, 4.5), (0.7, 3), (0, 3)]
ARM_OUT = [(0, 0), (1, 0), (1, 2.7), (2.5, 2.7), (2.5, 3), (0, 3)]
# Outside the torso (and its shoulder): where only the arm is.
AWAY = (X > 1.15) | (Y > 3.15)


def polygon(points) -> np.ndarray:
    return Path(points).contains_points(np.c_[X.ravel(), Y.ravel()]).reshape(N, N)


def bar(start, angle_deg: float, length: float, width: float) -> np.ndarray:
    u = np.array([np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))])
    t = (X - start[0]) * u[0] + (Y - start[1]) * u[1]
    q = -(X - start[0]) * u[1] + (Y - start[1]) * u[0]
    return (t >= 0) & (t <= length) & (np.abs(q) <= width / 2)


def canvas_point(x: float, y: float) -> tuple[float, float]:
    return (5.0 - y) / 5.0 * N, (x + 1.0) / 5.0 * N


def test_the_arm_is_a_limb_joined_at_the_shoulder():
    found = limbs.find(polygon(ARM_UP))
    assert len(found) == 1
    arm = found[0]
    # Its joint is where it meets the torso's top, its tip the far end of the arm.
    assert np.hypot(*np.subtract(arm.joint, canvas_point(0.85, 3.0))) < 4
    assert arm.width == pytest.approx(0.3 / 5 * N, rel=0.2)
    # The tip is the middle of the far end: on the arm's axis, within a width of its end.
    end = canvas_point(0.85, 4.5)
    assert abs(arm.tip[1] - end[1]) < 2 and 0 <= arm.tip[0] - end[0] < arm.width
    # The limb keeps a root in the body, so that it stays joined while it swings.
    assert (arm.mask & ~arm.own).any() and not (arm.own & ~arm.mask).any()


def test_shapes_of_one_stroke_width_and_short_nubs_have_no_limbs():
    ring = (np.hypot(X - 1.5, Y - 2.5) < 1.5) & (np.hypot(X - 1.5, Y - 2.5) > 1.2)
    assert limbs.find(ring) == []
    ell = polygon([(0, 0), (2, 0), (2, 0.4), (0.4, 0.4), (0.4, 3), (0, 3)])
    assert limbs.find(ell) == []
    # A stub a little longer than wide (a serif) stays with the body.
    stub = polygon([(0, 0), (1, 0), (1, 3), (0.85, 3), (0.85, 3.5), (0.55, 3.5), (0.55, 3), (0, 3)])
    assert limbs.find(stub) == []


def test_arms_pair_and_swing_a_quarter_turn():
    found = limbs.pair(polygon(ARM_UP), polygon(ARM_OUT))
    assert len(found) == 1
    _, _, swing = found[0]
    assert abs(np.degrees(swing.angle)) == pytest.approx(90, abs=6)
    assert swing.scale == pytest.approx(1.0, abs=0.1)


def test_unrelated_limbs_do_not_pair():
    # An arm into a leg on the far side: their joints are too far apart.
    leg = polygon([(0, 0), (1, 0), (1, 3), (0, 3)]) | bar((0.15, 0.05), -90, 1.5, 0.3)
    assert limbs.pair(polygon(ARM_UP), leg) == []


@pytest.mark.parametrize("pairing", ["auto", "whole"])
def test_the_arm_swings_through_the_middle(pairing):
    # Half-way, the arm points up and out at 45 degrees from the shoulder, whole and
    # straight; morphed with the torso (pairing="whole") it melts into a lump instead.
    s, d = polygon(ARM_UP), polygon(ARM_OUT)
    m = core.morph(s, d, [0.0, 0.5, 1.0], pairing=pairing)
    mid = m.frames[1] >= 0.5
    ideal = bar((0.925, 2.925), 45, 1.5, 0.3)
    got, want = mid & AWAY, ideal & AWAY
    iou = (got & want).sum() / (got | want).sum()
    if pairing == "auto":
        assert iou > 0.7
        assert got.sum() == pytest.approx((s & AWAY).sum(), rel=0.15)
    else:
        assert iou < 0.4
    assert m.groups == [((1,), (1,))]


def test_limbs_in_a_title_swing_and_the_rest_is_unchanged():
    # A title of two parts: the figure, and a letter-like block beside it that only moves.
    s = polygon(ARM_UP) & (X < 2.0)
    d = polygon(ARM_OUT)
    block_s = (X > 2.8) & (X < 3.6) & (Y > 3.6) & (Y < 4.6)
    block_d = (X > 2.8) & (X < 3.6) & (Y > 0.6) & (Y < 1.6)
    ps = np.where(s, 1, 0) + np.where(block_s, 2, 0)
    pd = np.where(d, 1, 0) + np.where(block_d, 2, 0)
    m = core.morph(s | block_s, d | block_d, [0.0, 0.5, 1.0], source_parts=ps, target_parts=pd)
    mid = m.frames[1] >= 0.5
    ideal = bar((0.925, 2.925), 45, 1.5, 0.3) & ~((X > 2.7) & (Y < 4.7))
    got, want = mid & AWAY & (X < 2.7), ideal & AWAY
    assert (got & want).sum() / (got | want).sum() > 0.7
    # The block is carried half-way down, as itself.
    moved = (X > 2.8) & (X < 3.6) & (Y > 2.1) & (Y < 3.1)
    box = mid & (X > 2.7)
    assert (box & moved).sum() / (box | moved).sum() > 0.9
    assert m.groups == [((1,), (1,)), ((2,), (2,))]


# The torso alone: ARM_UP without its arm.
TORSO = [(0, 0), (1, 0), (1, 3), (0, 3)]


def test_a_lone_arm_slides_into_its_shoulder_at_its_own_width():
    # Morphed into the torso alone, the arm does not thin to a thread: half-way it is
    # half as long, as thick as it was, and joined to the torso.
    s, d = polygon(ARM_UP), polygon(TORSO)
    m = core.morph(s, d, [0.0, 0.25, 0.5, 0.75, 1.0])
    frames = m.frames >= 0.5
    arm = (s & ~d).sum()
    width = 0.3 / 5 * N
    for a, f in zip(m.alphas[1:-1], frames[1:-1], strict=True):
        out = f & ~d
        assert out.sum() == pytest.approx((1 - a) * arm, rel=0.15)
        # As thick as the arm: its area over its height, above the shoulder.
        above = f & AWAY
        rows = np.flatnonzero(above.any(axis=1))
        assert above.sum() / len(rows) == pytest.approx(width, rel=0.25)
        assert core.topology.pieces(f)[1] == 1
    # The arm grows out of the shoulder the other way round.
    back = core.morph(d, s, [0.5]).frames[0] >= 0.5
    assert (back & ~d).sum() == pytest.approx(0.5 * arm, rel=0.15)


def test_only_lone_limbs_that_neither_branch_nor_lie_on_the_other_shape_slide():
    arm = limbs.find(polygon(ARM_UP))
    # The torso has no ink where the arm is: lone. A shape with ink over it: not lone.
    assert limbs.lone(arm, [], polygon(TORSO)) == arm
    assert limbs.lone(arm, [], polygon(ARM_UP) | polygon(TORSO)) == []
    assert limbs.lone(arm, arm, polygon(TORSO)) == []  # paired
    # A forked limb (a Y) would slide out in pieces.
    fork = (
        polygon(TORSO)
        | bar((0.5, 2.9), 90, 1.4, 0.25)
        | bar((0.5, 4.2), 60, 0.6, 0.25)
        | bar((0.5, 4.2), 120, 0.6, 0.25)
    )
    forked = limbs.find(fork)
    assert len(forked) == 1
    assert limbs.lone(forked, [], polygon(TORSO)) == []
