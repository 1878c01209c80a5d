"""Issue 9's decisions (3D transition) and defects 2 and 16 (the command line)."""

from __future__ import annotations

from pathlib import Path

import pytest

SCENARIOS = Path(__file__).parent / "scenarios"


@pytest.fixture(scope="module")
def decisions(blender_module):
    """One Blender session through the decided cases and the command line's failures."""
    facts = blender_module((SCENARIOS / "decisions.py").read_text(), name="decisions")
    facts["stdout"] = blender_module.stdout
    facts["stderr"] = blender_module.stderr
    return facts


def test_animated_titles_are_read_where_they_meet_the_morph(decisions):
    r = decisions["animated"]
    assert r["first_frame"] == pytest.approx(r["source_at_start"], abs=0.05)
    assert r["last_frame"] == pytest.approx(r["target_at_end"], abs=0.05)


@pytest.mark.parametrize("case", ["viewport_hidden", "render_disabled", "eye_hidden"])
def test_hidden_titles_bake_and_keep_their_own_state(decisions, case):
    r = decisions[case]
    assert r["ret"] == ["FINISHED"] and r["removed"]
    own = {"viewport_hidden": [True, False], "render_disabled": [False, True]}
    assert r["before"] == own.get(case, [False, False])  # shown (as the user had it) before
    assert r["after"] == [True, True]  # the source is replaced by the target after


@pytest.mark.parametrize(
    "case, words",
    [
        ("excluded", "only in collections excluded from the view layer"),
        ("other_scene", "is not in the scene 'Scene'"),
        # Says where it is, and how the command line picks that scene.
        ("other_scene", "but in 'Other': switch to that scene"),
        ("other_scene", "-S 'Other' -c emm"),
        ("no_collection", "is not in the scene 'Scene'; link it into"),
    ],
)
def test_titles_the_scene_does_not_show_are_refused(decisions, case, words):
    r = decisions[case]
    assert r["message"] is not None and words in r["message"], r["message"]
    assert r["unchanged"]


def test_an_output_folder_without_slashes_lies_beside_the_blend(decisions):
    assert decisions["relative"] == ["//frames/A_to_B", True, False]


def test_the_command_line_says_one_line_for_a_zero_resolution(decisions):
    assert decisions["cli_resolution_0"] == 1
    assert (
        # The flag's range (the options table's, as in the panel), named by the flag.
        "emm: error: --resolution must be between 16 and 8192, got 0" in (decisions["stdout"])
    )
    assert "Traceback" not in decisions["stderr"]


def test_the_command_line_checks_it_can_save_before_baking(decisions):
    assert decisions["cli_cannot_save"] == 1
    assert "emm: error: The file cannot be saved to" in decisions["stdout"]
    assert not decisions["cli_cannot_save_frames"]
    assert decisions["cli_sequencer_cannot_save"] == 1
    assert decisions["stdout"].count("emm: error: The file cannot be saved to") == 2


def test_unsaved_files_get_a_folder_per_bake(decisions):
    assert decisions["unsaved"] == [True, [10, 10]]


def test_rebake_and_remove_say_why_they_are_greyed_out(decisions):
    rebake, remove, message = decisions["poll_without_results"]
    assert rebake is False and remove is False
    assert "This scene has no morph result: bake one first" in message
