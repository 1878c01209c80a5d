"""Issue 9, defects 1, 5, 6, 7, 12, 13, 14: bakes that stop cleanly, saying why."""

from __future__ import annotations

from pathlib import Path

import pytest

SCENARIOS = Path(__file__).parent / "scenarios"


@pytest.fixture(scope="module")
def failures(blender_module):
    """One Blender session through every failure case."""
    return blender_module((SCENARIOS / "failures.py").read_text(), name="failures")


def refused(r: dict, words: str) -> None:
    assert r["message"] is not None and words.lower() in r["message"].lower(), r["message"]
    assert r["unchanged"]


def test_refused_failed_and_cancelled_first_bakes_leave_no_folder(failures):
    refused(failures["refused_first"], "text 'Blank' is empty")
    assert "no such pacing" in failures["failed_error"] and not failures["failed_left"]
    reports, left = failures["cancelled"]
    assert reports == [["WARNING", "The bake was cancelled; nothing was changed"]]
    assert not left


def test_target_deleted_during_a_modal_bake_leaves_nothing(failures):
    r = failures["deleted_during"]
    assert r["result"] == ["CANCELLED"]
    assert r["reports"][-1][0] == "ERROR" and "deleted during the bake" in r["reports"][-1][1]
    assert r["unchanged"] and not r["folder"]


def test_type_refusal_reads_well(failures):
    refused(failures["empty_source"], "The source 'Instance' is an empty;")
    refused(failures["instance_source"], "The source 'Instance' is a collection instance;")
    refused(failures["meta_source"], "The source 'Ball' is a metaball;")


def test_the_users_file_or_folder_where_the_frames_go_is_refused(failures):
    refused(failures["file_in_the_way"], "there is a file where the frames' folder goes")
    refused(failures["folder_in_the_way"], "holds files that are not morph frames ('keep.txt'")
    mine, keep, names = failures["users_files"]
    assert (mine, keep) == ("the user's notes", "keep")
    assert names == ["Mine", "Theirs"]  # no hidden .old or .new folders beside them


def test_rebake_refuses_a_material_of_the_users_and_renews_an_emptied_slot(failures):
    refused(failures["replaced_material"], "was replaced by 'Theirs'")
    assert failures["replaced_kept"] == [True, True]
    refused(failures["no_image_node"], "has no Image Texture node")
    assert failures["emptied_slot"] == ["FINISHED"]
    assert failures["deleted_material"] == ["FINISHED"]
    name, path, new_frames = failures["new_material"]
    assert name.startswith("EMM A_to_B") and path == "//emm/A_to_B/emm_0001.png" and new_frames


def test_missing_frames_are_counted_from_the_baked_length(failures):
    assert failures["longer_length"] is None
    assert "2 of its 10 frames are missing" in failures["shorter_length"]


def test_linked_titles_are_refused(failures):
    refused(failures["linked"], "is linked from")
    assert "library override" in failures["linked"]["message"]
    # The advice works: overrides bake, and their keys survive saving and reopening.
    assert failures["override_bake"] == ["FINISHED"]
    assert failures["override_keys_saved"] == [0.0, 10.0]  # first keys: source 0, target 10


def test_titles_in_an_overridden_collection_bake_into_the_scene(failures):
    r = failures["override_collection"]
    # Before the fix: "Could not (un)link the collection ... 'Titles' is overridden", a
    # traceback after the frames were written.
    assert r["message"] is None
    assert r["home"] == ["EMM OverA_to_OverB"] and r["at_root"]


def test_a_title_animated_by_a_linked_action_is_refused_before_any_change(failures):
    # Its keys would have to go into the library's action: on 5.0 the bake failed with a
    # traceback after making the plane, and left it behind.
    refused(failures["linked_action"], "animated by the action 'FlyIn', linked from")
    assert "make the action local" in failures["linked_action"]["message"]
    assert failures["linked_action"]["objects"] == ["AnimA", "AnimB"]


def test_a_title_with_visibility_keys_of_its_own_is_refused(failures):
    refused(failures["users_visibility_keys"], "has keys of its own on its visibility")
