"""The add-on's options table (emm_addon/options.py) against core.morph, without bpy."""

from __future__ import annotations

import argparse
import inspect

import numpy as np
import pytest

import core
from emm_addon import options

ROWS = options.table(core.morph, tuple(core.PACINGS))


def test_every_option_handed_to_core_is_a_keyword_of_morph():
    params = inspect.signature(core.morph).parameters
    handed = {o.name for o in ROWS if o.core}
    assert handed and handed <= set(params), handed - set(params)
    # With a row's default, core.morph runs as with its own default (same frames).
    a = np.zeros((64, 64), bool)
    a[12:52, 8:30] = True
    b = np.zeros((64, 64), bool)
    b[16:44, 26:58] = True
    alphas = np.linspace(0, 1, 4)
    defaults = {o.name: o.default for o in ROWS if o.core}
    frames = core.morph(a, b, alphas, **defaults).frames
    assert np.array_equal(frames, core.morph(a, b, alphas).frames)


def test_pacing_offers_exactly_cores_pacings_by_their_own_names():
    (pacing,) = [o for o in ROWS if o.name == "pacing"]
    assert [i[0] for i in pacing.items] == list(core.PACINGS)
    assert pacing.default in core.PACINGS


@pytest.mark.parametrize("role", [options.OBJECT, options.STRIP])
def test_flags_parse_back_into_the_settings_they_name(role):
    parser = argparse.ArgumentParser()
    options.add_flags(parser, ROWS, role)
    args = parser.parse_args(
        ["--clusters", "37", "--nor-weight", "2.5", "--no-dither", "--pacing", "linear"]
    )
    given = options.given_flags(args, ROWS, role)
    assert given == {"clusters": 37, "nor_weight": 2.5, "dither": False, "pacing": "linear"}
    assert options.given_flags(parser.parse_args([]), ROWS, role) == {}
    with pytest.raises(SystemExit):
        parser.parse_args(["--pacing", "EVEN"])


def test_object_only_settings_have_no_sequencer_flag():
    parser = argparse.ArgumentParser()
    options.add_flags(parser, ROWS, options.STRIP)
    with pytest.raises(SystemExit):
        parser.parse_args(["--resolution", "64"])


def test_output_kind_flag_takes_its_identifiers_in_any_case():
    parser = argparse.ArgumentParser()
    options.add_flags(parser, ROWS, options.OBJECT)
    for word in ("geometry", "GEOMETRY", "Geometry"):
        assert options.given_flags(parser.parse_args(["--kind", word]), ROWS, "object") == {
            "kind": "GEOMETRY"
        }
    with pytest.raises(SystemExit):
        parser.parse_args(["--kind", "mesh"])
    strip = argparse.ArgumentParser()
    options.add_flags(strip, ROWS, options.STRIP)
    with pytest.raises(SystemExit):  # the sequencer has no Output setting
        strip.parse_args(["--kind", "geometry"])
