"""Limbs: the thin, long parts of a silhouette (a leg, an arm, a tail), each moved as itself.

Morphed with its body, a thin limb is lost: its mass is a small share of the shape's, the
blend spreads it thinner than the cut can keep, and a leg that swings (an arm waving
down) is drawn through the torso on straight lines and absorbed. Where both shapes have
a limb of one shape (up to a turn and a stretch about the joint where it meets the body),
the limb is cut off at that joint and morphs on its own, moved by the similarity that
lays its joint on the other's and its tip towards the other's tip: it swings about its
joint. The rest of the shape morphs as before; the frames are laid over each other.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.optimize import linear_sum_assignment

from .similarity import Similarity, warp

# The body is what a disk of this fraction of the shape's thickest inscribed radius can
# reach (a morphological opening); what it cannot are the thin parts.
LIMB_DEPTH = 0.5
# A limb holds at least this share of its shape's area and is this many times longer than
# wide; a shorter nub (a serif, a corner left by the opening) stays with the body. It holds
# at most MAX_SHARE: a shape that is mostly thin (a stick figure) is its own body.
MIN_SHARE = 0.01
MAX_SHARE = 0.5
ELONGATION = 4.0
# Two limbs pair when one laid on the other overlaps it this much (both widened by half
# the limb's width, so that a thin limb a little bent still counts) and their joints are
# at most MAX_REACH of the shape's size apart.
LIMB_IOU = 0.5
MAX_REACH = 0.4
# The limb keeps this many of its widths of the body around its joint, so that it stays
# attached while it swings.
ROOT = 1.0
# A limb not paired slides away only where the other shape has ink over less than this
# share of it (elsewhere the morph keeps it as a stroke of the other shape).
LONE_OVERLAP = 0.3
# A lone limb slides only where its body, fitted by a similarity, overlaps the other
# body this much (IoU): the body stays itself, so its joint's path is known.
LONE_BODY_IOU = 0.6
# Levels along a lone limb at which it is looked at for branches.
BRANCH_LEVELS = 8
# A lone limb that slides is nowhere thicker than this many times its mean width.
SLEEVE = 1.6


@dataclass(frozen=True)
class Limb:
    """One thin part: its pixels (with a root in the body), joint and far end (y, x)."""

    mask: np.ndarray
    own: np.ndarray  # the limb's pixels without the root
    joint: tuple[float, float]
    tip: tuple[float, float]
    width: float

    @property
    def length(self) -> float:
        """From the joint to the tip."""
        return float(np.hypot(*np.subtract(self.tip, self.joint)))

    @property
    def axis(self) -> np.ndarray:
        """The unit vector (dy, dx) from the joint towards the tip."""
        return np.subtract(self.tip, self.joint) / max(self.length, 1e-9)

    @property
    def heading(self) -> float:
        """The angle of joint -> tip, in the convention of `Similarity.angle`."""
        dy, dx = np.subtract(self.tip, self.joint)
        return float(np.arctan2(dx, dy))


def find(mask: np.ndarray) -> list[Limb]:
    """The limbs of a shape, largest first."""
    inside = np.asarray(mask, bool)
    depth = ndimage.distance_transform_edt(inside)
    r = LIMB_DEPTH * float(depth.max())
    if r < 1.5:
        return []
    core = depth > r
    body = inside & (ndimage.distance_transform_edt(~core) <= r)
    thin = inside & ~body
    labels, n = ndimage.label(thin, np.ones((3, 3), bool))
    if n == 0:
        return []
    area = float(inside.sum())
    touching = ndimage.binary_dilation(body, np.ones((3, 3), bool)) & thin
    out = []
    for k, box in enumerate(ndimage.find_objects(labels), start=1):
        own_box = labels[box] == k
        size = float(own_box.sum())
        if not MIN_SHARE * area <= size <= MAX_SHARE * area:
            continue
        contact = own_box & touching[box]
        if not contact.any():
            continue  # a piece of its own, not a limb
        origin = np.array([box[0].start, box[1].start], np.float64)
        joint = np.array(np.nonzero(contact), np.float64).mean(axis=1) + origin
        ys, xs = np.nonzero(own_box)
        ys, xs = ys + origin[0], xs + origin[1]
        reach = np.hypot(ys - joint[0], xs - joint[1])
        width = size / max(float(reach.max()), 1.0)
        # The tip is the middle of the far end (not its corner, which would tilt the limb).
        far = reach >= reach.max() - width
        tip = np.array([ys[far].mean(), xs[far].mean()])
        length = float(np.hypot(*(tip - joint)))
        if length < ELONGATION * width:
            continue
        own = np.zeros_like(inside)
        own[box] = own_box
        # The root: the body within ROOT widths of the joint's pixels, looked at near them.
        pad = int(np.ceil(ROOT * width)) + 1
        near = tuple(
            slice(max(0, side.start - pad), min(extent, side.stop + pad))
            for side, extent in zip(box, inside.shape, strict=True)
        )
        touch = np.zeros_like(inside)
        touch[box] = contact
        root = np.zeros_like(inside)
        root[near] = body[near] & (ndimage.distance_transform_edt(~touch[near]) <= ROOT * width)
        out.append(Limb(own | root, own, tuple(joint), tuple(tip), width))
    out.sort(key=lambda limb: -limb.own.sum())
    return out


def swing(a: Limb, b: Limb) -> Similarity:
    """The similarity that lays limb a's joint on b's and its tip towards b's tip."""
    turn = (b.heading - a.heading + np.pi) % (2 * np.pi) - np.pi
    return Similarity(a.joint, b.joint, b.length / max(a.length, 1.0), float(turn))


