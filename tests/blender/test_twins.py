"""Issue 9, defects 3, 4, 8, 9: results sharing titles never restore the wrong state."""

from __future__ import annotations

from pathlib import Path

import pytest

SCENARIOS = Path(__file__).parent / "scenarios"
K = "CONSTANT"


@pytest.fixture(scope="module")
def twins(blender_module):
    """One Blender session with twins, a chain, copies and a renamed collection."""
    return blender_module((SCENARIOS / "twins.py").read_text(), name="twins")


def test_removing_one_of_two_identical_transitions_keeps_the_other(twins):
    assert twins["twin_names"] == ["A_to_B", "A_to_B_2"]
    r = twins["twin_after_remove"]
    assert r["keys_a"] == [[0.0, 0.0, K], [1.0, 1.0, K]]
    assert r["keys_b"] == [[10.0, 1.0, K], [11.0, 0.0, K]]
    assert r["shown"] == {"0": ["A"], "5": ["A_to_B"], "15": ["B"]}
    assert twins["twin_after_both"] == [True, True]


def test_a_chain_removed_gives_back_each_titles_own_state(twins):
    assert twins["chain_shown"] == {
        "0": ["A"],
        "5": ["A_to_B"],
        "15": [],  # B is render-disabled by the user: it stays so outside the morphs
        "25": ["B_to_C"],
        "35": ["C"],
    }
    assert twins["chain_viewport"]["15"] == ["B"]
    assert twins["chain_after"] == {
        "A": [False, False, True],
        "B": [False, True, True],
        "C": [False, False, True],
    }


def test_a_copied_result_rebakes_into_its_own_folder(twins):
    name, same_uid, same_folder = twins["copy_shares"]
    assert name == "A_to_B.001" and same_uid and same_folder
    r = twins["copy_rebaked"]
    assert r["original_frames_same"] and r["own_uid"] and r["own_material"]
    assert r["copy_folder"] == "//emm/A_to_B_001" and r["copy_files"] == 10
    # (Its folder is not //emm/A_to_B: the results removed before keep theirs for Undo.)
    assert r["original_image"] == r["original_folder"] + "/emm_0001.png"


def test_removing_a_copy_keeps_the_originals_keys_and_frames(twins):
    for key in ("copy_removed", "copy2_removed"):
        assert twins[key]["keys_a"] == [[0.0, 0.0, K], [1.0, 1.0, K]], key
    assert twins["copy_removed"]["shown"] == {"0": ["A"], "5": ["A_to_B"], "15": ["B"]}
    assert twins["copy_removed"]["original_material"]
    assert twins["copy2_removed"]["image"] and twins["copy2_removed"]["frames_same"]


def test_a_renamed_collection_does_not_hand_out_its_results_name(twins):
    assert twins["renamed"]["results"] == ["A_to_B", "A_to_B_2"]
    assert twins["renamed"]["first_frames_same"]


def test_a_linked_duplicate_of_a_keyed_title_starts_without_the_morphs_keys(twins):
    r = twins["linked_title"]
    assert r["dup_keys"] == [] and not r["dup_kept"] and r["original_keys"]
    assert r["shown"] == {"0": ["A", "A.001"], "45": ["A.001"]}  # A is morphed at 40


def test_a_title_sharing_its_action_gets_its_own_when_baked(twins):
    r = twins["linked_title"]
    assert r["shared_before"] and r["own_action"] and r["original_keys_same"]
    assert r["copy_keys"] == [[59.0, 0.0, K], [60.0, 1.0, K]]
    assert r["other_curves"] == ["location"]


def test_there_and_back_shows_the_first_title_again(twins):
    assert twins["there_and_back"] == {
        "0": ["A"],
        "5": ["There"],
        "15": ["B"],
        "25": ["Back"],
        "35": ["A"],
    }
