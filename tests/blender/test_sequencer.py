"""The Video Sequencer transition: two strips in, one morph image strip above them out.

Each scenario builds an edit in a saved file, morphs, then renders frames before, inside
and after the transition through Blender's sequencer at 128x72 and checks the pixels.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

# The scenarios are modules in scenarios/ (seq_*.py); each runs in its own Blender.
SCENARIOS = Path(__file__).parent / "scenarios"


def srgb(c: float) -> float:
    """The sRGB encoding of a linear value."""
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


TEXTS = (SCENARIOS / "seq_texts.py").read_text()


@pytest.fixture(scope="module")
def texts(blender_module):
    """Morph "EMM" (red, channel 1, frames 1-30) into "OK" (blue, channel 2, frames 21-50)."""
    facts = blender_module(TEXTS, name="texts")
    facts["tmp"] = blender_module.tmp
    return facts


def test_text_morph_adds_one_image_strip_above(texts):
    assert texts["ret"] == ["FINISHED"]
    assert texts["after"] == sorted([*texts["before"], "Title1_to_Title2"])
    s = texts["strip"]
    assert s["type"] == "IMAGE" and s["channel"] == 3  # the first free one above both
    assert s["range"] == [21, 31]  # the overlap of frames 1-30 and 21-50
    assert s["blend"] == "ALPHA_OVER" and s["alpha"] == 1.0
    assert s["dir"] == "//emm/Title1_to_Title2/"
    assert s["elements"] == [f"emm_{i:04d}.png" for i in range(1, 11)]
    assert s["is_result"] and s["inputs"] == ["Title1", "Title2"]
    assert s["settings"] == [10, 60, 21, 31]
    assert texts["active"] == "Title1_to_Title2"
    if texts["audio"]:  # bpy 4.2 from PyPI has no audio, so no sound strips
        assert texts["sound"] == ["SOUND", 4, True]  # selected, yet no part of the morph
    dx, dy, scale = texts["transform"]
    assert scale == 1.0 and dx == int(dx) and dy == int(dy) and (dx, dy) != (0, 0)
    # A reduced render size scales the morph strip with the rest of the frame.
    assert np.abs(texts["half"]).max() < 1.5, texts["half"]


def test_text_morph_leaves_the_inputs_intact_and_keys_their_opacity(texts):
    assert texts["inputs"] == [[1, 31, 1, 1.0, "EMM"], [21, 51, 2, 1.0, "OK"]]
    hide = [[20.0, 1.0, "CONSTANT"], [21.0, 0.0, "CONSTANT"], [31.0, 1.0, "CONSTANT"]]
    assert texts["keys"] == {"a": hide, "b": hide}


def test_text_morph_frames_on_disk(texts):
    folder = Path(texts["folder"])
    assert folder == texts["tmp"] / "emm" / "Title1_to_Title2"
    assert texts["files"] == [f"emm_{i:04d}.png" for i in range(1, 11)]
    first = np.asarray(Image.open(folder / "emm_0001.png").convert("RGBA"))
    last = np.asarray(Image.open(folder / "emm_0010.png").convert("RGBA"))
    # Only the box around both titles (plus a margin), with the frame's parity.
    h, w = first.shape[:2]
    assert first.shape == last.shape and h < 72 and w < 128 and h % 2 == 0 and w % 2 == 0
    # Straight alpha: the colour is the same everywhere, the alpha is the shape.
    assert tuple(first[0, 0, :3]) == (255, 0, 0) and tuple(last[0, 0, :3]) == (0, 0, 255)
    assert (first[..., 3] > 127).sum() == texts["solo_area"]["a"]
    assert (last[..., 3] > 127).sum() == texts["solo_area"]["b"]


def test_text_morph_renders_first_morph_second(texts):
    r = {int(k): v for k, v in texts["renders"].items()}
    # Before: the first text alone, red.
    assert r[20]["iou"]["a"] > 0.98 and r[20]["iou"]["b"] < 0.5
    assert r[20]["color"] == pytest.approx([1, 0, 0], abs=0.02)
    # The morph's end frames are the inputs' silhouettes, to the pixel (no jump at the cut).
    assert r[21]["diff"]["a"] == 0 and r[30]["diff"]["b"] == 0
    # Inside: a shape that is neither, in a colour between red and blue (alpha 4/9).
    mid = r[25]
    assert mid["iou"]["a"] < 0.8 and mid["iou"]["b"] < 0.8
    lo, hi = sorted(texts["solo_area"].values())
    assert 0.8 * lo < mid["area"] < 1.2 * hi
    red, green, blue = mid["color"]
    assert 0.6 < red < 0.9 and green < 0.05 and 0.55 < blue < 0.85
    # After: the second text alone, blue.
    assert r[31]["iou"]["b"] > 0.98 and r[31]["iou"]["a"] < 0.5
    assert r[31]["color"] == pytest.approx([0, 0, 1], abs=0.02)


def write_pngs(folder: Path) -> None:
    """A green disk on transparency (RGBA) and the same picture without alpha (RGB)."""
    yy, xx = np.mgrid[0:72, 0:128]
    disk = (yy - 36) ** 2 + (xx - 64) ** 2 < 26**2
    rgba = np.zeros((72, 128, 4), np.uint8)
    rgba[..., :3] = (51, 204, 77)
    rgba[..., 3] = np.where(disk, 255, 0)
    Image.fromarray(rgba).save(folder / "disk.png")
    Image.fromarray(np.ascontiguousarray(rgba[..., :3])).save(folder / "opaque.png")


IMAGE = (SCENARIOS / "seq_image.py").read_text()


@pytest.fixture(scope="module")
def image(blender_module):
    """Morph a green disk image strip (frames 1-20) into an orange text (frames 21-40)."""
    write_pngs(blender_module.tmp)
    facts = blender_module(IMAGE, name="image")
    facts["tmp"] = blender_module.tmp
    return facts


def test_touching_strips_morph_over_the_length_centred_on_the_cut(image):
    assert image["ret"] == ["FINISHED"]
    s = image["strip"]
    assert s["type"] == "IMAGE" and s["channel"] == 2 and s["blend"] == "ALPHA_OVER"
    assert s["range"] == [16, 26]  # 10 frames: 5 of Disk's end, 5 of Word's start
    assert len(s["elements"]) == 10 and len(image["files"]) == 10
    # Nothing was trimmed: the strips keep their ranges and channel.
    assert image["inputs"] == [[1, 21, 1], [21, 41, 1]]
    hide = [[15.0, 1.0, "CONSTANT"], [16.0, 0.0, "CONSTANT"], [26.0, 1.0, "CONSTANT"]]
    assert image["keys"] == {"a": hide, "b": hide}


def test_image_morph_samples_the_image_colour(image):
    first = np.asarray(Image.open(Path(image["folder"]) / "emm_0001.png").convert("RGBA"))
    assert np.abs(first[0, 0, :3].astype(int) - (51, 204, 77)).max() <= 2
    disk = first[..., 3] > 127
    assert abs(int(disk.sum()) - int(np.pi * 26**2)) < 60


def test_image_morph_renders_disk_morph_text(image):
    r = {int(k): v for k, v in image["renders"].items()}
    assert r[15]["iou"]["a"] > 0.98
    assert r[15]["color"] == pytest.approx([0.2, 0.8, 0.3], abs=0.02)
    assert r[16]["iou"]["a"] > 0.95 and r[25]["iou"]["b"] > 0.95
    mid = r[21]
    assert mid["iou"]["a"] < 0.8 and mid["iou"]["b"] < 0.8 and mid["area"] > 0
    # Between green (0.2, 0.8, 0.3) and orange (1.0, 0.5, 0.0), mixed in linear light.
    red, green, blue = mid["color"]
    assert 0.4 < red < 0.95 and 0.5 < green < 0.8 and 0.0 < blue < 0.3
    assert r[26]["iou"]["b"] > 0.98
    assert r[26]["color"] == pytest.approx([1.0, 0.5, 0.0], abs=0.02)


BAD = (SCENARIOS / "seq_bad.py").read_text()


@pytest.fixture(scope="module")
def bad(blender_module):
    """Every refused morph, with its message and whether anything changed."""
    write_pngs(blender_module.tmp)
    facts = blender_module(BAD, name="bad")
    facts["stdout"] = blender_module.stdout
    return facts


@pytest.mark.parametrize(
    "case, words",
    [
        ("one", "select exactly two overlapping or touching strips (sound strips aside); 1 is"),
        ("three", "select exactly two overlapping or touching strips (sound strips aside); 3 are"),
        ("gap", "19 empty frames between 'A' and 'Far', more than the 10-frame transition"),
        ("unsupported", "'Adjust' is an adjustment strip; the morph takes text, image, movie"),
        ("no_alpha", "'Opaque' has no alpha channel"),
        ("empty_text", "text strip 'Empty' is empty"),
        ("too_long", "needs 6 frames of 'Short' but it is only 4 frames long"),
        ("missing", "no strip named 'Nope'"),
        ("meta", "'Inner' is inside a meta strip"),
        ("no_camera", "'Blind' shows nothing opaque at frame 100 at 128x72; give its scene a"),
        ("folder", "cannot create the output folder '/proc/emm-frames'"),
        (
            "hand_over",
            "'B' is the second strip of 'A_to_B' (frames 11 to 20) and would be the "
            "first strip of this morph over frames 15 to 30",
        ),
    ],
)
def test_bad_input_is_refused_and_changes_nothing(bad, case, words):
    r = bad[case]
    assert r["ret"] == ["CANCELLED"]
    assert words.lower() in r["msg"].lower(), r["msg"]
    assert r["unchanged"]


def test_bad_input_on_the_command_line(bad):
    assert bad["cli"] == {"gap": 1, "no_alpha": 1, "selection": 1}
    assert bad["cli_unchanged"]
    assert "emm: error: There are 19 empty frames between 'A' and 'Far'" in bad["stdout"]
    assert "emm: error: The first image strip 'Opaque' has no alpha channel" in bad["stdout"]
    assert "emm: error: Select exactly two" in bad["stdout"]


LIFE = (SCENARIOS / "seq_life.py").read_text()


@pytest.fixture(scope="module")
def life(blender_module, tmp_path_factory):
    """Morph, Undo, morph again, edit and re-bake, a refused re-bake, Remove.

    In a folder of its own: beside the other scenarios' files, whose frames are in
    //emm/Title1_to_Title2 too, its morph would be named Title1_to_Title2_2.
    """
    run = type(blender_module)(tmp_path_factory.mktemp("life"))
    facts = run(LIFE, name="life")
    facts["stdout"] = run.stdout
    return facts


def test_operators_flags_menus_and_panels(life):
    assert life["flags"] == ["REGISTER", "UNDO"]
    assert life["menus"] == [True, True]
    assert [name for _k, name, ok in life["strip_menu"] if ok] == [
        "emm.sequencer_morph",
        "emm.sequencer_rebake",
        "emm.sequencer_remove",
        "emm.sequencer_release",
    ]
    assert life["sequencer_scene"] == ["Scene", "Other"]
    for case in ("panel_new", "panel_result"):
        assert life[case] and all(ok for _kind, _name, ok in life[case]), life[case]
        assert "pacing" in {name for _kind, name, _ok in life[case]}
    ops = [name for kind, name, _ok in life["panel_result"] if kind == "operator"]
    assert ops == ["emm.sequencer_rebake", "emm.sequencer_remove", "emm.sequencer_morph"]
    assert ["label", "Title1 \u2192 Title2", True] in life["panel_result"]
    assert life["size"] == [128, 72]
    assert "The render size changed: re-bake" in life["panel_resized"]
    assert not any("render size" in n for _k, n, _ok in life["panel_result"])


def test_undo_after_morph_restores_the_edit(life):
    assert "Title1_to_Title2" in life["before_undo"]
    fade = [[1.0, 0.0, "BEZIER"], [5.0, 1.0, "BEZIER"]]
    assert life["after_undo"] == {"strips": ["Title1", "Title2"], "keys": [fade, []]}


def test_morph_keeps_the_users_fade(life):
    keys_a = life["first_bake"]["keys"][0]
    assert keys_a == [
        [1.0, 0.0, "BEZIER"],
        [5.0, 1.0, "BEZIER"],
        [20.0, 1.0, "CONSTANT"],
        [21.0, 0.0, "CONSTANT"],
        [31.0, 1.0, "CONSTANT"],
    ]


def test_rebake_follows_edited_and_moved_strips(life):
    r = life["rebake"]
    assert r["ret"] == ["FINISHED"]
    s = r["strip"]
    assert s["range"] == [16, 31] and s["channel"] == 3 and len(s["elements"]) == 15
    assert s["settings"][2:] == [16, 31]
    assert r["files"] == [f"emm_{i:04d}.png" for i in range(1, 16)]
    hide_b = [[15.0, 1.0, "CONSTANT"], [16.0, 0.0, "CONSTANT"], [31.0, 1.0, "CONSTANT"]]
    assert r["keys"][1] == hide_b
    assert [k[0] for k in r["keys"][0]] == [1.0, 5.0, 15.0, 16.0, 31.0]  # old keys gone
    # The morph now ends on "GO" (the renders use the re-baked frames, not a cache).
    assert r["iou_last"] > 0.95 and r["iou_after"] > 0.98


def test_rebake_refuses_an_emptied_text_and_changes_nothing(life):
    assert "text strip 'Title2' is empty" in life["empty_rebake"]
    assert life["empty_rebake_unchanged"]


def test_rebake_refuses_a_users_key_inside_the_transition(life):
    assert "opacity of 'Title2' is keyed at frame 25" in life["conflict"]
    assert [k[0] for k in life["conflict_keys"]] == [15.0, 16.0, 25.0, 31.0]


def test_remove_shows_the_inputs_again(life):
    r = life["removed"]
    assert r["strips"] == ["Title1", "Title2"]
    assert r["keys"] == [[[1.0, 0.0, "BEZIER"], [5.0, 1.0, "BEZIER"]], []]
    assert r["alpha"] == [1.0, 1.0] and r["files"] == 15
    assert "'Title1' is not a sequencer morph" in life["not_result"]
    message, remove_poll = life["no_morph"]
    assert "The sequencer has no morph strip: make one first" in message
    assert remove_poll is False


MORE = (SCENARIOS / "seq_more.py").read_text()


@pytest.fixture(scope="module")
def more(blender_module):
    """A movie with alpha into a scene strip, a colour strip into a text, an opaque movie."""
    facts = blender_module(MORE, name="more")
    facts["stdout"] = blender_module.stdout
    return facts


def test_movie_with_alpha_into_scene_strip(more):
    assert more["movie_range"] == [1, 17] and more["ret"] == ["FINISHED"]
    assert more["output_after"] == ["FFMPEG", "QTRLE", True]
    assert more["muted_channel"] == [1.0, True]
    s = more["strip"]
    assert s["type"] == "IMAGE" and s["channel"] == 3 and s["range"] == [9, 17]
    r = {int(k): v for k, v in more["renders"].items()}
    assert r[8]["iou"]["a"] > 0.98 and r[8]["color"] == pytest.approx([0.9, 0.2, 0.6], abs=0.03)
    assert r[9]["iou"]["a"] > 0.95 and r[16]["iou"]["b"] > 0.95
    assert r[12]["iou"]["a"] < 0.8 and r[12]["iou"]["b"] < 0.8 and r[12]["area"] > 0
    # Workbench's object colour is linear; the sequencer shows it sRGB-encoded.
    disk = [float(srgb(c)) for c in (0.1, 0.3, 1.0)]
    assert r[17]["iou"]["b"] > 0.98 and r[17]["color"] == pytest.approx(disk, abs=0.02)


def test_color_strip_into_text(more):
    assert more["color_ret"] == ["FINISHED"]
    s = more["color_strip"]
    assert s["range"] == [50, 56] and s["channel"] == 5
    first, last = (np.asarray(Image.open(p).convert("RGBA")) for p in more["color_files"])
    assert (first[..., 3] > 127).mean() > 0.99  # the whole frame
    assert tuple(first[0, 0, :3]) == (255, 255, 0)
    assert 0.02 < (last[..., 3] > 127).mean() < 0.3  # the word
    assert np.abs(last[0, 0, :3].astype(int) - (0, 153, 0)).max() <= 1


def test_opaque_movie_is_refused(more):
    assert "'Opaque' renders as a solid rectangle" in more["opaque"]
    assert "alpha channel" in more["opaque"]
    assert "Opaque_to_After" not in more["opaque_strips"]


HEADLESS = (SCENARIOS / "seq_headless.py").read_text()

REBAKE = (SCENARIOS / "seq_rebake.py").read_text()

# A fresh Blender without the add-on opens the saved edit and renders it, as a farm would.
FARM_RENDER = (SCENARIOS / "seq_farm_render.py").read_text()


def test_command_line_morph_then_a_plain_blender_renders_it(blender):
    assert blender(HEADLESS, name="headless") == {"rc": 0}
    line = "emm: morphed 'Title1' into 'Title2' over frames 17 to 24: strip 'Cut' on channel 2"
    assert line in blender.stdout
    assert "emm: saved" in blender.stdout
    r = blender(FARM_RENDER, name="farm_render")
    assert r["addon"] is False
    assert r["cut"] == ["IMAGE", 2, 17, 25, "//emm/Cut/"]
    assert r["16"][1] == [1.0, 0.0, 0.0] and r["25"][1] == [0.0, 0.0, 1.0]
    assert r["17"][0] > 0 and r["24"][0] > 0  # the morph's end frames
    red, green, blue = r["20"][1]  # alpha 3/7: mostly red, some blue
    assert 0.7 < red < 0.95 and green < 0.05 and 0.5 < blue < 0.8
    # Re-bake the saved edit from the command line, with an option.
    r = blender(REBAKE, name="rebake_cli")
    assert r == {
        "rc": 0,
        "easing": ["LINEAR", "EASE_IN"],
        "pacing": ["even", "linear"],
        "old_pacing": ["even", "even"],
        "files": 8,
    }
    assert "emm: saved" in blender.stdout


UNSAVED = (SCENARIOS / "seq_unsaved.py").read_text()


def test_unsaved_file_uses_a_temporary_folder_and_long_names_fit_and_are_cleaned(blender):
    r = blender(UNSAVED, name="unsaved")
    assert r["ret"] == ["FINISHED"]
    assert len(r["name"].encode()) == 61 and r["name"].startswith("A" * 40 + "_to_B")
    assert r["folder_name"] == r["name"]  # the folder keeps the strip's name
    assert Path(r["dir"]).is_absolute() and r["dir"].startswith(r["temp"])
    assert r["files"] == 10
    assert "not saved" in blender.stdout
    assert r["rebake"] == ["FINISHED"] and r["rebake_dir"] == r["dir"]
    assert r["rebake_holder"] == [r["folder_name"]]
    assert r["copy"] == [["FINISHED"], True, True]
    assert r["removed_kept"]  # Undo may still bring the strip back
    assert r["closed"] == [False, False]


def test_renamed_inputs_still_rebake(life):
    assert life["renamed_rebake"] == ["FINISHED"]
    assert life["renamed_inputs"] == ["Intro", "Outro"]


def test_strips_hidden_by_a_deleted_morph_can_be_shown_again(life):
    panel = life["orphan_panel"]
    assert any(k == "label" and "deleted morph (frames 18-30)" in n for k, n, _ in panel), panel
    assert ["operator", "emm.sequencer_release", True] in panel
    assert life["orphan_keys"] == [5, 3]  # Intro: its fade (2) and the morph (3); Outro: 3
    fade = [[1.0, 0.0, "BEZIER"], [5.0, 1.0, "BEZIER"]]
    assert life["released"] == {"keys": [fade, []], "records": [0, 0]}
    assert "No deleted morph hides 'Outro'" in life["release_again"]


CHAIN = (SCENARIOS / "seq_chain.py").read_text()


def test_a_strip_between_two_morphs(blender):
    r = blender(CHAIN, name="chain")
    assert r["ab"] == ["FINISHED"] and r["bc"] == ["FINISHED"]
    # A_to_B (frames 11-20) lies above A and B on channel 3; B_to_C above C's channel 3.
    assert r["channels"] == [3, 4]
    assert r["b_keys"] == [10.0, 11.0, 21.0, 30.0, 31.0, 41.0]
    assert r["b_records"] == ["first", "second"]
    assert r["rebake"] == ["FINISHED"] and r["easing"] == "EASE_IN"
    # Ease in: the middle frame is still close to "EMM", so its area changes.
    assert r["mid_area"][0] != r["mid_area"][1]
    assert r["b_keys_after"] == [30.0, 31.0, 41.0] and r["b_records_after"] == ["first"]
    assert r["bc_still"]


MODAL = (SCENARIOS / "seq_modal.py").read_text()


def test_modal_morph_cancels_with_esc_and_finishes_on_timer_steps(blender):
    r = blender(MODAL, name="modal_seq")
    assert r["esc_start"] == ["RUNNING_MODAL"] and r["esc"] == ["CANCELLED"]
    assert r["esc_reports"] == [["WARNING", "The bake was cancelled; nothing was changed"]]
    assert r["esc_strips"] == ["Title1", "Title2"]
    assert r["esc_keys"] == [[], []] and r["esc_files"] == []
    assert r["done"] == ["FINISHED"]
    assert r["done_reports"][-1][0] == "INFO"
    assert "Morphed 'Title1' into 'Title2' over frames 21 to 30" in r["done_reports"][-1][1]
    assert r["done_strips"] == ["Title1", "Title1_to_Title2", "Title2"]
    assert r["active"] == "Title1_to_Title2"


def test_a_transparent_image_showing_a_rectangle_morphs(more):
    # A lower-third bar (a PNG, clear but for one opaque rectangle) was refused as "a
    # solid rectangle: it has no transparency", the opaque movie's refusal.
    assert more["bar"] == ["FINISHED"]
