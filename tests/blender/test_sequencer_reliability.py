"""Issue 9, defects 10, 11, 15 and the sequencer's decisions (muted, contained strips)."""

from __future__ import annotations

from pathlib import Path

import pytest

SCENARIOS = Path(__file__).parent / "scenarios"


@pytest.fixture(scope="module")
def seq(blender_module):
    """One edit: a look and a muted channel, a chain A -> B -> C, muted and nested strips."""
    path = SCENARIOS / "sequencer_reliability.py"
    return blender_module(path.read_text(), name="seq_reliability")


def test_the_morph_puts_back_every_scene_setting_it_touched(seq):
    assert seq["ret1"] == ["FINISHED"]
    assert seq["settings_changed"] == {
        k: {} for k in ("render", "image", "movie", "view", "display")
    }
    assert seq["look"] == "AgX - Punchy"


def test_the_morph_strip_skips_a_muted_channel(seq):
    assert seq["morph_channel"] == [4, False]
    assert seq["middle_area"] > 100  # the transition renders


def test_a_chain_with_a_strip_shown_alone_for_one_frame(seq):
    assert seq["ret2"] == ["FINISHED"]
    assert seq["b_keys"] == [[20.0, 1.0], [21.0, 0.0], [31.0, 1.0], [32.0, 0.0], [42.0, 1.0]]
    assert seq["b_alone_iou"] > 0.98
    assert seq["b_keys_after_first_removed"] == [[31.0, 1.0], [32.0, 0.0], [42.0, 1.0]]
    assert seq["b_at_25_iou"] > 0.98  # A and B both show where the first morph was
    assert seq["b_after_both"] == [[], 1.0, []]


@pytest.mark.parametrize(
    "case, words",
    [
        ("muted_strip", "the second strip 'E' is muted"),
        ("muted_channel", "the second strip 'E' is on the muted channel 2"),
        ("contained", "'F' ends before 'D' does, so 'D' would show again"),
    ],
)
def test_muted_and_contained_strips_are_refused(seq, case, words):
    msg, unchanged = seq[case]
    assert msg is not None and words.lower() in msg.lower(), msg
    assert unchanged


def test_a_copied_morph_strip_rebakes_on_its_own(seq):
    assert seq["copy_rebake"] == ["FINISHED"]
    assert seq["copy"] == dict.fromkeys(
        ("own_uid", "own_folder", "original_frames_same", "g_keys_same"), True
    )
    assert seq["copy_removed_g_keys_same"]


def test_a_renamed_morph_strip_keeps_its_folder(seq):
    assert seq["renamed"] == [["G_to_H_2", "Intro"], True]


def test_a_strip_deleted_during_a_modal_morph_leaves_nothing(seq):
    assert seq["doomed_start"] == ["RUNNING_MODAL"]
    r = seq["doomed"]
    assert r["result"] == ["CANCELLED"]
    assert r["report"][0] == "ERROR" and "deleted or renamed during the bake" in r["report"][1]
    assert r["strips"] and r["j_keys"] == [] and not r["folder"]


def test_a_copied_input_strip_is_named_on_rebake_and_released_on_remove(seq):
    msg, unchanged = seq["copied_input"]
    assert msg is not None and "'P' and 'P2' both count as the first strip" in msg, msg
    assert unchanged
    assert seq["copied_input_removed"] == [0, 0, [], []]
