"""Per-letter correspondence in Blender: titles morph letter by letter, or whole on request."""

from __future__ import annotations

import pytest

SCENARIO = """
import os
from pathlib import Path
import numpy as np
from scipy import ndimage
load_addon()
from emm_src.emm_addon import transition
from emm_src.emm_addon.settings import Settings
tmp = Path(os.environ["EMM_TMP"])
out = {}

def alpha(path):
    return load_png(path)[..., 3] >= 0.5

def pieces(mask):
    sizes = np.bincount(ndimage.label(mask, np.ones((3, 3)))[0].ravel())[1:]
    return int((sizes >= 0.002 * mask.sum()).sum())

def letters_kept(mask, letters):
    # Pieces of a frame that are one of the source's letters, moved (IoU > 0.9 once
    # laid on it by their centres).
    lab, n = ndimage.label(mask, np.ones((3, 3)))
    kept = 0
    for k in range(1, n + 1):
        piece = lab == k
        c = np.array(ndimage.center_of_mass(piece))
        for letter in letters:
            move = np.round(np.array(ndimage.center_of_mass(letter)) - c).astype(int)
            moved = np.roll(piece, tuple(move), axis=(0, 1))
            if (moved & letter).sum() > 0.9 * (moved | letter).sum():
                kept += 1
                break
    return kept

new_file()
a, b = text("Title1", "LEMON"), text("Title2", "MELON")
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "letters.blend"))
pg = settings(resolution=256, length=9)
out["defaults"] = [pg.pairing, pg.stagger]
plan = transition.plan(bpy.context, a, b, Settings.from_pg(pg))
out["parts"] = [int(plan.job.source_parts.max()), int(plan.job.target_parts.max())]

runs = {}
for pairing in ("auto", "whole"):
    name = f"LEMON_{pairing}"
    pg.pairing, pg.name = pairing, name
    bpy.ops.emm.bake(source="Title1", target="Title2")
    folder = tmp / "emm" / name
    files = sorted(folder.iterdir())
    runs[pairing] = [alpha(p) for p in files]
    lab, n = ndimage.label(runs[pairing][0], np.ones((3, 3)))
    source_letters = [lab == k for k in range(1, n + 1)]
    out[pairing] = {"pieces": [pieces(m) for m in runs[pairing]],
                    "kept": [letters_kept(m, source_letters) for m in runs[pairing]],
                    "stored": bpy.data.objects[name].emm.pairing}
out["differ"] = int(sum((x ^ y).sum() for x, y in zip(runs["auto"], runs["whole"])))

# Stagger reaches the result and the frames: the first letter leaves before the last.
pg.pairing, pg.stagger, pg.name = "auto", 0.6, "LEMON_stagger"
bpy.ops.emm.bake(source="Title1", target="Title2")
files = sorted((tmp / "emm" / "LEMON_stagger").iterdir())
early, start = alpha(files[1]), alpha(files[0])
w = start.shape[1]
cols = np.flatnonzero(start.any(axis=0))
span = cols[-1] - cols[0]
left = slice(0, cols[0] + span // 5)
middle = slice(cols[0] + 2 * span // 5, cols[0] + 3 * span // 5)  # the M, third of five
together = [alpha(p) for p in sorted((tmp / "emm" / "LEMON_auto").iterdir())]
out["stagger"] = {"stored": bpy.data.objects["LEMON_stagger"].emm.stagger,
                  "left_moved": int((early[:, left] ^ start[:, left]).sum()),
                  "middle_moved": int((early[:, middle] ^ start[:, middle]).sum()),
                  "middle_moved_together": int((together[1][:, middle] ^ start[:, middle]).sum())}

# Design -> Designer (both left-aligned at one place): every letter of Design is kept, so
# e and r grow from nothing beside it, and the kept letters stay as they are.
text("Title3", "Design"), text("Title4", "Designer")
pg.stagger, pg.name = 0.0, "Design_auto"
bpy.ops.emm.bake(source="Title3", target="Title4")
files = sorted((tmp / "emm" / "Design_auto").iterdir())
frames = [alpha(p) for p in files]
first, last = frames[0], frames[-1]
near = ndimage.binary_dilation(first, iterations=2)
new = last & ~near
kept_iou = [float((f & near & first).sum() / max(1, ((f & near) | first).sum())) for f in frames]
out["design"] = {"kept_iou": kept_iou,
                 "grown": [int((f & ~near).sum()) for f in frames], "new": int(new.sum())}

# ; -> : (one part each, two pieces each): piece by piece, nothing crosses the gap.
def rows_of(mask):
    lab, n = ndimage.label(mask, np.ones((3, 3)))
    boxes = sorted(ndimage.find_objects(lab), key=lambda b: b[0].start)
    return boxes[0][0].stop, boxes[-1][0].start

text("Title5", ";"), text("Title6", ":")
pg.name = "semi_auto"
bpy.ops.emm.bake(source="Title5", target="Title6")
frames = [alpha(p) for p in sorted((tmp / "emm" / "semi_auto").iterdir())]
(s_top, s_low), (d_top, d_low) = rows_of(frames[0]), rows_of(frames[-1])
gap = slice(max(s_top, d_top) + 1, min(s_low, d_low) - 1)
out["semi"] = {"gap_rows": gap.stop - gap.start, "in_gap": [int(f[gap].sum()) for f in frames],
               "pieces": [pieces(f) for f in frames]}

# A figure's arm swings from straight up to held out (filled curves, one island each):
# with Letters the arm is a limb that swings about the shoulder, so half-way it points
# up and out; morphed whole it melts into the shoulder.
def filled_curve(name, pts):
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions, cu.fill_mode = "2D", "BOTH"
    s = cu.splines.new("POLY")
    s.points.add(len(pts) - 1)
    for p, (x, y) in zip(s.points, pts):
        p.co = (x, y, 0, 1)
    s.use_cyclic_u = True
    obj = bpy.data.objects.new(name, cu)
    bpy.context.scene.collection.objects.link(obj)
    return obj

filled_curve("ArmUp", [(0, 0), (1, 0), (1, 4.5), (0.7, 4.5), (0.7, 3), (0, 3)])
filled_curve("ArmOut", [(0, 0), (1, 0), (1, 2.7), (2.5, 2.7), (2.5, 3), (0, 3)])
out["arm"] = {}
for pairing in ("auto", "whole"):
    pg.pairing, pg.name = pairing, f"arm_{pairing}"
    bpy.ops.emm.bake(source="ArmUp", target="ArmOut")
    frames = [alpha(p) for p in sorted((tmp / "emm" / pg.name).iterdir())]
    first, last = frames[0], frames[-1]
    rows, cols = np.nonzero(first & last)  # the torso
    top, right = rows.min(), cols.max()
    ends = ndimage.binary_dilation(first | last, iterations=2)
    # Up and out of the shoulder, where neither end's arm is: the arm half-way round.
    corner = np.zeros_like(first)
    corner[: top - 2, right + 3 :] = True
    corner &= ~ends
    mid = frames[len(frames) // 2]
    ys, xs = np.nonzero(mid & corner)
    arm_rows = np.flatnonzero((first & ~last).any(axis=1))
    out["arm"][pairing] = {"corner": int((mid & corner).sum()),
                           "arm": int((first & ~last).sum()), "pieces": pieces(mid),
                           "reach": float(np.hypot(ys - top, xs - right).max()) if len(ys) else 0.0,
                           "length": int(arm_rows.max() - arm_rows.min() + 1)}
emit(out)
"""