def _overlap(a: Limb, b: Limb, sim: Similarity) -> float:
    """IoU of limb a laid on b by sim, both widened by half b's width."""
    moved = warp(a.own.astype(np.float32), sim, a.own.shape) >= 0.5
    grow = max(1, int(round(0.5 * b.width)))
    st = ndimage.generate_binary_structure(2, 1)
    m = ndimage.binary_dilation(moved, st, grow)
    t = ndimage.binary_dilation(b.own, st, grow)
    union = np.count_nonzero(m | t)
    return np.count_nonzero(m & t) / union if union else 0.0


@dataclass(frozen=True)
class Lone:
    """A limb the other shape has nothing of: it slides into its joint (or out of it)."""

    limb: Limb
    appear: bool
    body: np.ndarray | None = None  # the body it slides into, at its own end


def lone(limbs: list[Limb], paired: list[Limb], other: np.ndarray) -> list[Limb]:
    """The limbs not paired that the other shape has little ink over (LONE_OVERLAP), that
    do not branch and are nowhere much thicker than on average (SLEEVE)."""
    ids = {id(limb) for limb in paired}
    return [
        limb
        for limb in limbs
        if id(limb) not in ids
        and np.count_nonzero(limb.own & other) < LONE_OVERLAP * np.count_nonzero(limb.own)
        and not _branches(limb)
        and _stroke(limb)
    ]


def _stroke(limb: Limb) -> bool:
    """Whether the limb is about as thick all along as on average (a leg, a twig), not
    thicker somewhere (a head on its neck), so that it can slide into its joint."""
    thickest = 2.0 * float(ndimage.distance_transform_edt(np.pad(limb.own, 1)).max())
    return thickest <= SLEEVE * limb.width


def _branches(limb: Limb) -> bool:
    """Whether the limb beyond some point along it is in more than one piece (an antler's
    tines): slid into its joint, it would come out in pieces."""
    ys, xs = np.nonzero(limb.own)
    proj = (np.c_[ys, xs] - np.asarray(limb.joint)) @ limb.axis
    along = np.full(limb.own.shape, -np.inf)
    along[ys, xs] = proj
    least = max(4.0, limb.width)
    for level in np.linspace(proj.min(), proj.max(), BRANCH_LEVELS + 2)[1:-1]:
        labels, n = ndimage.label(along >= level, np.ones((3, 3), bool))
        if n > 1 and (np.bincount(labels.ravel())[1:] >= least).sum() > 1:
            return True
    return False


def pair(
    source: np.ndarray, target: np.ndarray, found: tuple[list[Limb], list[Limb]] | None = None
) -> list[tuple[Limb, Limb, Similarity]]:
    """The limbs of source and target that pair, with the similarity of each pair."""
    ls, ld = found if found is not None else (find(source), find(target))
    if not ls or not ld:
        return []
    size = np.sqrt(0.5 * (float(np.count_nonzero(source)) + float(np.count_nonzero(target))))
    cost = np.full((len(ls), len(ld)), 1e6)
    sims = {}
    for i, a in enumerate(ls):
        for j, b in enumerate(ld):
            reach = np.hypot(*np.subtract(a.joint, b.joint)) / size
            if reach > MAX_REACH:
                continue
            sim = swing(a, b)
            iou = _overlap(a, b, sim)
            if iou < LIMB_IOU:
                continue
            sims[i, j] = sim
            cost[i, j] = (1.0 - iou) + reach
    rows, cols = linear_sum_assignment(cost)
    return [(ls[i], ld[j], sims[i, j]) for i, j in zip(rows, cols, strict=True) if (i, j) in sims]
