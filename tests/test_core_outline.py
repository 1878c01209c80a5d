"""Frames as vector outlines: exact shapes, orientation, fill-back on real morphs, SVG."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from scipy import ndimage

from core import morph, outline
from tools import samples

EIGHT = np.ones((3, 3), bool)


def _iou(a: np.ndarray, b: np.ndarray) -> float:
    union = (a | b).sum()
    return float((a & b).sum() / union) if union else 1.0


def _pieces_and_holes(mask: np.ndarray) -> tuple[int, int]:
    """8-connected pieces and 4-connected holes (background not reaching the border)."""
    pieces = ndimage.label(mask, EIGHT)[1]
    labels, n = ndimage.label(np.pad(~mask, 1))
    return pieces, n - 1  # the padded border joins every outer background region into one


def _rotations(ring: np.ndarray) -> list[list[tuple[float, float]]]:
    pts = [tuple(p) for p in ring.tolist()]
    return [pts[i:] + pts[:i] for i in range(len(pts))]


def test_a_square_gives_its_edges_with_half_pixel_corner_cuts():
    frame = np.zeros((30, 20), np.float32)
    frame[10:20, 5:15] = 1.0  # rows 10..19, columns 5..14: the square [5, 15] x [10, 20]
    rings = outline.outlines(frame)
    assert len(rings) == 1
    # Marching squares cuts each corner between the two neighbouring pixel-edge midpoints;
    # the straight runs between them collapse to one edge each.
    expected = [
        (5.5, 10.0),
        (14.5, 10.0),
        (15.0, 10.5),
        (15.0, 19.5),
        (14.5, 20.0),
        (5.5, 20.0),
        (5.0, 19.5),
        (5.0, 10.5),
    ]
    assert expected in _rotations(rings[0])
    assert outline.signed_area(rings[0]) == pytest.approx(100 - 4 * 0.125)


def test_soft_edges_put_the_outline_between_pixel_centres():
    """A column of 0.25 next to 1.0 puts the 0.5 crossing a third of the way out."""
    frame = np.zeros((8, 8))
    frame[2:6, 2:5] = 1.0
    frame[2:6, 5] = 0.25
    (ring,) = outline.trace(frame)
    right = ring[np.isclose(ring[:, 1] % 1, 0.5) & (ring[:, 0] > 4)]
    # Between the centres x = 4.5 (1.0) and x = 5.5 (0.25): 0.5 is reached at 4.5 + 2/3.
    assert np.allclose(right[:, 0], 4.5 + 2 / 3)


def test_an_empty_frame_has_no_polygons_and_a_full_one_follows_the_canvas_edge():
    assert outline.outlines(np.zeros((16, 12))) == []
    assert outline.outlines(np.full((16, 12), 0.49)) == []
    (ring,) = outline.outlines(np.ones((16, 12)))
    assert ring[:, 0].min() == 0 and ring[:, 0].max() == 12
    assert ring[:, 1].min() == 0 and ring[:, 1].max() == 16


def test_holes_run_the_other_way_round_and_lie_inside_their_outline():
    frame = samples.holed_disk(128, 3).astype(np.float32)
    rings = outline.outlines(frame)
    areas = [outline.signed_area(r) for r in rings]
    outer = [r for r, a in zip(rings, areas, strict=True) if a > 0]
    holes = [r for r, a in zip(rings, areas, strict=True) if a < 0]
    assert len(outer) == 1 and len(holes) == 3
    filled_outer = outline.fill(outer, frame.shape)
    for hole in holes:
        assert filled_outer[outline.fill([hole], frame.shape)].all()
    # The outline's area is the pixel count (to within the corner cuts along the edge).
    assert sum(areas) == pytest.approx(frame.sum(), rel=0.01)


def test_diagonal_pixels_are_one_piece_and_diagonal_gaps_one_hole():
    """Saddles follow the labelling: pieces 8-connected, holes 4-connected."""
    frame = np.zeros((6, 6))
    frame[2, 2] = frame[3, 3] = 1.0
    assert len(outline.outlines(frame)) == 1
    ring = np.ones((7, 7))
    ring[0, :] = ring[-1, :] = ring[:, 0] = ring[:, -1] = 0
    ring[2, 2] = ring[3, 3] = ring[4, 4] = 0  # a hole made of diagonal steps: 3 holes
    rings = outline.outlines(ring)
    assert sorted(outline.signed_area(r) > 0 for r in rings) == [False, False, False, True]


def test_simplifying_keeps_every_traced_vertex_within_the_tolerance():
    frame = samples.glyphs("S", 256, "serif-bold").astype(np.float32)
    frame = ndimage.gaussian_filter(frame, 1.0)  # soft edges, as in morph frames
    traced = outline.trace(frame)
    simple = outline.outlines(frame, tolerance=0.25)
    assert len(traced) == len(simple)
    for full, few in zip(traced, simple, strict=True):
        assert len(few) < len(full) / 3
        # Kept vertices are traced vertices; every traced one is near the simple ring.
        assert np.isin(few.view([("", few.dtype)] * 2), full.view([("", full.dtype)] * 2)).all()
        a, b = few, np.roll(few, -1, axis=0)
        d = b - a
        t = np.clip(((full[:, None] - a[None]) * d[None]).sum(-1) / (d * d).sum(-1)[None], 0.0, 1.0)
        dist = np.linalg.norm(full[:, None] - a[None] - t[..., None] * d[None], axis=-1)
        assert dist.min(axis=1).max() <= 0.25 + 1e-9


def test_an_inset_outline_is_the_labelling_eroded_by_a_disk():
    frame = np.zeros((40, 50))
    frame[10:30, 5:45] = 1.0  # the rectangle [5, 45] x [10, 30]
    (ring,) = outline.outlines(frame, inset=3)
    assert ring[:, 0].min() == 8 and ring[:, 0].max() == 42
    assert ring[:, 1].min() == 13 and ring[:, 1].max() == 27
    glyph = samples.glyphs("S", 256, "serif-bold")
    for inset in (2, 6):
        # The outline runs half a pixel outside the border pixels' centres: a centre
        # stays when no outside centre lies within inset + 0.5.
        y, x = np.ogrid[-inset - 1 : inset + 2, -inset - 1 : inset + 2]
        eroded = ndimage.binary_erosion(glyph, x * x + y * y <= (inset + 0.5) ** 2)
        filled = outline.fill(outline.outlines(glyph.astype(float), inset=inset), glyph.shape)
        assert _iou(filled, eroded) >= 0.99
        assert not (filled & ~glyph).any()
    # A stroke thinner than twice the inset has nothing left.
    bar = np.zeros((20, 20))
    bar[5:15, 8:11] = 1.0
    assert outline.outlines(bar, inset=2) == []


def test_an_inset_pair_erodes_by_an_ellipse():
    frame = np.zeros((40, 60))
    frame[10:30, 5:55] = 1.0  # the rectangle [5, 55] x [10, 30]
    (ring,) = outline.outlines(frame, inset=(2.0, 6.0))  # 2 down, 6 across
    assert ring[:, 0].min() == pytest.approx(11, abs=0.05)
    assert ring[:, 0].max() == pytest.approx(49, abs=0.05)
    assert ring[:, 1].min() == pytest.approx(12, abs=0.05)
    assert ring[:, 1].max() == pytest.approx(28, abs=0.05)
    # A glyph against the erosion by the ellipse itself.
    glyph = samples.glyphs("S", 256, "serif-bold")
    y, x = np.ogrid[-6:7, -10:11]
    eroded = ndimage.binary_erosion(glyph, (x / 8.5) ** 2 + (y / 4.5) ** 2 <= 1)
    filled = outline.fill(outline.outlines(glyph.astype(float), inset=(4.0, 8.0)), glyph.shape)
    assert _iou(filled, eroded) >= 0.97
    # Equal insets are the disk's.
    square = outline.outlines(frame, inset=(3.0, 3.0))
    assert [r.tolist() for r in square] == [r.tolist() for r in outline.outlines(frame, inset=3)]


def test_an_inset_outline_keeps_its_outer_corners_sharp():
    # A bevel offsets each vertex along its normal: a corner that tracing cut across
    # its last cell would grow into a chamfer, where the title keeps a sharp corner.
    frame = np.zeros((60, 80))
    frame[10:50, 10:70] = 1.0
    frame[25:35, 30:50] = 0.0  # a hole: its corners are inner corners of the ink
    outer, hole = sorted(outline.outlines(frame, inset=4.3), key=outline.signed_area)[::-1]
    corners = np.array([(14.3, 14.3), (65.7, 14.3), (65.7, 45.7), (14.3, 45.7)])
    assert len(outer) == 4
    assert np.abs(outer[:, None] - corners[None]).max(axis=2).min(axis=1).max() <= 0.3
    assert len(hole) > 8  # rounded by the inset, as an erosion rounds inner corners
    # An acute tip (a right triangle's 45 degree corners) keeps its point as well.
    tri = np.zeros((80, 80))
    tri[10:70, 10:70] = np.tril(np.ones((60, 60)))[::-1]
    (ring,) = outline.outlines(tri, inset=3)
    ((traced, ins, outs),) = outline._trace(outline.inside_distance(tri >= 0.5), 3)
    unsharp = outline.simplify(traced, outline.TOLERANCE, ins, outs)
    assert len(ring) == 3 and len(unsharp) > 3
    assert outline.signed_area(ring) > outline.signed_area(unsharp)


def test_an_inset_outline_does_not_depend_on_the_empty_canvas_around_it():
    # The distances are taken on the labelling's box only: the same shape with more
    # canvas around it, or touching the canvas's edge, gives the same outlines.
    glyph = samples.glyphs("Title", 256, "sans-bold").astype(float)
    rows, cols = np.flatnonzero(glyph.any(axis=1)), np.flatnonzero(glyph.any(axis=0))
    tight = glyph[rows[0] : rows[-1] + 1, cols[0] + 3 : cols[-1] + 1]  # cut at the left
    big = np.pad(tight, ((40, 7), (0, 60)))  # still at the left edge
    for kw in ({"inset": 3.0}, {"inset": 3.0, "fillet": 2.5}):
        small_rings, big_rings = outline.outlines(tight, **kw), outline.outlines(big, **kw)
        shifted = [ring - (0, 40) for ring in big_rings]
        assert len(small_rings) == len(shifted)  # (vertices may differ where ties break)
        filled = outline.fill(small_rings, tight.shape)
        assert filled.sum() > 0.3 * (tight > 0).sum()
        # The same but for a few pixel centres on the outline, where ties break otherwise.
        assert (filled ^ outline.fill(shifted, tight.shape)).sum() <= 0.005 * filled.sum()


def test_a_fillet_rounds_only_the_inner_corners_of_an_inset_outline():
    inset, fillet = 6, 2
    rect = np.zeros((60, 80))
    rect[10:50, 10:70] = 1.0
    # No inner corner: the fillet changes nothing.
    plain = outline.outlines(rect, inset=inset)
    filleted = outline.outlines(rect, inset=inset, fillet=fillet)
    assert len(plain) == len(filleted) == 1 and np.array_equal(plain[0], filleted[0])
    # An L (the rectangle less its top right quarter): one inner corner, at (40, 30).
    ell = rect.copy()
    ell[10:30, 40:70] = 0.0
    labels = ell >= 0.5
    y, x = np.ogrid[-inset - 1 : inset + 2, -inset - 1 : inset + 2]
    disk = x * x + y * y <= (inset + 0.5) ** 2
    grown = {}
    for f in (0.0, fillet):
        rings = outline.outlines(ell, inset=inset, fillet=f)
        grown[f] = ndimage.binary_dilation(outline.fill(rings, labels.shape), disk)
    # Grown back by the inset (a disk, which also rounds the outer corners), the exact
    # erosion keeps the L's inner corner a point, where a bevel folds; the filleted one
    # is the same but for that corner, filled in.
    assert not (grown[0.0] & ~labels).any() and _iou(grown[0.0], labels) >= 0.97
    assert not (grown[0.0] & ~grown[fillet]).any()
    rows, cols = np.nonzero(grown[fillet] & ~grown[0.0])
    assert len(rows) >= 2 and np.hypot(cols + 0.5 - 40, rows + 0.5 - 30).max() <= 2 * fillet


@pytest.fixture(scope="module")
def morph_frames():
    """Every sample pair morphed at 256 x 256, 24 frames."""
    return {name: morph(*pair.masks(256), 24).frames for name, pair in samples.pairs().items()}


def test_filling_the_outlines_gives_back_every_frame_of_every_sample_morph(morph_frames):
    worst = (1.0, "")
    for name, frames in morph_frames.items():
        for i, frame in enumerate(frames):
            labels = frame >= 0.5
            assert np.array_equal(outline.fill(outline.trace(frame), labels.shape), labels)
            rings = outline.outlines(frame)
            iou = _iou(outline.fill(rings, labels.shape), labels)
            worst = min(worst, (iou, f"{name} frame {i}"))
            outer = sum(outline.signed_area(r) > 0 for r in rings)
            assert (outer, len(rings) - outer) == _pieces_and_holes(labels), (name, i)
    assert worst[0] >= 0.99, worst


def _parse_path(d: str) -> list[np.ndarray]:
    rings = []
    for sub in re.findall(r"M([^MZ]*)Z", d):
        rings.append(np.array(sub.split(), float).reshape(-1, 2))
    return rings


def test_svg_is_one_even_odd_path_that_fills_back_to_the_frame(tmp_path, morph_frames):
    frame = morph_frames["disk-3holes"][16]
    path = outline.write_svg(tmp_path / "f.svg", frame)
    root = ET.parse(path).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert (root.get("width"), root.get("height"), root.get("viewBox")) == (
        "256",
        "256",
        "0 0 256 256",
    )
    paths = root.findall("{http://www.w3.org/2000/svg}path")
    assert len(paths) == 1 and paths[0].get("fill-rule") == "evenodd"
    rings = _parse_path(paths[0].get("d"))
    assert len(rings) == 4  # the disk and its three holes
    labels = frame >= 0.5
    assert _iou(outline.fill(rings, labels.shape), labels) >= 0.99


def test_an_empty_frame_writes_an_svg_with_an_empty_path(tmp_path):
    root = ET.parse(outline.write_svg(tmp_path / "e.svg", np.zeros((10, 20)))).getroot()
    (path,) = root.findall("{http://www.w3.org/2000/svg}path")
    assert path.get("d") == ""


@pytest.mark.parametrize(
    ("frame", "words"),
    [
        (np.full((4, 4), np.nan), "NaN"),
        (np.zeros((2, 4, 4)), "2-D"),
    ],
)
def test_bad_frames_are_refused_with_a_sentence(frame, words):
    for inset in (0.0, 2.0):
        with pytest.raises(ValueError, match=words):
            outline.outlines(frame, inset=inset)