@pytest.fixture(scope="module")
def letters(blender_module):
    return blender_module(SCENARIO, name="letters")


def test_letters_is_the_default_and_text_gives_one_part_per_character(letters):
    assert letters["defaults"] == ["auto", 0.0]
    assert letters["parts"] == [5, 5]


def test_letters_keep_the_word_in_pieces_and_whole_melts_it(letters):
    # LEMON -> MELON: every letter is carried to its twin, so no frame has more pieces
    # than the five letters, and on the way the pieces are the letters themselves; the
    # whole-word morph moves mass from letter to letter, and its pieces are not.
    auto, whole = letters["auto"], letters["whole"]
    assert auto["stored"] == "auto" and whole["stored"] == "whole"
    assert auto["pieces"][0] == auto["pieces"][-1] == 5
    assert max(auto["pieces"]) <= 5
    inner = slice(1, -1)
    assert sum(auto["kept"][inner]) > sum(whole["kept"][inner]) + 5
    assert letters["differ"] > 0


def test_stagger_starts_the_first_letter_before_the_third(letters):
    # LEMON -> MELON with stagger 0.6: at the first step the L (first) is on its way and
    # the M (third) has not left yet; without stagger the M has already moved.
    s = letters["stagger"]
    assert s["stored"] == pytest.approx(0.6)
    assert s["left_moved"] > 0 and s["middle_moved"] == 0
    assert s["middle_moved_together"] > 0


def test_extra_letters_grow_beside_the_kept_ones(letters):
    # Design -> Designer: the six kept letters stay put all the way (they used to be
    # torn when the n was paired with "ner"), and e and r grow from nothing, steadily.
    d = letters["design"]
    assert min(d["kept_iou"]) > 0.95
    grown = d["grown"]
    assert grown[0] == 0 and grown[-1] == pytest.approx(d["new"], rel=0.05)
    assert all(b >= a for a, b in zip(grown, grown[1:], strict=False))  # only growing
    assert 0 < grown[len(grown) // 2] < d["new"]


def test_a_semicolon_becomes_a_colon_piece_by_piece(letters):
    # One part per character, two pieces each: the comma shrinks into the lower dot and
    # the upper dot stays; no frame has a pixel in the gap between them, or a third piece.
    semi = letters["semi"]
    assert semi["gap_rows"] > 3
    assert semi["in_gap"] == [0] * len(semi["in_gap"])
    assert semi["pieces"] == [2] * len(semi["pieces"])


def test_an_arm_swings_about_its_shoulder(letters):
    # Half-way from straight up to held out, the arm points up and out: most of its pixels
    # are in the corner beyond the shoulder that neither end covers, reaching nearly its
    # length from the shoulder, one piece with the torso. Morphed whole, the arm melts
    # into the shoulder: it reaches not much more than half as far.
    auto, whole = letters["arm"]["auto"], letters["arm"]["whole"]
    assert auto["corner"] > 0.5 * auto["arm"]
    assert auto["reach"] > 0.8 * auto["length"] and auto["pieces"] == 1
    assert whole["reach"] < 0.6 * whole["length"]
