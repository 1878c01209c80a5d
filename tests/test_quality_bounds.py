"""Every bound of the title-grade and per-letter issues at 256 px (1024 px: make quality)."""

import numpy as np
import pytest

import core
from tools import metrics as q
from tools.quality import KNOWN_MISSES, all_failures, beyond
from tools.samples import pairs

SIZE = 256
FRAMES = 24
PAIRS = pairs()


@pytest.fixture(scope="module", params=list(PAIRS))
def measured(request):
    name = request.param
    pair = PAIRS[name]
    s, d = pair.masks(SIZE)
    ps, pd = pair.parts(SIZE)
    ideal = None if pair.ideal is None else (lambda a: pair.ideal(SIZE, a))
    m = core.morph(s, d, FRAMES, source_parts=ps, target_parts=pd)
    emm = q.evaluate(m, s, d, ideal, partial=pair.partial)
    emm["rigid_bound"] = pair.rigid_bound
    sdf = q.evaluate(core.sdf_morph(s, d, FRAMES), s, d, ideal)
    return name, emm, sdf


def test_title_grade_and_letter_bounds(measured):
    # Every bound of the title-grade and per-letter issues; a known miss may not get worse.
    name, emm, sdf = measured
    broken = all_failures(emm, sdf)
    for (pair, key), held in KNOWN_MISSES.items():
        if pair == name and key in broken:
            assert not beyond(key, emm[key], held), f"{name}: {key} {emm[key]} beyond {held}"
            del broken[key]
    assert not broken, f"{name}: {broken}"


def test_better_than_sdf_on_pop_ups_empty_frames_and_area(measured):
    name, emm, sdf = measured
    assert emm["popups"] <= sdf["popups"]
    assert emm["empty_frames"] <= sdf["empty_frames"]
    assert emm["area_error"] <= max(sdf["area_error"], q.BOUNDS["area_error"])


def test_rigid_motion_pairs_are_judged_against_their_ideal_motion(measured):
    name, emm, sdf = measured
    pair = PAIRS[name]
    if pair.ideal is None:
        assert emm["rigid_iou"] is None and sdf["rigid_iou"] is None
        return
    # The ideal motion starts and ends at the pair's own shapes (where it holds all) ...
    s, d = pair.masks(SIZE)
    if not pair.partial:
        assert q.iou(pair.ideal(SIZE, 0.0), s) == 1.0 and q.iou(pair.ideal(SIZE, 1.0), d) > 0.95
    # ... and the bound tells motion from blending where the ideal moves: sdf_morph, which
    # shrinks a shape in place while the other grows, breaks it where EMM holds it.
    assert emm["rigid_iou"] >= pair.rigid_bound
    if not pair.partial:
        assert sdf["rigid_iou"] < pair.rigid_bound


def test_the_distant_split_cannot_meet_the_perimeter_bound_once_torn():
    # Why its perimeter is a known miss: every frame of ours in two pieces has pieces
    # whose areas alone need more edge than the bound allows (isoperimetric inequality).
    s, d = PAIRS["disk-split"].masks(SIZE)
    m = core.morph(s, d, FRAMES)
    lin = (1 - m.alphas) * q.perimeter(s) + m.alphas * q.perimeter(d)
    torn = [i for i in range(1, FRAMES - 1) if len(q.piece_sizes(m.binary[i])) == 2]
    assert torn and torn[0] <= 2  # the halves part at once: their mass moves from frame 1
    first = torn[0]
    assert q.isoperimetric_floor(m.binary[first]) > q.BOUNDS["perimeter_ratio"] * lin[first]


def test_the_distant_split_cannot_meet_the_wobble_bound_once_torn():
    # Why its wobble is a known miss too. A closed outline turns by at least 2 pi
    # (Fenchel), so two pieces turn by at least 4 pi; smooth ends (a disk, two disks)
    # turn by 2 pi and 4 pi, so the bound allows 1.3 x 2 pi (1 + alpha), below 4 pi until
    # alpha = 2 / 1.3 - 1 = 0.54. Our halves part at once, from frame 1.
    s, d = PAIRS["disk-split"].masks(SIZE)
    m = core.morph(s, d, FRAMES)
    torn = [i for i in range(1, FRAMES - 1) if len(q.piece_sizes(m.binary[i])) == 2]
    first = torn[0]
    assert first <= 2
    assert 4 * np.pi > q.LETTER_BOUNDS["wobble"] * 2 * np.pi * (1 + m.alphas[first])
    # ... and ours, measured as the bound measures them, break it there.
    lin = (1 - m.alphas[first]) * q.turning(s) + m.alphas[first] * q.turning(d)
    assert q.turning(m.binary[first]) > q.LETTER_BOUNDS["wobble"] * lin


def test_a_dot_grown_into_a_letter_cannot_meet_the_perimeter_bound_at_first():
    # Why dot -> B's perimeter is a known miss: its area grows linearly, so at the first
    # step it is already 4 % of a B; no shape of that area (even 5 % less, as the area
    # bound allows) has as little edge as the bound asks, which interpolates the dot's
    # tiny perimeter: a disk of that area needs more (isoperimetric inequality).
    s, d = PAIRS["dot-B"].masks(SIZE)
    a = np.linspace(0.0, 1.0, FRAMES)
    lin = (1 - a) * q.perimeter(s) + a * q.perimeter(d)
    least_area = (1 - q.BOUNDS["area_error"]) * ((1 - a) * s.sum() + a * d.sum())
    floor = 2 * np.sqrt(np.pi * least_area)
    assert floor[1] > q.BOUNDS["perimeter_ratio"] * lin[1]
    # ... and ours stays within a few per cent of that floor's ratio there.
    ps, pd = PAIRS["dot-B"].parts(SIZE)
    m = core.morph(s, d, FRAMES, source_parts=ps, target_parts=pd)
    ours = q.perimeter(m.binary[1]) / lin[1]
    assert ours < 1.1 * floor[1] / lin[1]


def test_isoperimetric_floor_of_a_disk_is_its_perimeter():
    disk = PAIRS["disk-pinch"].masks(512)[0]
    assert q.isoperimetric_floor(disk) == pytest.approx(q.perimeter(disk), rel=0.02)
